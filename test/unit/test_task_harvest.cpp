// The harvest behaviour against the fake world: every transition of the paper's Algorithm 1
// (no boll -> follow, ahead / behind -> creep, above / below -> move the arm, level and in
// reach -> pick), reach, retries, the structure and the log, parameters and bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "test_task_fakes.h"

using namespace task_fakes;
using cotton_rover::task::HarvestEvent;

namespace {

bool pickedAll(const Loop& l, uint32_t n) { return l.world.allPicked() && l.last.status.bolls_picked >= n; }

int navCount(const FakeWorld& w, NavigationRequest::Command c) {
  return static_cast<int>(std::count_if(w.nav_log.begin(), w.nav_log.end(),
                                        [&](const NavigationRequest& r) { return r.command == c; }));
}

}  // namespace

TEST(TaskHarvest, StartHomesThenLooks) {
  Loop l;
  l.step();
  EXPECT_EQ(l.last.status.state, "IDLE");
  EXPECT_FALSE(l.last.status.running);
  l.machine.start();
  l.step();
  EXPECT_EQ(l.last.status.state, "HOMING");
  EXPECT_EQ(l.last.manip.action, ManipulatorRequest::kHome);
  EXPECT_TRUE(l.last.status.running);
  ASSERT_TRUE(l.runUntilState("HARVEST", 20.0));
  EXPECT_TRUE(l.world.homed);
  EXPECT_TRUE(l.sawTransition("HOMING", "done", "HARVEST/LOOK"));
}

TEST(TaskHarvest, NoBollFollowsThePathUntilFinished) {
  FakeWorldParams wp;
  wp.path_length = 2.0;
  Loop l(HarvestParams(), wp);
  l.startHarvest();
  ASSERT_TRUE(l.runUntilState("FINISHED", 30.0));
  EXPECT_TRUE(l.sawTransition("HARVEST/LOOK", "no_boll", "HARVEST/FOLLOW"));
  EXPECT_TRUE(l.sawTransition("HARVEST/FOLLOW", "finished", "HARVEST/LOOK"));
  EXPECT_TRUE(l.sawTransition("HARVEST/LOOK", "finished", "FINISHED"));
  ASSERT_GE(navCount(l.world, NavigationRequest::kFollow), 1);
  EXPECT_DOUBLE_EQ(l.world.nav_log.front().max_speed, HarvestParams().follow_speed);
  EXPECT_NEAR(l.last.status.distance_travelled, 2.0, 0.05);
  EXPECT_FALSE(l.last.status.running);
  EXPECT_GT(l.last.status.elapsed, 2.0 / 0.3);
}

TEST(TaskHarvest, BollAheadCreepsForwardAndIsPicked) {
  Loop l;
  l.world.bolls = {boll(1, 0.20, 0.30, 0.60)};
  l.startHarvest();
  ASSERT_TRUE(l.runUntil([&] { return pickedAll(l, 1); }, 20.0));
  EXPECT_TRUE(l.sawTransition("HARVEST/LOOK", "ahead", "HARVEST/CREEP"));
  ASSERT_GE(navCount(l.world, NavigationRequest::kCreep), 1);
  const auto creep = *std::find_if(l.world.nav_log.begin(), l.world.nav_log.end(),
                                   [](const NavigationRequest& r) { return r.command == NavigationRequest::kCreep; });
  EXPECT_NEAR(creep.creep_distance, 0.20, 0.01);
  EXPECT_DOUBLE_EQ(creep.max_speed, HarvestParams().creep_speed);
  EXPECT_TRUE(l.sawTransition("HARVEST/CREEP", "done", "HARVEST/LOOK"));
  EXPECT_NEAR(l.world.s, 0.20, HarvestParams().along_tolerance);
}

TEST(TaskHarvest, BollBehindCreepsBack) {
  Loop l;
  l.world.bolls = {boll(1, -0.15, 0.30, 0.60)};
  l.startHarvest();
  ASSERT_TRUE(l.runUntil([&] { return pickedAll(l, 1); }, 20.0));
  EXPECT_TRUE(l.sawTransition("HARVEST/LOOK", "behind", "HARVEST/CREEP"));
  bool back = false;
  for (const auto& r : l.world.nav_log) back |= r.command == NavigationRequest::kCreep && r.creep_distance < -0.1;
  EXPECT_TRUE(back) << "a creep backwards";
  EXPECT_NEAR(l.world.s, -0.15, HarvestParams().along_tolerance);
}

TEST(TaskHarvest, SweepOrderCreepsToTheRearmostBollFirst) {
  // One boll 0.12 m ahead, one 0.15 m behind: nearest-by-time goes ahead first (and may
  // leave the other beyond max_creep_back); the sweep goes back first, then forward.
  for (const bool sweep : {true, false}) {
    HarvestParams p;
    p.sweep_order = sweep;
    Loop l(p);
    homedAt(l.world, 0.6);
    l.world.bolls = {boll(1, 0.12, 0.30, 0.60), boll(2, -0.15, 0.35, 0.65)};
    l.startHarvest();
    ASSERT_TRUE(l.runUntil([&] { return pickedAll(l, 2); }, 30.0)) << "sweep " << sweep;
    const auto creep = *std::find_if(l.world.nav_log.begin(), l.world.nav_log.end(),
                                     [](const NavigationRequest& r) { return r.command == NavigationRequest::kCreep; });
    if (sweep) EXPECT_NEAR(creep.creep_distance, -0.15, 0.01) << "back to the rearmost first";
    else EXPECT_NEAR(creep.creep_distance, 0.12, 0.01) << "the nearest first";
    EXPECT_EQ(navCount(l.world, NavigationRequest::kCreep), 2);
  }
}

TEST(TaskHarvest, BollAboveMovesTheArmUp) {
  Loop l;
  homedAt(l.world, 0.3);
  l.world.bolls = {boll(1, 0.0, 0.30, 0.90)};
  l.startHarvest();
  ASSERT_TRUE(l.runUntil([&] { return pickedAll(l, 1); }, 20.0));
  EXPECT_TRUE(l.sawTransition("HARVEST/LOOK", "above", "HARVEST/MOVE_VERTICAL"));
  EXPECT_TRUE(l.sawTransition("HARVEST/MOVE_VERTICAL", "done", "HARVEST/LOOK"));
  EXPECT_TRUE(l.sawTransition("HARVEST/LOOK", "level", "HARVEST/PICK/EXTEND"));
  EXPECT_EQ(navCount(l.world, NavigationRequest::kCreep), 0) << "level along x: no creep";
}

TEST(TaskHarvest, BollBelowMovesTheArmDown) {
  Loop l;
  homedAt(l.world, 1.2);
  l.world.bolls = {boll(1, 0.0, 0.30, 0.40)};
  l.startHarvest();
  ASSERT_TRUE(l.runUntil([&] { return pickedAll(l, 1); }, 20.0));
  EXPECT_TRUE(l.sawTransition("HARVEST/LOOK", "below", "HARVEST/MOVE_VERTICAL"));
  EXPECT_TRUE(l.sawTransition("HOMING", "done", "HARVEST/LOOK")) << "already homed: HOMING passes";
}

TEST(TaskHarvest, LevelAndInReachIsPickedThroughEveryPickState) {
  Loop l;
  homedAt(l.world, 0.6);
  l.world.bolls = {boll(7, 0.0, 0.35, 0.60)};
  l.startHarvest();
  // The hose counts the boll during the dwell; the pick ends with the retract and VERIFY.
  ASSERT_TRUE(l.runUntil([&] {
    return pickedAll(l, 1) && l.sawTransition("HARVEST/PICK/VERIFY", "pending", "HARVEST/LOOK");
  }, 10.0));
  EXPECT_TRUE(l.sawTransition("HARVEST/LOOK", "level", "HARVEST/PICK/EXTEND"));
  EXPECT_TRUE(l.sawTransition("HARVEST/PICK/EXTEND", "reached", "HARVEST/PICK/DWELL"));
  EXPECT_TRUE(l.sawTransition("HARVEST/PICK/DWELL", "done", "HARVEST/PICK/RETRACT"));
  EXPECT_TRUE(l.sawTransition("HARVEST/PICK/RETRACT", "done", "HARVEST/PICK/VERIFY"));
  EXPECT_TRUE(l.sawTransition("HARVEST/PICK/VERIFY", "pending", "HARVEST/LOOK"));
  EXPECT_TRUE(l.sawState("HARVEST/PICK/EXTEND")) << "nested path in HarvestState.state";
  EXPECT_EQ(l.count(HarvestEvent::kPickStarted), 1);
  EXPECT_EQ(l.count(HarvestEvent::kPickConfirmed), 1);
  EXPECT_EQ(l.last.status.bolls_detected, 1u);
  EXPECT_EQ(l.last.status.bolls_attempted, 1u);
  EXPECT_EQ(l.last.status.bolls_picked, 1u);
  EXPECT_EQ(l.last.status.bolls_failed, 0u);
  // Suction was on at the boll, with the configured dwell.
  const auto log = l.machine.transitionLog();
  double dwell_start = 0.0, dwell_end = 0.0;
  for (const auto& r : log) {
    if (r.to == "HARVEST/PICK/DWELL") dwell_start = r.stamp;
    if (r.from == "HARVEST/PICK/DWELL") dwell_end = r.stamp;
  }
  EXPECT_GE(dwell_end - dwell_start, HarvestParams().dwell_time - 1e-9);
}

TEST(TaskHarvest, ForegroundVerificationWaitsForTheVerdict) {
  HarvestParams hp;
  hp.verify_in_background = false;
  Loop l(hp);
  homedAt(l.world, 0.6);
  l.world.bolls = {boll(7, 0.0, 0.35, 0.60)};
  l.startHarvest();
  ASSERT_TRUE(l.runUntil([&] { return pickedAll(l, 1); }, 10.0));
  l.runUntilState("HARVEST/LOOK", 2.0);
  EXPECT_TRUE(l.sawTransition("HARVEST/PICK/VERIFY", "picked", "HARVEST/LOOK"));
}

TEST(TaskHarvest, OutOfReachIsSkippedNotChased) {
  FakeWorldParams wp;
  wp.path_length = 1.5;
  Loop l(HarvestParams(), wp);
  l.world.bolls = {boll(1, 0.5, 0.70, 0.60), boll(2, 0.7, 0.30, 1.88)};  // too deep, too high
  l.startHarvest();
  ASSERT_TRUE(l.runUntilState("FINISHED", 30.0));
  EXPECT_EQ(l.count(HarvestEvent::kBollSkipped), 2);
  EXPECT_EQ(l.count(HarvestEvent::kPickStarted), 0);
  EXPECT_EQ(navCount(l.world, NavigationRequest::kCreep), 0);
  EXPECT_EQ(l.last.status.bolls_attempted, 0u);
}

// A boll in view beyond the path's end is never crept to: on the rover the path progress stops
// at the end, so the boll would stay ahead however far the rover crept (an endless loop).
TEST(TaskHarvest, BollBeyondThePathsEndIsSkippedNotCreptTo) {
  FakeWorldParams wp;
  wp.path_length = 1.0;
  Loop l(HarvestParams(), wp);
  l.world.bolls = {boll(1, 0.9, 0.30, 0.60), boll(2, 1.3, 0.30, 0.60)};
  l.startHarvest();
  ASSERT_TRUE(l.runUntilState("FINISHED", 60.0));
  EXPECT_EQ(l.count(HarvestEvent::kBollSkipped), 1);
  EXPECT_EQ(l.last.status.bolls_attempted, 1u);
  EXPECT_LE(l.world.s, 1.0 + HarvestParams().along_tolerance) << "the rover crept past the path's end";
}

TEST(TaskHarvest, FailedTwiceIsNotChasedAgain) {
  FakeWorldParams wp;
  wp.path_length = 1.0;
  Loop l(HarvestParams(), wp);
  homedAt(l.world, 0.6);
  FakeBoll b = boll(3, 0.0, 0.35, 0.60);
  b.sticky = true;  // never comes off
  l.world.bolls = {b};
  l.startHarvest();
  ASSERT_TRUE(l.runUntilState("FINISHED", 40.0));
  EXPECT_EQ(l.count(HarvestEvent::kPickStarted), 2) << "one retry";
  EXPECT_EQ(l.count(HarvestEvent::kPickFailed), 2);
  EXPECT_EQ(l.last.status.bolls_attempted, 1u);
  EXPECT_EQ(l.last.status.bolls_failed, 1u);
  EXPECT_EQ(l.last.status.bolls_picked, 0u);
  EXPECT_TRUE(l.sawTransition("HARVEST/LOOK", "no_boll", "HARVEST/FOLLOW")) << "moves on while it is still seen";
}

TEST(TaskHarvest, PickedIsNeverChasedAgain) {
  Loop l;
  homedAt(l.world, 0.6);
  FakeBoll b = boll(5, 0.0, 0.35, 0.60);
  b.ghost_after = 1.0;  // the tracker reports it again a second after the pick
  l.world.bolls = {b};
  l.startHarvest();
  ASSERT_TRUE(l.runUntil([&] { return pickedAll(l, 1); }, 10.0));
  l.runUntil([] { return false; }, 5.0);
  EXPECT_EQ(l.count(HarvestEvent::kPickStarted), 1);
  EXPECT_EQ(l.last.status.bolls_picked, 1u);
}

TEST(TaskHarvest, SeveralBollsAtOneStopWithoutCreeping) {
  Loop l;
  homedAt(l.world, 0.5);
  l.world.bolls = {boll(1, 0.0, 0.30, 0.45), boll(2, 0.004, 0.40, 0.95), boll(3, -0.003, 0.25, 0.70)};
  l.startHarvest();
  ASSERT_TRUE(l.runUntil([&] { return pickedAll(l, 3); }, 20.0));
  EXPECT_EQ(navCount(l.world, NavigationRequest::kCreep), 0);
  EXPECT_EQ(navCount(l.world, NavigationRequest::kPause), 0);
  // The vacuum stayed on between the three picks.
  EXPECT_EQ(l.count(HarvestEvent::kPickStarted), 3);
}

TEST(TaskHarvest, CloseBollsShareOneCreep) {
  Loop l;
  homedAt(l.world, 0.5);
  l.world.bolls = {boll(1, 0.200, 0.30, 0.45), boll(2, 0.208, 0.35, 0.85)};
  l.startHarvest();
  ASSERT_TRUE(l.runUntil([&] { return pickedAll(l, 2); }, 20.0));
  EXPECT_EQ(navCount(l.world, NavigationRequest::kCreep), 1);
  const auto creep = *std::find_if(l.world.nav_log.begin(), l.world.nav_log.end(),
                                   [](const NavigationRequest& r) { return r.command == NavigationRequest::kCreep; });
  EXPECT_NEAR(creep.creep_distance, 0.204, 0.005) << "to the middle of the two";
}

TEST(TaskHarvest, StructureAndLogDescribeTheNestedMachine) {
  Loop l;
  homedAt(l.world, 0.6);
  l.world.bolls = {boll(7, 0.0, 0.35, 0.60)};
  l.startHarvest();
  l.runUntilState("HARVEST/PICK/DWELL", 5.0);
  const auto s = l.machine.structure();
  EXPECT_EQ(s.name, "harvest");
  EXPECT_EQ(s.active, "HARVEST/PICK/DWELL");
  for (const char* st : {"IDLE", "HOMING", "HARVEST", "HARVEST/LOOK", "HARVEST/FOLLOW", "HARVEST/CREEP",
                         "HARVEST/MOVE_VERTICAL", "HARVEST/PICK", "HARVEST/PICK/EXTEND", "HARVEST/PICK/DWELL",
                         "HARVEST/PICK/RETRACT", "HARVEST/PICK/VERIFY", "FINISHED", "FAULT"})
    EXPECT_NE(std::find(s.states.begin(), s.states.end(), st), s.states.end()) << st;
  auto edge = [&](const std::string& f, const std::string& o, const std::string& t) {
    return std::any_of(s.transitions.begin(), s.transitions.end(),
                       [&](const cotton_rover::task::TransitionEdge& e) { return e.from == f && e.outcome == o && e.to == t; });
  };
  EXPECT_TRUE(edge("HARVEST/LOOK", "level", "HARVEST/PICK"));
  EXPECT_TRUE(edge("HARVEST/LOOK", "finished", "HARVEST:finished"));
  EXPECT_TRUE(edge("HARVEST/PICK/VERIFY", "pending", "HARVEST/PICK:pending"));
  EXPECT_TRUE(edge("HARVEST", "fault", "FAULT"));
  EXPECT_TRUE(edge("*", "aborted", "FAULT"));
  const auto fresh = cotton_rover::task::harvestStructure();
  EXPECT_EQ(fresh.states, s.states);
  EXPECT_EQ(fresh.transitions.size(), s.transitions.size());
  EXPECT_EQ(fresh.active, "");
  // The log: ordered, every transition explained; the status mirrors its last entry.
  const auto log = l.machine.transitionLog();
  ASSERT_GE(log.size(), 5u);
  for (size_t i = 1; i < log.size(); ++i) {
    EXPECT_GE(log[i].stamp, log[i - 1].stamp);
    EXPECT_FALSE(log[i].reason.empty()) << log[i].from << " -" << log[i].outcome << "->";
  }
  EXPECT_EQ(l.last.status.previous_state, log.back().from);
  EXPECT_EQ(l.last.status.last_outcome, log.back().outcome);
  EXPECT_EQ(l.last.status.last_transition_reason, log.back().reason);
  int transitions = 0;
  for (const auto& e : l.events) transitions += e.type == HarvestEvent::kTransition;
  EXPECT_EQ(transitions, static_cast<int>(log.size())) << "an event per transition";
}

TEST(TaskHarvest, ParametersAreValidatedWithCrossFieldRules) {
  EXPECT_TRUE(HarvestParams().validate().empty());
  HarvestParams p;
  p.vertical_min = 1.5;
  p.vertical_max = 1.0;
  p.approach_distance = 0.8;  // above max_creep 0.5
  p.dwell_time = 0.3;         // suction needs 0.5 s
  p.retract_policy = "sideways";
  p.mode = "trot";
  p.crawl_min_speed = 0.08;  // above crawl_dwell_speed 0.05
  const auto errors = p.validate();
  auto has = [&](const std::string& t) {
    return std::any_of(errors.begin(), errors.end(), [&](const std::string& e) { return e.find(t) != std::string::npos; });
  };
  EXPECT_TRUE(has("vertical_min"));
  EXPECT_TRUE(has("approach_distance"));
  EXPECT_TRUE(has("dwell_time"));
  EXPECT_TRUE(has("retract_policy = 'sideways'"));
  EXPECT_TRUE(has("mode = 'trot'"));
  EXPECT_TRUE(has("crawl_min_speed"));
  EXPECT_THROW(HarvestMachine m(p), std::invalid_argument);
}

TEST(TaskHarvest, BadInputIsRejectedWithoutCrashing) {
  Loop l;
  homedAt(l.world, 0.6);
  l.startHarvest();
  // A frame with non-finite positions: ignored, no candidate, no motion towards it.
  auto in = l.world.inputs();
  BollTarget bad;
  bad.id = 99;
  bad.position = Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), -0.3, 0.6);
  bad.times_seen = 10;
  BollTarget inf = bad;
  inf.id = 98;
  inf.position = Eigen::Vector3d(0.0, std::numeric_limits<double>::infinity(), 0.6);
  in.bolls = {bad, inf};
  in.bolls_stamp = in.now;
  auto out = l.machine.update(in);
  for (int i = 0; i < 5; ++i) l.step();
  EXPECT_EQ(l.count(HarvestEvent::kPickStarted), 0);
  EXPECT_TRUE(std::isfinite(out.manip.horizontal) && std::isfinite(out.manip.vertical));
  // Time going backwards: rejected, nothing ticks.
  const auto log_size = l.machine.transitionLog().size();
  auto back = l.world.inputs();
  back.now -= 5.0;
  out = l.machine.update(back);
  EXPECT_EQ(l.machine.transitionLog().size(), log_size);
  ASSERT_FALSE(out.events.empty());
  EXPECT_NE(out.events.back().text.find("rejected"), std::string::npos);
  back.now = std::numeric_limits<double>::quiet_NaN();
  out = l.machine.update(back);
  EXPECT_NE(out.events.back().text.find("rejected"), std::string::npos);
}

TEST(TaskHarvest, ABollFoundWhilePassingIsNotLostToTheStoppingDistance) {
  // A boll seen only from straight above (the camera sees 0.1 m each way) becomes a candidate
  // as the nozzle passes it; the rover then rolls 0.45 m while it stops (0.3 m/s at 0.1 m/s^2),
  // beyond max_creep_back 0.3. With stop_roll_allowance the roll, not the task's choice, widens
  // max_creep_back: it creeps back for the boll; without, the boll is skipped as behind.
  for (const bool allowance : {true, false}) {
    FakeWorldParams wp;
    wp.view = 0.1;
    wp.rover_decel = 0.1;
    HarvestParams p;
    p.max_creep_back = 0.3;
    p.stop_roll_allowance = allowance;
    Loop l(p, wp);
    l.world.bolls = {boll(1, 1.0, 0.30, 0.60)};
    l.startHarvest();
    const bool picked = l.runUntil([&] { return pickedAll(l, 1); }, 40.0);
    EXPECT_EQ(picked, allowance);
    bool back = false;
    for (const auto& r : l.world.nav_log) back |= r.command == NavigationRequest::kCreep && r.creep_distance < -0.3;
    EXPECT_EQ(back, allowance) << "a creep back farther than max_creep_back";
    EXPECT_EQ(l.count(HarvestEvent::kBollSkipped), allowance ? 0 : 1);
  }
}
