// The fake Arduinos on the field simulator: DriveLink / ManipulatorLink -> emulators ->
// sim::World external hooks -> physics -> sensors -> emulators -> statuses.  Fake time only.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "cotton_rover/hardware/drive_link.h"
#include "cotton_rover/hardware/manipulator_link.h"
#include "cotton_rover/hardware/sim_coupling.h"

using namespace cotton_rover;
using namespace cotton_rover::hardware;

namespace {

sim::WorldParams quietWorld() {
  sim::WorldParams p;
  p.noise = false;
  p.drive.pot.noise_counts = 0.0;
  return p;
}

struct SimRig {
  sim::World world{quietWorld()};
  EmulatedHardware hw{world};
  DriveLink drive;
  ManipulatorLink manip;
  bool cable = true;

  explicit SimRig(const sim::WorldParams& p = quietWorld()) : world(p), hw(world) {
    drive.link().portOpened(0.0);
    manip.link().portOpened(0.0);
  }
  double now() const { return world.time(); }
  void step() {
    hw.step();
    const double t = now();
    std::vector<uint8_t> d = hw.drive().takeOutput(), m = hw.manipulator().takeOutput();
    if (cable) {
      drive.receive(d.data(), d.size(), t);
      manip.receive(m.data(), m.size(), t);
    }
    drive.update(t);
    manip.update(t);
    d = drive.takeOutput();
    m = manip.takeOutput();
    if (cable) {
      hw.drive().receive(d.data(), d.size());
      hw.manipulator().receive(m.data(), m.size());
    }
  }
  void run(double seconds, const DriveCommandSi* cmd = nullptr) {
    const double end = now() + seconds;
    double next_cmd = now();
    while (now() < end - 1e-9) {
      if (cmd && now() >= next_cmd) {
        drive.command(*cmd, now(), now());
        next_cmd += 0.1;
      }
      step();
    }
  }
};

}  // namespace

TEST(HardwareSim, PotRescalingAndActuatorMapping) {
  sim::PotParams pot;  // 512 + 300 counts/rad
  firmware::ArticulationConfig fw;  // 512 + 510 counts/rad
  EXPECT_EQ(potCountsForFirmware(512, pot, fw), 512);
  EXPECT_NEAR(potCountsForFirmware(512 + 150, pot, fw), 512 + 255, 1);
  EXPECT_EQ(potCountsForFirmware(0, pot, fw), 0);
  firmware::DriveConfig cfg;
  firmware::DriveOutputs o;
  o.throttle_us = 1750;
  o.swash_us = 1250;
  o.relay = -1;
  const sim::DriveActuatorInputs a = driveActuatorsFromOutputs(o, cfg);
  EXPECT_DOUBLE_EQ(a.throttle, 0.75);
  EXPECT_DOUBLE_EQ(a.swashplate, -0.5);
  EXPECT_TRUE(a.relay_right);
  EXPECT_FALSE(a.relay_left);
}

TEST(HardwareSim, DriveCommandMovesTheSimulatedRoverAndEncodersReportIt) {
  SimRig r;
  r.run(0.2);
  ASSERT_EQ(r.drive.link().state(), LinkState::kUp);
  DriveCommandSi c;
  c.enable = true;
  c.throttle = 1.0;
  c.swashplate = 0.8;
  c.articulation = 0.0;
  r.run(4.0, &c);
  const sim::RoverTruth t = r.world.truth();
  EXPECT_GT(t.drive.distance, 0.5);
  const DriveStatusSi s = r.drive.status(r.now());
  EXPECT_EQ(s.faults, 0);
  EXPECT_TRUE(s.motion_allowed);
  EXPECT_GT(s.speed, 0.1f);
  // The firmware counts from its boot; compare with the travelled distance.
  const double travelled = 0.5 * (s.encoder_left_ticks + s.encoder_right_ticks) *
                           protocol::kWheelCircumference / protocol::kEncoderTicksPerRev;
  EXPECT_NEAR(travelled, t.drive.distance, 0.05 + 0.05 * t.drive.distance);
}

TEST(HardwareSim, ArticulationClosesTheLoopThroughThePot) {
  SimRig r;
  r.run(0.2);
  DriveCommandSi c;
  c.enable = true;
  c.throttle = 1.0;
  c.articulation = 0.3;
  r.run(6.0, &c);
  const DriveStatusSi s = r.drive.status(r.now());
  EXPECT_EQ(s.faults, 0);
  EXPECT_NEAR(r.world.truth().drive.articulation, 0.3, 0.05);
  EXPECT_NEAR(s.articulation, 0.3, 0.05);
  EXPECT_EQ(s.articulation_relay, 0);  // settled inside the hysteresis
}

TEST(HardwareSim, SilenceMakesTheOutputsSafeWithin300ms) {
  SimRig r;
  r.run(0.2);
  DriveCommandSi c;
  c.enable = true;
  c.throttle = 1.0;
  c.swashplate = 0.8;
  r.run(2.0, &c);
  r.cable = false;
  const double cut = r.now();
  double safe_at = -1.0;
  while (r.now() < cut + 1.0) {
    r.step();
    const firmware::DriveOutputs& o = r.hw.drive().outputs();
    if (safe_at < 0 && o.throttle_us == 1000 && o.swash_us == 1500 && o.relay == 0) safe_at = r.now();
  }
  ASSERT_GE(safe_at, 0.0);
  EXPECT_LE(safe_at - cut, 0.3);
  EXPECT_TRUE(r.drive.status(r.now()).faults & protocol::drive_fault::kLink);
}

TEST(HardwareSim, ManipulatorHomesOnTheSimulatedSwitchesAndMoves) {
  SimRig r;
  r.run(0.2);
  ManipulatorCommandSi home;
  home.action = 2;
  ASSERT_EQ(r.manip.command(home, r.now(), r.now()), CommandResult::kAccepted);
  for (int i = 0; i < 4000 && !r.manip.status(r.now()).homed; ++i) r.step();
  ASSERT_TRUE(r.manip.status(r.now()).homed);
  r.run(0.2);
  EXPECT_NEAR(r.world.truth().horizontal_position, 0.0, 0.01);
  ManipulatorCommandSi move;
  move.action = 1;
  move.horizontal_steps = 2000;
  move.horizontal_direction = 1;
  move.vertical_steps = 3000;
  move.vertical_direction = 1;
  move.vacuum = true;
  ASSERT_EQ(r.manip.command(move, r.now(), r.now()), CommandResult::kAccepted);
  r.run(3.0);
  const ManipulatorStatusSi s = r.manip.status(r.now());
  EXPECT_FALSE(s.busy);
  EXPECT_EQ(s.horizontal_position_steps, 2000);
  EXPECT_NEAR(r.world.truth().horizontal_position, 0.30, 0.01);
  EXPECT_NEAR(r.world.truth().vertical_position, 0.45, 0.01);
  EXPECT_TRUE(r.world.manipulator().vacuum());
  EXPECT_EQ(s.faults, 0);
}

namespace {

/// Put the field's first open boll on the nozzle, with a certain pick.
void bollOnTheNozzle(sim::World& world) {
  for (auto& b : world.mutableField().bolls()) {
    if (b.state != sim::BollState::kOpen) continue;
    b.position = world.truth().nozzle_in_map;
    b.diameter = 0.04;
    b.adhesion = 0.0;
    return;
  }
}

sim::WorldParams certainPicks() {
  sim::WorldParams p = quietWorld();
  p.pick.max_success = 1.0;
  p.pick.alignment_std = 1.0;
  return p;
}

}  // namespace

// A boll sucked into the hose interrupts the beam once: the firmware counts it, the bridge
// reports it; nothing else does.
TEST(HardwareSim, APickedBollIsCountedByTheHoseSensorThroughTheFirmware) {
  SimRig r(certainPicks());
  r.run(0.3);
  EXPECT_EQ(r.manip.status(r.now()).hose_count, 0u);
  ManipulatorCommandSi on;
  on.action = 0;
  on.vacuum = true;
  r.run(0.5);  // the vacuum alone sucks in nothing
  bollOnTheNozzle(r.world);
  ASSERT_EQ(r.manip.command(on, r.now(), r.now()), CommandResult::kAccepted);
  r.run(2.5);
  const auto events = r.world.drainPickEvents();
  ASSERT_EQ(events.size(), 1u);
  ASSERT_TRUE(events[0].success);
  EXPECT_EQ(r.manip.status(r.now()).hose_count, 1u);
  r.run(1.0);
  EXPECT_EQ(r.manip.status(r.now()).hose_count, 1u) << "one boll, one count";
}

// The same through the World's own manipulator controller model (lock-step evaluation).
TEST(HardwareSim, TheWorldsControllerModelCountsTheHoseToo) {
  sim::World world(certainPicks());
  sim::ManipulatorCommandInput on;
  on.vacuum = true;
  bollOnTheNozzle(world);
  uint32_t hose = 0;
  bool blocked_seen = false;
  for (int i = 0; i < 3000; ++i) {
    world.setManipulatorCommand(on);
    world.step();
    blocked_seen |= world.manipulatorSwitches().hose_beam_blocked;
    for (const auto& s : world.drainManipulatorStatus()) hose = s.hose_count;
  }
  EXPECT_TRUE(blocked_seen);
  EXPECT_EQ(hose, 1u);
}
