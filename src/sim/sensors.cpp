// IMU and GPS models (see sensors.h).
#include "cotton_rover/sim/sensors.h"

#include <cmath>

#include <GeographicLib/LocalCartesian.hpp>

namespace cotton_rover {
namespace sim {

namespace {
constexpr double kGravity = 9.80665;
Eigen::Vector3d vec3(const std::vector<double>& v) {
  return v.size() == 3 ? Eigen::Vector3d(v[0], v[1], v[2]) : Eigen::Vector3d::Zero();
}
void diag(std::array<double, 9>& c, double a, double b, double d) {
  c.fill(0.0);
  c[0] = a;
  c[4] = b;
  c[8] = d;
}
}  // namespace

Eigen::Matrix3d rotationFromRpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

GeodeticFrame::GeodeticFrame(double latitude, double longitude, double altitude)
    : proj_(std::make_shared<GeographicLib::LocalCartesian>(latitude, longitude, altitude)) {}

void GeodeticFrame::toGeodetic(const Eigen::Vector3d& enu, double& lat, double& lon, double& alt) const {
  proj_->Reverse(enu.x(), enu.y(), enu.z(), lat, lon, alt);
}

Eigen::Vector3d GeodeticFrame::toLocal(double lat, double lon, double alt) const {
  double x, y, z;
  proj_->Forward(lat, lon, alt, x, y, z);
  return {x, y, z};
}

// ---------------------------------------------------------------- IMU
ImuModel::ImuModel(const ImuParams& params, bool noise, uint64_t seed, uint64_t stream)
    : params_(params), noise_(noise), rng_(seed, stream) {
  if (noise_) {
    for (int i = 0; i < 3; ++i) gyro_bias_[i] = params_.gyro_bias * rng_.normal();
    for (int i = 0; i < 3; ++i) accel_bias_[i] = params_.accel_bias * rng_.normal();
  }
}

ImuSample ImuModel::sample(int64_t stamp_ns, const BodyMotion& m) {
  const ImuParams& p = params_;
  ImuSample s;
  s.stamp_ns = stamp_ns;
  s.frame_id = p.frame_id;
  const Eigen::Vector3d r = vec3(p.position);
  // Lever arm: acceleration of the mount point.
  const Eigen::Vector3d w = m.angular_velocity;
  const Eigen::Vector3d a_body_extra = m.angular_acceleration.cross(r) + w.cross(w.cross(r));
  const Eigen::Vector3d a_point_map = m.acceleration + m.rotation * a_body_extra;
  const Eigen::Vector3d specific_map = a_point_map + Eigen::Vector3d(0.0, 0.0, kGravity);
  s.linear_acceleration = m.rotation.transpose() * specific_map;
  s.angular_velocity = w;

  // Orientation (the IMU frame is parallel to base_link) with its errors.
  double yaw = std::atan2(m.rotation(1, 0), m.rotation(0, 0));
  double pitch = std::asin(std::max(-1.0, std::min(1.0, -m.rotation(2, 0))));
  double roll = std::atan2(m.rotation(2, 1), m.rotation(2, 2));
  if (noise_) {
    if (last_ns_ >= 0) {
      const double dt = (stamp_ns - last_ns_) * 1e-9;
      for (int i = 0; i < 3; ++i) gyro_bias_[i] += p.gyro_bias_walk * std::sqrt(std::max(0.0, dt)) * rng_.normal();
    }
    for (int i = 0; i < 3; ++i) s.angular_velocity[i] += gyro_bias_[i] + p.gyro_noise * rng_.normal();
    for (int i = 0; i < 3; ++i) s.linear_acceleration[i] += accel_bias_[i] + p.accel_noise * rng_.normal();
    roll += p.tilt_noise * rng_.normal();
    pitch += p.tilt_noise * rng_.normal();
    yaw += p.heading_bias + p.heading_noise * rng_.normal();
  }
  last_ns_ = stamp_ns;
  s.orientation = Eigen::Quaterniond(rotationFromRpy(roll, pitch, yaw));
  const double tilt_var = std::max(1e-6, p.tilt_noise * p.tilt_noise);
  const double yaw_var = std::max(1e-6, p.heading_noise * p.heading_noise + p.heading_bias * p.heading_bias);
  diag(s.orientation_covariance, tilt_var, tilt_var, yaw_var);
  const double g_var = std::max(1e-8, p.gyro_noise * p.gyro_noise + p.gyro_bias * p.gyro_bias);
  diag(s.angular_velocity_covariance, g_var, g_var, g_var);
  const double a_var = std::max(1e-6, p.accel_noise * p.accel_noise + p.accel_bias * p.accel_bias);
  diag(s.linear_acceleration_covariance, a_var, a_var, a_var);
  return s;
}

// ---------------------------------------------------------------- GPS
FixMode fixModeFromString(const std::string& s) {
  if (s == "rtk_fixed") return FixMode::kRtkFixed;
  if (s == "rtk_float") return FixMode::kRtkFloat;
  if (s == "single") return FixMode::kSingle;
  return FixMode::kNone;
}

const char* fixModeName(FixMode m) {
  switch (m) {
    case FixMode::kRtkFixed: return "rtk_fixed";
    case FixMode::kRtkFloat: return "rtk_float";
    case FixMode::kSingle: return "single";
    default: return "none";
  }
}

GpsModel::GpsModel(const GpsParams& params, const GeodeticFrame& frame, bool noise, uint64_t seed)
    : params_(params), frame_(frame), noise_(noise), rng_(seed, kStreamGps), multipath_rng_(seed, kStreamMultipath) {
  if (noise_) for (int i = 0; i < 3; ++i) unit_error_[i] = rng_.normal();
  if (noise_) for (int i = 0; i < 2; ++i) multipath_unit_[i] = multipath_rng_.normal();
}

double GpsModel::horizontalStd(FixMode mode) const {
  switch (mode) {
    case FixMode::kRtkFixed: return params_.rtk_fixed_std;
    case FixMode::kRtkFloat: return params_.rtk_float_std;
    default: return params_.single_std;
  }
}

bool GpsModel::sample(int64_t stamp_ns, const Eigen::Vector3d& antenna_enu, FixMode mode,
                      double dropout_probability, GpsSample& out, double multipath_std,
                      double multipath_tau) {
  // The error processes run whether or not a fix is delivered, so dropouts do not reset them.
  const double dt = last_ns_ >= 0 ? (stamp_ns - last_ns_) * 1e-9 : 0.0;
  if (noise_ && multipath_std > 0.0) {
    // Drawn only when some zone has multipath, so scenarios without it keep their noise.
    const double a = multipath_tau > 0.0 ? std::exp(-dt / multipath_tau) : 0.0;
    const double b = std::sqrt(std::max(0.0, 1.0 - a * a));
    for (int i = 0; i < 2; ++i) multipath_unit_[i] = a * multipath_unit_[i] + b * multipath_rng_.normal();
  }
  if (noise_) {
    const double tau = params_.error_time_constant;
    const double a = tau > 0.0 ? std::exp(-dt / tau) : 0.0;
    const double b = std::sqrt(std::max(0.0, 1.0 - a * a));
    for (int i = 0; i < 3; ++i) unit_error_[i] = a * unit_error_[i] + b * rng_.normal();
  }
  last_ns_ = stamp_ns;
  const bool dropped = dropout_probability > 0.0 && rng_.bernoulli(dropout_probability);
  if (mode == FixMode::kNone || dropped) return false;
  const double sh = horizontalStd(mode);
  const double sv = sh * params_.vertical_factor;
  Eigen::Vector3d err = Eigen::Vector3d::Zero();
  if (noise_) err = Eigen::Vector3d(sh * unit_error_.x(), sh * unit_error_.y(), sv * unit_error_.z());
  if (noise_ && multipath_std > 0.0) {
    err.x() += multipath_std * multipath_unit_.x();
    err.y() += multipath_std * multipath_unit_.y();
  }
  out = GpsSample();
  out.stamp_ns = stamp_ns;
  out.frame_id = params_.frame_id;
  out.fix_mode = mode;
  // NavSatStatus as gps_node reports a receiver through gpsd: RTK fixed = GBAS_FIX (2), RTK
  // float (like DGPS) = SBAS_FIX (1), single = FIX (0).
  out.status = mode == FixMode::kRtkFixed ? 2 : (mode == FixMode::kRtkFloat ? 1 : 0);
  out.truth_enu = antenna_enu;
  out.enu = antenna_enu + err;
  frame_.toGeodetic(out.enu, out.latitude, out.longitude, out.altitude);
  // The receiver does not know its multipath error: the reported covariance leaves it out.
  const double ch = params_.covariance_scale * std::max(1e-6, sh * sh);
  diag(out.position_covariance, ch, ch, params_.covariance_scale * std::max(1e-6, sv * sv));
  return true;
}

}  // namespace sim
}  // namespace cotton_rover
