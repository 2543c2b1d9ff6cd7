#pragma once
/// @file ros_conversions.h
/// ROS message <-> localisation core conversions, header-only, for the localization node and
/// the offline tools (evaluate_localization, replay_bag); the core .cpp files stay ROS-free.
/// Users need the package's generated messages (ModelParameters).

#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>

#include <Eigen/Geometry>

#include <cmath>
#include <string>

#include "cotton_rover/ModelParameters.h"
#include "cotton_rover/localization/dual_filter.h"
#include "cotton_rover/localization/ekf.h"
#include "cotton_rover/localization/sensors.h"

namespace cotton_rover {
namespace localization {
namespace ros_conversions {

inline Eigen::Matrix3d matrix3(const boost::array<double, 9>& a) {
  Eigen::Matrix3d m;
  for (int i = 0; i < 9; ++i) m(i / 3, i % 3) = a[i];
  return m;
}

inline Eigen::Matrix<double, 6, 6> matrix6(const boost::array<double, 36>& a) {
  Eigen::Matrix<double, 6, 6> m;
  for (int i = 0; i < 36; ++i) m(i / 6, i % 6) = a[i];
  return m;
}

inline ImuSample fromMsg(const sensor_msgs::Imu& msg) {
  ImuSample s;
  s.stamp = msg.header.stamp.toSec();
  s.frame_id = msg.header.frame_id;
  s.orientation = Eigen::Quaterniond(msg.orientation.w, msg.orientation.x, msg.orientation.y,
                                     msg.orientation.z);
  s.orientation_covariance = matrix3(msg.orientation_covariance);
  s.angular_velocity = {msg.angular_velocity.x, msg.angular_velocity.y, msg.angular_velocity.z};
  s.angular_velocity_covariance = matrix3(msg.angular_velocity_covariance);
  s.linear_acceleration = {msg.linear_acceleration.x, msg.linear_acceleration.y,
                           msg.linear_acceleration.z};
  s.linear_acceleration_covariance = matrix3(msg.linear_acceleration_covariance);
  return s;
}

inline OdomSample fromMsg(const nav_msgs::Odometry& msg) {
  OdomSample s;
  s.stamp = msg.header.stamp.toSec();
  s.frame_id = msg.header.frame_id;
  s.child_frame_id = msg.child_frame_id;
  const auto& p = msg.pose.pose;
  s.position = {p.position.x, p.position.y, p.position.z};
  s.orientation = Eigen::Quaterniond(p.orientation.w, p.orientation.x, p.orientation.y,
                                     p.orientation.z);
  s.pose_covariance = matrix6(msg.pose.covariance);
  const auto& t = msg.twist.twist;
  s.linear_velocity = {t.linear.x, t.linear.y, t.linear.z};
  s.angular_velocity = {t.angular.x, t.angular.y, t.angular.z};
  s.twist_covariance = matrix6(msg.twist.covariance);
  return s;
}

inline FixSample fromMsg(const sensor_msgs::NavSatFix& msg) {
  FixSample s;
  s.stamp = msg.header.stamp.toSec();
  s.frame_id = msg.header.frame_id;
  s.status = msg.status.status;
  s.latitude = msg.latitude;
  s.longitude = msg.longitude;
  s.altitude = msg.altitude;
  s.covariance = matrix3(msg.position_covariance);
  s.covariance_type = msg.position_covariance_type;
  return s;
}

/// heading0 (/row_heading/yaw): the yaw of the orientation and its variance (covariance[35]).
/// A crop row's direction is a line's: the filter resolves it mod pi (axial).
inline HeadingSample fromMsg(const geometry_msgs::PoseWithCovarianceStamped& msg) {
  HeadingSample s;
  s.stamp = msg.header.stamp.toSec();
  const auto& q = msg.pose.pose.orientation;
  s.yaw = rpyFromQuaternion(Eigen::Quaterniond(q.w, q.x, q.y, q.z)).z();
  s.variance = msg.pose.covariance[35];
  s.axial = true;
  return s;
}

inline ros::Time toRosTime(double stamp) {
  return std::isfinite(stamp) && stamp > 0.0 ? ros::Time(stamp) : ros::Time(0);
}

/// Odometry message of a filter: pose in `frame`, twist in `child_frame`.  Returns false
/// (message untouched) if the estimate is not finite: never publish it then.
inline bool toOdometryMsg(const Ekf& filter, const std::string& frame,
                          const std::string& child_frame, nav_msgs::Odometry& msg) {
  const StateVector& x = filter.state();
  const StateMatrix& P = filter.covariance();
  if (!std::isfinite(x.sum()) || !std::isfinite(P.sum())) return false;
  msg.header.stamp = toRosTime(filter.time());
  msg.header.frame_id = frame;
  msg.child_frame_id = child_frame;
  msg.pose.pose.position.x = x(kX);
  msg.pose.pose.position.y = x(kY);
  msg.pose.pose.position.z = x(kZ);
  const Eigen::Quaterniond q = quaternionFromRpy(x(kRoll), x(kPitch), x(kYaw));
  msg.pose.pose.orientation.w = q.w();
  msg.pose.pose.orientation.x = q.x();
  msg.pose.pose.orientation.y = q.y();
  msg.pose.pose.orientation.z = q.z();
  msg.twist.twist.linear.x = x(kVx);
  msg.twist.twist.linear.y = x(kVy);
  msg.twist.twist.linear.z = x(kVz);
  msg.twist.twist.angular.x = x(kVroll);
  msg.twist.twist.angular.y = x(kVpitch);
  msg.twist.twist.angular.z = x(kVyaw);
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      msg.pose.covariance[6 * i + j] = P(kX + i, kX + j);
      msg.twist.covariance[6 * i + j] = P(kVx + i, kVx + j);
    }
  }
  return true;
}

/// TransformStamped parent -> child from an isometry; false if not finite.
inline bool toTransformMsg(const Eigen::Isometry3d& T, double stamp, const std::string& parent,
                           const std::string& child, geometry_msgs::TransformStamped& msg) {
  if (!std::isfinite(T.matrix().sum())) return false;
  msg.header.stamp = toRosTime(stamp);
  msg.header.frame_id = parent;
  msg.child_frame_id = child;
  msg.transform.translation.x = T.translation().x();
  msg.transform.translation.y = T.translation().y();
  msg.transform.translation.z = T.translation().z();
  const Eigen::Quaterniond q(T.linear());
  msg.transform.rotation.w = q.w();
  msg.transform.rotation.x = q.x();
  msg.transform.rotation.y = q.y();
  msg.transform.rotation.z = q.z();
  return true;
}

/// Isometry from a geometry_msgs transform (e.g. a TF lookup base_link -> sensor frame).
inline Eigen::Isometry3d fromTransformMsg(const geometry_msgs::Transform& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(t.translation.x, t.translation.y, t.translation.z);
  return T;
}

/// NavSatFix of the fused position (lat, lon, alt) with the filter's position covariance
/// rotated into ENU by `enu_R_world`.
inline bool toNavSatFixMsg(const Eigen::Vector3d& lat_lon_alt, const Ekf& filter,
                           const Eigen::Matrix3d& enu_R_world, const std::string& frame,
                           sensor_msgs::NavSatFix& msg) {
  if (!std::isfinite(lat_lon_alt.sum())) return false;
  msg.header.stamp = toRosTime(filter.time());
  msg.header.frame_id = frame;
  msg.status.status = sensor_msgs::NavSatStatus::STATUS_FIX;
  msg.status.service = sensor_msgs::NavSatStatus::SERVICE_GPS;
  msg.latitude = lat_lon_alt.x();
  msg.longitude = lat_lon_alt.y();
  msg.altitude = lat_lon_alt.z();
  const Eigen::Matrix3d cov =
      enu_R_world * filter.covariance().block<3, 3>(kX, kX) * enu_R_world.transpose();
  for (int i = 0; i < 9; ++i) msg.position_covariance[i] = cov(i / 3, i % 3);
  msg.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_KNOWN;
  return true;
}

/// /odometry/gps of a fix the global filter has just fused: the base_link position of the fix
/// in `map_frame` (lever arm removed, filter.lastGpsPosition()) with the fix covariance rotated
/// into the map frame; orientation not measured.  False when not finite: do not publish then.
inline bool toGpsOdometryMsg(const DualFilter& filter, const FixSample& fix,
                             const std::string& map_frame, const std::string& child_frame,
                             nav_msgs::Odometry& msg) {
  const Eigen::Vector3d& p = filter.lastGpsPosition();
  const Eigen::Matrix3d R = filter.navsat().worldFromEnu().linear();
  const Eigen::Matrix3d cov = R * fix.covariance * R.transpose();
  if (!std::isfinite(p.sum()) || !std::isfinite(cov.sum())) return false;
  msg.header.stamp = toRosTime(fix.stamp);
  msg.header.frame_id = map_frame;
  msg.child_frame_id = child_frame;
  msg.pose.pose.position.x = p.x();
  msg.pose.pose.position.y = p.y();
  msg.pose.pose.position.z = p.z();
  msg.pose.pose.orientation.w = 1.0;
  for (int i = 0; i < 36; ++i) msg.pose.covariance[i] = 0.0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) msg.pose.covariance[6 * i + j] = cov(i, j);
  for (int i = 3; i < 6; ++i) msg.pose.covariance[7 * i] = 1e6;  // orientation: not measured
  return true;
}

/// localization/model_parameters of the parameter filter, stamped `stamp`; false when the
/// estimate or its variances are not finite.
inline bool toModelParametersMsg(const ParameterFilter& pf, double stamp,
                                 const std::string& frame, cotton_rover::ModelParameters& m) {
  const ParamVector& w = pf.estimate();
  const ParamMatrix& P = pf.covariance();
  if (!std::isfinite(w.sum()) || !std::isfinite(P.diagonal().sum())) return false;
  m.header.stamp = toRosTime(stamp);
  m.header.frame_id = frame;
  m.enabled = pf.enabled();
  m.odometry_scale = w(kOdomScale);
  m.odometry_scale_variance = P(kOdomScale, kOdomScale);
  m.slip_lateral = w(kSlipLateral);
  m.slip_lateral_variance = P(kSlipLateral, kSlipLateral);
  m.gyro_bias_imu1.x = w(kBias0X);
  m.gyro_bias_imu1.y = w(kBias0Y);
  m.gyro_bias_imu1.z = w(kBias0Z);
  m.gyro_bias_imu2.x = w(kBias1X);
  m.gyro_bias_imu2.y = w(kBias1Y);
  m.gyro_bias_imu2.z = w(kBias1Z);
  for (int i = 0; i < 3; ++i) {
    m.gyro_bias_variance_imu1[i] = P(kBias0X + i, kBias0X + i);
    m.gyro_bias_variance_imu2[i] = P(kBias1X + i, kBias1X + i);
  }
  m.updates = static_cast<uint32_t>(pf.updates());
  return true;
}

}  // namespace ros_conversions
}  // namespace localization
}  // namespace cotton_rover
