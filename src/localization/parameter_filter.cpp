// Wan-Nelson parameter filter: odometry scale, lateral slip and gyro biases from windows of
// raw sensor data compared with the state filter's estimates.
#include "cotton_rover/localization/parameter_filter.h"

#include <algorithm>
#include <cmath>

namespace cotton_rover {
namespace localization {

ParameterFilter::ParameterFilter(const ParameterFilterParams& params) : params_(params) {
  reset();
}

void ParameterFilter::reset() {
  w_.setZero();
  w_(kOdomScale) = params_.initial_scale;
  P_.setZero();
  q_.setZero();
  P_(kOdomScale, kOdomScale) = params_.scale_sigma * params_.scale_sigma;
  P_(kSlipLateral, kSlipLateral) = params_.slip_sigma * params_.slip_sigma;
  q_(kOdomScale) = params_.scale_random_walk * params_.scale_random_walk;
  q_(kSlipLateral) = params_.slip_random_walk * params_.slip_random_walk;
  for (int i = kBias0X; i <= kBias1Z; ++i) {
    P_(i, i) = params_.bias_sigma * params_.bias_sigma;
    q_(i) = params_.bias_random_walk * params_.bias_random_walk;
  }
  time_ = 0.0;
  started_ = false;
  updates_ = 0;
  restartWindows();
}

void ParameterFilter::predictTo(double stamp) {
  if (!started_) {
    time_ = stamp;
    started_ = true;
    return;
  }
  const double dt = stamp - time_;
  if (!(dt > 0.0)) return;
  P_.diagonal() += q_ * dt;
  time_ = stamp;
}

RejectReason ParameterFilter::correct(const Eigen::VectorXd& innovation, const Eigen::MatrixXd& H,
                                      const Eigen::MatrixXd& R) {
  const Eigen::MatrixXd PHt = P_ * H.transpose();
  const Eigen::MatrixXd S = H * PHt + R;
  const Eigen::MatrixXd S_inv = S.inverse();
  const double d2 = innovation.dot(S_inv * innovation);
  if (!std::isfinite(d2)) return RejectReason::kNotFinite;
  if (d2 > params_.rejection_threshold * params_.rejection_threshold) return RejectReason::kGated;
  const Eigen::MatrixXd K = PHt * S_inv;
  const ParamVector w_new = w_ + K * innovation;
  const ParamMatrix I_KH = ParamMatrix::Identity() - K * H;
  const ParamMatrix P_new = I_KH * P_ * I_KH.transpose() + K * R * K.transpose();
  if (!std::isfinite(w_new.sum()) || !std::isfinite(P_new.sum())) return RejectReason::kNotFinite;
  w_ = w_new;
  P_ = 0.5 * (P_new + P_new.transpose());
  clamp();
  ++updates_;
  return RejectReason::kAccepted;
}

void ParameterFilter::clamp() {
  w_(kOdomScale) = std::min(params_.scale_max, std::max(params_.scale_min, w_(kOdomScale)));
  for (int i = kBias0X; i <= kBias1Z; ++i)
    w_(i) = std::min(params_.bias_max, std::max(-params_.bias_max, w_(i)));
}

void ParameterFilter::restartWindows() {
  pos_open_ = false;
  att_open_[0] = att_open_[1] = false;
}

void ParameterFilter::addOdometry(double dt, const Eigen::Vector3d& v_raw, double yaw_rate,
                                  double yaw) {
  if (!params_.enabled || !pos_open_ || !(dt > 0.0) || !std::isfinite(v_raw.sum()) ||
      !std::isfinite(yaw_rate) || !std::isfinite(yaw))
    return;
  const Eigen::Rotation2Dd R(yaw);
  odo_D_ += R * Eigen::Vector2d(v_raw.x(), v_raw.y()) * dt;
  odo_S_ += R * Eigen::Vector2d(0.0, v_raw.x() * yaw_rate) * dt;
  odo_travel_ += std::fabs(v_raw.x()) * dt;
}

RejectReason ParameterFilter::updatePosition(double stamp, const Eigen::Vector2d& position,
                                             const Eigen::Matrix2d& cov) {
  if (!params_.enabled) return RejectReason::kDisabled;
  if (!std::isfinite(position.sum()) || !std::isfinite(cov.sum())) return RejectReason::kNotFinite;
  auto open = [&]() {
    pos_open_ = true;
    pos_start_ = stamp;
    pos_start_xy_ = position;
    pos_start_cov_ = cov;
    odo_D_.setZero();
    odo_S_.setZero();
    odo_travel_ = 0.0;
  };
  if (!pos_open_ || stamp - pos_start_ > params_.max_window || stamp < pos_start_) {
    open();
    return RejectReason::kNotReady;
  }
  if (stamp - pos_start_ < params_.scale_window) return RejectReason::kNotReady;
  RejectReason result = RejectReason::kNotReady;
  if (odo_travel_ >= params_.min_distance &&
      (params_.estimate_odometry_scale || params_.estimate_slip)) {
    predictTo(stamp);
    const double s = w_(kOdomScale), k = w_(kSlipLateral);
    const Eigen::Vector2d d = position - pos_start_xy_;
    const Eigen::Vector2d innovation = d - (s * odo_D_ + k * s * odo_S_);
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(2, kParamSize);
    if (params_.estimate_odometry_scale) H.col(kOdomScale) = odo_D_ + k * odo_S_;
    if (params_.estimate_slip) H.col(kSlipLateral) = s * odo_S_;
    const Eigen::Matrix2d R = pos_start_cov_ + cov +
                              Eigen::Matrix2d::Identity() * params_.odometry_noise * odo_travel_;
    result = correct(innovation, H, R);
  }
  open();
  return result;
}

void ParameterFilter::addGyro(int imu, double dt, const Eigen::Vector3d& w_raw, double roll,
                              double pitch) {
  if (!params_.enabled || imu < 0 || imu > 1 || !att_open_[imu] || !(dt > 0.0) ||
      !std::isfinite(w_raw.sum()))
    return;
  const double sr = std::sin(roll), cr = std::cos(roll);
  const double cp = std::cos(pitch), tp = std::tan(pitch);
  Eigen::Matrix3d T;
  T << 1, sr * tp, cr * tp, 0, cr, -sr, 0, sr / cp, cr / cp;
  gyro_int_[imu] += T * w_raw * dt;
  gyro_T_[imu] += T * dt;
}

RejectReason ParameterFilter::updateAttitude(int imu, double stamp, const Eigen::Vector3d& rpy,
                                             const Eigen::Vector3d& rpy_variance) {
  if (!params_.enabled || !params_.estimate_gyro_bias || imu < 0 || imu > 1)
    return RejectReason::kDisabled;
  if (!std::isfinite(rpy.sum()) || !std::isfinite(rpy_variance.sum()))
    return RejectReason::kNotFinite;
  auto open = [&]() {
    att_open_[imu] = true;
    att_start_[imu] = stamp;
    att_start_rpy_[imu] = rpy;
    att_start_var_[imu] = rpy_variance;
    gyro_int_[imu].setZero();
    gyro_T_[imu].setZero();
  };
  if (!att_open_[imu] || stamp - att_start_[imu] > params_.max_window ||
      stamp < att_start_[imu]) {
    open();
    return RejectReason::kNotReady;
  }
  if (stamp - att_start_[imu] < params_.bias_window) return RejectReason::kNotReady;
  predictTo(stamp);
  const int b = imu == 0 ? kBias0X : kBias1X;
  Eigen::Vector3d delta;
  for (int i = 0; i < 3; ++i) delta(i) = wrapAngle(rpy(i) - att_start_rpy_[imu](i));
  const Eigen::Vector3d innovation =
      delta - (gyro_int_[imu] - gyro_T_[imu] * w_.segment<3>(b));
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(3, kParamSize);
  H.block<3, 3>(0, b) = -gyro_T_[imu];
  Eigen::Matrix3d R = Eigen::Matrix3d::Zero();
  R.diagonal() = att_start_var_[imu] + rpy_variance;
  const RejectReason result = correct(innovation, H, R);
  open();
  return result;
}

}  // namespace localization
}  // namespace cotton_rover
