#pragma once
/// @file pose_smoother.h
/// A complementary filter on the pose the navigator steers on: between two poses the rover's
/// motion is predicted from the encoders (distance) and the measured articulation (curvature of
/// the front half), and the prediction is pulled towards each new pose with time constant
/// `time_constant`.  Real motion passes without lag (the encoders see it); the white noise of a
/// localisation estimate (RTK fixes fused at 5 Hz move the global filter by ~1 cm each) is
/// averaged over ~time_constant, so that it does not dither the articulation relays.  A pose
/// that disagrees with the prediction by more than `reset_distance` (or after a gap) replaces it.
///
/// With `distance` > 0 the pull also scales with the distance driven: per step it is the
/// smaller of dt / time_constant and |ds| / distance, and never below dt / max_time_constant.
/// Slow (a crawl at 5 cm/s with distance 0.1 m: a 2 s time constant) or standing (up to
/// `max_time_constant`), the encoders' prediction is nearly exact and the estimate's centimetre
/// errors would only swing the articulation, and with it the nozzle on the front half, under a
/// boll; at speed (from distance / time_constant up) nothing changes.
#include <limits>

#include "cotton_rover/common/articulated_kinematics.h"

namespace cotton_rover {
namespace control {

class PoseSmoother {
 public:
  /// `time_constant` [s] (0 = off: the measured pose passes through), `reset_distance` [m];
  /// `distance` [m] (0 = the pull depends on time only) and `max_time_constant` [s] as above.
  PoseSmoother(const common::ArticulatedGeometry& geometry, double time_constant, double reset_distance,
               double distance = 0.0, double max_time_constant = 0.0);

  /// The smoothed pose at `time` from the measured `pose`, the odometer [m] and the measured
  /// articulation [rad] (NaN = unknown: straight).  Non-finite input resets.
  common::Pose2D update(double time, const common::Pose2D& pose, double odometer, double articulation);

  void reset() { initialized_ = false; }

 private:
  common::ArticulatedGeometry geometry_;
  double time_constant_;
  double reset_distance_;
  double distance_;
  double max_time_constant_;
  bool initialized_ = false;
  common::Pose2D pose_;
  double time_ = 0.0;
  double odometer_ = 0.0;
};

}  // namespace control
}  // namespace cotton_rover
