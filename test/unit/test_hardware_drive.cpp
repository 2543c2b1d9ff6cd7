// DriveLink against the DriveEmulator (the drive firmware's own logic) in memory, on a fake
// millisecond clock: command in -> outputs and status out, resend rate, link loss -> safe
// outputs within 0.3 s, the motion gate, corrupt bytes, refused commands.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "cotton_rover/hardware/drive_link.h"
#include "cotton_rover/hardware/emulators.h"

using namespace cotton_rover;
using namespace cotton_rover::hardware;

namespace {

int countType(const std::vector<uint8_t>& bytes, protocol::MsgType t) {
  protocol::Parser p;
  int n = 0;
  for (uint8_t b : bytes) {
    protocol::Parser::Event e = p.feed(b);
    while (e != protocol::Parser::Event::kNone) {
      if (e == protocol::Parser::Event::kFrame && p.frame().type == t) ++n;
      e = p.poll();
    }
  }
  return n;
}

/// Bridge core + fake Arduino joined by a "cable" that can be cut, stepped 1 ms at a time.
struct DriveRig {
  DriveLink bridge;
  DriveEmulator arduino;
  firmware::DriveInputs inputs;
  uint32_t ms = 0;
  bool cable = true;
  int commands_to_arduino = 0;
  uint32_t last_command_delivered_ms = 0;
  std::vector<uint8_t> inject_to_arduino, inject_to_bridge;

  double now() const { return ms * 0.001; }
  DriveRig() {
    bridge.link().portOpened(0.0);
    step(1);
  }
  void step(int n = 1) {
    for (int i = 0; i < n; ++i) {
      ++ms;
      arduino.setInputs(inputs);
      arduino.runUntil(ms);
      std::vector<uint8_t> up = arduino.takeOutput();
      up.insert(up.begin(), inject_to_bridge.begin(), inject_to_bridge.end());
      inject_to_bridge.clear();
      if (cable) bridge.receive(up.data(), up.size(), now());
      bridge.update(now());
      std::vector<uint8_t> down = bridge.takeOutput();
      const int cmds = countType(down, protocol::MsgType::kDriveCommand);
      commands_to_arduino += cmds;
      if (cmds > 0 && cable) last_command_delivered_ms = ms;
      down.insert(down.begin(), inject_to_arduino.begin(), inject_to_arduino.end());
      inject_to_arduino.clear();
      if (cable) arduino.receive(down.data(), down.size());
    }
  }
  void stepFor(double seconds) { step(static_cast<int>(std::lround(seconds * 1000.0))); }
  CommandResult drive(double throttle, double swash, double artic, bool enable = true) {
    DriveCommandSi c;
    c.enable = enable;
    c.throttle = throttle;
    c.swashplate = swash;
    c.articulation = artic;
    c.speed_setpoint = 0.4;
    return bridge.command(c, now(), now());
  }
  /// Upstream publishing at 10 Hz for @p seconds.
  void driveFor(double seconds, double throttle, double swash, double artic) {
    const int steps = static_cast<int>(std::lround(seconds * 1000.0));
    for (int i = 0; i < steps; ++i) {
      if (i % 100 == 0) drive(throttle, swash, artic);
      step();
    }
  }
  bool arduinoSafe() const {
    const firmware::DriveOutputs& o = arduino.outputs();
    return o.throttle_us == 1000 && o.swash_us == 1500 && o.relay == 0;
  }
};

}  // namespace

TEST(HardwareDrive, HelloExchangeBringsTheLinkUp) {
  DriveRig r;
  r.step(20);
  EXPECT_EQ(r.bridge.link().state(), LinkState::kUp);
  const DriveStatusSi s = r.bridge.status(r.now());
  EXPECT_EQ(s.link.protocol_version, protocol::kProtocolVersion);
  EXPECT_EQ(s.link.firmware_version, firmware::kFirmwareVersion);
  EXPECT_EQ(s.link.controller_resets, 0u);  // boot Hello + reply to our request
}

TEST(HardwareDrive, CommandInStatusOut) {
  DriveRig r;
  r.step(20);
  r.inputs.articulation_adc = 512 + 100;  // 0.196 rad
  r.inputs.encoder_left = 1234;
  r.inputs.encoder_right = -56;
  ASSERT_EQ(r.drive(0.5, 0.3, 0.2), CommandResult::kAccepted);
  r.step(60);
  EXPECT_TRUE(r.bridge.motionCommanded(r.now()));
  EXPECT_EQ(r.arduino.outputs().throttle_us, 1500);
  EXPECT_EQ(r.arduino.outputs().swash_us, 1650);
  EXPECT_EQ(r.bridge.lastSent().throttle_permille, 500);
  EXPECT_EQ(r.bridge.lastSent().articulation_mrad, 200);
  EXPECT_EQ(r.bridge.lastSent().speed_setpoint_mm_s, 400);
  ASSERT_TRUE(r.bridge.takeStatusUpdate());
  const DriveStatusSi s = r.bridge.status(r.now());
  ASSERT_TRUE(s.valid);
  EXPECT_EQ(s.faults, 0);
  EXPECT_TRUE(s.motion_allowed);
  EXPECT_EQ(s.link.state, LinkState::kUp);
  EXPECT_EQ(s.encoder_left_ticks, 1234);
  EXPECT_EQ(s.encoder_right_ticks, -56);
  EXPECT_FLOAT_EQ(s.throttle, 0.5f);
  EXPECT_FLOAT_EQ(s.swashplate, 0.3f);
  EXPECT_NEAR(s.articulation, 0.196, 1e-3);
  EXPECT_NEAR(s.articulation_target, 0.2, 1e-6);
  EXPECT_EQ(s.articulation_adc, 612);
  EXPECT_EQ(s.last_command_sequence, r.bridge.lastSent().sequence);
  EXPECT_LT(s.link.last_frame_age, 0.06f);
  EXPECT_FALSE(std::isnan(s.link.round_trip_latency));
  EXPECT_LE(s.link.round_trip_latency, 0.003f);  // one or two fake ms
  // Articulation target 0.2 rad, measured 0.196: inside the hysteresis, relays off.
  EXPECT_EQ(r.arduino.outputs().relay, 0);
  r.inputs.articulation_adc = 512;  // straight: 0.2 rad error -> turn left
  r.step(30);
  EXPECT_EQ(r.arduino.outputs().relay, 1);
  EXPECT_EQ(r.bridge.status(r.now()).articulation_relay, 1);
}

TEST(HardwareDrive, ResendsTheLastCommandAtLeastAt20Hz) {
  DriveRig r;
  r.step(20);
  const int before = r.commands_to_arduino;
  r.driveFor(1.0, 0.2, 0.1, 0.0);  // upstream at 10 Hz
  EXPECT_GE(r.commands_to_arduino - before, 20);
  EXPECT_LE(r.commands_to_arduino - before, 40);
  EXPECT_EQ(r.arduino.core().faults() & protocol::drive_fault::kWatchdog, 0);
}

TEST(HardwareDrive, CutCableMakesMotionZeroWithin300msOnBothSides) {
  DriveRig r;
  r.step(20);
  r.driveFor(1.0, 0.6, 0.5, 0.0);
  ASSERT_FALSE(r.arduinoSafe());
  ASSERT_TRUE(r.bridge.motionCommanded(r.now()));
  r.cable = false;
  const uint32_t cut = r.ms;
  uint32_t arduino_safe_ms = 0, bridge_safe_ms = 0;
  for (int i = 0; i < 500; ++i) {
    if (i % 100 == 0) r.drive(0.6, 0.5, 0.0);  // upstream keeps commanding
    r.step();
    if (!arduino_safe_ms && r.arduinoSafe()) arduino_safe_ms = r.ms;
    const DriveStatusSi s = r.bridge.status(r.now());
    if (!bridge_safe_ms && !r.bridge.motionCommanded(r.now()) && (s.faults & protocol::drive_fault::kLink) &&
        !s.motion_allowed) {
      bridge_safe_ms = r.ms;
    }
  }
  ASSERT_NE(arduino_safe_ms, 0u);
  ASSERT_NE(bridge_safe_ms, 0u);
  EXPECT_LE(arduino_safe_ms - cut, 300u);
  // The firmware watchdog did it: 250 ms after the last command it received (+ control step).
  EXPECT_GE(arduino_safe_ms - r.last_command_delivered_ms, 250u);
  EXPECT_LE(arduino_safe_ms - r.last_command_delivered_ms, 262u);
  EXPECT_LE(bridge_safe_ms - cut, 300u);
  EXPECT_EQ(r.bridge.link().state(), LinkState::kStale);
  EXPECT_TRUE(r.arduino.core().faults() & protocol::drive_fault::kWatchdog);
  // While stale the bridge sends only the safe state.
  EXPECT_EQ(r.bridge.lastSent().flags & protocol::DriveCommand::kFlagEnable, 0);
  EXPECT_EQ(r.bridge.lastSent().throttle_permille, 0);
}

TEST(HardwareDrive, MotionGateNeedsLinkBackAndAFreshCommand) {
  DriveRig r;
  r.step(20);
  r.driveFor(0.5, 0.6, 0.5, 0.0);
  const double before_loss = r.now();
  r.cable = false;
  r.stepFor(1.0);
  ASSERT_EQ(r.bridge.link().state(), LinkState::kStale);
  EXPECT_EQ(r.drive(0.6, 0.5, 0.0), CommandResult::kRefusedLink);
  r.cable = true;
  r.step(60);
  ASSERT_EQ(r.bridge.link().state(), LinkState::kUp);
  // Link is back but no fresh command yet: the old one is not resumed; the bridge sends the
  // safe state explicitly and the firmware holds still.
  EXPECT_FALSE(r.bridge.motionCommanded(r.now()));
  EXPECT_TRUE(r.arduinoSafe());
  EXPECT_FALSE(r.arduino.core().motionAllowed());
  EXPECT_EQ(r.bridge.lastSent().flags & protocol::DriveCommand::kFlagEnable, 0);
  // A command stamped before the link came back (queued during the outage) is refused.
  DriveCommandSi old;
  old.enable = true;
  old.throttle = 0.6;
  EXPECT_EQ(r.bridge.command(old, before_loss, r.now()), CommandResult::kRefusedLink);
  r.step(50);
  EXPECT_TRUE(r.arduinoSafe());
  // A fresh one moves again.
  EXPECT_EQ(r.drive(0.6, 0.5, 0.0), CommandResult::kAccepted);
  r.step(30);
  EXPECT_TRUE(r.bridge.motionCommanded(r.now()));
  EXPECT_EQ(r.arduino.outputs().throttle_us, 1600);
  EXPECT_TRUE(r.bridge.status(r.now()).motion_allowed);
}

TEST(HardwareDrive, UpstreamSilenceMakesTheBridgeCommandTheSafeState) {
  DriveRig r;
  r.step(20);
  r.drive(0.6, 0.5, 0.0);
  const uint32_t last = r.ms;
  r.step(20);
  ASSERT_FALSE(r.arduinoSafe());
  uint32_t safe_ms = 0;
  for (int i = 0; i < 800 && !safe_ms; ++i) {
    r.step();
    if (r.arduinoSafe()) safe_ms = r.ms;
  }
  ASSERT_NE(safe_ms, 0u);
  // After command_timeout (0.2 s) the bridge sends enable = 0 at the command rate (40 ms), and
  // the firmware applies it at once: well inside 0.3 s, without waiting for its watchdog.
  EXPECT_GE(safe_ms - last, 200u);
  EXPECT_LE(safe_ms - last, 260u);
  r.step(60);
  const DriveStatusSi s = r.bridge.status(r.now());
  EXPECT_FALSE(s.motion_allowed);
  EXPECT_FALSE(s.faults & protocol::drive_fault::kLink);  // the link itself is fine
  EXPECT_FALSE(r.bridge.motionCommanded(r.now()));
  EXPECT_EQ(r.bridge.link().state(), LinkState::kUp);
}

TEST(HardwareDrive, PortGoneIsDownAndReportsLinkFault) {
  DriveRig r;
  r.step(20);
  r.driveFor(0.3, 0.6, 0.5, 0.0);
  r.bridge.link().portClosed(r.now());
  r.cable = false;
  EXPECT_EQ(r.bridge.link().state(), LinkState::kDown);
  EXPECT_FALSE(r.bridge.motionCommanded(r.now()));
  const DriveStatusSi s = r.bridge.status(r.now());
  EXPECT_TRUE(s.faults & protocol::drive_fault::kLink);
  EXPECT_FALSE(s.motion_allowed);
  EXPECT_TRUE(std::isnan(s.link.round_trip_latency));
  r.step(499);
  EXPECT_FALSE(r.bridge.link().reconnectDue(r.now()));  // back-off 0.5 s
  r.step(1);
  EXPECT_TRUE(r.arduinoSafe());
  // Reopen: UP again after the Hello exchange, motion still refused until a fresh command.
  ASSERT_TRUE(r.bridge.link().reconnectDue(r.now()));
  r.bridge.link().portOpened(r.now());
  r.cable = true;
  r.step(20);
  EXPECT_EQ(r.bridge.link().state(), LinkState::kUp);
  EXPECT_EQ(r.bridge.status(r.now()).link.reconnects, 1u);
  EXPECT_FALSE(r.bridge.motionCommanded(r.now()));
  EXPECT_EQ(r.drive(0.3, 0.2, 0.0), CommandResult::kAccepted);
  r.step(20);
  EXPECT_EQ(r.arduino.outputs().throttle_us, 1300);
}

TEST(HardwareDrive, CorruptBytesAreCountedAndNeverActedOn) {
  DriveRig r;
  r.step(20);
  r.driveFor(0.2, 0.5, 0.2, 0.0);
  // Host -> Arduino: a command with a flipped bit asking for full throttle, plus garbage.
  protocol::DriveCommand evil;
  evil.flags = protocol::DriveCommand::kFlagEnable;
  evil.throttle_permille = 1000;
  uint8_t buf[protocol::kMaxFrameSize];
  const size_t n = protocol::encode(evil, buf, sizeof(buf));
  buf[5] ^= 0x04;
  r.inject_to_arduino.assign(buf, buf + n);
  r.inject_to_arduino.insert(r.inject_to_arduino.end(), {0xA5, 0x11, 0x00, 0x42, 0xA5, 0xA5});
  // Arduino -> host: a status with a flipped bit.
  protocol::DriveStatus fake;
  fake.encoder_left_ticks = 999999;
  const size_t m = protocol::encode(fake, buf, sizeof(buf));
  buf[9] ^= 0x01;
  r.inject_to_bridge.assign(buf, buf + m);
  const uint32_t bridge_errors = r.bridge.status(r.now()).link.frame_errors;
  const uint32_t arduino_errors = r.arduino.parserStats().errors();
  r.driveFor(0.2, 0.2, 0.5, 0.0);
  EXPECT_GT(r.arduino.parserStats().errors(), arduino_errors);
  EXPECT_GT(r.bridge.status(r.now()).link.frame_errors, bridge_errors);
  EXPECT_EQ(r.arduino.outputs().throttle_us, 1200);  // never full throttle
  EXPECT_NE(r.bridge.status(r.now()).encoder_left_ticks, 999999);
  EXPECT_GT(r.bridge.status(r.now()).rx_errors, 0);  // the Arduino reports its parser errors
  EXPECT_GT(r.bridge.status(r.now()).link.error_replies, 0u);
  EXPECT_EQ(r.bridge.link().state(), LinkState::kUp);
}

TEST(HardwareDrive, NonFiniteCommandIsRefusedAndHoldsTheSafeState) {
  DriveRig r;
  r.step(20);
  r.driveFor(0.3, 0.6, 0.5, 0.0);
  ASSERT_EQ(r.arduino.outputs().throttle_us, 1600);
  EXPECT_EQ(r.drive(std::nan(""), 0.5, 0.0), CommandResult::kRefusedValue);
  r.step(30);
  EXPECT_TRUE(r.arduinoSafe());
  EXPECT_TRUE(r.bridge.status(r.now()).faults & protocol::drive_fault::kBadCommand);
  EXPECT_FALSE(r.bridge.motionCommanded(r.now()));
  EXPECT_EQ(r.drive(0.3, 0.6, 0.0), CommandResult::kAccepted);
  r.step(30);
  EXPECT_FALSE(r.bridge.status(r.now()).faults & protocol::drive_fault::kBadCommand);
  EXPECT_EQ(r.arduino.outputs().throttle_us, 1300);
}

TEST(HardwareDrive, OutOfRangeValuesAreClampedNotRejected) {
  DriveRig r;
  r.step(20);
  EXPECT_EQ(r.drive(3.0, -7.0, 2.0), CommandResult::kAccepted);
  r.step(30);
  EXPECT_EQ(r.bridge.lastSent().throttle_permille, 1000);
  EXPECT_EQ(r.bridge.lastSent().swashplate_permille, -1000);
  EXPECT_EQ(r.bridge.lastSent().articulation_mrad, 785);
  EXPECT_EQ(r.arduino.outputs().throttle_us, 2000);
  EXPECT_EQ(r.arduino.outputs().swash_us, 1000);
}

TEST(HardwareDrive, VersionMismatchedControllerGetsNoCommands) {
  DriveLink bridge;
  bridge.link().portOpened(0.0);
  protocol::Hello h;
  h.protocol_version = protocol::kProtocolVersion + 1;
  h.device = protocol::Device::kDrive;
  uint8_t buf[protocol::kMaxFrameSize];
  const size_t n = protocol::encode(h, buf, sizeof(buf));
  bridge.receive(buf, n, 0.01);
  DriveCommandSi c;
  c.enable = true;
  c.throttle = 1.0;
  EXPECT_EQ(bridge.command(c, 0.02, 0.02), CommandResult::kRefusedLink);
  int commands = 0;
  for (int ms = 20; ms < 2000; ++ms) {
    bridge.update(ms * 0.001);
    commands += countType(bridge.takeOutput(), protocol::MsgType::kDriveCommand);
  }
  EXPECT_EQ(commands, 0);
  const DriveStatusSi s = bridge.status(2.0);
  EXPECT_TRUE(s.link.version_mismatch);
  EXPECT_EQ(s.link.state, LinkState::kConnecting);
  EXPECT_TRUE(s.faults & protocol::drive_fault::kLink);
}
