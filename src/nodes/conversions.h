#pragma once
// The one place where ROS messages and core structs meet.
#include <cmath>

#include <geometry_msgs/Quaternion.h>
#include <nav_msgs/Odometry.h>

#include "cotton_rover/DriveCommand.h"
#include "cotton_rover/DriveStatus.h"
#include "cotton_rover/common/wheel_odometry.h"
#include "cotton_rover/demo/drive_demo.h"

namespace cotton_rover {
namespace nodes {

inline geometry_msgs::Quaternion yawToQuaternion(double yaw) {
  geometry_msgs::Quaternion q;
  q.z = std::sin(0.5 * yaw);
  q.w = std::cos(0.5 * yaw);
  return q;
}

inline double quaternionToYaw(const geometry_msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

/// The wheel odometry topic (/wheel_odom): the twist of base_link in odom, no pose.  Planar
/// rover: vy, vz, roll and pitch rates are zero with a small variance.
inline nav_msgs::Odometry toWheelOdometry(const common::WheelTwist& twist, const ros::Time& stamp,
                                          const common::WheelOdometryParams& params) {
  nav_msgs::Odometry odom;
  odom.header.stamp = stamp;
  odom.header.frame_id = "odom";
  odom.child_frame_id = "base_link";
  odom.pose.covariance[0] = -1.0;  // twist only
  odom.twist.twist.linear.x = twist.speed;
  odom.twist.twist.angular.z = twist.yaw_rate;
  for (int i = 0; i < 6; ++i) odom.twist.covariance[i * 7] = 1e-4;
  odom.twist.covariance[0] = params.speed_variance;
  odom.twist.covariance[35] = params.yaw_rate_variance;
  return odom;
}

inline DriveCommand toMsg(const demo::DriveInput& in) {
  DriveCommand msg;
  msg.enable = in.enable;
  msg.throttle = static_cast<float>(in.throttle);
  msg.swashplate = static_cast<float>(in.swashplate);
  msg.articulation = static_cast<float>(in.articulation);
  return msg;
}

inline demo::DemoObservation toObservation(const DriveStatus& status,
                                           const nav_msgs::Odometry& truth, double now) {
  demo::DemoObservation obs;
  obs.time = now;
  obs.status_time = status.header.stamp.toSec();
  obs.truth.x = truth.pose.pose.position.x;
  obs.truth.y = truth.pose.pose.position.y;
  obs.truth.yaw = quaternionToYaw(truth.pose.pose.orientation);
  obs.articulation = status.articulation;
  obs.speed = status.speed;
  obs.encoder_left_ticks = status.encoder_left_ticks;
  obs.encoder_right_ticks = status.encoder_right_ticks;
  obs.motion_allowed = status.motion_allowed;
  obs.throttle = status.throttle;
  obs.swashplate = status.swashplate;
  return obs;
}

}  // namespace nodes
}  // namespace cotton_rover
