// ManipulatorLink against the ManipulatorEmulator (the manipulator firmware's own logic) in
// memory with a toy axis model for the limit switches: homing, a MOVE runs exactly once despite
// the keep-alive, vacuum/brush, link loss -> stepping stops and vacuum off within 0.3 s, the
// motion gate, refused commands, sequence numbers after a bridge restart.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "cotton_rover/hardware/emulators.h"
#include "cotton_rover/hardware/manipulator_link.h"

using namespace cotton_rover;
using namespace cotton_rover::hardware;

namespace {

using Action = protocol::ManipulatorAction;

/// A bridge straight on the wire: the controller's Hello at 0.05 s brings the link UP.
void helloUp(ManipulatorLink& bridge) {
  bridge.link().portOpened(0.0);
  uint8_t buf[protocol::kMaxFrameSize];
  protocol::Hello hello;
  hello.device = protocol::Device::kManipulator;
  bridge.receive(buf, protocol::encode(hello, buf, sizeof(buf)), 0.05);
}

/// The controller's status with @p count and @p uptime at @p now, then the bridge's update.
void receiveStatus(ManipulatorLink& bridge, uint16_t count, uint32_t uptime, double now) {
  uint8_t buf[protocol::kMaxFrameSize];
  protocol::ManipulatorStatus s;
  s.hose_count = count;
  s.uptime_ms = uptime;
  bridge.receive(buf, protocol::encode(s, buf, sizeof(buf)), now);
  bridge.update(now);
}

/// Bridge + fake Arduino + two belt axes whose true positions follow the STEP pulses.
struct ManipRig {
  std::unique_ptr<ManipulatorLink> bridge = std::make_unique<ManipulatorLink>();
  ManipulatorEmulator arduino;
  int64_t start[2] = {700, 2000};  ///< true positions at power-up [steps from the home switch]
  uint32_t ms = 0;
  bool hose_blocked = false;  ///< the hose beam-break input
  bool cable = true;

  double now() const { return ms * 0.001; }
  int64_t truePos(int a) const {
    return start[a] + (a == 0 ? arduino.horizontalPulses() : arduino.verticalPulses());
  }
  ManipRig() {
    bridge->link().portOpened(0.0);
    step(1);
  }
  void step(int n = 1) {
    for (int i = 0; i < n; ++i) {
      ++ms;
      firmware::Switches sw;
      sw.horizontal_home = truePos(0) <= 0;
      sw.horizontal_end = truePos(0) >= protocol::kHorizontalTravelSteps + 20;
      sw.vertical_home = truePos(1) <= 0;
      sw.vertical_end = truePos(1) >= protocol::kVerticalTravelSteps + 20;
      sw.hose_beam_blocked = hose_blocked;
      arduino.setSwitches(sw);
      arduino.runUntil(ms);
      std::vector<uint8_t> up = arduino.takeOutput();
      if (cable) bridge->receive(up.data(), up.size(), now());
      bridge->update(now());
      std::vector<uint8_t> down = bridge->takeOutput();
      if (cable) arduino.receive(down.data(), down.size());
    }
  }
  void stepFor(double s) { step(static_cast<int>(std::lround(s * 1000.0))); }
  CommandResult send(uint8_t action, int32_t h = 0, int32_t v = 0, bool vacuum = false, bool brush = false,
                     double max_speed = 0.0) {
    ManipulatorCommandSi c;
    c.action = action;
    c.horizontal_steps = static_cast<uint32_t>(std::abs(h));
    c.horizontal_direction = static_cast<int8_t>(h > 0 ? 1 : h < 0 ? -1 : 0);
    c.vertical_steps = static_cast<uint32_t>(std::abs(v));
    c.vertical_direction = static_cast<int8_t>(v > 0 ? 1 : v < 0 ? -1 : 0);
    c.vacuum = vacuum;
    c.brush = brush;
    c.max_speed = max_speed;
    return bridge->command(c, now(), now());
  }
  /// Wait until the controller acknowledged the current command and is no longer busy.
  bool waitIdle(double timeout) {
    for (int i = 0; i < timeout * 1000; ++i) {
      step();
      const ManipulatorStatusSi s = bridge->status(now());
      if (s.acknowledged && !s.busy && s.stamp > 0) return true;
    }
    return false;
  }
  void home() {
    step(100);
    ASSERT_EQ(send(2), CommandResult::kAccepted);
    step(100);
    ASSERT_TRUE(waitIdle(15.0));
    ASSERT_TRUE(bridge->status(now()).homed);
  }
};

}  // namespace

TEST(HardwareManipulator, HomesThroughTheLinkAndReportsSwitches) {
  ManipRig r;
  r.step(100);
  ManipulatorStatusSi s = r.bridge->status(r.now());
  EXPECT_EQ(s.link.state, LinkState::kUp);
  EXPECT_FALSE(s.homed);
  EXPECT_TRUE(s.faults & protocol::manipulator_fault::kNotHomed);
  EXPECT_FALSE(s.faults & protocol::manipulator_fault::kWatchdog);  // fed by the bridge's STOP
  EXPECT_EQ(r.bridge->lastSent().action, Action::kStop);
  r.home();
  s = r.bridge->status(r.now());
  EXPECT_EQ(s.horizontal_position_steps, 0);
  EXPECT_EQ(s.vertical_position_steps, 0);
  EXPECT_TRUE(s.horizontal_home_switch);
  EXPECT_TRUE(s.vertical_home_switch);
  EXPECT_FALSE(s.faults & protocol::manipulator_fault::kNotHomed);
  EXPECT_LE(r.truePos(0), 0);
  EXPECT_GE(r.truePos(0), -5);
}

TEST(HardwareManipulator, MoveRunsExactlyOnceDespiteTheKeepAlive) {
  ManipRig r;
  r.home();
  const int64_t h0 = r.arduino.horizontalPulses(), v0 = r.arduino.verticalPulses();
  ASSERT_EQ(r.send(1, 2000, 3000, true, true, 1.0), CommandResult::kAccepted);
  EXPECT_EQ(r.bridge->lastSent().max_speed_mm_s, 0);  // not sent yet
  r.step(5);
  EXPECT_EQ(r.bridge->lastSent().max_speed_mm_s, 1000);
  ASSERT_TRUE(r.waitIdle(5.0));
  r.stepFor(2.0);  // 50 keep-alive resends of the same sequence
  const ManipulatorStatusSi s = r.bridge->status(r.now());
  EXPECT_EQ(r.arduino.horizontalPulses() - h0, 2000);
  EXPECT_EQ(r.arduino.verticalPulses() - v0, 3000);
  EXPECT_EQ(s.horizontal_position_steps, 2000);
  EXPECT_EQ(s.vertical_position_steps, 3000);
  EXPECT_NEAR(s.horizontal_position, 0.30, 1e-4);
  EXPECT_NEAR(s.vertical_position, 0.45, 1e-4);
  EXPECT_TRUE(s.vacuum);
  EXPECT_TRUE(s.brush);
  EXPECT_TRUE(r.arduino.vacuum());
  EXPECT_EQ(s.faults, 0);
  EXPECT_TRUE(s.acknowledged);
  EXPECT_EQ(s.command_sequence, s.last_command_sequence);
  // A second, identical message is a second move (relative).
  ASSERT_EQ(r.send(1, 2000, 3000, true, true, 1.0), CommandResult::kAccepted);
  ASSERT_TRUE(r.waitIdle(5.0));
  EXPECT_EQ(r.bridge->status(r.now()).horizontal_position_steps, 4000);
}

// The task sends a move and, a tick later, its keep-alive (ACTION_NONE); when both arrive within
// one bridge cycle the move must still go out, with the keep-alive's vacuum and brush.
TEST(HardwareManipulator, AKeepAliveInTheSameCycleDoesNotSwallowAMove) {
  ManipRig r;
  r.home();
  const int64_t h0 = r.arduino.horizontalPulses();
  ASSERT_EQ(r.send(1, 1500, 0, false, false, 1.0), CommandResult::kAccepted);
  ASSERT_EQ(r.send(0, 0, 0, true, true), CommandResult::kAccepted);  // before any update()
  r.step(5);
  EXPECT_EQ(r.bridge->lastSent().action, Action::kMove);
  ASSERT_TRUE(r.waitIdle(5.0));
  EXPECT_EQ(r.arduino.horizontalPulses() - h0, 1500);
  EXPECT_TRUE(r.arduino.vacuum());
  // Once sent, the next keep-alive replaces it as usual (no second move).
  ASSERT_EQ(r.send(0, 0, 0, true, true), CommandResult::kAccepted);
  r.stepFor(0.5);
  EXPECT_EQ(r.bridge->lastSent().action, Action::kNone);
  EXPECT_EQ(r.arduino.horizontalPulses() - h0, 1500);
}

TEST(HardwareManipulator, LinkLossStopsStepsAndVacuumWithin300ms) {
  ManipRig r;
  r.home();
  ASSERT_EQ(r.send(1, 0, 12000, true, false, 0.3), CommandResult::kAccepted);  // a long slow move
  r.stepFor(1.0);
  ASSERT_TRUE(r.bridge->status(r.now()).busy);
  r.cable = false;
  const uint32_t cut = r.ms;
  uint32_t stopped_ms = 0;
  int64_t last_pulses = r.arduino.verticalPulses();
  for (int i = 0; i < 600; ++i) {
    r.step();
    const int64_t p = r.arduino.verticalPulses();
    if (p != last_pulses) stopped_ms = 0;
    else if (!stopped_ms) stopped_ms = r.ms;
    last_pulses = p;
  }
  ASSERT_NE(stopped_ms, 0u);
  EXPECT_LE(stopped_ms - cut, 300u);
  EXPECT_FALSE(r.arduino.vacuum());
  EXPECT_TRUE(r.arduino.core().faults() & protocol::manipulator_fault::kWatchdog);
  const ManipulatorStatusSi s = r.bridge->status(r.now());
  EXPECT_EQ(s.link.state, LinkState::kStale);
  EXPECT_TRUE(s.faults & protocol::manipulator_fault::kLink);
  EXPECT_EQ(r.bridge->lastSent().action, Action::kStop);  // the bridge's safe command
  EXPECT_EQ(r.bridge->lastSent().flags, 0);
}

TEST(HardwareManipulator, MotionGateAfterLossNeedsAFreshCommand) {
  ManipRig r;
  r.home();
  r.cable = false;
  r.stepFor(0.5);
  ASSERT_EQ(r.bridge->link().state(), LinkState::kStale);
  EXPECT_EQ(r.send(1, 100, 0), CommandResult::kRefusedLink);
  r.cable = true;
  r.step(100);
  ASSERT_EQ(r.bridge->link().state(), LinkState::kUp);
  const int64_t h0 = r.arduino.horizontalPulses();
  ManipulatorCommandSi old;
  old.action = 1;
  old.horizontal_steps = 100;
  old.horizontal_direction = 1;
  EXPECT_EQ(r.bridge->command(old, 0.1, r.now()), CommandResult::kRefusedLink);  // stale stamp
  r.step(200);
  EXPECT_EQ(r.arduino.horizontalPulses(), h0);
  EXPECT_FALSE(r.bridge->status(r.now()).faults & protocol::manipulator_fault::kWatchdog);
  EXPECT_EQ(r.send(1, 100, 0), CommandResult::kAccepted);
  ASSERT_TRUE(r.waitIdle(2.0));
  EXPECT_EQ(r.arduino.horizontalPulses() - h0, 100);
}

TEST(HardwareManipulator, BadCommandsAreRefused) {
  ManipRig r;
  r.home();
  ManipulatorCommandSi c;
  c.action = 9;
  EXPECT_EQ(r.bridge->command(c, r.now(), r.now()), CommandResult::kRefusedValue);
  c.action = 1;
  c.horizontal_steps = 0x1000000;  // > 24 bits
  EXPECT_EQ(r.bridge->command(c, r.now(), r.now()), CommandResult::kRefusedValue);
  c.horizontal_steps = 10;
  c.horizontal_direction = 2;
  EXPECT_EQ(r.bridge->command(c, r.now(), r.now()), CommandResult::kRefusedValue);
  c.horizontal_direction = 1;
  c.max_speed = std::nan("");
  EXPECT_EQ(r.bridge->command(c, r.now(), r.now()), CommandResult::kRefusedValue);
  r.step(10);
  EXPECT_TRUE(r.bridge->status(r.now()).faults & protocol::manipulator_fault::kBadCommand);
  // Beyond travel: sent, refused by the firmware (BAD_VALUE error reply), nothing moves.
  const int64_t h0 = r.arduino.horizontalPulses();
  EXPECT_EQ(r.send(1, -10, 0), CommandResult::kAccepted);
  r.step(200);
  EXPECT_EQ(r.arduino.horizontalPulses(), h0);
  const ManipulatorStatusSi s = r.bridge->status(r.now());
  EXPECT_TRUE(s.faults & protocol::manipulator_fault::kBadCommand);  // latched from the reply
  EXPECT_EQ(s.rejected, protocol::ErrorCode::kBadValue);
  EXPECT_EQ(s.link.last_error_reply, protocol::ErrorCode::kBadValue);
  // The next good command clears it.
  EXPECT_EQ(r.send(1, 10, 0), CommandResult::kAccepted);
  ASSERT_TRUE(r.waitIdle(2.0));
  EXPECT_FALSE(r.bridge->status(r.now()).faults & protocol::manipulator_fault::kBadCommand);
  // Speeds above 1.5 m/s are clamped.
  ManipulatorCommandSi fast;
  fast.action = 1;
  fast.horizontal_steps = 10;
  fast.horizontal_direction = 1;
  fast.max_speed = 9.0;
  protocol::ManipulatorCommand w;
  ASSERT_TRUE(manipulatorCommandFromSi(fast, w));
  EXPECT_EQ(w.max_speed_mm_s, 1500);
}

TEST(HardwareManipulator, RestartedBridgeNeverReusesTheControllersSequence) {
  ManipRig r;
  r.step(100);  // the first bridge sent its STOP with sequence 1
  ASSERT_EQ(r.bridge->status(r.now()).last_command_sequence, 1);
  // A new bridge process counts from 1 again while the controller keeps running and holds 1:
  // its first command must not look like a keep-alive of the old one.
  r.bridge = std::make_unique<ManipulatorLink>();
  r.bridge->link().portOpened(r.now());
  ASSERT_EQ(r.send(2), CommandResult::kRefusedLink);  // not UP yet
  r.step(5);
  ASSERT_EQ(r.bridge->link().state(), LinkState::kUp);
  ASSERT_EQ(r.send(2), CommandResult::kAccepted);  // HOME before the first status arrived
  r.step(100);
  EXPECT_NE(r.bridge->lastSent().sequence, 1);
  ASSERT_TRUE(r.waitIdle(15.0));
  EXPECT_TRUE(r.bridge->status(r.now()).homed);  // the HOME ran
}

// The hose count through the wire: every boll the firmware counts reaches the bridge's status.
TEST(HardwareManipulator, HoseCountReachesTheBridge) {
  ManipRig r;
  r.step(200);
  EXPECT_EQ(r.bridge->status(r.now()).hose_count, 0u);
  for (int boll = 0; boll < 3; ++boll) {
    r.hose_blocked = true;
    r.step(30);
    r.hose_blocked = false;
    r.step(40);
  }
  r.step(100);  // two status periods
  EXPECT_EQ(r.bridge->status(r.now()).hose_count, 3u);
}

// The controller's 16-bit count wraps and restarts at a reboot; the bridge's never goes back.
TEST(HardwareManipulator, HoseCountUnwrapsAndSurvivesAControllerReboot) {
  ManipulatorLink bridge;
  helloUp(bridge);
  auto status = [&](uint16_t count, uint32_t uptime, double now) {
    receiveStatus(bridge, count, uptime, now);
    return bridge.status(now).hose_count;
  };
  EXPECT_EQ(status(65534, 1000, 0.1), 65534u);
  EXPECT_EQ(status(1, 1050, 0.15), 65537u) << "wrapped past 65535";
  EXPECT_EQ(status(2, 10, 0.2), 65539u) << "rebooted: its 2 bolls since the reboot are added";
  EXPECT_EQ(status(2, 60, 0.25), 65539u);
}

// Between the controller's Hello (link UP) and its first status, the bridge's status fields are
// its own defaults (a hose count of 0, not the controller's): it reports the link fault.
TEST(HardwareManipulator, NoControllerStatusYetIsALinkFault) {
  ManipulatorLink bridge;
  helloUp(bridge);
  bridge.update(0.05);
  ASSERT_TRUE(bridge.link().isUp());
  EXPECT_NE(bridge.status(0.06).faults & protocol::manipulator_fault::kLink, 0) << "no status yet";
  receiveStatus(bridge, 7, 1000, 0.1);
  EXPECT_EQ(bridge.status(0.1).faults & protocol::manipulator_fault::kLink, 0);
  EXPECT_EQ(bridge.status(0.1).hose_count, 7u);
}
