#pragma once
/// @file state.h
/// State layout, measurement type and rejection reasons shared by the localisation cores.
///
/// The state is robot_localization's 15-vector: pose (x y z roll pitch yaw) in the world frame,
/// velocity (vx vy vz vroll vpitch vyaw) and linear acceleration (ax ay az) in base_link.

#include <Eigen/Dense>

#include <array>
#include <limits>
#include <string>
#include <vector>

namespace cotton_rover {
namespace localization {

/// Index of each state variable (robot_localization order).
enum StateIndex : int {
  kX = 0, kY, kZ, kRoll, kPitch, kYaw,
  kVx, kVy, kVz, kVroll, kVpitch, kVyaw,
  kAx, kAy, kAz,
  kStateSize
};

using StateVector = Eigen::Matrix<double, kStateSize, 1>;
using StateMatrix = Eigen::Matrix<double, kStateSize, kStateSize>;
/// Which state variables a measurement feeds (robot_localization's `sensor_config`).
using UpdateMask = std::array<bool, kStateSize>;

/// Why a measurement (or one part of it) was not fused.  kAccepted means it was.
enum class RejectReason {
  kAccepted = 0,
  kNotFinite,       ///< NaN or inf in a fused value
  kBadCovariance,   ///< NaN/inf or non-positive variance of a fused value
  kOutOfOrder,      ///< stamp older than the filter time (beyond the tolerance)
  kStale,           ///< stamp too old with respect to the newest data
  kGated,           ///< Mahalanobis distance above the threshold
  kNoFix,           ///< GPS without a fix
  kNotReady,        ///< needed input missing (e.g. navsat transform not initialised yet)
  kNotProvided,     ///< the message flags the data as absent (covariance[0] = -1)
  kDisabled,        ///< sensor or filter not configured to use it
  kEmpty,           ///< nothing left to fuse after masking
};

/// Short stable name of a reason ("accepted", "not_finite", ...), for logs and diagnostics.
const char* reasonName(RejectReason reason);

/// A measurement in state space: only the masked entries of `z` and `covariance` are used.
struct Measurement {
  double stamp = 0.0;                 ///< [s]
  StateVector z = StateVector::Zero();
  StateMatrix covariance = StateMatrix::Zero();
  UpdateMask mask{};                  ///< all false by default
  double mahalanobis_threshold = std::numeric_limits<double>::infinity();  ///< [sigma]
};

/// Mask from a list of 15 numbers (0 = off, anything else = on); all-false if the size is wrong.
UpdateMask maskFromNumbers(const std::vector<double>& values);
/// Element-wise AND of two masks.
UpdateMask maskAnd(const UpdateMask& a, const UpdateMask& b);
/// Number of true entries.
int maskCount(const UpdateMask& mask);

/// Wrap an angle to (-pi, pi].
double wrapAngle(double angle);
/// Roll, pitch, yaw (ZYX, as tf2's getRPY) of a rotation.
Eigen::Vector3d rpyFromQuaternion(const Eigen::Quaterniond& q);
/// Rotation from roll, pitch, yaw (R = Rz(yaw) Ry(pitch) Rx(roll)).
Eigen::Matrix3d rotationFromRpy(double roll, double pitch, double yaw);
Eigen::Quaterniond quaternionFromRpy(double roll, double pitch, double yaw);
/// Pose of base_link in the world frame from a state vector.
Eigen::Isometry3d poseFromState(const StateVector& x);

}  // namespace localization
}  // namespace cotton_rover
