// Local (odom) and global (map) EKFs, navsat transform and parameter feedback.
#include "cotton_rover/localization/dual_filter.h"

#include <cmath>

namespace cotton_rover {
namespace localization {

const char* const kSensorNames[kSensorCount] = {"imu0", "imu1", "odom0", "gps0", "heading0"};

std::vector<std::string> LocalizationParams::validate() const {
  return common::validateParams(*this);
}

SensorParams LocalizationParams::defaultHeadingParams() {
  SensorParams p;
  p.enabled = false;
  p.topic = "/row_heading/yaw";
  p.config[kYaw] = 1.0;
  p.use_in_local = false;
  p.use_in_global = true;
  p.pose_rejection_threshold = 5.0;
  p.timeout = 2.0;
  return p;
}

RejectReason FilterOutcome::overall() const {
  if (local != RejectReason::kAccepted && local != RejectReason::kDisabled) return local;
  if (global != RejectReason::kAccepted && global != RejectReason::kDisabled) return global;
  if (local == RejectReason::kAccepted || global == RejectReason::kAccepted)
    return RejectReason::kAccepted;
  return RejectReason::kDisabled;
}

DualFilter::DualFilter(const LocalizationParams& params)
    : params_(params),
      local_(params.local),
      global_(params.global),
      navsat_(params.navsat),
      parameter_filter_(params.parameter_estimation) {
  mounts_.fill(Eigen::Isometry3d::Identity());
  for (int i = 0; i < kSensorCount; ++i) {
    const SensorParams& sp = sensorParams(static_cast<SensorId>(i));
    monitors_[i] = SensorMonitor(std::string(kSensorNames[i]) + " (" + sp.topic + ")", sp.timeout);
  }
  const double offset_var = params_.imu_yaw_offset.sigma * params_.imu_yaw_offset.sigma;
  yaw_offset_var_[0] = yaw_offset_var_[1] = offset_var;
  if (params_.navsat.use_datum) navsat_.initializeFromDatum();
}

const SensorParams& DualFilter::sensorParams(SensorId sensor) const {
  switch (sensor) {
    case SensorId::kImu0: return params_.imu0;
    case SensorId::kImu1: return params_.imu1;
    case SensorId::kOdom0: return params_.odom0;
    case SensorId::kGps0: return params_.gps0;
    case SensorId::kHeading0: return params_.heading0;
  }
  return params_.imu0;
}

void DualFilter::setMount(SensorId sensor, const Eigen::Isometry3d& base_T_sensor) {
  mounts_[static_cast<int>(sensor)] = base_T_sensor;
  if (sensor == SensorId::kGps0) navsat_.setLeverArm(base_T_sensor.translation());
}

bool DualFilter::sensorForFrame(const std::string& frame, SensorId& sensor) const {
  for (int i = 0; i < kSensorCount; ++i) {
    const SensorParams& sp = sensorParams(static_cast<SensorId>(i));
    if (sp.enabled && sp.frame_id == frame) {
      sensor = static_cast<SensorId>(i);
      return true;
    }
  }
  return false;
}

bool DualFilter::stale(const SensorParams& sp, double stamp, FilterOutcome& out) {
  RejectReason r = RejectReason::kAccepted;
  if (!std::isfinite(stamp)) r = RejectReason::kNotFinite;
  else if (stamp < latest_stamp_ - sp.max_age) r = RejectReason::kStale;
  if (r == RejectReason::kAccepted) return false;
  out.local = sp.use_in_local ? r : RejectReason::kDisabled;
  out.global = sp.use_in_global ? r : RejectReason::kDisabled;
  return true;
}

RejectReason DualFilter::fuse(Ekf& filter, const SensorMeasurements& sm) {
  RejectReason result = sm.reason;
  bool any = false;
  for (const Measurement& m : sm.parts) {
    const RejectReason r = filter.process(m);
    if (r == RejectReason::kAccepted) any = true;
    else if (result == RejectReason::kAccepted) result = r;
  }
  if (!any && result == RejectReason::kAccepted) result = RejectReason::kEmpty;
  return result;
}

FilterOutcome DualFilter::addImu(int index, const ImuSample& imu) {
  FilterOutcome out;
  const SensorId id = index == 0 ? SensorId::kImu0 : SensorId::kImu1;
  const SensorParams& sp = sensorParams(id);
  if (!sp.enabled || index < 0 || index > 1) return out;
  if (stale(sp, imu.stamp, out)) {
    monitors_[static_cast<int>(id)].record(imu.stamp, out.overall());
    return out;
  }
  const Eigen::Isometry3d& mount = mounts_[static_cast<int>(id)];
  if (local_.initialized()) local_.predictTo(imu.stamp);
  if (global_.initialized()) global_.predictTo(imu.stamp);

  // Parameter filter: integrate this gyro's raw rates (base_link) since the last message.
  const UpdateMask config = maskFromNumbers(sp.config);
  const bool gyro_used = config[kVroll] || config[kVpitch] || config[kVyaw];
  if (parameter_filter_.enabled() && gyro_used && imu.angular_velocity_covariance(0, 0) != -1.0) {
    const Ekf& src = parameterSource();
    if (src.initialized() && last_gyro_stamp_[index] > -1e299)
      parameter_filter_.addGyro(index, imu.stamp - last_gyro_stamp_[index],
                                mount.linear() * imu.angular_velocity, src.state()(kRoll),
                                src.state()(kPitch));
    last_gyro_stamp_[index] = imu.stamp;
  }
  const Eigen::Vector3d bias_imu = parameter_filter_.enabled()
                                       ? Eigen::Vector3d(mount.linear().transpose() *
                                                         parameter_filter_.gyroBias(index))
                                       : Eigen::Vector3d::Zero();
  const SensorMeasurements sm = imuMeasurements(imu, sp, mount, params_.gravity, bias_imu);
  if (sp.use_in_local) out.local = fuse(local_, sm);
  for (const Measurement& m : sm.parts)
    if (m.mask[kYaw] && std::isfinite(m.z(kYaw))) {
      last_imu_yaw_[index] = m.z(kYaw);
      last_imu_yaw_stamp_[index] = imu.stamp;
    }
  if (sp.use_in_global) {
    if (yaw_offset_active_ && params_.imu_yaw_offset.enabled) {
      // The global filter takes the compass corrected by the offset learned from heading0.
      SensorMeasurements corrected = sm;
      for (Measurement& m : corrected.parts)
        if (m.mask[kYaw]) m.z(kYaw) = wrapAngle(m.z(kYaw) - yaw_offset_[index]);
      out.global = fuse(global_, corrected);
    } else {
      out.global = fuse(global_, sm);
    }
  }

  // Close the gyro window against the state's attitude (fed by the IMU orientation).
  if (parameter_filter_.enabled() && gyro_used) {
    const Ekf& src = parameterSource();
    if (src.initialized())
      parameter_filter_.updateAttitude(index, imu.stamp, src.state().segment<3>(kRoll),
                                       src.covariance().diagonal().segment<3>(kRoll));
  }
  // Earth-referenced heading for the navsat transform.
  if (index == params_.heading_imu) {
    for (const Measurement& m : sm.parts) {
      if (m.mask[kYaw] && std::isfinite(m.z(kYaw))) {
        heading_yaw_ = m.z(kYaw);
        have_heading_ = true;
      }
    }
  }
  latest_stamp_ = std::max(latest_stamp_, imu.stamp);
  monitors_[static_cast<int>(id)].record(imu.stamp, out.overall());
  return out;
}

FilterOutcome DualFilter::addOdometry(const OdomSample& odom) {
  FilterOutcome out;
  const SensorParams& sp = params_.odom0;
  const int id = static_cast<int>(SensorId::kOdom0);
  if (!sp.enabled) return out;
  if (stale(sp, odom.stamp, out)) {
    monitors_[id].record(odom.stamp, out.overall());
    return out;
  }
  const Eigen::Isometry3d& mount = mounts_[id];
  if (local_.initialized()) local_.predictTo(odom.stamp);
  if (global_.initialized()) global_.predictTo(odom.stamp);

  if (parameter_filter_.enabled()) {
    // Integrate raw odometry along the state heading (closed by GPS fixes in addFix).
    const Ekf& src = parameterSource();
    if (src.initialized() && last_odom_stamp_ > -1e299) {
      const Eigen::Matrix3d R = mount.linear();
      const Eigen::Vector3d w = R * odom.angular_velocity;
      const Eigen::Vector3d v = R * odom.linear_velocity - w.cross(mount.translation());
      parameter_filter_.addOdometry(odom.stamp - last_odom_stamp_, v, w.z(), src.state()(kYaw));
    }
    last_odom_stamp_ = odom.stamp;
  }
  const double scale = parameter_filter_.enabled() ? parameter_filter_.odometryScale() : 1.0;
  const double slip = parameter_filter_.enabled() ? parameter_filter_.slipLateral() : 0.0;
  const SensorMeasurements sm = odomMeasurements(odom, sp, mount, scale, slip);
  if (sp.use_in_local) out.local = fuse(local_, sm);
  if (sp.use_in_global) out.global = fuse(global_, sm);
  latest_stamp_ = std::max(latest_stamp_, odom.stamp);
  monitors_[id].record(odom.stamp, out.overall());
  return out;
}

FilterOutcome DualFilter::addFix(const FixSample& fix) {
  FilterOutcome out;
  const SensorParams& sp = params_.gps0;
  const int id = static_cast<int>(SensorId::kGps0);
  if (!sp.enabled) return out;
  auto finish = [&](RejectReason r) {
    out.global = sp.use_in_global ? r : RejectReason::kDisabled;
    monitors_[id].record(fix.stamp, out.overall());
    return out;
  };
  if (stale(sp, fix.stamp, out)) return finish(out.overall());
  if (fix.status < params_.navsat.min_status) return finish(RejectReason::kNoFix);
  // Dead-reckon through a short degraded stretch rather than follow its correlated errors.
  if (fix.status < 2 && fix.stamp - last_precise_fix_ < params_.navsat.degraded_hold_time)
    return finish(RejectReason::kNoFix);
  if (!std::isfinite(fix.latitude) || !std::isfinite(fix.longitude) ||
      !std::isfinite(fix.altitude) || std::fabs(fix.latitude) > 90.0)
    return finish(RejectReason::kNotFinite);
  if (!global_.initialized()) return finish(RejectReason::kNotReady);
  global_.predictTo(fix.stamp);
  if (!navsat_.initialized()) {
    if (!have_heading_) return finish(RejectReason::kNotReady);
    if (!navsat_.initialize(fix, poseFromState(global_.state()), heading_yaw_))
      return finish(RejectReason::kNotReady);
  }
  Measurement m;
  m.stamp = fix.stamp;
  Eigen::Matrix3d cov;
  const StateVector& x = global_.state();
  const Eigen::Vector3d p =
      navsat_.fixToWorld(fix, rotationFromRpy(x(kRoll), x(kPitch), x(kYaw)), &cov);
  if (fix.covariance_type == 0) cov.setZero();  // unknown: only an override can make it usable
  m.z.segment<3>(kX) = p;
  m.covariance.block<3, 3>(kX, kX) = cov;
  const UpdateMask config = maskFromNumbers(sp.config);
  for (int i = kX; i <= kZ; ++i) m.mask[i] = config[i];
  m.mahalanobis_threshold = sp.pose_rejection_threshold;
  applyCovarianceOverride(sp, m);
  last_gps_position_ = p;
  const RejectReason r = sp.use_in_global ? global_.process(m) : RejectReason::kDisabled;
  if (r == RejectReason::kAccepted) {
    if (!gps_fused_) parameter_filter_.restartWindows();  // source switches to the global filter
    gps_fused_ = true;
    if (fix.status >= 2) last_precise_fix_ = fix.stamp;
    parameter_filter_.updatePosition(fix.stamp, p.head<2>(), cov.topLeftCorner<2, 2>());
  }
  latest_stamp_ = std::max(latest_stamp_, fix.stamp);
  return finish(r);
}

FilterOutcome DualFilter::addHeading(const HeadingSample& h) {
  FilterOutcome out;
  const SensorParams& sp = params_.heading0;
  const int id = static_cast<int>(SensorId::kHeading0);
  if (!sp.enabled) return out;
  auto finish = [&](RejectReason r) {
    out.global = sp.use_in_global ? r : RejectReason::kDisabled;
    monitors_[id].record(h.stamp, out.overall());
    return out;
  };
  if (stale(sp, h.stamp, out)) return finish(out.overall());
  if (!std::isfinite(h.yaw)) return finish(RejectReason::kNotFinite);
  if (!std::isfinite(h.variance) || h.variance <= 0.0) return finish(RejectReason::kBadCovariance);
  if (!global_.initialized()) return finish(RejectReason::kNotReady);
  global_.predictTo(h.stamp);
  double yaw = h.yaw;
  if (h.axial)  // a line: the direction nearest the filter's yaw
    yaw = global_.state()(kYaw) + std::remainder(h.yaw - global_.state()(kYaw), M_PI);
  Measurement m;
  m.stamp = h.stamp;
  m.z(kYaw) = wrapAngle(yaw);
  m.covariance(kYaw, kYaw) = h.variance;
  const UpdateMask config = maskFromNumbers(sp.config);
  m.mask[kYaw] = config[kYaw];
  m.mahalanobis_threshold = sp.pose_rejection_threshold;
  applyCovarianceOverride(sp, m);
  const RejectReason r = sp.use_in_global ? global_.process(m) : RejectReason::kDisabled;

  // IMU compass offsets: offset_i = IMU yaw_i - heading (random constant + walk).
  const ImuYawOffsetParams& op = params_.imu_yaw_offset;
  if (op.enabled && r == RejectReason::kAccepted) {
    for (int i = 0; i < 2; ++i) {
      if (std::fabs(h.stamp - last_imu_yaw_stamp_[i]) > op.max_age) continue;
      if (yaw_offset_stamp_[i] > -1e299)
        yaw_offset_var_[i] += op.random_walk * op.random_walk * std::max(0.0, h.stamp - yaw_offset_stamp_[i]);
      yaw_offset_stamp_[i] = h.stamp;
      const double innovation = wrapAngle(last_imu_yaw_[i] - m.z(kYaw) - yaw_offset_[i]);
      const double s = yaw_offset_var_[i] + m.covariance(kYaw, kYaw) + op.imu_noise * op.imu_noise;
      if (innovation * innovation > op.rejection_threshold * op.rejection_threshold * s) continue;
      const double k = yaw_offset_var_[i] / s;
      yaw_offset_[i] += k * innovation;
      yaw_offset_var_[i] *= 1.0 - k;
      yaw_offset_active_ = true;
    }
  }
  latest_stamp_ = std::max(latest_stamp_, h.stamp);
  return finish(r);
}

void DualFilter::predictTo(double stamp) {
  local_.predictTo(stamp);
  global_.predictTo(stamp);
}

Eigen::Isometry3d DualFilter::odomToBase() const { return poseFromState(local_.state()); }

Eigen::Isometry3d DualFilter::mapToOdom() const {
  if (!local_.initialized() || !global_.initialized()) return Eigen::Isometry3d::Identity();
  return poseFromState(global_.state()) * poseFromState(local_.state()).inverse();
}

bool DualFilter::fusedGeodetic(Eigen::Vector3d& lat_lon_alt) const {
  if (!navsat_.initialized() || !global_.initialized()) return false;
  lat_lon_alt = navsat_.worldToGeodetic(global_.state().segment<3>(kX));
  return std::isfinite(lat_lon_alt.sum());
}

}  // namespace localization
}  // namespace cotton_rover
