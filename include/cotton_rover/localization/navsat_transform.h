#pragma once
/// @file navsat_transform.h
/// GNSS fix <-> world-frame position (robot_localization's navsat_transform, ROS-free).
///
/// Fixes go to a local tangent plane (GeographicLib::LocalCartesian, east-north-up, no UTM
/// zones, so a field across a zone boundary is fine), then into the filter's world frame by a
/// rotation about z and a translation.  The world frame either is the datum's ENU frame turned
/// by a known heading (`use_datum`), or is aligned at the first good fix so that the fix lands
/// on the filter's current pose, with the heading from an earth-referenced IMU yaw corrected by
/// the magnetic declination and the yaw offset.  The antenna lever arm (base_link -> gps_link,
/// 2.46 m mast on the rover) is removed with the current roll, pitch and yaw.

#include <Eigen/Geometry>

#include <memory>
#include <string>
#include <vector>

#include "cotton_rover/common/params.h"
#include "cotton_rover/localization/sensors.h"

namespace GeographicLib {
class LocalCartesian;
}

namespace cotton_rover {
namespace localization {

/// navsat transform parameters.
struct NavSatParams {
  bool use_datum = false;           ///< world frame from `datum` instead of the first fix
  /// latitude [deg], longitude [deg], altitude [m], heading of world x in ENU [rad] (0 = east).
  std::vector<double> datum{0.0, 0.0, 0.0, 0.0};
  double magnetic_declination = 0.0;  ///< [rad], east positive; added to the IMU yaw
  double yaw_offset = 0.0;            ///< [rad]; IMU yaw + offset = 0 when facing east
  std::vector<double> lever_arm{0.24, 0.0, 2.46};  ///< antenna in base_link [m] (URDF default)
  int min_status = 0;                 ///< fixes with a lower status are rejected (0 = any fix)
  /// After a fused RTK-fixed fix (status 2), fixes of a lower status are not fused for this long
  /// [s]: the filter dead-reckons through short float / single stretches (their errors are
  /// correlated for tens of seconds, so fusing them as white noise drags the pose off); 0 = off.
  double degraded_hold_time = 0.0;
  bool zero_altitude = false;         ///< world z of every fix forced to 0
  double min_variance = 1e-6;         ///< floor on the fix's position variance [m^2]

  template <class V>
  void visit(V& v) {
    v.flag("use_datum", use_datum, "world frame from datum instead of the first fix");
    v.numbers("datum", datum, 4, -360.0, 1e5, "deg, deg, m, rad",
              "latitude, longitude, altitude, heading of world x (0 = east)");
    v.number("magnetic_declination", magnetic_declination, -3.1416, 3.1416, "rad",
             "added to the IMU yaw (east positive)");
    v.number("yaw_offset", yaw_offset, -6.2832, 6.2832, "rad",
             "IMU yaw + offset = 0 when facing east");
    v.numbers("lever_arm", lever_arm, 3, -10.0, 10.0, "m",
              "GPS antenna position in base_link (used unless TF provides it)");
    v.integer("min_status", min_status, -1, 2, "", "lowest accepted NavSatStatus status");
    v.number("degraded_hold_time", degraded_hold_time, 0.0, 3600.0, "s",
             "after an RTK-fixed fix, lower-status fixes are not fused for this long (dead "
             "reckoning through short float stretches); 0 = off");
    v.flag("zero_altitude", zero_altitude, "force world z of fixes to 0");
    v.number("min_variance", min_variance, 1e-12, 1e4, "m^2", "floor on fix variance");
  }
};

/// The transform between fixes and world-frame positions.
class NavSatTransform {
 public:
  explicit NavSatTransform(const NavSatParams& params = NavSatParams());
  ~NavSatTransform();
  NavSatTransform(const NavSatTransform& other);
  NavSatTransform& operator=(const NavSatTransform& other);

  bool initialized() const { return initialized_; }
  /// Align at a fix: `world_T_base` is the filter's pose then, `imu_yaw` the base_link yaw
  /// reported by the earth-referenced IMU (before declination and offset).  With use_datum the
  /// pose and yaw are ignored.  Returns false for a fix that is not good enough.
  bool initialize(const FixSample& fix, const Eigen::Isometry3d& world_T_base, double imu_yaw);
  /// Initialise from the datum parameter alone (use_datum).
  bool initializeFromDatum();

  /// base_link position in the world frame from a fix, given base_link's world orientation
  /// (roll, pitch, yaw) for the lever arm; covariance (world) into `cov` if not null.
  Eigen::Vector3d fixToWorld(const FixSample& fix, const Eigen::Matrix3d& world_R_base,
                             Eigen::Matrix3d* cov = nullptr) const;
  /// Latitude, longitude [deg] and altitude [m] of a world-frame point.
  Eigen::Vector3d worldToGeodetic(const Eigen::Vector3d& world_point) const;
  /// World-frame point of a geodetic position (no lever arm).
  Eigen::Vector3d geodeticToWorld(double lat, double lon, double alt) const;

  /// Rotation + translation from the ENU tangent frame to the world frame.
  const Eigen::Isometry3d& worldFromEnu() const { return world_T_enu_; }
  Eigen::Vector3d leverArm() const { return lever_arm_; }
  void setLeverArm(const Eigen::Vector3d& lever_arm) { lever_arm_ = lever_arm; }
  const NavSatParams& params() const { return params_; }

 private:
  NavSatParams params_;
  std::unique_ptr<GeographicLib::LocalCartesian> enu_;
  Eigen::Isometry3d world_T_enu_ = Eigen::Isometry3d::Identity();
  Eigen::Vector3d lever_arm_;
  bool initialized_ = false;
};

}  // namespace localization
}  // namespace cotton_rover
