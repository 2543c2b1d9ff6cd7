#pragma once
/// @file navigator.h
/// The ROS-free core of the `navigation` node: a state machine over path following (pure
/// pursuit + speed PID), pause / resume, creep and stop, producing the drive command and the
/// NavigationStatus fields.  Time is passed in; non-finite input never produces motion; every
/// output is checked finite.
///
/// States (cotton_rover/NavigationStatus): IDLE -follow-> FOLLOWING -pause-> PAUSED -resume->
/// FOLLOWING; FOLLOWING/PAUSED/CREEP_DONE -creep-> CREEPING -> CREEP_DONE; FOLLOWING -> FINISHED
/// at the end of the path; any moving state -> FAULT on a stale or non-finite pose, a drive
/// fault, a failed creep or a rover far off the path; stop -> IDLE (drops the path).

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "cotton_rover/common/articulated_kinematics.h"
#include "cotton_rover/common/params.h"
#include "cotton_rover/control/field_path.h"
#include "cotton_rover/control/path.h"
#include "cotton_rover/control/pose_smoother.h"
#include "cotton_rover/control/pure_pursuit.h"
#include "cotton_rover/control/speed_pid.h"

namespace cotton_rover {
namespace control {

/// Navigation states; values match cotton_rover/NavigationStatus.
enum class NavState : uint8_t {
  kIdle = 0,
  kFollowing = 1,
  kPaused = 2,
  kCreeping = 3,
  kCreepDone = 4,
  kFinished = 5,
  kFault = 6,
};
const char* navStateName(NavState s);

/// Everything the navigator needs; groups as in config/navigation.yaml.
struct NavigatorParams {
  common::ArticulatedGeometry geometry;
  PathCheckParams path;
  PurePursuitParams pursuit;
  SpeedProfileParams speed;
  SpeedPidParams pid;
  CreepParams creep;
  double steering_rate = 5.0;     ///< pure pursuit update rate [Hz] (the paper's "ROS rate")
  double pose_timeout = 0.5;      ///< pose older than this while following = fault [s]
  double goal_tolerance = 0.15;   ///< finished within this of the path end [m]
  double max_cross_track = 1.5;   ///< farther off the path = fault [m]
  /// Complementary filter of the steering pose with the encoders (PoseSmoother) [s]; 0 = off.
  double pose_smoothing = 0.0;
  double pose_reset_distance = 0.3;  ///< a pose this far from the smoothed one replaces it [m]
  /// Below pose_smoothing_distance / pose_smoothing [m/s] the smoothing's time constant grows to
  /// pose_smoothing_distance / speed, up to pose_smoothing_max (PoseSmoother) [m]; 0 = off.
  double pose_smoothing_distance = 0.0;
  double pose_smoothing_max = 5.0;   ///< the longest time constant, slow or standing [s]
  bool steer_while_creeping = true;  ///< forward creeps run pure pursuit (false: hold the articulation)
  /// Rate-aware steering: a new articulation target only once the drive reports the last one
  /// as its target (NavigatorInput::drive_target), at most `drive_wait_timeout` later.
  bool wait_for_drive = false;
  double drive_wait_timeout = 1.0;  ///< [s]

  template <class V>
  void visit(V& v) {
    v.group("geometry", geometry);
    v.group("path", path);
    v.group("pursuit", pursuit);
    v.group("speed", speed);
    v.group("pid", pid);
    v.group("creep", creep);
    v.number("steering_rate", steering_rate, 0.2, 100.0, "Hz",
             "pure pursuit update rate (paper: 10 Hz oscillated, 1-3 Hz tracked)");
    v.number("pose_timeout", pose_timeout, 0.02, 10.0, "s",
             "a pose older than this while following stops the rover (FAULT)");
    v.number("goal_tolerance", goal_tolerance, 0.01, 5.0, "m",
             "FINISHED when the closest point is this close to the path end");
    v.number("max_cross_track", max_cross_track, 0.1, 20.0, "m",
             "cross-track error beyond this stops the rover (FAULT)");
    v.number("pose_smoothing", pose_smoothing, 0.0, 10.0, "s",
             "time constant of the steering pose's complementary filter with the encoders; 0 = off");
    v.number("pose_reset_distance", pose_reset_distance, 0.01, 10.0, "m",
             "a pose this far from the smoothed one replaces it");
    v.number("pose_smoothing_distance", pose_smoothing_distance, 0.0, 10.0, "m",
             "slower than this / pose_smoothing, the smoothing's time constant is this / speed (the "
             "pose pulled by 1/this per metre driven), up to pose_smoothing_max; 0 = time only");
    v.number("pose_smoothing_max", pose_smoothing_max, 0.01, 60.0, "s",
             "with pose_smoothing_distance: the longest time constant (slow or standing)");
    v.flag("steer_while_creeping", steer_while_creeping,
           "forward creeps steer by pure pursuit; false = hold the last articulation command");
    v.flag("wait_for_drive", wait_for_drive,
           "send a new articulation target only when the drive reports the last one as its "
           "target (DriveStatus.articulation_target): never faster than the drive takes them");
    v.number("drive_wait_timeout", drive_wait_timeout, 0.05, 10.0, "s",
             "with wait_for_drive: steer anyway after waiting this long for the drive");
  }
  std::vector<std::string> validate() const { return common::validateParams(*this); }
};

/// Encoder calibration the navigation node turns DriveStatus ticks into the odometer with
/// (group "encoder" of config/navigation.yaml; same values as config/wheel_odometry.yaml).
struct EncoderParams {
  double ticks_per_revolution = 4096.0;  ///< counts per wheel revolution (4 x 1024 pulses)
  double wheel_circumference = 1.9151;   ///< [m] (paper)

  template <class V>
  void visit(V& v) {
    v.number("ticks_per_revolution", ticks_per_revolution, 1.0, 1e6, "counts/rev",
             "encoder counts per wheel revolution (x4 quadrature of 1024 pulses)");
    v.number("wheel_circumference", wheel_circumference, 0.1, 10.0, "m",
             "front wheel rolling circumference (paper: 1.9151)");
  }
  std::vector<std::string> validate() const { return common::validateParams(*this); }

  /// Odometer [m] from the two front wheels' cumulative counts (their mean).
  double odometer(int32_t left_ticks, int32_t right_ticks) const {
    return 0.5 * (static_cast<double>(left_ticks) + static_cast<double>(right_ticks)) /
           ticks_per_revolution * wheel_circumference;
  }
};

/// Everything in config/navigation.yaml (the navigation node's private parameters).
struct NavigationConfig {
  double update_rate = 20.0;              ///< node loop and speed PID rate [Hz]
  std::string path_source = "file";       ///< file | field
  std::string path_file = "paths/paper_field.path";  ///< relative to the package's config/
  std::string pose_topic = "ground_truth/odom";  ///< nav_msgs/Odometry of base_link in map
  FieldDescription field;                 ///< used when path_source = field
  EncoderParams encoder;                  ///< DriveStatus ticks -> odometer
  NavigatorParams navigator;              ///< flattened into the top level

  template <class V>
  void visit(V& v) {
    v.number("update_rate", update_rate, 1.0, 200.0, "Hz", "control loop and speed PID rate");
    v.text("path_source", path_source, {"file", "field"},
           "follow path_file, or a path generated from `field`");
    v.text("path_file", path_file, {}, "path file; relative paths are under the package config/");
    v.text("pose_topic", pose_topic, {},
           "nav_msgs/Odometry pose of base_link in map (ground_truth/odom until localisation "
           "runs, then /odometry/global)");
    v.group("field", field);
    v.group("encoder", encoder);
    navigator.visit(v);
  }
  std::vector<std::string> validate() const { return common::validateParams(*this); }
};

/// The path `cfg` names: `path_file` (relative names are under `config_dir`, the package's
/// config/) or, with path_source "field", one generated from `cfg.field`.  Throws PathError
/// listing every problem.  `description` (optional) says which.
std::shared_ptr<const Path> configuredPath(const NavigationConfig& cfg, const std::string& config_dir,
                                           std::string* description = nullptr);

/// One control step's inputs.
struct NavigatorInput {
  double time = 0.0;          ///< now [s] (sim or wall time, never read by the core)
  common::Pose2D pose;        ///< base_link in the path frame (map) [m, rad]
  double pose_time = -std::numeric_limits<double>::infinity();  ///< stamp of `pose` [s]
  double speed = 0.0;         ///< encoder ground speed [m/s], + forward
  double odometer = 0.0;      ///< cumulative signed encoder distance [m]
  double articulation = std::numeric_limits<double>::quiet_NaN();  ///< measured [rad], NaN=none
  bool drive_ok = true;       ///< drive reports motion allowed and no fault
  /// Articulation target the drive reports it is working on [rad]; NaN = unknown (no waiting).
  double drive_target = std::numeric_limits<double>::quiet_NaN();
};

/// cotton_rover/DriveCommand without the header.
struct DriveCommandOut {
  bool enable = false;
  double throttle = 0.0;        ///< 0..1
  double swashplate = 0.0;      ///< -1..1
  double articulation = 0.0;    ///< target [rad]
  double speed_setpoint = 0.0;  ///< [m/s]
};

/// cotton_rover/NavigationStatus without the header.
struct NavigationStatusOut {
  NavState state = NavState::kIdle;
  SegmentType segment_type = SegmentType::kRow;
  uint32_t segment_index = 0;
  uint32_t closest_point = 0;
  double progress = 0.0;
  double path_length = 0.0;
  double cross_track_error = 0.0;
  double heading_error = 0.0;
  double lookahead = 0.0;
  double curvature = 0.0;
  double articulation_command = 0.0;
  double speed_command = 0.0;
  std::string message;
};

struct NavigatorOutput {
  DriveCommandOut command;
  NavigationStatusOut status;
  PursuitResult pursuit;        ///< last steering result (goal points for rviz markers)
  bool steering_updated = false;  ///< pure pursuit ran in this step
};

/// Navigation state machine.  Commands take effect at the next update().
class Navigator {
 public:
  explicit Navigator(const NavigatorParams& params);

  /// Validate and load a path (state -> IDLE).  Returns the validation errors; on errors the
  /// previous path is kept.
  std::vector<std::string> setPath(std::shared_ptr<const Path> path);
  const std::shared_ptr<const Path>& path() const { return pursuit_.path(); }

  /// FOLLOW: from the closest aligned point.  `max_speed` > 0 caps the speed.  False (and a
  /// message) without a path.
  bool follow(double max_speed = 0.0);
  /// PAUSE: stop and hold, keeping the progress.  Valid while FOLLOWING or CREEPING.
  bool pause();
  /// RESUME: continue following after PAUSE, CREEP_DONE or FAULT (progress kept); while
  /// FOLLOWING, a new `max_speed` > 0 replaces the speed cap (the harvest crawl sets its speed so).
  bool resume(double max_speed = 0.0);
  /// CREEP: move by `distance` [m] along the encoder (+ forward), then CREEP_DONE.
  bool creep(double distance, double max_speed = 0.0);
  /// STOP: stop and drop the path (-> IDLE).
  void stop();

  /// One control step.
  NavigatorOutput update(const NavigatorInput& in);

  NavState state() const { return state_; }
  const std::string& message() const { return message_; }
  const NavigatorParams& params() const { return params_; }

 private:
  void enterFault(const std::string& why);
  NavigatorOutput finish(NavigatorOutput out, double speed_cmd, double creep_swash, double dt,
                         double measured_speed);

  NavigatorParams params_;
  PurePursuit pursuit_;
  SpeedPid pid_;
  Creep creep_;
  PoseSmoother smoother_;
  NavState state_ = NavState::kIdle;
  std::string message_;
  double max_speed_ = 0.0;
  double last_time_ = std::numeric_limits<double>::quiet_NaN();
  double last_steer_time_ = -std::numeric_limits<double>::infinity();
  bool creep_pending_ = false;
  double creep_distance_ = 0.0;
  double creep_max_speed_ = 0.0;
  double speed_target_ = 0.0;
  PursuitResult last_;
};

}  // namespace control
}  // namespace cotton_rover
