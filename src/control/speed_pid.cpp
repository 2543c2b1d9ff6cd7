// Speed PID and creep controller (see speed_pid.h).
#include "cotton_rover/control/speed_pid.h"

#include <algorithm>
#include <cmath>

namespace cotton_rover {
namespace control {

double deadbandCompensate(double u, double deadband) {
  if (!std::isfinite(u) || std::fabs(u) < 1e-4) return 0.0;
  const double mag = std::min(1.0, deadband + (1.0 - deadband) * std::fabs(u));
  return u > 0.0 ? mag : -mag;
}

SpeedPid::SpeedPid(const SpeedPidParams& params) : params_(params) {}

void SpeedPid::reset() {
  integral_ = 0.0;
  deriv_ = 0.0;
  has_last_ = false;
  demand_ = 0.0;
}

double SpeedPid::update(double setpoint, double measured, double dt) {
  if (!std::isfinite(setpoint) || !std::isfinite(measured) || !std::isfinite(dt) || dt < 0.0) {
    reset();
    return 0.0;
  }
  if (std::fabs(setpoint) < params_.zero_speed) {
    // Stop: neutral swashplate (the hydrostatic drive brakes); forget the integral.
    reset();
    last_measured_ = measured;
    has_last_ = true;
    return 0.0;
  }
  const double error = setpoint - measured;
  const double ff = params_.feed_forward_gain * setpoint / params_.full_speed;
  if (has_last_ && dt > 0.0) {
    const double raw = -(measured - last_measured_) / dt;  // derivative on measurement
    const double a = params_.derivative_filter > 0.0 ? dt / (params_.derivative_filter + dt) : 1.0;
    deriv_ += a * (raw - deriv_);
  }
  last_measured_ = measured;
  has_last_ = true;
  // Output range: never against the set-point's direction.
  const double lo = setpoint > 0.0 ? 0.0 : -1.0;
  const double hi = setpoint > 0.0 ? 1.0 : 0.0;
  const double fixed = ff + params_.kp * error + params_.kd * deriv_;
  // Conditional integration: integrate unless the output is saturated in the error's direction.
  const double trial = std::clamp(integral_ + params_.ki * error * dt, -params_.integral_limit,
                                  params_.integral_limit);
  const double u_trial = fixed + trial;
  const bool winding = (u_trial > hi && error > 0.0) || (u_trial < lo && error < 0.0);
  if (!winding) integral_ = trial;
  demand_ = std::clamp(fixed + integral_, lo, hi);
  return deadbandCompensate(demand_, params_.deadband);
}

// ---------------------------------------------------------------------------------------------
Creep::Creep(const CreepParams& params, const SpeedPidParams& drive)
    : params_(params), drive_(drive) {}

double Creep::command(double speed) {
  swashplate_ = deadbandCompensate(
      std::clamp(drive_.feed_forward_gain * speed / drive_.full_speed, -1.0, 1.0), drive_.deadband);
  return speed;
}

void Creep::start(double distance, double odometer, double time) {
  message_.clear();
  if (!std::isfinite(distance) || !std::isfinite(odometer) || !std::isfinite(time) ||
      std::fabs(distance) > params_.max_distance) {
    state_ = State::kFailed;
    message_ = "creep distance not finite or above max_distance";
    return;
  }
  target_ = odometer + distance;
  remaining_ = distance;
  start_time_ = time;
  attempts_ = 1;
  direction_ = distance >= 0.0 ? 1.0 : -1.0;
  still_ = false;
  state_ = std::fabs(distance) <= 0.25 * params_.tolerance ? State::kSettling : State::kMoving;
}

double Creep::update(double odometer, double speed, double time) {
  swashplate_ = 0.0;
  if (state_ == State::kIdle || state_ == State::kDone || state_ == State::kFailed) return 0.0;
  if (!std::isfinite(odometer) || !std::isfinite(speed) || !std::isfinite(time)) {
    state_ = State::kFailed;
    message_ = "non-finite encoder distance, speed or time";
    return 0.0;
  }
  remaining_ = target_ - odometer;
  if (time - start_time_ > params_.timeout) {
    state_ = State::kFailed;
    message_ = "creep timed out " + std::to_string(remaining_) + " m from the target";
    return 0.0;
  }
  if (state_ == State::kMoving) {
    // Where the rover would come to rest if the swashplate went neutral now.
    const double r_pred = (remaining_ - speed * params_.stop_lag) * direction_;
    if (r_pred <= 0.25 * params_.tolerance) {
      state_ = State::kSettling;
      still_ = false;
    } else {
      const double v = std::clamp(params_.position_gain * std::fabs(remaining_),
                                  params_.min_speed, params_.max_speed);
      return command(direction_ * v);
    }
  }
  // Settling: neutral until standing still for settle_time, then judge.
  if (std::fabs(speed) > params_.settle_speed) {
    still_ = false;
    return 0.0;
  }
  if (!still_) {
    still_ = true;
    still_since_ = time;
  }
  if (time - still_since_ < params_.settle_time) return 0.0;
  // Aim for half the tolerance while corrections are left; accept the tolerance at the end.
  const bool last = attempts_ >= params_.max_attempts;
  if (std::fabs(remaining_) <= (last ? 1.0 : 0.5) * params_.tolerance) {
    state_ = State::kDone;
    return 0.0;
  }
  if (last) {
    state_ = State::kFailed;
    message_ = "creep stopped " + std::to_string(remaining_) + " m from the target after " +
               std::to_string(attempts_) + " attempts";
    return 0.0;
  }
  ++attempts_;
  direction_ = remaining_ >= 0.0 ? 1.0 : -1.0;
  state_ = State::kMoving;
  return command(direction_ * params_.min_speed);
}

}  // namespace control
}  // namespace cotton_rover
