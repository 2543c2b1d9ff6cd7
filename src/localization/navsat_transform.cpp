// GNSS <-> world frame through a GeographicLib local tangent plane, with lever-arm removal.
#include "cotton_rover/localization/navsat_transform.h"

#include <GeographicLib/LocalCartesian.hpp>

#include <cmath>

namespace cotton_rover {
namespace localization {

NavSatTransform::NavSatTransform(const NavSatParams& params)
    : params_(params), enu_(new GeographicLib::LocalCartesian()) {
  lever_arm_ = params_.lever_arm.size() == 3
                   ? Eigen::Vector3d(params_.lever_arm[0], params_.lever_arm[1],
                                     params_.lever_arm[2])
                   : Eigen::Vector3d::Zero();
}

NavSatTransform::~NavSatTransform() = default;

NavSatTransform::NavSatTransform(const NavSatTransform& other)
    : params_(other.params_),
      enu_(new GeographicLib::LocalCartesian(*other.enu_)),
      world_T_enu_(other.world_T_enu_),
      lever_arm_(other.lever_arm_),
      initialized_(other.initialized_) {}

NavSatTransform& NavSatTransform::operator=(const NavSatTransform& other) {
  if (this != &other) {
    params_ = other.params_;
    enu_.reset(new GeographicLib::LocalCartesian(*other.enu_));
    world_T_enu_ = other.world_T_enu_;
    lever_arm_ = other.lever_arm_;
    initialized_ = other.initialized_;
  }
  return *this;
}

bool NavSatTransform::initializeFromDatum() {
  if (params_.datum.size() != 4) return false;
  const double lat = params_.datum[0], lon = params_.datum[1];
  if (!std::isfinite(lat) || !std::isfinite(lon) || std::fabs(lat) > 90.0) return false;
  enu_->Reset(lat, lon, params_.datum[2]);
  world_T_enu_ = Eigen::Isometry3d::Identity();
  world_T_enu_.linear() = Eigen::AngleAxisd(-params_.datum[3], Eigen::Vector3d::UnitZ())
                              .toRotationMatrix();
  initialized_ = true;
  return true;
}

bool NavSatTransform::initialize(const FixSample& fix, const Eigen::Isometry3d& world_T_base,
                                 double imu_yaw) {
  if (params_.use_datum) return initializeFromDatum();
  if (fix.status < params_.min_status || !std::isfinite(fix.latitude) ||
      !std::isfinite(fix.longitude) || !std::isfinite(fix.altitude) ||
      std::fabs(fix.latitude) > 90.0 || !std::isfinite(imu_yaw) ||
      !std::isfinite(world_T_base.matrix().sum()))
    return false;
  enu_->Reset(fix.latitude, fix.longitude, fix.altitude);
  // base_link orientation in ENU: the filter's roll and pitch with the earth-referenced yaw.
  const Eigen::Vector3d rpy = rpyFromQuaternion(Eigen::Quaterniond(world_T_base.linear()));
  const double earth_yaw = imu_yaw + params_.magnetic_declination + params_.yaw_offset;
  const Eigen::Matrix3d enu_R_base = rotationFromRpy(rpy(0), rpy(1), earth_yaw);
  // The antenna is at the ENU origin; base_link sits one lever arm away.
  const Eigen::Vector3d enu_base = -enu_R_base * lever_arm_;
  const Eigen::Matrix3d world_R_enu =
      Eigen::AngleAxisd(wrapAngle(rpy(2) - earth_yaw), Eigen::Vector3d::UnitZ())
          .toRotationMatrix();
  world_T_enu_ = Eigen::Isometry3d::Identity();
  world_T_enu_.linear() = world_R_enu;
  world_T_enu_.translation() = world_T_base.translation() - world_R_enu * enu_base;
  initialized_ = true;
  return true;
}

Eigen::Vector3d NavSatTransform::fixToWorld(const FixSample& fix,
                                            const Eigen::Matrix3d& world_R_base,
                                            Eigen::Matrix3d* cov) const {
  double e = 0, n = 0, u = 0;
  enu_->Forward(fix.latitude, fix.longitude, fix.altitude, e, n, u);
  const Eigen::Vector3d antenna = world_T_enu_ * Eigen::Vector3d(e, n, u);
  Eigen::Vector3d base = antenna - world_R_base * lever_arm_;
  if (params_.zero_altitude) base.z() = 0.0;
  if (cov) {
    const Eigen::Matrix3d R = world_T_enu_.linear();
    *cov = R * fix.covariance * R.transpose();
    for (int i = 0; i < 3; ++i) (*cov)(i, i) = std::max((*cov)(i, i), params_.min_variance);
  }
  return base;
}

Eigen::Vector3d NavSatTransform::worldToGeodetic(const Eigen::Vector3d& world_point) const {
  const Eigen::Vector3d enu = world_T_enu_.inverse() * world_point;
  double lat = 0, lon = 0, alt = 0;
  enu_->Reverse(enu.x(), enu.y(), enu.z(), lat, lon, alt);
  return Eigen::Vector3d(lat, lon, alt);
}

Eigen::Vector3d NavSatTransform::geodeticToWorld(double lat, double lon, double alt) const {
  double e = 0, n = 0, u = 0;
  enu_->Forward(lat, lon, alt, e, n, u);
  return world_T_enu_ * Eigen::Vector3d(e, n, u);
}

}  // namespace localization
}  // namespace cotton_rover
