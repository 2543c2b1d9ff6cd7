#pragma once
// Simulator structs <-> ROS messages (the one conversions header of the simulator nodes).
#include <nav_msgs/Odometry.h>
#include <ros/time.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/NavSatFix.h>

#include <cstring>

#include "cotton_rover/BollTruthArray.h"
#include "cotton_rover/DriveCommand.h"
#include "cotton_rover/DriveStatus.h"
#include "cotton_rover/ManipulatorCommand.h"
#include "cotton_rover/ManipulatorStatus.h"
#include "cotton_rover/sim/world.h"

namespace cotton_rover {
namespace nodes {

/// Simulator time [ns] -> ROS time, shifted by `offset` so that sim time never starts at 0
/// (ros::Time(0) means "no time yet" to ROS).
inline ros::Time toRosTime(int64_t stamp_ns, double offset) {
  ros::Time t;
  t.fromNSec(static_cast<uint64_t>(stamp_ns + static_cast<int64_t>(offset * 1e9)));
  return t;
}

inline sim::DriveCommandInput toSim(const DriveCommand& m) {
  sim::DriveCommandInput in;
  in.enable = m.enable;
  in.throttle = m.throttle;
  in.swashplate = m.swashplate;
  in.articulation = m.articulation;
  in.speed_setpoint = m.speed_setpoint;
  return in;
}

inline sim::ManipulatorCommandInput toSim(const ManipulatorCommand& m) {
  sim::ManipulatorCommandInput in;
  in.action = m.action;
  in.horizontal_steps = m.horizontal_steps;
  in.horizontal_direction = m.horizontal_direction;
  in.vertical_steps = m.vertical_steps;
  in.vertical_direction = m.vertical_direction;
  in.max_speed = m.max_speed;
  in.vacuum = m.vacuum;
  in.brush = m.brush;
  return in;
}

inline DriveStatus toMsg(const sim::DriveControllerStatus& s, double offset) {
  DriveStatus m;
  m.header.stamp = toRosTime(s.stamp_ns, offset);
  m.link.state = LinkStatus::STATE_UP;
  m.faults = s.faults;
  m.motion_allowed = s.motion_allowed;
  m.encoder_left_ticks = s.encoder_left_ticks;
  m.encoder_right_ticks = s.encoder_right_ticks;
  m.speed = static_cast<float>(s.speed);
  m.articulation = static_cast<float>(s.articulation);
  m.articulation_target = static_cast<float>(s.articulation_target);
  m.articulation_relay = s.articulation_relay;
  m.throttle = static_cast<float>(s.throttle);
  m.swashplate = static_cast<float>(s.swashplate);
  return m;
}

inline ManipulatorStatus toMsg(const sim::ManipulatorControllerStatus& s, double offset) {
  ManipulatorStatus m;
  m.header.stamp = toRosTime(s.stamp_ns, offset);
  m.link.state = LinkStatus::STATE_UP;
  m.faults = s.faults;
  m.homed = s.homed;
  m.busy = s.busy;
  m.horizontal_position_steps = s.horizontal_position_steps;
  m.vertical_position_steps = s.vertical_position_steps;
  m.horizontal_position = static_cast<float>(s.horizontal_position);
  m.vertical_position = static_cast<float>(s.vertical_position);
  m.horizontal_home_switch = s.switches.horizontal_home;
  m.horizontal_end_switch = s.switches.horizontal_end;
  m.vertical_home_switch = s.switches.vertical_home;
  m.vertical_end_switch = s.switches.vertical_end;
  m.vacuum = s.vacuum;
  m.brush = s.brush;
  m.hose_count = s.hose_count;
  return m;
}

inline void copyCovariance(const std::array<double, 9>& in, boost::array<double, 9>& out) {
  for (size_t i = 0; i < 9; ++i) out[i] = in[i];
}

inline sensor_msgs::Imu toMsg(const sim::ImuSample& s, double offset) {
  sensor_msgs::Imu m;
  m.header.stamp = toRosTime(s.stamp_ns, offset);
  m.header.frame_id = s.frame_id;
  m.orientation.x = s.orientation.x();
  m.orientation.y = s.orientation.y();
  m.orientation.z = s.orientation.z();
  m.orientation.w = s.orientation.w();
  copyCovariance(s.orientation_covariance, m.orientation_covariance);
  m.angular_velocity.x = s.angular_velocity.x();
  m.angular_velocity.y = s.angular_velocity.y();
  m.angular_velocity.z = s.angular_velocity.z();
  copyCovariance(s.angular_velocity_covariance, m.angular_velocity_covariance);
  m.linear_acceleration.x = s.linear_acceleration.x();
  m.linear_acceleration.y = s.linear_acceleration.y();
  m.linear_acceleration.z = s.linear_acceleration.z();
  copyCovariance(s.linear_acceleration_covariance, m.linear_acceleration_covariance);
  return m;
}

inline sensor_msgs::NavSatFix toMsg(const sim::GpsSample& s, double offset) {
  sensor_msgs::NavSatFix m;
  m.header.stamp = toRosTime(s.stamp_ns, offset);
  m.header.frame_id = s.frame_id;
  m.status.status = s.status;
  m.status.service = s.service;
  m.latitude = s.latitude;
  m.longitude = s.longitude;
  m.altitude = s.altitude;
  copyCovariance(s.position_covariance, m.position_covariance);
  m.position_covariance_type = s.position_covariance_type;
  return m;
}

inline sensor_msgs::Image toMsg(const cv::Mat& bgr, const std::string& frame_id, ros::Time stamp) {
  sensor_msgs::Image m;
  m.header.stamp = stamp;
  m.header.frame_id = frame_id;
  m.height = bgr.rows;
  m.width = bgr.cols;
  m.encoding = "bgr8";
  m.step = static_cast<uint32_t>(bgr.cols * 3);
  m.data.resize(static_cast<size_t>(m.step) * m.height);
  for (int r = 0; r < bgr.rows; ++r)
    std::memcpy(&m.data[static_cast<size_t>(r) * m.step], bgr.ptr(r), m.step);
  return m;
}

inline sensor_msgs::CameraInfo toMsg(const sim::CameraInfo& c, ros::Time stamp) {
  sensor_msgs::CameraInfo m;
  m.header.stamp = stamp;
  m.header.frame_id = c.frame_id;
  m.width = c.width;
  m.height = c.height;
  m.distortion_model = c.distortion_model;
  m.D = c.D;
  for (size_t i = 0; i < 9; ++i) {
    m.K[i] = c.K[i];
    m.R[i] = c.R[i];
  }
  for (size_t i = 0; i < 12; ++i) m.P[i] = c.P[i];
  return m;
}

inline nav_msgs::Odometry toTruthOdometry(const sim::RoverTruth& t, double offset) {
  nav_msgs::Odometry m;
  m.header.stamp = toRosTime(t.stamp_ns, offset);
  m.header.frame_id = "map";
  m.child_frame_id = "base_link";
  const Eigen::Vector3d p = t.base_in_map.translation();
  const Eigen::Quaterniond q(t.base_in_map.rotation());
  m.pose.pose.position.x = p.x();
  m.pose.pose.position.y = p.y();
  m.pose.pose.position.z = p.z();
  m.pose.pose.orientation.x = q.x();
  m.pose.pose.orientation.y = q.y();
  m.pose.pose.orientation.z = q.z();
  m.pose.pose.orientation.w = q.w();
  m.twist.twist.linear.x = t.drive.ground_speed;
  m.twist.twist.linear.y = t.drive.lateral_speed;
  m.twist.twist.angular.z = t.drive.yaw_rate;
  return m;
}

inline sensor_msgs::JointState toJointState(const sim::RoverTruth& t, double wheel_radius,
                                            double offset) {
  sensor_msgs::JointState m;
  m.header.stamp = toRosTime(t.stamp_ns, offset);
  m.name = {"articulation_joint",     "front_left_wheel_joint",      "front_right_wheel_joint",
            "rear_left_wheel_joint",  "rear_right_wheel_joint",      "manipulator_horizontal_joint",
            "manipulator_vertical_joint"};
  const double left = t.drive.wheel_travel_left / wheel_radius;
  const double right = t.drive.wheel_travel_right / wheel_radius;
  m.position = {t.drive.articulation, left, right, left, right, t.horizontal_position,
                t.vertical_position};
  return m;
}

inline BollTruthArray toMsg(const sim::Field& field, ros::Time stamp) {
  BollTruthArray m;
  m.header.stamp = stamp;
  m.header.frame_id = "map";
  m.bolls.reserve(field.bolls().size());
  for (const auto& b : field.bolls()) {
    BollTruth t;
    t.id = b.id;
    t.state = static_cast<uint8_t>(b.state);
    t.position.x = b.position.x();
    t.position.y = b.position.y();
    t.position.z = b.position.z();
    t.diameter = static_cast<float>(b.diameter);
    m.bolls.push_back(t);
  }
  return m;
}

}  // namespace nodes
}  // namespace cotton_rover
