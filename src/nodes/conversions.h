#pragma once
// The one place where ROS messages and core structs meet.
#include <cmath>

#include <geometry_msgs/Quaternion.h>
#include <nav_msgs/Odometry.h>

#include "cotton_rover/DriveCommand.h"
#include "cotton_rover/DriveStatus.h"
#include "cotton_rover/common/articulated_kinematics.h"
#include "cotton_rover/fake/drive_demo.h"
#include "cotton_rover/fake/fake_drive.h"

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

inline fake::DriveInput toCore(const DriveCommand& msg) {
  fake::DriveInput in;
  in.enable = msg.enable;
  in.throttle = msg.throttle;
  in.swashplate = msg.swashplate;
  in.articulation = msg.articulation;
  return in;
}

inline DriveCommand toMsg(const fake::DriveInput& in) {
  DriveCommand msg;
  msg.enable = in.enable;
  msg.throttle = static_cast<float>(in.throttle);
  msg.swashplate = static_cast<float>(in.swashplate);
  msg.articulation = static_cast<float>(in.articulation);
  return msg;
}

inline DriveStatus toMsg(const fake::DriveState& s) {
  DriveStatus msg;
  msg.link.state = LinkStatus::STATE_UP;
  msg.link.round_trip_latency = 0.0f;
  msg.faults = s.watchdog_tripped ? DriveStatus::FAULT_WATCHDOG : DriveStatus::FAULT_NONE;
  msg.motion_allowed = !s.watchdog_tripped;
  msg.encoder_left_ticks = static_cast<int32_t>(s.encoder_ticks);
  msg.encoder_right_ticks = static_cast<int32_t>(s.encoder_ticks);
  msg.speed = static_cast<float>(s.speed);
  msg.articulation = static_cast<float>(s.articulation);
  msg.articulation_target = static_cast<float>(s.articulation_target);
  msg.articulation_relay = static_cast<int8_t>(s.relay);
  msg.throttle = static_cast<float>(s.throttle);
  msg.swashplate = static_cast<float>(s.swashplate);
  return msg;
}

inline nav_msgs::Odometry toOdometry(const common::Pose2D& pose, double speed, double yaw_rate) {
  nav_msgs::Odometry odom;
  odom.pose.pose.position.x = pose.x;
  odom.pose.pose.position.y = pose.y;
  odom.pose.pose.orientation = yawToQuaternion(pose.yaw);
  odom.twist.twist.linear.x = speed;
  odom.twist.twist.angular.z = yaw_rate;
  return odom;
}

inline fake::DemoObservation toObservation(const DriveStatus& status,
                                           const nav_msgs::Odometry& truth, double now) {
  fake::DemoObservation obs;
  obs.time = now;
  obs.truth.x = truth.pose.pose.position.x;
  obs.truth.y = truth.pose.pose.position.y;
  obs.truth.yaw = quaternionToYaw(truth.pose.pose.orientation);
  obs.articulation = status.articulation;
  obs.speed = status.speed;
  obs.encoder_ticks = status.encoder_left_ticks;
  obs.watchdog_tripped = (status.faults & DriveStatus::FAULT_WATCHDOG) != 0;
  obs.swashplate = status.swashplate;
  return obs;
}

}  // namespace nodes
}  // namespace cotton_rover
