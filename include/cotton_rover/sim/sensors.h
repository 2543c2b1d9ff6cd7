#pragma once
/// @file sensors.h
/// IMU and RTK-GPS models, and the geodetic frame of the map.  Each model turns ground truth into
/// a timestamped plain struct shaped like the ROS message the node publishes (sensor_msgs/Imu,
/// sensor_msgs/NavSatFix), with settable noise and biases.

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "cotton_rover/common/params.h"
#include "cotton_rover/sim/rng.h"

namespace GeographicLib {
class LocalCartesian;
}

namespace cotton_rover {
namespace sim {

/// Map (ENU at a geodetic origin) <-> WGS-84 latitude / longitude / ellipsoidal height.
class GeodeticFrame {
 public:
  GeodeticFrame(double latitude, double longitude, double altitude);
  void toGeodetic(const Eigen::Vector3d& enu, double& lat, double& lon, double& alt) const;
  Eigen::Vector3d toLocal(double lat, double lon, double alt) const;

 private:
  std::shared_ptr<const GeographicLib::LocalCartesian> proj_;
};

/// One IMU (Phidget Spatial Precision 3/3/3 1044_1B).
struct ImuParams {
  bool enabled = true;
  double rate = 100.0;                        ///< [Hz]
  std::string frame_id = "imu1_link";
  std::vector<double> position{0.23, 0.0, 0.95};  ///< mount in base_link [m]
  double gyro_noise = 0.0017;       ///< [rad/s] white noise std per sample
  double gyro_bias = 0.002;         ///< [rad/s] std of the turn-on bias per axis
  double gyro_bias_walk = 2e-5;     ///< [rad/s/sqrt(s)]
  double accel_noise = 0.05;        ///< [m/s^2] incl. engine vibration
  double accel_bias = 0.02;         ///< [m/s^2] std of the turn-on bias per axis
  double tilt_noise = 0.003;        ///< [rad] roll/pitch noise of the orientation
  double heading_noise = 0.01;      ///< [rad] yaw noise of the orientation
  double heading_bias = 0.03;       ///< [rad] constant heading error (compass calibration)

  template <class V>
  void visit(V& v) {
    v.flag("enabled", enabled, "publish this IMU");
    v.number("rate", rate, 1.0, 1000.0, "Hz", "sample rate (estimate; the 1044 does up to 250)");
    v.text("frame_id", frame_id, {}, "frame of the samples");
    v.numbers("position", position, 3, -5.0, 5.0, "m", "mount point in base_link");
    v.number("gyro_noise", gyro_noise, 0.0, 1.0, "rad/s", "gyro white noise std per sample (estimate)");
    v.number("gyro_bias", gyro_bias, 0.0, 0.5, "rad/s", "std of the turn-on gyro bias per axis (estimate)");
    v.number("gyro_bias_walk", gyro_bias_walk, 0.0, 0.1, "rad/s/sqrt(s)", "gyro bias random walk (estimate)");
    v.number("accel_noise", accel_noise, 0.0, 10.0, "m/s^2",
             "accelerometer noise std incl. engine vibration (estimate)");
    v.number("accel_bias", accel_bias, 0.0, 2.0, "m/s^2", "std of the turn-on accelerometer bias (estimate)");
    v.number("tilt_noise", tilt_noise, 0.0, 0.5, "rad", "roll/pitch noise of the fused orientation (estimate)");
    v.number("heading_noise", heading_noise, 0.0, 1.0, "rad", "yaw noise of the fused orientation (estimate)");
    v.number("heading_bias", heading_bias, -1.0, 1.0, "rad",
             "constant heading error of the compass after calibration (estimate)");
  }
  std::vector<std::string> validate() const { return common::validateParams(*this); }
};

/// sensor_msgs/Imu without the header's seq.
struct ImuSample {
  int64_t stamp_ns = 0;
  std::string frame_id;
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< imu frame in ENU
  std::array<double, 9> orientation_covariance{};
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();      ///< [rad/s] imu frame
  std::array<double, 9> angular_velocity_covariance{};
  Eigen::Vector3d linear_acceleration = Eigen::Vector3d::Zero();   ///< [m/s^2] specific force
  std::array<double, 9> linear_acceleration_covariance{};
};

/// Rigid-body motion of the front half at one instant (inputs of the IMU model).
struct BodyMotion {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< base_link -> map
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();      ///< body frame [rad/s]
  Eigen::Vector3d angular_acceleration = Eigen::Vector3d::Zero();  ///< body frame [rad/s^2]
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  ///< base_link origin, map [m/s^2]
};

/// IMU model: gyro bias + walk + noise, accelerometer with gravity and lever arm, orientation
/// with heading error.
class ImuModel {
 public:
  ImuModel(const ImuParams& params, bool noise, uint64_t seed, uint64_t stream);
  ImuSample sample(int64_t stamp_ns, const BodyMotion& motion);
  const Eigen::Vector3d& gyroBias() const { return gyro_bias_; }
  const ImuParams& params() const { return params_; }

 private:
  ImuParams params_;
  bool noise_;
  Rng rng_;
  Eigen::Vector3d gyro_bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_ = Eigen::Vector3d::Zero();
  int64_t last_ns_ = -1;
};

/// GPS fix modes, best first.
enum class FixMode : uint8_t { kRtkFixed = 0, kRtkFloat = 1, kSingle = 2, kNone = 3 };
FixMode fixModeFromString(const std::string& s);
const char* fixModeName(FixMode m);

/// RTK-GPS receiver (Emlid Reach RS) on the mast.
struct GpsParams {
  bool enabled = true;
  double rate = 5.0;  ///< [Hz]
  std::string frame_id = "gps_link";
  std::vector<double> position{0.24, 0.0, 2.46};  ///< antenna in base_link [m]
  std::string fix = "rtk_fixed";        ///< fix mode outside GPS zones
  double dropout_probability = 0.0;     ///< outside GPS zones
  double rtk_fixed_std = 0.01;          ///< [m] horizontal
  double rtk_float_std = 0.25;          ///< [m]
  double single_std = 1.5;              ///< [m]
  double vertical_factor = 2.0;         ///< vertical std / horizontal std
  double error_time_constant = 20.0;    ///< [s] Gauss-Markov correlation time
  double covariance_scale = 1.0;        ///< reported covariance / true error variance

  template <class V>
  void visit(V& v) {
    v.flag("enabled", enabled, "publish fixes");
    v.number("rate", rate, 0.1, 50.0, "Hz", "fix rate (estimate; Reach RS up to 14 Hz)");
    v.text("frame_id", frame_id, {}, "frame of the fixes");
    v.numbers("position", position, 3, -5.0, 5.0, "m", "antenna in base_link (paper: 2.46 m mast)");
    v.text("fix", fix, {"rtk_fixed", "rtk_float", "single", "none"}, "fix mode outside GPS zones");
    v.number("dropout_probability", dropout_probability, 0.0, 1.0, "1",
             "probability a fix is lost outside GPS zones");
    v.number("rtk_fixed_std", rtk_fixed_std, 0.0, 10.0, "m", "horizontal error std, RTK fixed (estimate)");
    v.number("rtk_float_std", rtk_float_std, 0.0, 10.0, "m", "horizontal error std, RTK float (estimate)");
    v.number("single_std", single_std, 0.0, 50.0, "m", "horizontal error std, single point (estimate)");
    v.number("vertical_factor", vertical_factor, 0.1, 10.0, "1", "vertical / horizontal std (estimate)");
    v.number("error_time_constant", error_time_constant, 0.0, 3600.0, "s",
             "correlation time of the position error; 0 = white (estimate)");
    v.number("covariance_scale", covariance_scale, 0.01, 100.0, "1",
             "reported covariance = scale x true error variance");
  }
  std::vector<std::string> validate() const { return common::validateParams(*this); }
};

/// sensor_msgs/NavSatFix plus the fix mode and the true antenna position.
struct GpsSample {
  int64_t stamp_ns = 0;
  std::string frame_id;
  int8_t status = 2;       ///< NavSatStatus: -1 no fix, 0 fix, 1 SBAS, 2 GBAS (RTK)
  uint16_t service = 1;    ///< NavSatStatus SERVICE_GPS
  FixMode fix_mode = FixMode::kRtkFixed;
  double latitude = 0.0, longitude = 0.0, altitude = 0.0;  ///< [deg, deg, m]
  std::array<double, 9> position_covariance{};             ///< ENU [m^2]
  uint8_t position_covariance_type = 2;                    ///< COVARIANCE_TYPE_DIAGONAL_KNOWN
  Eigen::Vector3d enu = Eigen::Vector3d::Zero();           ///< reported position in map [m]
  Eigen::Vector3d truth_enu = Eigen::Vector3d::Zero();     ///< true antenna position in map [m]
};

/// GPS model: fix mode from the zone, correlated error, dropouts.
class GpsModel {
 public:
  GpsModel(const GpsParams& params, const GeodeticFrame& frame, bool noise, uint64_t seed);
  /// Returns false (no sample) during a dropout or without a fix.  `multipath_std` [m] adds a
  /// correlated horizontal error (its own Gauss-Markov process, time constant `multipath_tau`
  /// [s], advanced at each fix inside a multipath zone and frozen outside).
  bool sample(int64_t stamp_ns, const Eigen::Vector3d& antenna_enu, FixMode mode,
              double dropout_probability, GpsSample& out, double multipath_std = 0.0,
              double multipath_tau = 5.0);
  double horizontalStd(FixMode mode) const;

 private:
  GpsParams params_;
  GeodeticFrame frame_;
  bool noise_;
  Rng rng_;
  Eigen::Vector3d unit_error_ = Eigen::Vector3d::Zero();
  Rng multipath_rng_;
  Eigen::Vector2d multipath_unit_ = Eigen::Vector2d::Zero();
  int64_t last_ns_ = -1;
};

/// Rotation base_link -> map from roll, pitch, yaw (ZYX).
Eigen::Matrix3d rotationFromRpy(double roll, double pitch, double yaw);

}  // namespace sim
}  // namespace cotton_rover
