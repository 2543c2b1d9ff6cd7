#pragma once
/// @file sensors.h
/// Sensor configuration (robot_localization's `imu0_config` etc.), ROS-free sensor samples and
/// their conversion into state-space measurements (frame rotation, gravity removal, covariance
/// overrides), plus a per-sensor monitor for rejections and timeouts.

#include <Eigen/Geometry>

#include <array>
#include <string>
#include <vector>

#include "cotton_rover/common/params.h"
#include "cotton_rover/localization/state.h"

namespace cotton_rover {
namespace localization {

/// Configuration of one sensor input (IMU, wheel odometry or GPS).
struct SensorParams {
  bool enabled = true;
  std::string topic = "/imu";
  /// Frame the data are expressed in; its mount (base_link -> frame) comes from TF/--static-tf.
  std::string frame_id = "base_link";
  /// 15 values 0/1: which of x y z roll pitch yaw vx vy vz vroll vpitch vyaw ax ay az it feeds.
  std::vector<double> config = std::vector<double>(kStateSize, 0.0);
  bool use_in_local = true;    ///< fused by the odom-frame filter
  bool use_in_global = true;   ///< fused by the map-frame filter
  /// Per-variable variance used instead of the message's when > 0 (15 values, 0 = message).
  std::vector<double> covariance_override = std::vector<double>(kStateSize, 0.0);
  /// Mahalanobis gates [sigma] for the pose / twist / acceleration parts (1e9 = off).
  double pose_rejection_threshold = 1e9;
  double twist_rejection_threshold = 1e9;
  double acceleration_rejection_threshold = 1e9;
  /// IMU only: subtract gravity using the message's orientation.
  bool remove_gravitational_acceleration = true;
  double timeout = 0.5;        ///< no data for this long = timed out [s]
  double max_age = 1.0;        ///< data older than the newest stamp by more than this is stale [s]

  template <class V>
  void visit(V& v) {
    v.flag("enabled", enabled, "use this sensor");
    v.text("topic", topic, {}, "topic name");
    v.text("frame_id", frame_id, {}, "frame of the data (mount from TF)");
    v.numbers("config", config, kStateSize, 0.0, 1.0, "0/1",
              "fused variables: x y z roll pitch yaw vx vy vz vroll vpitch vyaw ax ay az");
    v.flag("use_in_local", use_in_local, "fused by the local (odom) filter");
    v.flag("use_in_global", use_in_global, "fused by the global (map) filter");
    v.numbers("covariance_override", covariance_override, kStateSize, 0.0, 1e6, "unit^2",
              "variance replacing the message's when > 0");
    v.number("pose_rejection_threshold", pose_rejection_threshold, 0.1, 1e9, "sigma",
             "Mahalanobis gate of the pose part");
    v.number("twist_rejection_threshold", twist_rejection_threshold, 0.1, 1e9, "sigma",
             "Mahalanobis gate of the twist part");
    v.number("acceleration_rejection_threshold", acceleration_rejection_threshold, 0.1, 1e9,
             "sigma", "Mahalanobis gate of the acceleration part");
    v.flag("remove_gravitational_acceleration", remove_gravitational_acceleration,
           "IMU: subtract gravity from the linear acceleration");
    v.number("timeout", timeout, 0.001, 1e4, "s", "timed out after this long without data");
    v.number("max_age", max_age, 0.001, 1e4, "s", "older than the newest data by this = stale");
  }
};

/// An IMU reading (sensor_msgs/Imu without ROS).  A covariance with (0,0) = -1 means "absent".
struct ImuSample {
  double stamp = 0.0;
  std::string frame_id;
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Matrix3d orientation_covariance = Eigen::Matrix3d::Zero();
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();          ///< [rad/s]
  Eigen::Matrix3d angular_velocity_covariance = Eigen::Matrix3d::Zero();
  Eigen::Vector3d linear_acceleration = Eigen::Vector3d::Zero();       ///< [m/s^2]
  Eigen::Matrix3d linear_acceleration_covariance = Eigen::Matrix3d::Zero();
};

/// A wheel-odometry reading (nav_msgs/Odometry without ROS); twist in child_frame_id.
struct OdomSample {
  double stamp = 0.0;
  std::string frame_id, child_frame_id;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Matrix<double, 6, 6> pose_covariance = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 6, 6> twist_covariance = Eigen::Matrix<double, 6, 6>::Zero();
};

/// A GNSS fix (sensor_msgs/NavSatFix without ROS).
struct FixSample {
  double stamp = 0.0;
  std::string frame_id;
  int status = -1;          ///< -1 no fix, 0 fix, 1 SBAS, 2 GBAS (RTK)
  double latitude = 0.0;    ///< [deg]
  double longitude = 0.0;   ///< [deg]
  double altitude = 0.0;    ///< [m] above the ellipsoid
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  ///< ENU [m^2]
  int covariance_type = 0;  ///< 0 unknown, 1 approximated, 2 diagonal known, 3 known
};

/// Up to three measurements (pose, twist, acceleration parts) built from one message.
struct SensorMeasurements {
  std::vector<Measurement> parts;
  RejectReason reason = RejectReason::kAccepted;  ///< why something was dropped, if it was
};

/// IMU -> orientation, angular-velocity and acceleration measurements in base_link.
/// `base_T_imu` is the mount; gravity (m/s^2) is removed in the IMU frame with the message's
/// orientation when configured.  `gyro_bias` (IMU frame) is subtracted from the rates.
SensorMeasurements imuMeasurements(const ImuSample& imu, const SensorParams& params,
                                   const Eigen::Isometry3d& base_T_imu, double gravity,
                                   const Eigen::Vector3d& gyro_bias = Eigen::Vector3d::Zero());

/// Wheel odometry -> twist (and, if configured, pose) measurements.  The linear velocity is
/// multiplied by `scale` and `slip_lateral * vx * yaw_rate` is added to vy (parameter filter).
SensorMeasurements odomMeasurements(const OdomSample& odom, const SensorParams& params,
                                    const Eigen::Isometry3d& base_T_child, double scale = 1.0,
                                    double slip_lateral = 0.0);

/// Apply the per-variable overrides of `params` to the masked variables of `m`.
void applyCovarianceOverride(const SensorParams& params, Measurement& m);

/// Counts, last reasons and timeout state of one sensor (for throttled warnings and diagnostics).
class SensorMonitor {
 public:
  enum class Level { kOk = 0, kWarn = 1, kError = 2 };

  explicit SensorMonitor(std::string name = "", double timeout = 0.5)
      : name_(std::move(name)), timeout_(timeout) {}
  /// Record the outcome of one message at `stamp`.
  void record(double stamp, RejectReason reason);
  /// True when no accepted data for more than the timeout before `now` (or never any).
  bool timedOut(double now) const;
  Level level(double now) const;
  /// One-line summary for a diagnostic message.
  std::string summary(double now) const;

  const std::string& name() const { return name_; }
  long accepted() const { return accepted_; }
  long rejected() const { return rejected_; }
  long count(RejectReason reason) const;
  RejectReason lastReason() const { return last_reason_; }
  double lastAcceptedStamp() const { return last_accepted_; }
  /// True when the last record was a rejection of a new kind or the first after an accept:
  /// the node logs a warning then (throttled by the node's own rate limit).
  bool shouldWarn() const { return warn_; }

 private:
  std::string name_;
  double timeout_;
  long accepted_ = 0, rejected_ = 0;
  std::array<long, 11> counts_{};
  RejectReason last_reason_ = RejectReason::kAccepted;
  double last_accepted_ = -1e300;
  bool warn_ = false;
};

}  // namespace localization
}  // namespace cotton_rover
