// sim.launch end to end: drive/status at its rate, a command moves the rover, silence trips
// the watchdog within 0.3 s, and TF follows the articulation.
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <cmath>
#include <mutex>

#include "cotton_rover/DriveCommand.h"
#include "cotton_rover/DriveStatus.h"

using cotton_rover::DriveCommand;
using cotton_rover::DriveStatus;

namespace {

std::mutex mutex;
DriveStatus last_status;
int status_count = 0;
nav_msgs::Odometry last_truth;

void onStatus(const DriveStatus::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex);
  last_status = *m;
  ++status_count;
}
void onTruth(const nav_msgs::Odometry::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex);
  last_truth = *m;
}
DriveStatus status() {
  std::lock_guard<std::mutex> lock(mutex);
  return last_status;
}

}  // namespace

TEST(SimWiring, StatusRateCommandWatchdogAndTf) {
  ros::NodeHandle nh;
  ros::Subscriber s1 = nh.subscribe("drive/status", 50, onStatus);
  ros::Subscriber s2 = nh.subscribe("ground_truth/odom", 50, onTruth);
  ros::Publisher cmd_pub = nh.advertise<DriveCommand>("drive/command", 10);
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);

  // Wait for the first status, then measure the rate over 2 s.
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(20.0);
  while (status_count == 0 && ros::WallTime::now() < deadline) ros::WallDuration(0.05).sleep();
  ASSERT_GT(status_count, 0) << "no drive/status";
  const int c0 = status_count;
  ros::WallDuration(2.0).sleep();
  const double rate = (status_count - c0) / 2.0;
  EXPECT_NEAR(rate, 50.0, 8.0);
  EXPECT_TRUE(status().faults & DriveStatus::FAULT_WATCHDOG) << "no command yet: must be safe";

  // Drive forward with articulation for 3 s at 10 Hz.
  const int ticks0 = status().encoder_left_ticks;
  DriveCommand cmd;
  cmd.enable = true;
  cmd.throttle = 1.0;
  cmd.swashplate = 0.8;
  cmd.articulation = 0.3;
  for (int i = 0; i < 30; ++i) {
    cmd.header.stamp = ros::Time::now();
    cmd_pub.publish(cmd);
    ros::WallDuration(0.1).sleep();
  }
  const DriveStatus moving = status();
  EXPECT_FALSE(moving.faults & DriveStatus::FAULT_WATCHDOG);
  EXPECT_GT(moving.encoder_left_ticks - ticks0, 1000);
  EXPECT_GT(moving.articulation, 0.2);

  // Silence: outputs safe within 0.3 s (+ one status period).
  const ros::WallTime silent = ros::WallTime::now();
  double safe_after = -1.0;
  while ((ros::WallTime::now() - silent).toSec() < 2.0) {
    const DriveStatus s = status();
    if ((s.faults & DriveStatus::FAULT_WATCHDOG) && s.swashplate == 0.0f) {
      safe_after = (ros::WallTime::now() - silent).toSec();
      break;
    }
    ros::WallDuration(0.005).sleep();
  }
  ASSERT_GE(safe_after, 0.0) << "watchdog never tripped";
  EXPECT_LT(safe_after, 0.3 + 0.05);

  // TF follows the articulation reported in joint_states.
  const auto t = buffer.lookupTransform("base_link", "rear_link", ros::Time(0), ros::Duration(5.0));
  const double yaw = 2.0 * std::atan2(t.transform.rotation.z, t.transform.rotation.w);
  EXPECT_NEAR(yaw, -status().articulation, 0.05);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_sim_wiring");
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int rc = RUN_ALL_TESTS();
  spinner.stop();
  return rc;
}
