#pragma once
/// @file parameter_filter.h
/// The parameter half of the Wan-Nelson dual EKF: a slow random-walk EKF on the model
/// parameters w = [odometry scale, lateral slip, gyro bias IMU0 (x y z), gyro bias IMU1 (x y z)],
/// whose measurement models use the state filter's estimates.
///
/// Odometry: between GPS fixes at least `scale_window` apart, the fix-derived base_link
/// displacement d (map) is compared with the raw odometry integrated along the state filter's
/// heading, D = sum R(yaw) v_raw dt:  d = s D + k s S  (S: lateral-slip integral of vx wz).
/// Gyro: over `bias_window`, the state filter's attitude change (fed by the IMU orientation) is
/// compared with the raw rates integrated through the Euler-rate matrix T(roll, pitch):
/// d(rpy) = int T w_raw dt - (int T dt) b.  Per-step velocity innovations were tried first and
/// are nearly unobservable when odometry dominates the velocity state, hence the windows.
/// The estimates are fed back into the sensor conversions of both state filters.

#include <Eigen/Dense>

#include <string>
#include <vector>

#include "cotton_rover/common/params.h"
#include "cotton_rover/localization/state.h"

namespace cotton_rover {
namespace localization {

/// Index of each model parameter.
enum ParamIndex : int {
  kOdomScale = 0, kSlipLateral,
  kBias0X, kBias0Y, kBias0Z,
  kBias1X, kBias1Y, kBias1Z,
  kParamSize
};
using ParamVector = Eigen::Matrix<double, kParamSize, 1>;
using ParamMatrix = Eigen::Matrix<double, kParamSize, kParamSize>;

/// Parameter-filter settings.
struct ParameterFilterParams {
  bool enabled = false;
  bool estimate_odometry_scale = true;
  bool estimate_slip = false;
  bool estimate_gyro_bias = true;
  double initial_scale = 1.0;
  double scale_sigma = 0.05;          ///< prior std of the scale [-]
  double scale_random_walk = 1e-4;    ///< [1/sqrt(s)]
  double scale_min = 0.5, scale_max = 1.5;
  double slip_sigma = 0.05;           ///< prior std of the lateral slip [1/(rad/s)]
  double slip_random_walk = 1e-4;
  double bias_sigma = 0.01;           ///< prior std of each gyro bias [rad/s]
  double bias_random_walk = 1e-5;     ///< [rad/s/sqrt(s)]
  double bias_max = 0.2;              ///< |bias| clamp [rad/s]
  double scale_window = 2.0;          ///< odometry window between fixes [s]
  double min_distance = 0.5;          ///< windows with less odometry travel are skipped [m]
  double odometry_noise = 1e-3;       ///< odometry displacement variance per metre [m^2/m]
  double bias_window = 2.0;           ///< gyro window [s]
  double max_window = 10.0;           ///< longer windows (outages) are dropped [s]
  double rejection_threshold = 5.0;   ///< Mahalanobis gate [sigma]

  template <class V>
  void visit(V& v) {
    v.flag("enabled", enabled, "run the parameter filter and feed its estimates back");
    v.flag("estimate_odometry_scale", estimate_odometry_scale, "estimate the odometry scale");
    v.flag("estimate_slip", estimate_slip, "estimate the lateral slip coefficient");
    v.flag("estimate_gyro_bias", estimate_gyro_bias, "estimate the gyro biases");
    v.number("initial_scale", initial_scale, 0.5, 1.5, "", "prior odometry scale");
    v.number("scale_sigma", scale_sigma, 1e-6, 1.0, "", "prior std of the scale");
    v.number("scale_random_walk", scale_random_walk, 0.0, 1.0, "1/sqrt(s)",
             "random walk of the scale");
    v.number("scale_min", scale_min, 0.1, 1.0, "", "lowest scale");
    v.number("scale_max", scale_max, 1.0, 10.0, "", "highest scale");
    v.number("slip_sigma", slip_sigma, 1e-6, 10.0, "1/(rad/s)", "prior std of the slip");
    v.number("slip_random_walk", slip_random_walk, 0.0, 1.0, "1/(rad/s)/sqrt(s)",
             "random walk of the slip");
    v.number("bias_sigma", bias_sigma, 1e-8, 1.0, "rad/s", "prior std of each gyro bias");
    v.number("bias_random_walk", bias_random_walk, 0.0, 1.0, "rad/s/sqrt(s)",
             "random walk of the gyro biases");
    v.number("bias_max", bias_max, 0.0, 10.0, "rad/s", "clamp on each bias");
    v.number("scale_window", scale_window, 0.05, 600.0, "s", "odometry window between fixes");
    v.number("min_distance", min_distance, 0.0, 1000.0, "m", "skip windows with less travel");
    v.number("odometry_noise", odometry_noise, 0.0, 10.0, "m^2/m",
             "odometry displacement variance per metre");
    v.number("bias_window", bias_window, 0.05, 600.0, "s", "gyro window");
    v.number("max_window", max_window, 0.1, 3600.0, "s", "drop longer windows (outages)");
    v.number("rejection_threshold", rejection_threshold, 0.1, 1e9, "sigma",
             "Mahalanobis gate");
  }
};

/// The parameter filter.  Time is passed in; the random walk grows with elapsed time.
class ParameterFilter {
 public:
  explicit ParameterFilter(const ParameterFilterParams& params = ParameterFilterParams());
  void reset();
  bool enabled() const { return params_.enabled; }

  /// Integrate raw odometry (base_link, unscaled) over `dt` along the state heading `yaw`.
  void addOdometry(double dt, const Eigen::Vector3d& v_raw, double yaw_rate, double yaw);
  /// A fix-derived base_link position (map) with its horizontal covariance: closes a window.
  RejectReason updatePosition(double stamp, const Eigen::Vector2d& position,
                              const Eigen::Matrix2d& cov);
  /// Integrate raw gyro rates (base_link) of IMU `imu` over `dt` at the state's roll, pitch.
  void addGyro(int imu, double dt, const Eigen::Vector3d& w_raw, double roll, double pitch);
  /// The state's attitude (roll, pitch, yaw) and its variances: closes a gyro window of `imu`.
  RejectReason updateAttitude(int imu, double stamp, const Eigen::Vector3d& rpy,
                              const Eigen::Vector3d& rpy_variance);
  /// Forget open windows (e.g. when the source filter changes or after an outage).
  void restartWindows();

  double odometryScale() const { return w_(kOdomScale); }
  double slipLateral() const { return w_(kSlipLateral); }
  /// Gyro bias of IMU `imu` in base_link [rad/s].
  Eigen::Vector3d gyroBias(int imu) const { return w_.segment<3>(imu == 0 ? kBias0X : kBias1X); }
  const ParamVector& estimate() const { return w_; }
  const ParamMatrix& covariance() const { return P_; }
  long updates() const { return updates_; }

 private:
  void predictTo(double stamp);
  RejectReason correct(const Eigen::VectorXd& innovation, const Eigen::MatrixXd& H,
                       const Eigen::MatrixXd& R);
  void clamp();

  ParameterFilterParams params_;
  ParamVector w_;
  ParamMatrix P_;
  ParamVector q_;   ///< random-walk variance per second
  // Odometry window.
  bool pos_open_ = false;
  double pos_start_ = 0.0;
  Eigen::Vector2d pos_start_xy_ = Eigen::Vector2d::Zero();
  Eigen::Matrix2d pos_start_cov_ = Eigen::Matrix2d::Zero();
  Eigen::Vector2d odo_D_ = Eigen::Vector2d::Zero(), odo_S_ = Eigen::Vector2d::Zero();
  double odo_travel_ = 0.0;
  // Gyro windows, per IMU.
  bool att_open_[2] = {false, false};
  double att_start_[2] = {0.0, 0.0};
  Eigen::Vector3d att_start_rpy_[2], att_start_var_[2], gyro_int_[2];
  Eigen::Matrix3d gyro_T_[2];
  double time_ = 0.0;
  bool started_ = false;
  long updates_ = 0;
};

}  // namespace localization
}  // namespace cotton_rover
