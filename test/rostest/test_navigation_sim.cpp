// navigation_sim.test: the navigation node follows a 6 m row on sim.launch (serial hardware)
// from FOLLOW to FINISHED: the cross-track error stays small, the true rover ends at the end of
// the row, and the drive command returns to the safe state.
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <mutex>

#include "cotton_rover/DriveCommand.h"
#include "cotton_rover/NavigationCommand.h"
#include "cotton_rover/NavigationStatus.h"

using cotton_rover::DriveCommand;
using cotton_rover::NavigationCommand;
using cotton_rover::NavigationStatus;

namespace {

std::mutex mutex;
NavigationStatus status;
int status_count = 0;
double max_cte_following = 0.0;
nav_msgs::Odometry truth;
size_t path_points = 0;
int marker_count = 0;
DriveCommand command;

bool waitFor(const std::function<bool()>& done, double wall_seconds) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(wall_seconds);
  while (ros::ok() && ros::WallTime::now() < end) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (done()) return true;
    }
    ros::WallDuration(0.05).sleep();
  }
  std::lock_guard<std::mutex> lock(mutex);
  return done();
}

}  // namespace

void onStatus(const NavigationStatus::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex);
  status = *m;
  ++status_count;
  if (m->state == NavigationStatus::FOLLOWING)
    max_cte_following = std::max(max_cte_following, std::fabs(double(m->cross_track_error)));
}
void onTruth(const nav_msgs::Odometry::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex);
  truth = *m;
}
void onPath(const nav_msgs::Path::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex);
  path_points = m->poses.size();
}
void onMarkers(const visualization_msgs::MarkerArray::ConstPtr&) {
  std::lock_guard<std::mutex> lock(mutex);
  ++marker_count;
}
void onCommand(const DriveCommand::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex);
  command = *m;
}

TEST(NavigationSim, FollowsAShortRowToTheEnd) {
  ros::NodeHandle nh;
  ros::Subscriber s1 = nh.subscribe("navigation/status", 50, onStatus);
  ros::Subscriber s2 = nh.subscribe("ground_truth/odom", 10, onTruth);
  ros::Subscriber s3 = nh.subscribe("navigation/path", 1, onPath);
  ros::Subscriber s4 = nh.subscribe("navigation/markers", 10, onMarkers);
  ros::Subscriber s5 = nh.subscribe("drive/command", 10, onCommand);
  ros::Publisher pub = nh.advertise<NavigationCommand>("navigation/command", 1, true);

  ASSERT_TRUE(waitFor([] { return status_count > 0 && path_points > 0; }, 60.0))
      << "no navigation/status or navigation/path";
  EXPECT_EQ(path_points, 61u);  // 6 m at 0.1 m
  EXPECT_EQ(status.state, NavigationStatus::IDLE);

  NavigationCommand follow;
  follow.command = NavigationCommand::FOLLOW;
  // Wait for a drive status to reach the node (bridge link up) before following.
  ros::WallDuration(3.0).sleep();
  follow.header.stamp = ros::Time::now();
  pub.publish(follow);
  ASSERT_TRUE(waitFor([] { return status.state != NavigationStatus::IDLE; }, 10.0));
  ASSERT_TRUE(waitFor(
      [] {
        return status.state == NavigationStatus::FINISHED ||
               status.state == NavigationStatus::FAULT;
      },
      100.0))
      << "still " << int(status.state) << " at progress " << status.progress;
  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_EQ(status.state, NavigationStatus::FINISHED) << status.message;
  EXPECT_LT(max_cte_following, 0.10);
  EXPECT_NEAR(truth.pose.pose.position.x, 6.0, 0.35);
  EXPECT_NEAR(truth.pose.pose.position.y, 0.0, 0.10);
  EXPECT_GT(marker_count, 0);
  std::printf("navigation on sim.launch: %s, max |cross-track| %.3f m, end (%.2f, %.2f)\n",
              status.message.c_str(), max_cte_following, truth.pose.pose.position.x,
              truth.pose.pose.position.y);
}

TEST(NavigationSim, SafeStateAfterTheEnd) {
  ros::NodeHandle nh;
  ros::Subscriber s1 = nh.subscribe("navigation/status", 50, onStatus);
  ros::Subscriber s5 = nh.subscribe("drive/command", 10, onCommand);
  ASSERT_TRUE(waitFor([] { return status.state == NavigationStatus::FINISHED; }, 5.0));
  ASSERT_TRUE(waitFor([] { return !command.enable; }, 2.0));
  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_EQ(command.swashplate, 0.0f);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_navigation_sim");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int r = RUN_ALL_TESTS();
  spinner.stop();
  return r;
}
