// wheel_odometry: drive/status (encoder ticks + articulation) -> /wheel_odom (twist of the front
// axle, the paper's wheel odometry topic).  Core: cotton_rover::common::WheelOdometry.
#include <diagnostic_updater/diagnostic_updater.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>

#include <cmath>

#include "cotton_rover/DriveStatus.h"
#include "cotton_rover/common/wheel_odometry.h"
#include "conversions.h"
#include "ros_params.h"

using cotton_rover::DriveStatus;
using cotton_rover::common::WheelOdometry;

int main(int argc, char** argv) {
  ros::init(argc, argv, "wheel_odometry");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  cotton_rover::common::WheelOdometryParams params;
  if (!cotton_rover::nodes::loadParamsOrComplain(pnh, params)) return 1;
  // REP-105: a twist of base_link, reported in the odom frame.

  WheelOdometry odometry(params);
  ros::Publisher pub = nh.advertise<nav_msgs::Odometry>("wheel_odom", 20);
  diagnostic_updater::Updater diagnostics;
  diagnostics.setHardwareID("front wheel encoders");
  unsigned long published = 0, rejected = 0;
  std::string last_problem;
  diagnostics.add("wheel odometry", [&](diagnostic_updater::DiagnosticStatusWrapper& s) {
    if (last_problem.empty())
      s.summary(diagnostic_msgs::DiagnosticStatus::OK, "ok");
    else
      s.summary(diagnostic_msgs::DiagnosticStatus::WARN, last_problem);
    s.add("published", published);
    s.add("rejected", rejected);
  });

  ros::Subscriber sub = nh.subscribe<DriveStatus>(
      "drive/status", 50, [&](const DriveStatus::ConstPtr& m) {
        cotton_rover::common::WheelTwist twist;
        const auto r = odometry.update(m->header.stamp.toSec(), m->encoder_left_ticks,
                                       m->encoder_right_ticks, m->articulation, twist);
        switch (r) {
          case WheelOdometry::Result::kOk:
            break;
          case WheelOdometry::Result::kFirst:
            return;
          case WheelOdometry::Result::kRestarted:
            last_problem = "gap in drive/status: odometry restarted";
            ROS_WARN_THROTTLE(5.0, "wheel_odometry: %s", last_problem.c_str());
            return;
          case WheelOdometry::Result::kOutOfOrder:
            ++rejected;
            last_problem = "drive/status stamp not after the previous one: rejected";
            ROS_WARN_THROTTLE(5.0, "wheel_odometry: %s", last_problem.c_str());
            return;
          case WheelOdometry::Result::kNotFinite:
            ++rejected;
            last_problem = "non-finite drive/status: rejected";
            ROS_WARN_THROTTLE(5.0, "wheel_odometry: %s", last_problem.c_str());
            return;
        }
        const nav_msgs::Odometry odom = cotton_rover::nodes::toWheelOdometry(twist, m->header.stamp, params);
        ++published;
        last_problem.clear();
        pub.publish(odom);
      });
  ros::Timer diag_timer =
      nh.createTimer(ros::Duration(1.0), [&](const ros::TimerEvent&) { diagnostics.update(); });
  ros::spin();
  return 0;
}
