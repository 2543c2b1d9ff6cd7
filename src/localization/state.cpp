// Shared helpers of the localisation cores: masks, angles, rotations, reason names.
#include "cotton_rover/localization/state.h"

#include <cmath>

namespace cotton_rover {
namespace localization {

const char* reasonName(RejectReason reason) {
  switch (reason) {
    case RejectReason::kAccepted: return "accepted";
    case RejectReason::kNotFinite: return "not_finite";
    case RejectReason::kBadCovariance: return "bad_covariance";
    case RejectReason::kOutOfOrder: return "out_of_order";
    case RejectReason::kStale: return "stale";
    case RejectReason::kGated: return "gated";
    case RejectReason::kNoFix: return "no_fix";
    case RejectReason::kNotReady: return "not_ready";
    case RejectReason::kNotProvided: return "not_provided";
    case RejectReason::kDisabled: return "disabled";
    case RejectReason::kEmpty: return "empty";
  }
  return "unknown";
}

UpdateMask maskFromNumbers(const std::vector<double>& values) {
  UpdateMask mask{};
  if (values.size() != static_cast<size_t>(kStateSize)) return mask;
  for (int i = 0; i < kStateSize; ++i) mask[i] = values[i] != 0.0;
  return mask;
}

UpdateMask maskAnd(const UpdateMask& a, const UpdateMask& b) {
  UpdateMask out{};
  for (int i = 0; i < kStateSize; ++i) out[i] = a[i] && b[i];
  return out;
}

int maskCount(const UpdateMask& mask) {
  int n = 0;
  for (bool b : mask) n += b ? 1 : 0;
  return n;
}

double wrapAngle(double angle) {
  if (!std::isfinite(angle)) return angle;
  angle = std::fmod(angle + M_PI, 2.0 * M_PI);
  if (angle <= 0.0) angle += 2.0 * M_PI;
  return angle - M_PI;
}

Eigen::Vector3d rpyFromQuaternion(const Eigen::Quaterniond& q_in) {
  const Eigen::Quaterniond q = q_in.normalized();
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  const double roll = std::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
  const double s = std::max(-1.0, std::min(1.0, 2.0 * (w * y - z * x)));
  const double pitch = std::asin(s);
  const double yaw = std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
  return Eigen::Vector3d(roll, pitch, yaw);
}

Eigen::Matrix3d rotationFromRpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Quaterniond quaternionFromRpy(double roll, double pitch, double yaw) {
  return Eigen::Quaterniond(rotationFromRpy(roll, pitch, yaw));
}

Eigen::Isometry3d poseFromState(const StateVector& x) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotationFromRpy(x(kRoll), x(kPitch), x(kYaw));
  T.translation() = x.segment<3>(kX);
  return T;
}

}  // namespace localization
}  // namespace cotton_rover
