// Host tests of the drive firmware logic: watchdog, quadrature decoding, articulation
// hysteresis controller, servo mapping with dead-band compensation, DriveCore safety gating.
#include <gtest/gtest.h>

#include "articulation_controller.h"
#include "command_watchdog.h"
#include "drive_core.h"
#include "quadrature.h"

using namespace cotton_rover;
using namespace cotton_rover::firmware;

TEST(FirmwareWatchdog, ExpiresAfter250msAndBeforeFirstCommand) {
  CommandWatchdog w;
  EXPECT_TRUE(w.expired(0));
  w.feed(1000);
  EXPECT_FALSE(w.expired(1000));
  EXPECT_FALSE(w.expired(1250));
  EXPECT_TRUE(w.expired(1251));
  w.feed(0xFFFFFFF0UL);  // millis() wrap-around
  EXPECT_FALSE(w.expired(0x00000010UL));
  EXPECT_TRUE(w.expired(0x00000100UL));
}

TEST(FirmwareQuadrature, CountsBothDirectionsAndFlagsMissedEdges) {
  QuadratureDecoder q;
  q.reset(0);
  const uint8_t fwd[] = {0b10, 0b11, 0b01, 0b00};  // A leads B
  for (int rev = 0; rev < 10; ++rev)
    for (uint8_t s : fwd) q.update(s);
  EXPECT_EQ(q.count(), 40);
  const uint8_t back[] = {0b01, 0b11, 0b10, 0b00};
  for (uint8_t s : back) q.update(s);
  EXPECT_EQ(q.count(), 36);
  q.update(0b11);  // both channels at once
  EXPECT_EQ(q.illegal(), 1);
  EXPECT_EQ(q.count(), 36);
}

namespace {
/// Pot reading for an angle with the default calibration.
uint16_t adcFor(int mrad) { return static_cast<uint16_t>(512 + mrad * 100 / 196); }
}  // namespace

TEST(FirmwareArticulation, HysteresisTurnsAndStops) {
  ArticulationController c;
  uint32_t t = 1000;
  EXPECT_EQ(c.update(adcFor(0), 20, true, t), 0) << "inside the on-threshold: hold";
  EXPECT_EQ(c.update(adcFor(0), 300, true, t += 10), 1) << "target left: left relay";
  EXPECT_EQ(c.update(adcFor(200), 300, true, t += 10), 1);
  EXPECT_EQ(c.update(adcFor(285), 300, true, t += 10), 1) << "error 15 > off band: keep going";
  EXPECT_EQ(c.update(adcFor(296), 300, true, t += 10), 0) << "error < 10: stop";
  EXPECT_EQ(c.update(adcFor(280), 300, true, t += 10), 0) << "error 20 < on-threshold: hold";
  EXPECT_EQ(c.update(adcFor(296), -300, true, t += 10), 0) << "minimum off time";
  t += 200;
  EXPECT_EQ(c.update(adcFor(296), -300, true, t), -1) << "then right relay";
  EXPECT_EQ(c.update(adcFor(-400), -300, true, t += 10), 0) << "overshoot stops at once";
  EXPECT_EQ(c.update(adcFor(0), 300, false, t += 500), 0) << "disabled: off";
}

TEST(FirmwareArticulation, SensorAndStallFaults) {
  ArticulationController c;
  EXPECT_EQ(c.update(5, 300, true, 0), 0);
  EXPECT_EQ(c.faults(), ArticulationController::kFaultSensor);
  EXPECT_EQ(c.update(adcFor(0), 300, true, 10), 1);
  EXPECT_EQ(c.faults(), 0);
  uint32_t t = 10;
  while (t < 1510) EXPECT_EQ(c.update(adcFor(5), 300, true, t += 10), 1) << t;
  EXPECT_EQ(c.update(adcFor(5), 300, true, t += 10), 0) << "no movement for > 1.5 s";
  EXPECT_EQ(c.faults(), ArticulationController::kFaultStall);
  EXPECT_EQ(c.update(adcFor(5), 300, true, t += 10), 0) << "stall latched for this target";
  EXPECT_EQ(c.update(adcFor(5), -300, true, t += 200), -1) << "new target retries";
}

TEST(FirmwareDrive, ServoMappingAndDeadband) {
  DriveCore d;
  EXPECT_EQ(d.throttleToUs(0), 1000);
  EXPECT_EQ(d.throttleToUs(1000), 2000);
  EXPECT_EQ(d.swashToUs(0, false), 1500);
  EXPECT_EQ(d.swashToUs(-1000, false), 1000);
  EXPECT_EQ(d.swashToUs(100, false), 1550);
  EXPECT_EQ(d.swashToUs(100, true), 1500 + (250 + 75) / 2) << "jumps the pump dead band";
  EXPECT_EQ(d.swashToUs(-1000, true), 1000);
  EXPECT_EQ(d.swashToUs(3, true), 1500) << "tiny commands stay neutral";
}

TEST(FirmwareDrive, WatchdogEstopAndEnableGateOutputs) {
  DriveCore d;
  DriveInputs in;
  DriveOutputs o = d.update(in, 0);
  EXPECT_EQ(o.throttle_us, 1000);
  EXPECT_TRUE(d.faults() & protocol::drive_fault::kWatchdog) << "no command since boot";
  protocol::DriveCommand c;
  c.sequence = 5;
  c.flags = protocol::DriveCommand::kFlagEnable;
  c.throttle_permille = 500;
  c.swashplate_permille = 400;
  c.articulation_mrad = 300;
  d.handleCommand(c, 100);
  o = d.update(in, 110);
  EXPECT_EQ(o.throttle_us, 1500);
  EXPECT_EQ(o.swash_us, 1700);
  EXPECT_EQ(o.relay, 1);
  EXPECT_TRUE(d.motionAllowed());
  protocol::DriveStatus s = d.status(110, 0);
  EXPECT_EQ(s.faults, 0);
  EXPECT_EQ(s.last_command_sequence, 5);
  EXPECT_EQ(s.throttle_permille, 500);
  EXPECT_EQ(s.articulation_relay, 1);
  // Silence: at 351 ms (251 ms after the command) everything is safe.
  o = d.update(in, 350);
  EXPECT_EQ(o.throttle_us, 1500);
  o = d.update(in, 351);
  EXPECT_EQ(o.throttle_us, 1000);
  EXPECT_EQ(o.swash_us, 1500);
  EXPECT_EQ(o.relay, 0);
  EXPECT_TRUE(d.faults() & protocol::drive_fault::kWatchdog);
  EXPECT_EQ(d.status(351, 0).throttle_permille, 0);
  // Fresh command: back; e-stop: safe again.
  d.handleCommand(c, 400);
  EXPECT_EQ(d.update(in, 401).throttle_us, 1500);
  in.estop = true;
  o = d.update(in, 402);
  EXPECT_EQ(o.throttle_us, 1000);
  EXPECT_TRUE(d.faults() & protocol::drive_fault::kEstop);
  in.estop = false;
  c.flags = 0;  // enable = false
  d.handleCommand(c, 403);
  EXPECT_EQ(d.update(in, 404).throttle_us, 1000);
  EXPECT_FALSE(d.motionAllowed());
  d.rejectCommand();
  d.update(in, 405);
  EXPECT_TRUE(d.faults() & protocol::drive_fault::kBadCommand);
}

TEST(FirmwareDrive, SpeedFromEncoders) {
  DriveCore d;
  DriveInputs in;
  d.update(in, 0);
  in.encoder_left = 4096;   // one wheel revolution in 100 ms on both wheels
  in.encoder_right = 4096;
  d.update(in, 100);
  EXPECT_NEAR(d.status(100, 0).speed_mm_s, 19151, 2);
  in.encoder_left = 4096 + 1;
  in.encoder_illegal = 1;
  d.update(in, 150);
  EXPECT_TRUE(d.faults() & protocol::drive_fault::kEncoder);
}
