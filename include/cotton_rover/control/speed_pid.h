#pragma once
/// @file speed_pid.h
/// Speed control of the hydrostatic drive on encoder speed, and the creep controller that moves
/// the rover by a given distance for picking.
///
/// The PID output is a pump displacement demand u in [-1, 1] (feed-forward v / full_speed plus
/// PID terms, conditional-integration anti-windup, never opposing the set-point's sign: a
/// neutral swashplate already brakes a hydrostatic drive).  The swashplate command adds the
/// dead band: swashplate = sign(u) (d + (1 - d) |u|), so a small demand leaves the no-flow band
/// around the centre (the paper: ~2.5 cm of the 10.16 cm servo travel showed no flow change).

#include <string>
#include <vector>

#include "cotton_rover/common/params.h"

namespace cotton_rover {
namespace control {

/// Speed PID settings (group "pid" of config/navigation.yaml).
struct SpeedPidParams {
  double kp = 0.6;                ///< [1 per m/s]
  double ki = 0.8;                ///< [1 per m]
  double kd = 0.0;                ///< on measured acceleration [1 per m/s^2 = s^2/m]
  double derivative_filter = 0.1; ///< derivative low-pass time constant [s]
  double full_speed = 1.2;        ///< ground speed at full displacement, run throttle [m/s]
  double feed_forward_gain = 1.0; ///< scale of the feed-forward v / full_speed
  double integral_limit = 0.4;    ///< largest integral contribution (fraction of travel)
  double deadband = 0.25;         ///< no-flow band, fraction of half travel each side of centre
  double zero_speed = 0.005;      ///< |set-point| below = stop: neutral swashplate [m/s]
  double throttle_run = 1.0;      ///< engine throttle while enabled, 0..1
  double throttle_idle = 0.0;     ///< engine throttle when disabled, 0..1

  template <class V>
  void visit(V& v) {
    v.number("kp", kp, 0.0, 20.0, "1/(m/s)", "proportional gain on speed error");
    v.number("ki", ki, 0.0, 50.0, "1/m", "integral gain on speed error");
    v.number("kd", kd, 0.0, 10.0, "s^2/m", "derivative gain on measured acceleration");
    v.number("derivative_filter", derivative_filter, 0.0, 5.0, "s",
             "low-pass time constant of the derivative term");
    v.number("full_speed", full_speed, 0.05, 5.0, "m/s",
             "ground speed at full displacement with throttle_run (feed-forward)");
    v.number("feed_forward_gain", feed_forward_gain, 0.0, 2.0, "1",
             "scale of the feed-forward set-point / full_speed");
    v.number("integral_limit", integral_limit, 0.0, 1.0, "1",
             "largest integral contribution, fraction of swashplate travel");
    v.number("deadband", deadband, 0.0, 0.9, "1",
             "swashplate no-flow band, fraction of half travel (sim/paper: 0.0125/0.0508 = 0.25)");
    v.number("zero_speed", zero_speed, 0.0, 0.2, "m/s",
             "set-points below this stop the rover with a neutral swashplate");
    v.number("throttle_run", throttle_run, 0.0, 1.0, "1", "engine throttle while enabled");
    v.number("throttle_idle", throttle_idle, 0.0, 1.0, "1", "engine throttle when disabled");
  }
  std::vector<std::string> validate() const { return common::validateParams(*this); }
};

/// Swashplate command for displacement demand u: 0 when |u| < 1e-4, else
/// sign(u) (deadband + (1 - deadband) |u|), clamped to [-1, 1].
double deadbandCompensate(double u, double deadband);

/// Speed PID with feed-forward, anti-windup and dead-band compensation.  Time is passed in.
class SpeedPid {
 public:
  explicit SpeedPid(const SpeedPidParams& params);

  /// One step: set-point and measured encoder speed [m/s], dt [s] since the last step.
  /// Returns the swashplate command in [-1, 1]; 0 (neutral) for a zero set-point or any
  /// non-finite input (which also resets the controller).
  double update(double setpoint, double measured, double dt);
  void reset();

  double demand() const { return demand_; }      ///< last displacement demand u
  double integral() const { return integral_; }  ///< integral contribution
  const SpeedPidParams& params() const { return params_; }

 private:
  SpeedPidParams params_;
  double integral_ = 0.0;
  double deriv_ = 0.0;
  double last_measured_ = 0.0;
  bool has_last_ = false;
  double demand_ = 0.0;
};

/// Creep settings (group "creep" of config/navigation.yaml).
struct CreepParams {
  double max_speed = 0.15;     ///< [m/s]
  double min_speed = 0.03;     ///< slowest approach speed [m/s]
  double position_gain = 0.5;  ///< approach speed per metre to go [1/s]
  double tolerance = 0.01;     ///< done within this of the target [m] (issue: +-1 cm)
  double stop_lag = 0.5;       ///< distance rolled after a stop command = speed * stop_lag [s]
  double settle_speed = 0.003; ///< standing still below this [m/s]
  double settle_time = 0.4;    ///< standing still this long before judging [s]
  int max_attempts = 5;        ///< approaches (first + corrections) before giving up
  double timeout = 60.0;       ///< give up after this long [s]
  double max_distance = 5.0;   ///< largest creep accepted [m]

  template <class V>
  void visit(V& v) {
    v.number("max_speed", max_speed, 0.01, 1.0, "m/s", "fastest creep speed");
    v.number("min_speed", min_speed, 0.005, 0.5, "m/s", "slowest approach speed");
    v.number("position_gain", position_gain, 0.05, 10.0, "1/s",
             "approach speed = position_gain x distance to go, within [min_speed, max_speed]");
    v.number("tolerance", tolerance, 0.001, 0.2, "m", "final position tolerance");
    v.number("stop_lag", stop_lag, 0.0, 5.0, "s",
             "coasting after a stop command: distance = speed x stop_lag (drive time constant)");
    v.number("settle_speed", settle_speed, 0.0005, 0.1, "m/s", "speed counted as standing still");
    v.number("settle_time", settle_time, 0.0, 10.0, "s", "standstill before judging the position");
    v.integer("max_attempts", max_attempts, 1, 20, "1", "approaches before giving up");
    v.number("timeout", timeout, 1.0, 600.0, "s", "creep fails after this long");
    v.number("max_distance", max_distance, 0.01, 50.0, "m", "largest creep distance accepted");
  }
  std::vector<std::string> validate() const { return common::validateParams(*this); }
};

/// Position loop on encoder distance: approach at a speed proportional to the distance to go
/// (at least min_speed), stop early by the predicted coast, settle, correct at min_speed if
/// outside the tolerance, hold.  The swashplate comes straight from the approach speed through
/// the feed-forward and the dead-band compensation of `drive` (no speed integral to wind up
/// while the servo crosses the dead band); the position loop closes around it.
class Creep {
 public:
  enum class State { kIdle, kMoving, kSettling, kDone, kFailed };

  Creep(const CreepParams& params, const SpeedPidParams& drive);

  /// Start moving by `distance` [m] (+ forward) from encoder distance `odometer` at `time`.
  void start(double distance, double odometer, double time);
  /// One step with encoder distance [m] and speed [m/s]; returns the speed set-point [m/s]
  /// (0 when settling, done or failed).  swashplate() is the matching drive command.
  double update(double odometer, double speed, double time);
  /// Swashplate command of the last update, -1..1 (0 = neutral, braking).
  double swashplate() const { return swashplate_; }
  void cancel() { state_ = State::kIdle; }

  State state() const { return state_; }
  /// Target minus current encoder distance at the last update [m].
  double remaining() const { return remaining_; }
  int attempts() const { return attempts_; }
  const std::string& message() const { return message_; }

 private:
  double command(double speed);

  CreepParams params_;
  SpeedPidParams drive_;
  double swashplate_ = 0.0;
  State state_ = State::kIdle;
  double target_ = 0.0;
  double start_time_ = 0.0;
  double still_since_ = 0.0;
  bool still_ = false;
  double direction_ = 1.0;
  double remaining_ = 0.0;
  int attempts_ = 0;
  std::string message_;
};

}  // namespace control
}  // namespace cotton_rover
