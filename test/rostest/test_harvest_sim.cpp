// harvest_sim.test: the whole stack harvests the first 0.5 m of the picking row: the harvest
// machine reaches FINISHED, the simulator's ground truth shows picked bolls, the rover is at the
// end of the path, the machine's own (hose sensor) count is within 5 % of the truth, and the arm
// is left still (idle, parked or where it was) with the vacuum off.  The truth is read from a
// ground_truth/bolls message (1 Hz) published after the harvest ended, so that a boll picked in
// the last second counts on both sides.
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>

#include <cstdio>
#include <cstdlib>
#include <functional>
#include <mutex>
#include <set>
#include <string>

#include "cotton_rover/BollTruthArray.h"
#include "cotton_rover/HarvestState.h"
#include "cotton_rover/ManipulatorCommand.h"
#include "cotton_rover/ManipulatorStatus.h"
#include "cotton_rover/StateMachineStructure.h"

using cotton_rover::BollTruth;
using cotton_rover::BollTruthArray;
using cotton_rover::HarvestState;
using cotton_rover::ManipulatorCommand;
using cotton_rover::ManipulatorStatus;
using cotton_rover::StateMachineStructure;

namespace {

std::mutex mutex;
HarvestState state;
bool have_state = false;
bool was_running = false;
std::set<std::string> states_seen;
BollTruthArray bolls;
ros::Time bolls_stamp;
nav_msgs::Odometry truth;
ManipulatorCommand command;
ManipulatorStatus arm;
bool have_arm = false;
StateMachineStructure structure;
int moves = 0;

bool waitFor(const std::function<bool()>& done, double wall_seconds) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(wall_seconds);
  while (ros::ok() && ros::WallTime::now() < end) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (done()) return true;
    }
    ros::WallDuration(0.1).sleep();
  }
  std::lock_guard<std::mutex> lock(mutex);
  return done();
}

}  // namespace

void onState(const HarvestState::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex);
  state = *m;
  have_state = true;
  was_running |= m->running;
  states_seen.insert(m->state);
}
void onBolls(const BollTruthArray::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex);
  bolls = *m;
  bolls_stamp = m->header.stamp;
}
void onTruth(const nav_msgs::Odometry::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex);
  truth = *m;
}
void onCommand(const ManipulatorCommand::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex);
  command = *m;
  moves += m->action == ManipulatorCommand::ACTION_MOVE;
}
void onArm(const ManipulatorStatus::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex);
  arm = *m;
  have_arm = true;
}
void onStructure(const StateMachineStructure::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex);
  structure = *m;
}

TEST(HarvestSim, PicksBollsAndFinishesThePath) {
  ros::NodeHandle nh;
  ros::Subscriber s1 = nh.subscribe("harvest/state", 50, onState);
  ros::Subscriber s2 = nh.subscribe("ground_truth/bolls", 2, onBolls);
  ros::Subscriber s3 = nh.subscribe("ground_truth/odom", 5, onTruth);
  ros::Subscriber s4 = nh.subscribe("manipulator/command", 50, onCommand);
  ros::Subscriber s5 = nh.subscribe("harvest/structure", 5, onStructure);
  ros::Subscriber s6 = nh.subscribe("manipulator/status", 10, onArm);

  ASSERT_TRUE(waitFor([] { return have_state && !structure.states.empty(); }, 60.0))
      << "no harvest/state or harvest/structure";
  ASSERT_TRUE(waitFor([] { return was_running; }, 90.0)) << "the harvest never started: " << state.state;
  ASSERT_TRUE(waitFor([] { return !state.running; }, 540.0))
      << "still " << state.state << " after 540 s (wall); picked " << state.bolls_picked;
  const ros::Time ended = ros::Time::now();
  // The truth after the end (a pick in the last second is on both sides), and the arm done with
  // what FINISHED asked of it (it parks an extended arm out of the row).
  EXPECT_TRUE(waitFor([&] { return bolls_stamp > ended; }, 10.0)) << "no ground_truth/bolls after the end";
  EXPECT_TRUE(waitFor([&] { return have_arm && !arm.busy && arm.header.stamp > ended + ros::Duration(1.0); }, 20.0))
      << "the arm is still busy after the harvest ended";
  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_EQ(state.state.rfind("FINISHED", 0), 0u) << state.state << " fault: " << state.fault;
  EXPECT_TRUE(state.fault.empty()) << state.fault;
  int picked = 0, reached = 0;
  for (const BollTruth& b : bolls.bolls) {
    picked += b.state == BollTruth::STATE_PICKED;
    reached += b.state != BollTruth::STATE_OPEN && b.state != BollTruth::STATE_CLOSED;
  }
  std::printf("harvest on sim.launch: %s after %.1f s, machine: %u picked / %u dropped / %u uncertain / "
              "%u attempted / %u failed "
              "of %u detected; truth: %d picked, %d reached; %d moves; rover at x = %.2f m; %zu states seen\n",
              state.state.c_str(), state.elapsed, state.bolls_picked, state.bolls_dropped, state.bolls_uncertain,
              state.bolls_attempted, state.bolls_failed,
              state.bolls_detected, picked, reached, moves, truth.pose.pose.position.x, states_seen.size());
  EXPECT_GE(picked, 4) << "too few bolls picked on the stretch";
  // The operator's count is the hose sensor's: within 5 % of the ground truth (issue #15).
  EXPECT_LE(std::abs(static_cast<int>(state.bolls_picked) - picked), 0.05 * picked)
      << "the machine counted " << state.bolls_picked << " picked, the truth is " << picked << " (dropped "
      << state.bolls_dropped << ", uncertain " << state.bolls_uncertain << ")";
  EXPECT_GE(state.bolls_attempted, 4u);
  EXPECT_NEAR(truth.pose.pose.position.x, 0.5, 0.3) << "the rover is not at the end of the path";
  EXPECT_GE(states_seen.size(), 5u) << "the machine went through too few states";
  EXPECT_GT(moves, 5);
  EXPECT_FALSE(command.vacuum) << "vacuum left on after the harvest";
  // The last command is no move, or the park: straight back out of the row, height kept.
  const bool park = command.action == ManipulatorCommand::ACTION_MOVE && command.vertical_steps == 0 &&
                    command.horizontal_direction != ManipulatorCommand::DIRECTION_POSITIVE;
  EXPECT_TRUE(command.action != ManipulatorCommand::ACTION_MOVE || park)
      << "the last manipulator command moves the arm elsewhere than out of the row";
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_harvest_sim");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int rc = RUN_ALL_TESTS();
  spinner.stop();
  return rc;
}
