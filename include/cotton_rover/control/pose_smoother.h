#pragma once
/// @file pose_smoother.h
/// A complementary filter on the pose the navigator steers on: between two poses the rover's
/// motion is predicted from the encoders (distance) and the measured articulation (curvature of
/// the front half), and the prediction is pulled towards each new pose with time constant
/// `time_constant`.  Real motion passes without lag (the encoders see it); the white noise of a
/// localisation estimate (RTK fixes fused at 5 Hz move the global filter by ~1 cm each) is
/// averaged over ~time_constant, so that it does not dither the articulation relays.  A pose
/// that disagrees with the prediction by more than `reset_distance` (or after a gap) replaces it.
#include <limits>

#include "cotton_rover/common/articulated_kinematics.h"

namespace cotton_rover {
namespace control {

class PoseSmoother {
 public:
  /// `time_constant` [s] (0 = off: the measured pose passes through), `reset_distance` [m].
  PoseSmoother(const common::ArticulatedGeometry& geometry, double time_constant, double reset_distance);

  /// The smoothed pose at `time` from the measured `pose`, the odometer [m] and the measured
  /// articulation [rad] (NaN = unknown: straight).  Non-finite input resets.
  common::Pose2D update(double time, const common::Pose2D& pose, double odometer, double articulation);

  void reset() { initialized_ = false; }

 private:
  common::ArticulatedGeometry geometry_;
  double time_constant_;
  double reset_distance_;
  bool initialized_ = false;
  common::Pose2D pose_;
  double time_ = 0.0;
  double odometer_ = 0.0;
};

}  // namespace control
}  // namespace cotton_rover
