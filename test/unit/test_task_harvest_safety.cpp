// The harvest behaviour's safety: timeouts, stop (preemption), pause / resume, e-stop, a fault
// from each input, and recovery only by an explicit reset once the fault has cleared.
#include <gtest/gtest.h>

#include <functional>
#include <ostream>
#include <string>

#include "test_task_fakes.h"

using namespace task_fakes;
using cotton_rover::task::HarvestEvent;

namespace {

/// Safe outputs: the arm told to stop, suction and brush off.
void expectSafeArm(const Loop& l) {
  EXPECT_EQ(l.last.manip.action, ManipulatorRequest::kStop);
  EXPECT_FALSE(l.last.manip.vacuum);
  EXPECT_FALSE(l.last.manip.brush);
}

bool lastNavIs(const FakeWorld& w, NavigationRequest::Command c) {
  return !w.nav_log.empty() && w.nav_log.back().command == c;
}

}  // namespace

TEST(TaskHarvestSafety, AMoveThatNeverCompletesTimesOutSafely) {
  Loop l;
  homedAt(l.world, 0.3);
  l.world.bolls = {boll(1, 0.0, 0.30, 0.90)};  // above: MOVE_VERTICAL
  l.world.arm_frozen = true;
  l.startHarvest();
  ASSERT_TRUE(l.runUntilState("FAULT", 10.0));
  EXPECT_TRUE(l.sawTransition("HARVEST/MOVE_VERTICAL", "fault", "FAULT")) << "timeout -> HARVEST:fault -> FAULT";
  EXPECT_NE(l.last.status.fault.find("MOVE_VERTICAL timed out after 3 s"), std::string::npos) << l.last.status.fault;
  expectSafeArm(l);
  EXPECT_FALSE(l.last.status.running);
  EXPECT_EQ(l.count(HarvestEvent::kFault), 1);
}

TEST(TaskHarvestSafety, HomingThatNeverEndsTimesOut) {
  HarvestParams hp;
  hp.home_timeout = 5.0;
  Loop l(hp);
  l.world.home_broken = true;
  l.machine.start();
  ASSERT_TRUE(l.runUntilState("FAULT", 10.0));
  EXPECT_TRUE(l.sawTransition("HOMING", "timeout", "FAULT"));
  expectSafeArm(l);
}

TEST(TaskHarvestSafety, ACreepNavigationIgnoresIsAFault) {
  FakeWorldParams wp;
  Loop l(HarvestParams(), wp);
  homedAt(l.world, 0.6);
  l.world.nav = NavState::kPaused;  // paused on its path
  l.world.bolls = {boll(1, 0.2, 0.30, 0.60)};
  l.startHarvest();
  l.world.nav_frozen = true;
  ASSERT_TRUE(l.runUntilState("FAULT", 10.0));
  EXPECT_TRUE(l.sawTransition("HARVEST/CREEP", "fault", "FAULT"));
  EXPECT_NE(l.last.status.fault.find("did not start the creep"), std::string::npos) << l.last.status.fault;
  expectSafeArm(l);
}

TEST(TaskHarvestSafety, StopDuringTheDwellEndsInIdleWithTheArmParked) {
  Loop l;
  homedAt(l.world, 0.6);
  l.world.nav = NavState::kPaused;  // paused on its path
  l.world.bolls = {boll(1, 0.0, 0.35, 0.60)};
  l.startHarvest();
  ASSERT_TRUE(l.runUntilState("HARVEST/PICK/DWELL", 5.0));
  l.machine.stop();
  l.step();
  EXPECT_EQ(l.last.status.state, "IDLE");
  EXPECT_TRUE(l.sawTransition("HARVEST/PICK/DWELL", "preempted", "IDLE"));
  EXPECT_FALSE(l.last.manip.vacuum);
  EXPECT_TRUE(lastNavIs(l.world, NavigationRequest::kStop));
  ASSERT_TRUE(l.runUntil([&] { return l.world.h < 0.005 && !l.last.manip.vacuum && l.world.hv == 0.0; }, 3.0))
      << "the arm parks out of the row";
  EXPECT_FALSE(l.last.status.running);
}

TEST(TaskHarvestSafety, StopDuringTheRetractLetsItFinish) {
  Loop l;
  homedAt(l.world, 0.6);
  l.world.bolls = {boll(1, 0.0, 0.35, 0.60)};
  l.startHarvest();
  ASSERT_TRUE(l.runUntilState("HARVEST/PICK/RETRACT", 5.0));
  l.machine.stop();
  l.step();
  EXPECT_EQ(l.last.status.state, "HARVEST/PICK/RETRACT") << "finishes first";
  ASSERT_TRUE(l.runUntilState("IDLE", 3.0));
  EXPECT_TRUE(l.sawTransition("HARVEST/PICK/RETRACT", "preempted", "IDLE"));
  EXPECT_NEAR(l.world.h, 0.35 - HarvestParams().standoff, 0.006) << "the whole retract, not stopped half-way";
}

TEST(TaskHarvestSafety, PauseHoldsSafeAndResumeContinuesTheCreep) {
  Loop l;
  homedAt(l.world, 0.6);
  l.world.bolls = {boll(1, 0.30, 0.30, 0.60)};
  l.startHarvest();
  ASSERT_TRUE(l.runUntil([&] { return l.world.nav == NavState::kCreeping && l.world.s > 0.05; }, 10.0));
  l.machine.pause();
  l.step();
  EXPECT_TRUE(l.last.status.paused);
  EXPECT_TRUE(lastNavIs(l.world, NavigationRequest::kPause));
  expectSafeArm(l);
  const size_t log_size = l.machine.transitionLog().size();
  const double s_paused = l.world.s;
  l.runUntil([] { return false; }, 20.0);  // longer than creep_timeout (15 s)
  EXPECT_EQ(l.machine.transitionLog().size(), log_size) << "no transition while paused";
  EXPECT_EQ(l.last.status.state, "HARVEST/CREEP");
  EXPECT_NEAR(l.world.s, s_paused, 0.05);
  l.machine.resume();
  l.step();
  EXPECT_FALSE(l.last.status.paused);
  ASSERT_TRUE(lastNavIs(l.world, NavigationRequest::kCreep));
  EXPECT_NEAR(l.world.nav_log.back().creep_distance, 0.30 - l.world.s, 0.02) << "the rest of the creep";
  ASSERT_TRUE(l.runUntil([&] { return l.world.allPicked() && l.last.status.bolls_picked == 1; }, 15.0));
}

TEST(TaskHarvestSafety, PauseDuringTheDwellRestartsIt) {
  Loop l;
  homedAt(l.world, 0.6);
  FakeBoll b = boll(1, 0.0, 0.35, 0.60);
  l.world.bolls = {b};
  l.startHarvest();
  ASSERT_TRUE(l.runUntilState("HARVEST/PICK/DWELL", 5.0));
  l.machine.pause();
  l.step();
  EXPECT_FALSE(l.last.manip.vacuum);
  l.runUntil([] { return false; }, 2.0);
  EXPECT_FALSE(l.world.bolls[0].picked) << "no suction while paused";
  l.machine.resume();
  ASSERT_TRUE(l.runUntil([&] { return l.last.status.bolls_picked == 1; }, 10.0));
}

TEST(TaskHarvestSafety, EstopAbortsAtOnceAndNeedsReleaseAndReset) {
  Loop l;
  l.world.bolls = {boll(1, 0.2, 0.30, 0.60)};
  l.startHarvest();
  ASSERT_TRUE(l.runUntilState("HARVEST/CREEP", 5.0));
  l.machine.setEstop(true);
  l.step();
  EXPECT_EQ(l.last.status.state, "FAULT");
  EXPECT_TRUE(l.last.status.estop);
  EXPECT_EQ(l.last.status.fault, "e-stop");
  expectSafeArm(l);
  EXPECT_TRUE(lastNavIs(l.world, NavigationRequest::kPause)) << "the rover was creeping";
  l.machine.reset();
  l.step();
  EXPECT_EQ(l.last.status.state, "FAULT") << "reset refused while the e-stop is active";
  bool refused = false;
  for (const auto& e : l.events) refused |= e.text.find("reset refused: e-stop") != std::string::npos;
  EXPECT_TRUE(refused);
  l.machine.setEstop(false);
  l.step();
  EXPECT_EQ(l.last.status.state, "FAULT") << "releasing alone does not restart";
  l.machine.reset();
  l.step();
  EXPECT_EQ(l.last.status.state, "IDLE");
  EXPECT_TRUE(l.last.status.fault.empty());
  l.machine.start();
  ASSERT_TRUE(l.runUntil([&] { return l.last.status.bolls_picked == 1; }, 20.0)) << "runs again after the reset";
}

namespace {

struct FaultCase {
  const char* name;
  std::function<void(FakeWorld&)> inject;
  std::function<void(FakeWorld&)> clear;
  const char* reason;
};

void PrintTo(const FaultCase& c, std::ostream* os) { *os << c.name; }

class TaskHarvestInputFault : public ::testing::TestWithParam<FaultCase> {};

}  // namespace

TEST_P(TaskHarvestInputFault, FaultMakesOutputsSafeAndNeedsAnExplicitReset) {
  const FaultCase& fc = GetParam();
  FakeWorldParams wp;
  wp.path_length = 50.0;
  Loop l(HarvestParams(), wp);
  l.startHarvest();
  ASSERT_TRUE(l.runUntil([&] { return l.world.nav == NavState::kFollowing && l.world.speed > 0.2; }, 10.0));
  fc.inject(l.world);
  ASSERT_TRUE(l.runUntilState("FAULT", 2.0)) << fc.name;
  EXPECT_NE(l.last.status.fault.find(fc.reason), std::string::npos) << l.last.status.fault;
  expectSafeArm(l);
  EXPECT_TRUE(lastNavIs(l.world, NavigationRequest::kPause)) << "the following rover is paused";
  EXPECT_FALSE(l.last.status.running);
  // Still faulty: a reset is refused.
  l.machine.reset();
  l.step();
  EXPECT_EQ(l.last.status.state, "FAULT");
  // Cleared: nothing happens by itself...
  fc.clear(l.world);
  l.runUntil([] { return false; }, 2.0);
  EXPECT_EQ(l.last.status.state, "FAULT");
  // ...until an explicit reset.
  l.machine.reset();
  l.step();
  EXPECT_EQ(l.last.status.state, "IDLE") << l.last.status.fault;
}

INSTANTIATE_TEST_SUITE_P(
    EachInput, TaskHarvestInputFault,
    ::testing::Values(
        FaultCase{"manipulator_fault", [](FakeWorld& w) { w.faults = 32; }, [](FakeWorld& w) { w.faults = 0; },
                  "manipulator fault LINK"},
        FaultCase{"link_down", [](FakeWorld& w) { w.link_ok = false; }, [](FakeWorld& w) { w.link_ok = true; },
                  "manipulator link down"},
        FaultCase{"manipulator_stale", [](FakeWorld& w) { w.manip_status_on = false; },
                  [](FakeWorld& w) { w.manip_status_on = true; }, "manipulator status stale"},
        FaultCase{"navigation_stale", [](FakeWorld& w) { w.nav_status_on = false; },
                  [](FakeWorld& w) { w.nav_status_on = true; }, "navigation status stale"},
        FaultCase{"detection_stale", [](FakeWorld& w) { w.camera_on = false; },
                  [](FakeWorld& w) { w.camera_on = true; }, "boll detection stale"},
        FaultCase{"detection_not_ok", [](FakeWorld& w) { w.detection_ok = false; },
                  [](FakeWorld& w) { w.detection_ok = true; }, "boll detection not ok"},
        FaultCase{"localisation_not_ok", [](FakeWorld& w) { w.localization_ok = false; },
                  [](FakeWorld& w) { w.localization_ok = true; }, "localisation not ok"},
        FaultCase{"drive_stale", [](FakeWorld& w) { w.drive_status_on = false; },
                  [](FakeWorld& w) { w.drive_status_on = true; }, "drive status stale"},
        FaultCase{"drive_not_ok", [](FakeWorld& w) { w.drive_ok = false; }, [](FakeWorld& w) { w.drive_ok = true; },
                  "drive link down"}),
    [](const ::testing::TestParamInfo<FaultCase>& i) { return std::string(i.param.name); });

TEST(TaskHarvestSafety, ADeadDriveBridgeStopsAPickWhileNavigationIsIdle) {
  // Navigation only faults on a silent drive while it is active; a pick at a standstill right
  // after a (re)start has navigation IDLE (faults_sim: the drive bridge killed there went
  // unnoticed, the arm and vacuum ran on).
  FakeWorldParams wp;
  wp.path_length = 3.0;
  Loop l(HarvestParams(), wp);
  homedAt(l.world, 0.6);
  l.world.bolls = {boll(1, 0.0, 0.35, 0.60)};
  l.startHarvest();
  ASSERT_TRUE(l.runUntilState("HARVEST/PICK", 10.0));
  ASSERT_EQ(l.world.nav, NavState::kIdle) << "the boll was level: no FOLLOW before the pick";
  l.world.drive_status_on = false;
  ASSERT_TRUE(l.runUntilState("FAULT", 2.0)) << l.last.status.state;
  EXPECT_NE(l.last.status.fault.find("drive status stale"), std::string::npos) << l.last.status.fault;
  expectSafeArm(l);
}

TEST(TaskHarvestSafety, NavigationFaultIsClearedByTheResetsStop) {
  FakeWorldParams wp;
  wp.path_length = 50.0;
  Loop l(HarvestParams(), wp);
  l.startHarvest();
  ASSERT_TRUE(l.runUntil([&] { return l.world.nav == NavState::kFollowing; }, 10.0));
  l.world.nav = NavState::kFault;
  ASSERT_TRUE(l.runUntilState("FAULT", 2.0));
  EXPECT_EQ(l.last.status.fault, "navigation fault");
  expectSafeArm(l);
  l.machine.reset();
  l.step();  // STOP sent; IDLE once navigation reports it has left FAULT (the next tick)
  EXPECT_TRUE(lastNavIs(l.world, NavigationRequest::kStop));
  EXPECT_TRUE(l.runUntilState("IDLE", 0.5)) << l.last.status.state;
  EXPECT_EQ(l.world.nav, NavState::kIdle);
  l.machine.start();
  ASSERT_TRUE(l.runUntil([&] { return l.world.nav == NavState::kFollowing; }, 10.0)) << "follows again";
}

// A start from FAULT while navigation is in FAULT (e.g. after the drive link was lost): the
// machine sends STOP and stays in FAULT until navigation has left FAULT, so that HARVEST does not
// see the old FAULT status (navigation answers a tick or more later) and abort again.
TEST(TaskHarvestSafety, StartWaitsForNavigationToClearItsFault) {
  FakeWorldParams wp;
  wp.path_length = 50.0;
  Loop l(HarvestParams(), wp);
  l.world.nav_latency = 0.1;  // navigation answers 0.1 s (5 ticks) later
  l.startHarvest();
  ASSERT_TRUE(l.runUntil([&] { return l.world.nav == NavState::kFollowing; }, 10.0));
  l.world.nav = NavState::kFault;
  ASSERT_TRUE(l.runUntilState("FAULT", 2.0));
  l.machine.start();
  l.step();
  EXPECT_EQ(l.last.status.state, "FAULT") << "left FAULT before navigation cleared its fault";
  ASSERT_TRUE(l.runUntil([&] { return l.world.nav == NavState::kIdle; }, 1.0)) << "no STOP";
  EXPECT_EQ(l.last.status.state, "FAULT");
  ASSERT_TRUE(l.runUntil([&] { return l.world.nav == NavState::kFollowing; }, 10.0)) << l.last.status.state;
  EXPECT_EQ(l.count(HarvestEvent::kFault), 1) << "faulted again: " << l.last.status.fault;
  // Navigation that never leaves FAULT: the start is refused after nav_ack_timeout, still in FAULT.
  l.world.nav = NavState::kFault;
  ASSERT_TRUE(l.runUntilState("FAULT", 2.0));
  l.world.nav_frozen = true;
  l.machine.start();
  l.runUntil([] { return false; }, 2.0);
  EXPECT_EQ(l.last.status.state, "FAULT");
  bool refused = false;
  for (const auto& e : l.events) refused |= e.text.find("start refused: navigation still in FAULT") == 0;
  EXPECT_TRUE(refused);
  expectSafeArm(l);
}

// The controller reports WATCHDOG until its first command: a start is not refused for it (the
// start's HOME feeds the watchdog); while harvesting it is a fault: the controller stopped the
// arm and the suction (e.g. its bridge restarted faster than input_timeout).
TEST(TaskHarvestSafety, StartIgnoresTheWatchdogOfAControllerNotYetCommanded) {
  Loop l;
  l.world.faults = cotton_rover::task::kFaultWatchdog;
  l.step();
  l.machine.start();
  l.step();
  l.step();
  EXPECT_EQ(l.last.status.state, "HOMING");
  l.world.faults = 0;  // the first command cleared it
  ASSERT_TRUE(l.runUntilState("HARVEST", 20.0)) << l.last.status.state << " " << l.last.status.fault;
  l.world.faults = cotton_rover::task::kFaultWatchdog;
  ASSERT_TRUE(l.runUntilState("FAULT", 1.0));
  EXPECT_EQ(l.last.status.fault, "manipulator fault WATCHDOG");
  expectSafeArm(l);
}

TEST(TaskHarvestSafety, StartIsRefusedWhileAFaultIsPresent) {
  Loop l;
  l.world.link_ok = false;
  l.step();
  l.machine.start();
  l.runUntil([] { return false; }, 1.0);
  EXPECT_EQ(l.last.status.state, "IDLE");
  bool refused = false;
  for (const auto& e : l.events) refused |= e.text == "start refused: manipulator link down";
  EXPECT_TRUE(refused);
  l.world.link_ok = true;
  l.machine.start();
  EXPECT_TRUE(l.runUntilState("HARVEST", 20.0));
}

TEST(TaskHarvestSafety, FaultNavCommandStopDropsThePath) {
  HarvestParams hp;
  hp.fault_nav_command = "stop";
  FakeWorldParams wp;
  wp.path_length = 50.0;
  Loop l(hp, wp);
  l.startHarvest();
  ASSERT_TRUE(l.runUntil([&] { return l.world.nav == NavState::kFollowing; }, 10.0));
  l.world.link_ok = false;
  ASSERT_TRUE(l.runUntilState("FAULT", 2.0));
  EXPECT_TRUE(lastNavIs(l.world, NavigationRequest::kStop));
}

TEST(TaskHarvestSafety, OutputsAreReEmittedEveryTickWithOneSequencePerAction) {
  Loop l;
  homedAt(l.world, 0.6);
  l.world.bolls = {boll(1, 0.0, 0.35, 0.60)};
  l.startHarvest();
  uint32_t seq = l.last.manip.sequence;
  int changes = 0, ticks = 0, jumps = 0;
  l.runUntil([&] {
    ++ticks;
    if (l.last.manip.sequence != seq) {
      ++changes;
      jumps += l.last.manip.sequence != seq + 1;
      seq = l.last.manip.sequence;
    }
    return l.last.status.bolls_picked == 1;
  }, 10.0);
  EXPECT_EQ(jumps, 0) << "at most one new arm action per tick";
  EXPECT_EQ(l.world.manip_log.size(), static_cast<size_t>(l.last.manip.sequence)) << "each sequence reached the arm once";
  EXPECT_GE(changes, 2) << "extend, retract";
  EXPECT_GT(ticks, 5 * changes) << "the request is repeated between new actions";
}

TEST(TaskHarvestSafety, ALimitFaultForcesHomingAfterTheReset) {
  FakeWorldParams wp;
  wp.path_length = 50.0;
  Loop l(HarvestParams(), wp);
  homedAt(l.world, 0.6);
  l.startHarvest();
  EXPECT_TRUE(l.sawTransition("HOMING", "done", "HARVEST")) << "first start: already homed";
  l.world.faults = 4;  // LIMIT: the position may be lost
  ASSERT_TRUE(l.runUntilState("FAULT", 2.0));
  l.world.faults = 0;
  l.machine.reset();
  l.step();
  ASSERT_EQ(l.last.status.state, "IDLE");
  const size_t homes = l.world.manip_log.size();
  l.machine.start();
  ASSERT_TRUE(l.runUntilState("HARVEST", 20.0));
  bool homed_again = false;
  for (size_t i = homes; i < l.world.manip_log.size(); ++i)
    homed_again |= l.world.manip_log[i].action == ManipulatorRequest::kHome;
  EXPECT_TRUE(homed_again);
}
