// Complementary filter on the steering pose (see pose_smoother.h).
#include "cotton_rover/control/pose_smoother.h"

#include <algorithm>
#include <cmath>

namespace cotton_rover {
namespace control {

PoseSmoother::PoseSmoother(const common::ArticulatedGeometry& geometry, double time_constant,
                           double reset_distance, double distance, double max_time_constant)
    : geometry_(geometry),
      time_constant_(time_constant),
      reset_distance_(reset_distance),
      distance_(distance),
      max_time_constant_(std::max(max_time_constant, time_constant)) {}

common::Pose2D PoseSmoother::update(double time, const common::Pose2D& pose, double odometer,
                                    double articulation) {
  const bool finite = std::isfinite(time) && std::isfinite(pose.x) && std::isfinite(pose.y) &&
                      std::isfinite(pose.yaw) && std::isfinite(odometer);
  if (!finite || time_constant_ <= 0.0) {
    initialized_ = false;
    return pose;
  }
  const double dt = time - time_;
  if (!initialized_ || dt < 0.0 || dt > 1.0) {
    initialized_ = true;
    pose_ = pose;
    time_ = time;
    odometer_ = odometer;
    return pose_;
  }
  // Predict: the front axle moves ds along an arc of the front half's curvature.
  const double ds = odometer - odometer_;
  const double curvature =
      std::isfinite(articulation) ? common::curvatureFromArticulation(geometry_, articulation) : 0.0;
  const double dyaw = ds * curvature;
  const double mid = pose_.yaw + 0.5 * dyaw;
  pose_.x += ds * std::cos(mid);
  pose_.y += ds * std::sin(mid);
  pose_.yaw = common::wrapAngle(pose_.yaw + dyaw);
  time_ = time;
  odometer_ = odometer;
  // Correct towards the measurement.
  const double ex = pose.x - pose_.x, ey = pose.y - pose_.y;
  const double eyaw = common::wrapAngle(pose.yaw - pose_.yaw);
  if (std::hypot(ex, ey) > reset_distance_ || std::fabs(eyaw) > 0.5) {
    pose_ = pose;
    return pose_;
  }
  double a = dt / time_constant_;
  if (distance_ > 0.0) a = std::max(dt / max_time_constant_, std::min(a, std::fabs(ds) / distance_));
  a = std::min(1.0, a);
  pose_.x += a * ex;
  pose_.y += a * ey;
  pose_.yaw = common::wrapAngle(pose_.yaw + a * eyaw);
  return pose_;
}

}  // namespace control
}  // namespace cotton_rover
