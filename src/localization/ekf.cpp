// The 15-state EKF: omnidirectional kinematic prediction and masked linear corrections.
#include "cotton_rover/localization/ekf.h"

#include <cmath>
#include <vector>

namespace cotton_rover {
namespace localization {

std::vector<std::string> FilterParams::validate() const { return common::validateParams(*this); }

Ekf::Ekf(const FilterParams& params) : params_(params) {
  Q_.setZero();
  for (int i = 0; i < kStateSize && i < static_cast<int>(params_.process_noise.size()); ++i)
    Q_(i, i) = params_.process_noise[i];
  for (int i : {kZ, kRoll, kPitch, kVz, kVroll, kVpitch, kAz}) planar_mask_[i] = true;
  reset();
}

void Ekf::reset() {
  x_.setZero();
  P_.setZero();
  for (int i = 0; i < kStateSize; ++i)
    P_(i, i) = i < static_cast<int>(params_.initial_covariance.size())
                   ? params_.initial_covariance[i]
                   : 1e-9;
  prior_x_ = x_;
  prior_P_ = P_;
  time_ = 0.0;
  initialized_ = false;
  last_mahalanobis2_ = 0.0;
}

void Ekf::setState(const StateVector& x, const StateMatrix& P, double stamp) {
  x_ = x;
  P_ = P;
  time_ = stamp;
  initialized_ = true;
  wrapAngles();
  enforcePlanar();
}

void Ekf::predictTo(double stamp) {
  if (!initialized_ || !(stamp > time_)) return;
  predict(stamp - time_);
  time_ = stamp;
}

void Ekf::predict(double dt) {
  const double roll = x_(kRoll), pitch = x_(kPitch), yaw = x_(kYaw);
  const double sr = std::sin(roll), cr = std::cos(roll);
  const double sp = std::sin(pitch), cp = std::cos(pitch);
  const double sy = std::sin(yaw), cy = std::cos(yaw);
  const double cpi = 1.0 / cp, tp = sp * cpi;

  // Rotation base_link -> world and its partial derivatives by roll, pitch, yaw.
  Eigen::Matrix3d Rx, Ry, Rz, dRx, dRy, dRz;
  Rx << 1, 0, 0, 0, cr, -sr, 0, sr, cr;
  Ry << cp, 0, sp, 0, 1, 0, -sp, 0, cp;
  Rz << cy, -sy, 0, sy, cy, 0, 0, 0, 1;
  dRx << 0, 0, 0, 0, -sr, -cr, 0, cr, -sr;
  dRy << -sp, 0, cp, 0, 0, 0, -cp, 0, -sp;
  dRz << -sy, -cy, 0, cy, -sy, 0, 0, 0, 0;
  const Eigen::Matrix3d R = Rz * Ry * Rx;

  // Euler-angle rates from body rates, and its derivatives by roll and pitch.
  Eigen::Matrix3d T, dT_dr, dT_dp;
  T << 1, sr * tp, cr * tp, 0, cr, -sr, 0, sr * cpi, cr * cpi;
  dT_dr << 0, cr * tp, -sr * tp, 0, -sr, -cr, 0, cr * cpi, -sr * cpi;
  dT_dp << 0, sr * cpi * cpi, cr * cpi * cpi, 0, 0, 0, 0, sr * tp * cpi, cr * tp * cpi;

  const Eigen::Vector3d v = x_.segment<3>(kVx);
  const Eigen::Vector3d w = x_.segment<3>(kVroll);
  const Eigen::Vector3d a = x_.segment<3>(kAx);
  const Eigen::Vector3d u = v * dt + 0.5 * a * dt * dt;

  // Transfer function F (linear part) and its Jacobian J.
  StateMatrix F = StateMatrix::Identity();
  F.block<3, 3>(kX, kVx) = R * dt;
  F.block<3, 3>(kX, kAx) = R * (0.5 * dt * dt);
  F.block<3, 3>(kRoll, kVroll) = T * dt;
  F.block<3, 3>(kVx, kAx) = Eigen::Matrix3d::Identity() * dt;
  StateMatrix J = F;
  J.block<3, 1>(kX, kRoll) = Rz * Ry * dRx * u;
  J.block<3, 1>(kX, kPitch) = Rz * dRy * Rx * u;
  J.block<3, 1>(kX, kYaw) = dRz * Ry * Rx * u;
  J.block<3, 1>(kRoll, kRoll) += dT_dr * w * dt;
  J.block<3, 1>(kRoll, kPitch) += dT_dp * w * dt;

  x_ = F * x_;
  wrapAngles();

  StateMatrix Q = Q_;
  if (params_.dynamic_process_noise) {
    const double speed2 = x_.segment<6>(kVx).squaredNorm();
    Q.block<6, 6>(kX, kX) *= speed2;
  }
  P_ = J * P_ * J.transpose() + Q * dt;
  P_ = 0.5 * (P_ + P_.transpose());
  enforcePlanar();
}

RejectReason Ekf::check(const Measurement& m) const {
  if (!std::isfinite(m.stamp)) return RejectReason::kNotFinite;
  int used = 0;
  for (int i = 0; i < kStateSize; ++i) {
    if (!m.mask[i]) continue;
    if (params_.two_d_mode && planar_mask_[i]) continue;
    ++used;
    if (!std::isfinite(m.z(i))) return RejectReason::kNotFinite;
    const double var = m.covariance(i, i);
    if (!std::isfinite(var) || var <= 0.0) return RejectReason::kBadCovariance;
    for (int j = 0; j < kStateSize; ++j)
      if (m.mask[j] && !std::isfinite(m.covariance(i, j))) return RejectReason::kBadCovariance;
  }
  return used == 0 ? RejectReason::kEmpty : RejectReason::kAccepted;
}

RejectReason Ekf::process(const Measurement& m) {
  const RejectReason bad = check(m);
  if (bad != RejectReason::kAccepted) return bad;
  UpdateMask mask = m.mask;
  if (params_.two_d_mode)
    for (int i = 0; i < kStateSize; ++i) mask[i] = mask[i] && !planar_mask_[i];

  if (!initialized_) {
    // Initialise only the measured variables, as robot_localization does.
    for (int i = 0; i < kStateSize; ++i) {
      if (!mask[i]) continue;
      x_(i) = m.z(i);
      for (int j = 0; j < kStateSize; ++j)
        if (mask[j]) P_(i, j) = m.covariance(i, j);
      P_(i, i) = std::max(P_(i, i), params_.min_variance);
    }
    time_ = m.stamp;
    initialized_ = true;
    wrapAngles();
    enforcePlanar();
    prior_x_ = x_;
    prior_P_ = P_;
    last_mahalanobis2_ = 0.0;
    return RejectReason::kAccepted;
  }
  if (m.stamp < time_ - params_.out_of_order_tolerance) return RejectReason::kOutOfOrder;
  predictTo(m.stamp);
  prior_x_ = x_;
  prior_P_ = P_;
  correct(m, mask);
  if (!std::isfinite(x_.sum()) || !std::isfinite(P_.sum())) {
    // Never keep a non-finite estimate: fall back to the prior.
    x_ = prior_x_;
    P_ = prior_P_;
    return RejectReason::kNotFinite;
  }
  return last_mahalanobis2_ < m.mahalanobis_threshold * m.mahalanobis_threshold
             ? RejectReason::kAccepted
             : RejectReason::kGated;
}

void Ekf::correct(const Measurement& m, const UpdateMask& mask) {
  std::vector<int> idx;
  for (int i = 0; i < kStateSize; ++i)
    if (mask[i]) idx.push_back(i);
  const int n = static_cast<int>(idx.size());
  Eigen::VectorXd innovation(n);
  Eigen::MatrixXd R(n, n);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, kStateSize);
  for (int r = 0; r < n; ++r) {
    const int i = idx[r];
    innovation(r) = m.z(i) - x_(i);
    if (i == kRoll || i == kPitch || i == kYaw) innovation(r) = wrapAngle(innovation(r));
    for (int c = 0; c < n; ++c) R(r, c) = m.covariance(i, idx[c]);
    R(r, r) = std::max(R(r, r), params_.min_variance);
    H(r, i) = 1.0;
  }
  const Eigen::MatrixXd PHt = P_ * H.transpose();
  const Eigen::MatrixXd S = H * PHt + R;
  const Eigen::MatrixXd S_inv = S.inverse();
  last_mahalanobis2_ = innovation.dot(S_inv * innovation);
  if (!(last_mahalanobis2_ < m.mahalanobis_threshold * m.mahalanobis_threshold)) return;
  const Eigen::MatrixXd K = PHt * S_inv;
  x_ += K * innovation;
  const StateMatrix I_KH = StateMatrix::Identity() - K * H;
  P_ = I_KH * P_ * I_KH.transpose() + K * R * K.transpose();
  P_ = 0.5 * (P_ + P_.transpose());
  wrapAngles();
  enforcePlanar();
}

void Ekf::enforcePlanar() {
  if (!params_.two_d_mode) return;
  for (int i = 0; i < kStateSize; ++i) {
    if (!planar_mask_[i]) continue;
    x_(i) = 0.0;
    P_.row(i).setZero();
    P_.col(i).setZero();
    P_(i, i) = 1e-9;
  }
}

void Ekf::wrapAngles() {
  for (int i : {kRoll, kPitch, kYaw}) x_(i) = wrapAngle(x_(i));
}

}  // namespace localization
}  // namespace cotton_rover
