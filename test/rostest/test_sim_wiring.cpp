// sim.launch end to end: every sensor topic at its rate and in its frame (counted over sim
// time), a drive command moves the rover, silence trips the watchdog within 0.3 s, TF follows
// the articulation and /wheel_odom follows the encoders.
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <cmath>
#include <map>
#include <mutex>

#include "cotton_rover/DriveCommand.h"
#include "cotton_rover/DriveStatus.h"
#include "cotton_rover/ManipulatorStatus.h"

using cotton_rover::DriveCommand;
using cotton_rover::DriveStatus;

namespace {

/// Counts a topic's messages by header stamp and remembers their frame.
struct TopicStats {
  std::mutex mutex;
  std::vector<ros::Time> stamps;
  std::string frame;
  template <class M>
  void onMessage(const boost::shared_ptr<const M>& m) {
    std::lock_guard<std::mutex> lock(mutex);
    stamps.push_back(m->header.stamp);
    frame = m->header.frame_id;
  }
  double rate(ros::Time from, ros::Time to) {
    std::lock_guard<std::mutex> lock(mutex);
    int n = 0;
    for (const auto& s : stamps) n += (s >= from && s < to);
    return n / (to - from).toSec();
  }
};

std::map<std::string, TopicStats> stats;
std::mutex status_mutex;
DriveStatus last_status;
nav_msgs::Odometry last_wheel_odom;

void waitSim(double seconds) {
  const ros::Time until = ros::Time::now() + ros::Duration(seconds);
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(seconds * 10 + 10);
  while (ros::Time::now() < until && ros::WallTime::now() < deadline)
    ros::WallDuration(0.01).sleep();
}

void onStatus(const DriveStatus::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(status_mutex);
  last_status = *m;
}

void onWheelOdom(const nav_msgs::Odometry::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(status_mutex);
  last_wheel_odom = *m;
}

DriveStatus status() {
  std::lock_guard<std::mutex> lock(status_mutex);
  return last_status;
}

}  // namespace

class SimWiring : public testing::Test {
 protected:
  template <class M>
  ros::Subscriber watch(const std::string& topic) {
    TopicStats* s = &stats[topic];
    return nh_.subscribe<M>(topic, 200,
                            [s](const boost::shared_ptr<const M>& m) { s->onMessage<M>(m); });
  }
  ros::NodeHandle nh_;
};

TEST_F(SimWiring, SensorRatesAndFrames) {
  std::vector<ros::Subscriber> subs{
      watch<sensor_msgs::Imu>("/imu_link1/data"),
      watch<sensor_msgs::Imu>("/imu_link2/data"),
      watch<sensor_msgs::NavSatFix>("/gps/fix"),
      watch<DriveStatus>("drive/status"),
      watch<cotton_rover::ManipulatorStatus>("manipulator/status"),
      watch<sensor_msgs::Image>("camera/left/image_raw"),
      watch<sensor_msgs::Image>("camera/right/image_raw"),
      watch<sensor_msgs::CameraInfo>("camera/left/camera_info"),
      watch<sensor_msgs::CameraInfo>("camera/right/camera_info"),
      watch<nav_msgs::Odometry>("ground_truth/odom"),
  };
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(30.0);
  while (ros::Time::now().isZero() && ros::WallTime::now() < deadline)
    ros::WallDuration(0.05).sleep();
  ASSERT_FALSE(ros::Time::now().isZero()) << "no /clock";
  waitSim(1.0);  // let every subscription connect
  const ros::Time from = ros::Time::now();
  waitSim(4.0);
  const ros::Time to = ros::Time::now() - ros::Duration(0.2);  // messages in flight
  struct Expect {
    const char* topic;
    double rate;
    const char* frame;
  };
  const Expect expected[] = {
      {"/imu_link1/data", 100.0, "imu1_link"},
      {"/imu_link2/data", 100.0, "imu2_link"},
      {"/gps/fix", 5.0, "gps_link"},
      {"drive/status", 20.0, ""},
      {"manipulator/status", 20.0, ""},
      {"camera/left/image_raw", 10.0, "camera_left_optical_frame"},
      {"camera/right/image_raw", 10.0, "camera_right_optical_frame"},
      {"camera/left/camera_info", 10.0, "camera_left_optical_frame"},
      {"camera/right/camera_info", 10.0, "camera_right_optical_frame"},
      {"ground_truth/odom", 50.0, "map"},
  };
  for (const auto& e : expected) {
    EXPECT_NEAR(stats[e.topic].rate(from, to), e.rate, 0.15 * e.rate) << e.topic;
    EXPECT_EQ(stats[e.topic].frame, e.frame) << e.topic;
  }
}

TEST_F(SimWiring, DriveCommandWatchdogTfAndWheelOdometry) {
  ros::Subscriber s1 = nh_.subscribe("drive/status", 50, onStatus);
  ros::Subscriber s2 = nh_.subscribe("wheel_odom", 50, onWheelOdom);
  ros::Publisher cmd_pub = nh_.advertise<DriveCommand>("drive/command", 10);
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  waitSim(1.0);
  ASSERT_TRUE(status().faults & DriveStatus::FAULT_WATCHDOG) << "no command yet: must be safe";

  // Drive forward with articulation for 6 s of sim time at 10 Hz.
  const int ticks0 = status().encoder_left_ticks;
  DriveCommand cmd;
  cmd.enable = true;
  cmd.throttle = 1.0;
  cmd.swashplate = 0.8;
  cmd.articulation = 0.3;
  for (int i = 0; i < 60; ++i) {
    cmd.header.stamp = ros::Time::now();
    cmd_pub.publish(cmd);
    waitSim(0.1);
  }
  const DriveStatus moving = status();
  EXPECT_FALSE(moving.faults & DriveStatus::FAULT_WATCHDOG);
  EXPECT_GT(moving.encoder_left_ticks - ticks0, 1000);
  EXPECT_GT(moving.articulation, 0.2);
  {
    std::lock_guard<std::mutex> lock(status_mutex);
    EXPECT_NEAR(last_wheel_odom.twist.twist.linear.x, moving.speed, 0.1);
    EXPECT_GT(last_wheel_odom.twist.twist.angular.z, 0.0);  // turning left
    EXPECT_EQ(last_wheel_odom.header.frame_id, "odom");
  }

  // TF follows the articulation reported in joint_states.
  const auto t = buffer.lookupTransform("base_link", "rear_link", ros::Time(0), ros::Duration(5.0));
  const double yaw = 2.0 * std::atan2(t.transform.rotation.z, t.transform.rotation.w);
  EXPECT_NEAR(yaw, -moving.articulation, 0.05);

  // Silence: outputs safe within 0.3 s of sim time (+ one 20 Hz status period).
  const ros::Time silent = ros::Time::now();
  double safe_after = -1.0;
  while ((ros::Time::now() - silent).toSec() < 3.0) {
    const DriveStatus s = status();
    if ((s.faults & DriveStatus::FAULT_WATCHDOG) && s.swashplate == 0.0f) {
      safe_after = (s.header.stamp - silent).toSec();
      break;
    }
    ros::WallDuration(0.002).sleep();
  }
  ASSERT_GE(safe_after, 0.0) << "watchdog never tripped";
  EXPECT_LT(safe_after, 0.3 + 0.05);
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
