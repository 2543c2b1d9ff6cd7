// Wheel odometry from encoder ticks and articulation (see wheel_odometry.h).
#include "cotton_rover/common/wheel_odometry.h"

#include <cmath>

namespace cotton_rover {
namespace common {

WheelOdometry::WheelOdometry(const WheelOdometryParams& params) : params_(params) {}

namespace {
// Difference of two wrapping 32-bit counters.
int64_t tickDelta(int32_t now, int32_t before) {
  return static_cast<int32_t>(static_cast<uint32_t>(now) - static_cast<uint32_t>(before));
}
}  // namespace

WheelOdometry::Result WheelOdometry::update(double stamp, int32_t left_ticks, int32_t right_ticks,
                                            double articulation, WheelTwist& out) {
  if (!std::isfinite(stamp) || !std::isfinite(articulation)) return Result::kNotFinite;
  if (have_last_ && stamp <= last_stamp_) return Result::kOutOfOrder;
  const bool first = !have_last_;
  const bool gap = have_last_ && stamp - last_stamp_ > params_.max_interval;
  const double dt = stamp - last_stamp_;
  const int64_t dl = tickDelta(left_ticks, last_left_);
  const int64_t dr = tickDelta(right_ticks, last_right_);
  const double gamma0 = last_articulation_;
  have_last_ = true;
  last_stamp_ = stamp;
  last_left_ = left_ticks;
  last_right_ = right_ticks;
  last_articulation_ = articulation;
  if (first) return Result::kFirst;
  if (gap) return Result::kRestarted;

  const double metres_per_tick = params_.wheel_circumference / params_.ticks_per_revolution;
  const double left = dl * metres_per_tick, right = dr * metres_per_tick;
  const double ds = 0.5 * (left + right);
  distance_ += ds;
  out.stamp = stamp;
  out.speed = ds / dt;
  if (params_.yaw_rate_source == "differential") {
    out.yaw_rate = (right - left) / params_.track / dt;
  } else {
    const double gamma = 0.5 * (gamma0 + articulation);
    out.yaw_rate = frontYawRate(params_.geometry, out.speed, gamma, (articulation - gamma0) / dt);
  }
  out.distance = distance_;
  if (!std::isfinite(out.speed) || !std::isfinite(out.yaw_rate)) return Result::kNotFinite;
  return Result::kOk;
}

}  // namespace common
}  // namespace cotton_rover
