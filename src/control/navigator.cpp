// Navigation state machine core (see navigator.h).
#include "cotton_rover/control/navigator.h"

#include <algorithm>
#include <cmath>

namespace cotton_rover {
namespace control {

const char* navStateName(NavState s) {
  switch (s) {
    case NavState::kIdle: return "IDLE";
    case NavState::kFollowing: return "FOLLOWING";
    case NavState::kPaused: return "PAUSED";
    case NavState::kCreeping: return "CREEPING";
    case NavState::kCreepDone: return "CREEP_DONE";
    case NavState::kFinished: return "FINISHED";
    case NavState::kFault: return "FAULT";
  }
  return "?";
}

Navigator::Navigator(const NavigatorParams& params)
    : params_(params),
      pursuit_(params.geometry, params.pursuit, params.speed),
      pid_(params.pid),
      creep_(params.creep, params.pid),
      smoother_(params.geometry, params.pose_smoothing, params.pose_reset_distance, params.pose_smoothing_distance,
                params.pose_smoothing_max) {}

std::vector<std::string> Navigator::setPath(std::shared_ptr<const Path> path) {
  if (!path) return {"no path given"};
  auto errors = validatePath(*path, params_.geometry, params_.path);
  if (!errors.empty()) return errors;
  pursuit_.setPath(std::move(path));
  state_ = NavState::kIdle;
  message_ = "path loaded";
  creep_.cancel();
  creep_pending_ = false;
  return {};
}

bool Navigator::follow(double max_speed) {
  if (!pursuit_.path()) {
    message_ = "follow refused: no path loaded";
    return false;
  }
  pursuit_.reset();
  pid_.reset();
  creep_.cancel();
  creep_pending_ = false;
  max_speed_ = std::isfinite(max_speed) ? std::max(0.0, max_speed) : 0.0;
  last_steer_time_ = -std::numeric_limits<double>::infinity();
  state_ = NavState::kFollowing;
  message_.clear();
  return true;
}

bool Navigator::pause() {
  if (state_ == NavState::kPaused) return true;
  if (state_ != NavState::kFollowing && state_ != NavState::kCreeping) {
    message_ = std::string("pause refused in ") + navStateName(state_);
    return false;
  }
  creep_.cancel();
  creep_pending_ = false;
  pid_.reset();
  state_ = NavState::kPaused;
  message_.clear();
  return true;
}

bool Navigator::resume(double max_speed) {
  if (state_ == NavState::kFollowing) {  // already following: a new speed limit (crawling)
    if (max_speed > 0.0 && std::isfinite(max_speed)) max_speed_ = max_speed;
    return true;
  }
  if (!pursuit_.path() || (state_ != NavState::kPaused && state_ != NavState::kCreepDone &&
                           state_ != NavState::kFault)) {
    message_ = std::string("resume refused in ") + navStateName(state_);
    return false;
  }
  if (max_speed > 0.0 && std::isfinite(max_speed)) max_speed_ = max_speed;
  pid_.reset();
  creep_.cancel();
  creep_pending_ = false;
  last_steer_time_ = -std::numeric_limits<double>::infinity();
  state_ = NavState::kFollowing;
  message_.clear();
  return true;
}

bool Navigator::creep(double distance, double max_speed) {
  if (!std::isfinite(distance) || std::fabs(distance) > params_.creep.max_distance) {
    message_ = "creep refused: distance " + std::to_string(distance) + " m not finite or above " +
               std::to_string(params_.creep.max_distance) + " m";
    return false;
  }
  if (state_ != NavState::kFollowing && state_ != NavState::kPaused &&
      state_ != NavState::kCreepDone && state_ != NavState::kCreeping) {
    message_ = std::string("creep refused in ") + navStateName(state_);
    return false;
  }
  creep_pending_ = true;
  creep_distance_ = distance;
  creep_max_speed_ = std::isfinite(max_speed) ? std::max(0.0, max_speed) : 0.0;
  pid_.reset();
  state_ = NavState::kCreeping;
  message_.clear();
  return true;
}

void Navigator::stop() {
  pursuit_.setPath(nullptr);
  creep_.cancel();
  creep_pending_ = false;
  pid_.reset();
  state_ = NavState::kIdle;
  message_ = "stopped";
}

void Navigator::enterFault(const std::string& why) {
  state_ = NavState::kFault;
  message_ = why;
  creep_.cancel();
  creep_pending_ = false;
  pid_.reset();
}

NavigatorOutput Navigator::update(const NavigatorInput& in) {
  NavigatorOutput out;
  const bool time_ok = std::isfinite(in.time) && !(std::isfinite(last_time_) && in.time < last_time_);
  const double dt = (time_ok && std::isfinite(last_time_)) ? in.time - last_time_ : 0.0;
  if (time_ok) last_time_ = in.time;

  const bool active = state_ == NavState::kFollowing || state_ == NavState::kPaused ||
                      state_ == NavState::kCreeping || state_ == NavState::kCreepDone;
  const bool pose_finite =
      std::isfinite(in.pose.x) && std::isfinite(in.pose.y) && std::isfinite(in.pose.yaw);
  const bool pose_fresh = pose_finite && std::isfinite(in.pose_time) &&
                          in.time - in.pose_time <= params_.pose_timeout &&
                          in.time - in.pose_time >= -params_.pose_timeout;
  if (active) {
    if (!time_ok) enterFault("time not finite or going backwards");
    else if (!in.drive_ok) enterFault("drive fault: motion not allowed");
    else if (!std::isfinite(in.speed) || !std::isfinite(in.odometer))
      enterFault("non-finite encoder speed or distance");
    else if (state_ == NavState::kFollowing && !pose_fresh)
      enterFault(pose_finite ? "pose stale: " + std::to_string(in.time - in.pose_time) +
                                   " s old (pose_timeout " +
                                   std::to_string(params_.pose_timeout) + " s)"
                             : "pose not finite");
  }

  PursuitInput pin;
  pin.time = in.time;
  if (pose_fresh)
    pin.pose = smoother_.update(in.time, in.pose, in.odometer, in.articulation);
  else {
    smoother_.reset();
    pin.pose = in.pose;
  }
  pin.speed = std::isfinite(in.speed) ? in.speed : 0.0;
  pin.articulation = in.articulation;
  double speed_cmd = 0.0;
  double creep_swash = std::numeric_limits<double>::quiet_NaN();

  if (state_ == NavState::kFollowing) {
    bool due = in.time - last_steer_time_ >= 1.0 / params_.steering_rate - 1e-9;
    // Rate-aware: hold the target until the drive has taken the last one (2 mrad: the
    // firmware's integer milliradians), or the wait times out.
    if (due && params_.wait_for_drive && std::isfinite(in.drive_target) &&
        std::isfinite(last_steer_time_) &&
        std::fabs(in.drive_target - pursuit_.lastArticulationCommand()) > 0.002 &&
        in.time - last_steer_time_ < params_.drive_wait_timeout)
      due = false;
    PursuitResult r;
    if (due) {
      r = pursuit_.update(pin, max_speed_);
      if (r.valid) {
        last_steer_time_ = in.time;
        out.steering_updated = true;
        speed_target_ = r.speed_limit;
      }
    } else {
      r = pursuit_.track(pin);
      r.lookahead = last_.lookahead;
      r.goal = last_.goal;
      r.goal_on_path = last_.goal_on_path;
      r.goal_rover = last_.goal_rover;
      r.curvature_raw = last_.curvature_raw;
      r.speed_limit = last_.speed_limit;
      r.predicted_pose = last_.predicted_pose;
      r.saturated = last_.saturated;
    }
    if (!r.valid) {
      enterFault("cannot follow: " + r.message);
    } else {
      last_ = r;
      if (r.remaining <= params_.goal_tolerance) {
        state_ = NavState::kFinished;
        message_ = "end of path reached";
      } else if (std::fabs(r.cross_track_error) > params_.max_cross_track) {
        enterFault("off the path: cross-track error " + std::to_string(r.cross_track_error) +
                   " m (max_cross_track " + std::to_string(params_.max_cross_track) + " m)");
      } else {
        speed_cmd = speed_target_;
      }
    }
  } else if (state_ == NavState::kCreeping) {
    if (creep_pending_) {
      creep_.start(creep_distance_, in.odometer, in.time);
      creep_pending_ = false;
    }
    speed_cmd = creep_.update(in.odometer, in.speed, in.time);
    creep_swash = creep_.swashplate();
    // A forward creep steers as following does (at the steering rate); holding the articulation
    // of the last follow would drive every creep of a harvest along the same arc off the row.
    if (params_.steer_while_creeping && creep_distance_ > 0.0 && pose_fresh &&
        in.time - last_steer_time_ >= 1.0 / params_.steering_rate - 1e-9) {
      const PursuitResult r = pursuit_.update(pin, max_speed_);
      if (r.valid) {
        last_steer_time_ = in.time;
        out.steering_updated = true;
      }
    }
    if (creep_max_speed_ > 0.0 && std::fabs(speed_cmd) > creep_max_speed_) {
      // Scale the creep's own drive command down to the requested speed limit.
      creep_swash *= std::fabs(deadbandCompensate(creep_max_speed_ / params_.pid.full_speed,
                                                  params_.pid.deadband) /
                               creep_swash);
      speed_cmd = std::copysign(creep_max_speed_, speed_cmd);
    }
    if (creep_.state() == Creep::State::kDone) {
      state_ = NavState::kCreepDone;
      message_ = "creep done, " + std::to_string(creep_.remaining()) + " m from the target";
    } else if (creep_.state() == Creep::State::kFailed) {
      enterFault("creep failed: " + creep_.message());
      speed_cmd = 0.0;
      creep_swash = 0.0;
    }
  }
  // Keep the status current while not steering (paused, creeping, done) when the pose is good.
  if (state_ != NavState::kFollowing && pursuit_.path() && pose_finite && time_ok) {
    PursuitResult r = pursuit_.track(pin);
    if (r.valid) {
      r.lookahead = last_.lookahead;
      last_ = r;
    }
  }
  return finish(std::move(out), speed_cmd, creep_swash, dt,
                std::isfinite(in.speed) ? in.speed : 0.0);
}

NavigatorOutput Navigator::finish(NavigatorOutput out, double speed_cmd, double creep_swash,
                                  double dt, double measured_speed) {
  const bool moving_state = state_ == NavState::kFollowing || state_ == NavState::kPaused ||
                            state_ == NavState::kCreeping || state_ == NavState::kCreepDone;
  DriveCommandOut& c = out.command;
  if (moving_state) {
    c.enable = true;
    c.throttle = params_.pid.throttle_run;
    c.articulation = pursuit_.lastArticulationCommand();
    c.speed_setpoint = std::isfinite(speed_cmd) ? speed_cmd : 0.0;
    // The PID runs every step; a zero set-point gives a neutral (braking) swashplate.  While
    // creeping the creep's position loop drives the swashplate itself.
    if (std::isfinite(creep_swash)) {
      pid_.reset();
      c.swashplate = creep_swash;
    } else {
      c.swashplate = pid_.update(c.speed_setpoint, measured_speed, dt);
    }
    const bool finite = std::isfinite(c.throttle) && std::isfinite(c.swashplate) &&
                        std::isfinite(c.articulation) && std::isfinite(c.speed_setpoint);
    if (!finite) {
      enterFault("non-finite drive command suppressed");
      c = DriveCommandOut();
    }
  } else {
    pid_.reset();
    c.throttle = params_.pid.throttle_idle;
  }
  out.pursuit = last_;
  NavigationStatusOut& s = out.status;
  s.state = state_;
  s.message = message_;
  if (pursuit_.path()) {
    s.path_length = pursuit_.path()->length();
    s.closest_point = static_cast<uint32_t>(last_.closest_point);
    s.segment_type = last_.segment_type;
    s.segment_index = static_cast<uint32_t>(std::max(0, last_.segment_index));
    s.progress = last_.progress;
    s.cross_track_error = last_.cross_track_error;
    s.heading_error = last_.heading_error;
    s.lookahead = last_.lookahead;
  }
  s.curvature = common::curvatureFromArticulation(params_.geometry, c.articulation);
  s.articulation_command = c.articulation;
  s.speed_command = c.speed_setpoint;
  return out;
}

std::shared_ptr<const Path> configuredPath(const NavigationConfig& cfg, const std::string& config_dir,
                                           std::string* description) {
  if (cfg.path_source == "field") {
    if (description) *description = "generated from field/*";
    return std::make_shared<Path>(
        generateFieldPath(cfg.field, cfg.navigator.geometry, cfg.navigator.path.curvature_window));
  }
  std::string file = cfg.path_file;
  if (!file.empty() && file[0] != '/') file = config_dir + "/" + file;
  if (description) *description = file;
  return std::make_shared<Path>(loadPath(file, cfg.navigator.geometry, cfg.navigator.path));
}

}  // namespace control
}  // namespace cotton_rover
