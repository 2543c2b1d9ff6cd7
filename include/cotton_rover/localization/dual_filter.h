#pragma once
/// @file dual_filter.h
/// The paper's Figure 2: a local EKF in `odom` (IMUs + wheel odometry; continuous, gives
/// odom -> base_link) and a global EKF in `map` (the same + GPS through the navsat transform;
/// gives map -> odom), with the Wan-Nelson parameter filter feeding odometry scale, slip and gyro
/// biases back into both.  ROS-free: the node (or the replay tool) converts messages into the
/// samples of sensors.h and passes them in with their stamps.

#include <Eigen/Geometry>

#include <array>
#include <limits>
#include <string>
#include <vector>

#include "cotton_rover/common/params.h"
#include "cotton_rover/localization/ekf.h"
#include "cotton_rover/localization/navsat_transform.h"
#include "cotton_rover/localization/parameter_filter.h"
#include "cotton_rover/localization/sensors.h"

namespace cotton_rover {
namespace localization {

/// The IMU compass offsets learned from the heading input (heading0): each IMU's yaw minus the
/// heading measurement, a random constant per IMU (a scalar Kalman filter), subtracted from that
/// IMU's yaw before the global filter fuses it.  The compasses' calibration error (a constant
/// few hundredths of a radian) otherwise pins the global yaw, and dead reckoning through a GPS
/// outage drifts sideways by distance x that error.
struct ImuYawOffsetParams {
  bool enabled = true;            ///< learn and apply the offsets (only while heading0 is fused)
  double sigma = 0.1;             ///< prior std of each offset [rad]
  double random_walk = 1e-4;      ///< random walk of the offsets [rad/sqrt(s)]
  double imu_noise = 0.01;        ///< std of the IMU yaw's white noise (not its offset) [rad]
  double rejection_threshold = 5.0;  ///< Mahalanobis gate of an offset update [sigma]
  double max_age = 0.2;           ///< the IMU yaw used is at most this older than the heading [s]

  template <class V>
  void visit(V& v) {
    v.flag("enabled", enabled, "learn the IMU yaw offsets from heading0 and apply them in the global filter");
    v.number("sigma", sigma, 1e-6, 1.0, "rad", "prior std of each offset");
    v.number("random_walk", random_walk, 0.0, 1.0, "rad/sqrt(s)", "random walk of the offsets");
    v.number("imu_noise", imu_noise, 1e-6, 1.0, "rad", "IMU yaw white noise std");
    v.number("rejection_threshold", rejection_threshold, 0.1, 1e9, "sigma", "gate of an offset update");
    v.number("max_age", max_age, 0.001, 10.0, "s", "largest IMU yaw age at a heading sample");
  }
};

/// Everything in config/localization.yaml (and config/localization_jackal.yaml).
struct LocalizationParams {
  std::string map_frame = "map";
  std::string odom_frame = "odom";
  std::string base_link_frame = "base_link";
  double frequency = 50.0;          ///< output (odometry + TF) rate of the node [Hz]
  double gravity = 9.80665;         ///< [m/s^2]
  double reorder_window = 0.05;     ///< measurements are sorted by stamp over this window [s]
  bool publish_tf = true;           ///< node: broadcast odom->base_link and map->odom
  int heading_imu = 0;              ///< IMU whose yaw aligns the navsat transform (0 or 1)
  FilterParams local;
  FilterParams global;
  SensorParams imu0, imu1, odom0, gps0;
  /// Yaw measurements in map (the fisheye row heading: the path's row heading + the measured
  /// row direction relative to the rover), global filter only; off by default.
  SensorParams heading0 = defaultHeadingParams();
  ImuYawOffsetParams imu_yaw_offset;
  NavSatParams navsat;
  ParameterFilterParams parameter_estimation;

  template <class V>
  void visit(V& v) {
    v.text("map_frame", map_frame, {}, "global filter's world frame");
    v.text("odom_frame", odom_frame, {}, "local filter's world frame");
    v.text("base_link_frame", base_link_frame, {}, "robot body frame");
    v.number("frequency", frequency, 1.0, 1000.0, "Hz", "output rate");
    v.number("gravity", gravity, 9.0, 10.5, "m/s^2", "gravitational acceleration");
    v.number("reorder_window", reorder_window, 0.0, 1.0, "s", "stamp-sorting window");
    v.flag("publish_tf", publish_tf, "broadcast odom->base_link and map->odom");
    v.integer("heading_imu", heading_imu, 0, 1, "", "IMU giving the earth heading for navsat");
    v.group("local", local);
    v.group("global", global);
    v.group("imu0", imu0);
    v.group("imu1", imu1);
    v.group("odom0", odom0);
    v.group("gps0", gps0);
    v.group("heading0", heading0);
    v.group("imu_yaw_offset", imu_yaw_offset);
    v.group("navsat", navsat);
    v.group("parameter_estimation", parameter_estimation);
  }
  std::vector<std::string> validate() const;
  /// heading0's defaults: disabled, yaw only, global only, gated at 5 sigma.
  static SensorParams defaultHeadingParams();
};

/// Which input a sample comes from.
enum class SensorId : int { kImu0 = 0, kImu1 = 1, kOdom0 = 2, kGps0 = 3, kHeading0 = 4 };
constexpr int kSensorCount = 5;
/// Parameter group names by SensorId ("imu0", ..., "heading0").
extern const char* const kSensorNames[kSensorCount];

/// A yaw measurement of base_link in map (heading0).
struct HeadingSample {
  double stamp = 0.0;
  double yaw = 0.0;        ///< [rad]
  double variance = 0.0;   ///< [rad^2]
  /// The measurement is a line's direction (defined mod pi, as a crop row's): the filter takes
  /// yaw + k pi nearest its own yaw.
  bool axial = false;
};

/// Outcome of one sample in each filter (kDisabled when that filter does not use the sensor).
struct FilterOutcome {
  RejectReason local = RejectReason::kDisabled;
  RejectReason global = RejectReason::kDisabled;
  /// The outcome to report for the sensor: the first rejection among the used filters.
  RejectReason overall() const;
};

/// Local + global EKF, navsat transform and parameter filter.
class DualFilter {
 public:
  explicit DualFilter(const LocalizationParams& params);

  /// Mount of a sensor frame in base_link (from TF); identity by default.  For the GPS this
  /// sets the lever arm.
  void setMount(SensorId sensor, const Eigen::Isometry3d& base_T_sensor);
  /// Sensor id whose frame_id parameter equals `frame` (for TF lookups); false if none.
  bool sensorForFrame(const std::string& frame, SensorId& sensor) const;

  FilterOutcome addImu(int index, const ImuSample& imu);
  FilterOutcome addOdometry(const OdomSample& odom);
  FilterOutcome addFix(const FixSample& fix);
  /// Fuse a yaw measurement in the global filter (heading0; gated) and, with imu_yaw_offset
  /// enabled, update the IMU compass offsets from it.
  FilterOutcome addHeading(const HeadingSample& heading);
  /// Learned yaw offset of IMU `index` (0 until heading0 samples arrive) and its variance.
  double imuYawOffset(int index) const { return yaw_offset_[index == 1 ? 1 : 0]; }
  double imuYawOffsetVariance(int index) const { return yaw_offset_var_[index == 1 ? 1 : 0]; }
  /// Predict both filters to `stamp` (output time of the node); no measurement involved.
  void predictTo(double stamp);

  const Ekf& local() const { return local_; }
  const Ekf& global() const { return global_; }
  /// Local filter's pose (odom -> base_link).
  Eigen::Isometry3d odomToBase() const;
  /// map -> odom = (map -> base_link) (odom -> base_link)^-1; identity before both start.
  Eigen::Isometry3d mapToOdom() const;
  const NavSatTransform& navsat() const { return navsat_; }
  /// True once a fix has been fused by the global filter.
  bool gpsFused() const { return gps_fused_; }
  /// base_link position (map) of the last fix, before fusion (for /odometry/gps).
  const Eigen::Vector3d& lastGpsPosition() const { return last_gps_position_; }
  /// Latitude, longitude, altitude of the global estimate of base_link (for /gps/filtered);
  /// false before the navsat transform is initialised.
  bool fusedGeodetic(Eigen::Vector3d& lat_lon_alt) const;
  const ParameterFilter& parameters() const { return parameter_filter_; }
  const SensorMonitor& monitor(SensorId sensor) const {
    return monitors_[static_cast<int>(sensor)];
  }
  /// Newest stamp seen on any input [s].
  double latestStamp() const { return latest_stamp_; }
  const LocalizationParams& params() const { return params_; }
  const SensorParams& sensorParams(SensorId sensor) const;

 private:
  bool stale(const SensorParams& sp, double stamp, FilterOutcome& out);
  RejectReason fuse(Ekf& filter, const SensorMeasurements& sm);
  /// State filter whose estimates the parameter filter uses: global once GPS is fused.
  const Ekf& parameterSource() const { return gps_fused_ ? global_ : local_; }

  LocalizationParams params_;
  Ekf local_, global_;
  NavSatTransform navsat_;
  ParameterFilter parameter_filter_;
  std::array<Eigen::Isometry3d, kSensorCount> mounts_;
  std::array<SensorMonitor, kSensorCount> monitors_;
  double latest_stamp_ = -1e300;
  bool have_heading_ = false;
  double heading_yaw_ = 0.0;
  bool gps_fused_ = false;
  double last_gyro_stamp_[2] = {-1e300, -1e300};
  double last_odom_stamp_ = -1e300;
  Eigen::Vector3d last_gps_position_ = Eigen::Vector3d::Zero();
  double last_imu_yaw_[2] = {0.0, 0.0};            ///< raw yaw of each IMU's last sample [rad]
  double last_imu_yaw_stamp_[2] = {-1e300, -1e300};
  double yaw_offset_[2] = {0.0, 0.0};              ///< learned IMU yaw offsets [rad]
  double yaw_offset_var_[2] = {0.0, 0.0};
  double yaw_offset_stamp_[2] = {-1e300, -1e300};  ///< last offset update
  bool yaw_offset_active_ = false;                 ///< a heading0 sample updated the offsets
  double last_precise_fix_ = -std::numeric_limits<double>::infinity();  ///< stamp of the last fused RTK-fixed fix
};

}  // namespace localization
}  // namespace cotton_rover
