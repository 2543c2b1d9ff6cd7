// Drive firmware model: articulation hysteresis loop, watchdog, bad commands, e-stop.
#include <gtest/gtest.h>

#include <cmath>

#include "cotton_rover/sim/world.h"

using namespace cotton_rover;
using namespace cotton_rover::sim;

namespace {
WorldParams quiet() {
  WorldParams wp;
  wp.noise = false;
  wp.camera.enabled = false;
  wp.field.terrain.amplitude = 0.0;
  return wp;
}
DriveCommandInput cmd(double swash, double art) {
  DriveCommandInput c;
  c.enable = true;
  c.throttle = 1.0;
  c.swashplate = swash;
  c.articulation = art;
  return c;
}
// Stream a command at 20 Hz for `seconds`.
void hold(World& w, const DriveCommandInput& c, double seconds) {
  for (int i = 0; i < static_cast<int>(std::lround(seconds * 20)); ++i) {
    w.setDriveCommand(c);
    w.advance(0.05);
  }
}
}  // namespace

TEST(DriveController, ArticulationSettlesWithinHysteresisWithoutChatter) {
  World w(quiet());
  hold(w, cmd(0.0, 0.0), 3.0);
  for (double target : {0.3, -0.5, 0.1}) {
    int switches = 0;
    int8_t last = 0;
    for (int i = 0; i < 200; ++i) {  // 10 s
      w.setDriveCommand(cmd(0.0, target));
      w.advance(0.05);
      for (const auto& s : w.drainDriveStatus()) {
        if (s.articulation_relay != last) ++switches;
        last = s.articulation_relay;
      }
    }
    EXPECT_NEAR(w.truth().drive.articulation, target, quiet().drive_controller.articulation_on_error);
    EXPECT_FALSE(w.truth().drive.relay_left || w.truth().drive.relay_right);
    EXPECT_LE(switches, 4) << "relay chatter at target " << target;
  }
}

TEST(DriveController, WatchdogPutsOutputsInSafeState) {
  World w(quiet());
  hold(w, cmd(1.0, 0.4), 5.0);
  ASSERT_GT(w.truth().drive.swashplate_position, 0.03);
  w.drainDriveStatus();
  w.advance(0.3);  // no command for 300 ms
  const auto st = w.drainDriveStatus();
  ASSERT_FALSE(st.empty());
  EXPECT_TRUE(st.back().faults & kDriveFaultWatchdog);
  EXPECT_FALSE(st.back().motion_allowed);
  EXPECT_EQ(st.back().swashplate, 0.0);
  EXPECT_EQ(st.back().articulation_relay, 0);
  w.advance(10.0);
  EXPECT_NEAR(w.truth().drive.ground_speed, 0.0, 1e-6) << "servo back in the dead band: rover stops";
}

TEST(DriveController, NaNCommandIsRejectedAndStopsTheRover) {
  World w(quiet());
  hold(w, cmd(1.0, 0.0), 5.0);
  const double moving = w.truth().drive.ground_speed;
  ASSERT_GT(moving, 0.2);
  DriveCommandInput bad = cmd(std::nan(""), 0.0);
  bad.articulation = std::nan("");
  for (int i = 0; i < 200; ++i) {
    w.setDriveCommand(bad);
    w.advance(0.05);
  }
  const auto st = w.drainDriveStatus();
  EXPECT_TRUE(st.back().faults & kDriveFaultBadCommand);
  EXPECT_EQ(st.back().swashplate, 0.0);
  EXPECT_NEAR(w.truth().drive.ground_speed, 0.0, 1e-6);
  EXPECT_TRUE(std::isfinite(w.truth().drive.front.x));
  // A valid command clears the fault.
  hold(w, cmd(0.0, 0.0), 0.2);
  EXPECT_FALSE(w.drainDriveStatus().back().faults & kDriveFaultBadCommand);
}

TEST(DriveController, OutOfRangeIsClampedDisableAndEstopAreSafe) {
  World w(quiet());
  hold(w, cmd(5.0, 3.0), 1.0);
  auto st = w.drainDriveStatus().back();
  EXPECT_EQ(st.swashplate, 1.0);
  EXPECT_NEAR(st.articulation_target, 0.7853981633974483, 1e-12);
  DriveCommandInput off = cmd(1.0, 0.3);
  off.enable = false;
  hold(w, off, 1.0);
  st = w.drainDriveStatus().back();
  EXPECT_FALSE(st.motion_allowed);
  EXPECT_EQ(st.swashplate, 0.0);
  w.setEstop(true);
  hold(w, cmd(1.0, 0.3), 1.0);
  st = w.drainDriveStatus().back();
  EXPECT_TRUE(st.faults & kDriveFaultEstop);
  EXPECT_EQ(st.swashplate, 0.0);
}

TEST(DriveController, ExternalFirmwareDrivesTheRawInputs) {
  World w(quiet());
  w.useExternalDriveController(true);
  DriveActuatorInputs in;
  in.throttle = 1.0;
  in.swashplate = 1.0;
  w.setDriveActuators(in);
  w.advance(10.0);
  EXPECT_GT(w.truth().drive.distance, 3.0);
  const auto r = w.driveSensors();
  EXPECT_EQ(r.encoder_left_ticks, w.truth().encoder_left_ticks);
  EXPECT_NEAR(r.pot_counts, 512, 1);
}
