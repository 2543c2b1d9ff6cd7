// Sensor samples -> state-space measurements; per-sensor monitoring.
#include "cotton_rover/localization/sensors.h"

#include <cmath>
#include <sstream>

namespace cotton_rover {
namespace localization {

namespace {

bool finite3(const Eigen::Matrix3d& m) { return std::isfinite(m.sum()); }

/// Put a 3x3 block into the measurement at `offset` and mark the configured variables.
void setBlock(Measurement& m, int offset, const Eigen::Vector3d& value,
              const Eigen::Matrix3d& cov, const UpdateMask& config) {
  m.z.segment<3>(offset) = value;
  m.covariance.block<3, 3>(offset, offset) = cov;
  for (int i = 0; i < 3; ++i) m.mask[offset + i] = config[offset + i];
}

bool anyOf(const UpdateMask& mask, int offset) {
  return mask[offset] || mask[offset + 1] || mask[offset + 2];
}

}  // namespace

void applyCovarianceOverride(const SensorParams& params, Measurement& m) {
  if (params.covariance_override.size() != static_cast<size_t>(kStateSize)) return;
  for (int i = 0; i < kStateSize; ++i) {
    const double v = params.covariance_override[i];
    if (!m.mask[i] || !(v > 0.0)) continue;
    m.covariance.row(i).setZero();
    m.covariance.col(i).setZero();
    m.covariance(i, i) = v;
  }
}

SensorMeasurements imuMeasurements(const ImuSample& imu, const SensorParams& params,
                                   const Eigen::Isometry3d& base_T_imu, double gravity,
                                   const Eigen::Vector3d& gyro_bias) {
  SensorMeasurements out;
  const UpdateMask config = maskFromNumbers(params.config);
  const Eigen::Matrix3d R = base_T_imu.linear();  // imu -> base rotation
  const bool has_orientation = imu.orientation_covariance(0, 0) != -1.0;
  const double qnorm = imu.orientation.coeffs().norm();
  const bool orientation_ok = has_orientation && std::isfinite(qnorm) && qnorm > 1e-6;
  const Eigen::Quaterniond q_imu =
      orientation_ok ? imu.orientation.normalized() : Eigen::Quaterniond::Identity();

  // Orientation: world_R_base = world_R_imu * imu_R_base.
  if (anyOf(config, kRoll)) {
    if (!has_orientation) {
      out.reason = RejectReason::kNotProvided;
    } else if (!orientation_ok) {
      out.reason = RejectReason::kNotFinite;
    } else {
      Measurement m;
      m.stamp = imu.stamp;
      const Eigen::Matrix3d world_R_base = q_imu.toRotationMatrix() * R.transpose();
      const Eigen::Vector3d rpy = rpyFromQuaternion(Eigen::Quaterniond(world_R_base));
      setBlock(m, kRoll, rpy, R * imu.orientation_covariance * R.transpose(), config);
      m.mahalanobis_threshold = params.pose_rejection_threshold;
      applyCovarianceOverride(params, m);
      out.parts.push_back(m);
    }
  }
  // Angular velocity, bias-corrected, in base_link.
  if (anyOf(config, kVroll)) {
    if (imu.angular_velocity_covariance(0, 0) == -1.0) {
      out.reason = RejectReason::kNotProvided;
    } else {
      Measurement m;
      m.stamp = imu.stamp;
      setBlock(m, kVroll, R * (imu.angular_velocity - gyro_bias),
               R * imu.angular_velocity_covariance * R.transpose(), config);
      m.mahalanobis_threshold = params.twist_rejection_threshold;
      applyCovarianceOverride(params, m);
      out.parts.push_back(m);
    }
  }
  // Linear acceleration with gravity removed in the IMU frame, then rotated to base_link.
  if (anyOf(config, kAx)) {
    if (imu.linear_acceleration_covariance(0, 0) == -1.0) {
      out.reason = RejectReason::kNotProvided;
    } else if (params.remove_gravitational_acceleration && !orientation_ok) {
      out.reason = has_orientation ? RejectReason::kNotFinite : RejectReason::kNotReady;
    } else {
      Eigen::Vector3d acc = imu.linear_acceleration;
      if (params.remove_gravitational_acceleration)
        acc -= q_imu.toRotationMatrix().transpose() * Eigen::Vector3d(0.0, 0.0, gravity);
      Measurement m;
      m.stamp = imu.stamp;
      setBlock(m, kAx, R * acc, R * imu.linear_acceleration_covariance * R.transpose(), config);
      m.mahalanobis_threshold = params.acceleration_rejection_threshold;
      applyCovarianceOverride(params, m);
      out.parts.push_back(m);
    }
  }
  if (!finite3(imu.orientation_covariance) || !finite3(imu.angular_velocity_covariance) ||
      !finite3(imu.linear_acceleration_covariance)) {
    // Non-finite covariances are caught per part by Ekf::check; note it here too.
    if (out.reason == RejectReason::kAccepted) out.reason = RejectReason::kBadCovariance;
  }
  return out;
}

SensorMeasurements odomMeasurements(const OdomSample& odom, const SensorParams& params,
                                    const Eigen::Isometry3d& base_T_child, double scale,
                                    double slip_lateral) {
  SensorMeasurements out;
  const UpdateMask config = maskFromNumbers(params.config);
  const Eigen::Matrix3d R = base_T_child.linear();
  if (anyOf(config, kX) || anyOf(config, kRoll)) {
    Measurement m;
    m.stamp = odom.stamp;
    Eigen::Isometry3d world_T_child = Eigen::Isometry3d::Identity();
    world_T_child.linear() = odom.orientation.normalized().toRotationMatrix();
    world_T_child.translation() = odom.position;
    const Eigen::Isometry3d world_T_base = world_T_child * base_T_child.inverse();
    m.z.segment<3>(kX) = world_T_base.translation();
    m.z.segment<3>(kRoll) = rpyFromQuaternion(Eigen::Quaterniond(world_T_base.linear()));
    m.covariance.block<6, 6>(kX, kX) = odom.pose_covariance;
    for (int i = kX; i <= kYaw; ++i) m.mask[i] = config[i];
    m.mahalanobis_threshold = params.pose_rejection_threshold;
    applyCovarianceOverride(params, m);
    out.parts.push_back(m);
  }
  if (anyOf(config, kVx) || anyOf(config, kVroll)) {
    const Eigen::Vector3d w = R * odom.angular_velocity;
    Eigen::Vector3d v = R * odom.linear_velocity - w.cross(base_T_child.translation());
    v *= scale;
    v.y() += slip_lateral * v.x() * w.z();
    Measurement m;
    m.stamp = odom.stamp;
    m.z.segment<3>(kVx) = v;
    m.z.segment<3>(kVroll) = w;
    Eigen::Matrix<double, 6, 6> Rot = Eigen::Matrix<double, 6, 6>::Zero();
    Rot.block<3, 3>(0, 0) = R * scale;
    Rot.block<3, 3>(3, 3) = R;
    m.covariance.block<6, 6>(kVx, kVx) = Rot * odom.twist_covariance * Rot.transpose();
    for (int i = kVx; i <= kVyaw; ++i) m.mask[i] = config[i];
    m.mahalanobis_threshold = params.twist_rejection_threshold;
    applyCovarianceOverride(params, m);
    out.parts.push_back(m);
  }
  return out;
}

void SensorMonitor::record(double stamp, RejectReason reason) {
  const RejectReason previous = last_reason_;
  counts_[static_cast<size_t>(reason)]++;
  if (reason == RejectReason::kAccepted) {
    ++accepted_;
    if (stamp > last_accepted_) last_accepted_ = stamp;
    warn_ = false;
  } else {
    ++rejected_;
    warn_ = reason != previous;
  }
  last_reason_ = reason;
}

bool SensorMonitor::timedOut(double now) const { return now - last_accepted_ > timeout_; }

long SensorMonitor::count(RejectReason reason) const {
  return counts_[static_cast<size_t>(reason)];
}

SensorMonitor::Level SensorMonitor::level(double now) const {
  if (accepted_ == 0 || timedOut(now)) return Level::kError;
  if (last_reason_ != RejectReason::kAccepted) return Level::kWarn;
  return Level::kOk;
}

std::string SensorMonitor::summary(double now) const {
  std::ostringstream s;
  s << name_ << ": " << accepted_ << " accepted, " << rejected_ << " rejected";
  if (last_reason_ != RejectReason::kAccepted) s << ", last rejection " << reasonName(last_reason_);
  if (accepted_ == 0)
    s << ", no data yet";
  else if (timedOut(now))
    s << ", timed out (" << now - last_accepted_ << " s without data)";
  return s.str();
}

}  // namespace localization
}  // namespace cotton_rover
