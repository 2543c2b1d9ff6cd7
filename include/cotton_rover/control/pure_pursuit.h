#pragma once
/// @file pure_pursuit.h
/// The paper's modified pure pursuit for the centre-articulated rover (Fue et al., eqs. 2-11),
/// plus a speed profile regulated by the path curvature and the articulation rate.
///
/// One update follows the paper's six steps on the pose of base_link (front axle centre):
///  1. current pose (given; optionally predicted forward by the actuator delay),
///  2. closest path point, searched in a window around the last one so it never jumps across
///     to a neighbouring row,
///  3. goal at look-ahead L along the path, pushed K * path error further from the rover's side
///     of the path (eq. 11),
///  4. goal into the rover frame (REP-103: x forward, y left),
///  5. curvature C = 2 y / (x^2 + y^2) (eq. 4 with the lateral offset y; x^2 + y^2 = L^2 when the
///     goal is exactly L away),
///  6. articulation gamma = 2 atan(Lf C) for equal halves (common::articulationFromCurvature,
///     the general form otherwise), clamped to the articulation limit.
/// docs/steering.md derives step 6 from eq. (7) and shows where eqs. (8)-(9) go wrong.

#include <cstddef>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cotton_rover/common/articulated_kinematics.h"
#include "cotton_rover/common/params.h"
#include "cotton_rover/control/path.h"

namespace cotton_rover {
namespace control {

/// Pure pursuit settings (group "pursuit" of config/navigation.yaml).
struct PurePursuitParams {
  double lookahead_base = 1.0;     ///< look-ahead at standstill [m]
  double lookahead_gain = 1.0;     ///< look-ahead added per unit speed [m per m/s = s]
  double lookahead_min = 1.0;      ///< [m]
  double lookahead_max = 3.5;      ///< [m] (paper: 3 m tracked, 1 m oscillated)
  double path_error_gain = 1.5;    ///< K of eq. (11) (paper: 1.5)
  double search_ahead = 3.0;       ///< closest-point window ahead of the last one [m]
  double search_behind = 1.0;      ///< closest-point window behind the last one [m]
  double acquire_distance = 3.0;   ///< farthest the rover may start from the path [m]
  double acquire_heading = 1.5708; ///< start only on path parts within this heading error [rad]
  double articulation_rate = 0.15; ///< modelled hydraulic swing rate [rad/s] (sim estimate)
  double prediction_time = 0.5;    ///< predict the pose this far ahead [s]; 0 = off

  template <class V>
  void visit(V& v) {
    v.number("lookahead_base", lookahead_base, 0.2, 20.0, "m", "look-ahead at standstill");
    v.number("lookahead_gain", lookahead_gain, 0.0, 30.0, "s", "look-ahead added per m/s");
    v.number("lookahead_min", lookahead_min, 0.2, 20.0, "m", "smallest look-ahead");
    v.number("lookahead_max", lookahead_max, 0.2, 20.0, "m", "largest look-ahead");
    v.number("path_error_gain", path_error_gain, 0.0, 10.0, "1",
             "K of eq. (11): goal pushed K x path error towards the path (paper: 1.5)");
    v.number("search_ahead", search_ahead, 0.1, 50.0, "m",
             "closest-point search window ahead of the last closest point");
    v.number("search_behind", search_behind, 0.0, 50.0, "m",
             "closest-point search window behind the last closest point");
    v.number("acquire_distance", acquire_distance, 0.1, 100.0, "m",
             "farthest the rover may be from the path when following starts");
    v.number("acquire_heading", acquire_heading, 0.1, 3.1416, "rad",
             "at start only path parts within this heading difference are considered");
    v.number("articulation_rate", articulation_rate, 0.005, 5.0, "rad/s",
             "modelled articulation swing rate (prediction, speed limit)");
    v.number("prediction_time", prediction_time, 0.0, 5.0, "s",
             "actuator delay the pose is predicted over; 0 = no prediction");
  }
  std::vector<std::string> validate() const { return common::validateParams(*this); }
};

/// Speed profile settings (group "speed" of config/navigation.yaml).
struct SpeedProfileParams {
  double cruise_speed = 0.4;       ///< speed on straight rows [m/s]
  double turn_speed = 0.2;         ///< speed at the articulation limit's curvature [m/s]
  double min_speed = 0.08;         ///< never slower while following [m/s]
  double preview_distance = 4.0;   ///< curvature looked at ahead [m]
  double end_deceleration = 0.1;   ///< braking towards the end of the path [m/s^2]
  bool articulation_rate_limit = true;  ///< slow down so the articulation can swing in time

  template <class V>
  void visit(V& v) {
    v.number("cruise_speed", cruise_speed, 0.01, 3.0, "m/s", "speed on straight path");
    v.number("turn_speed", turn_speed, 0.01, 3.0, "m/s",
             "speed at the curvature of the articulation limit");
    v.number("min_speed", min_speed, 0.01, 1.0, "m/s", "slowest following speed");
    v.number("preview_distance", preview_distance, 0.0, 50.0, "m",
             "path ahead whose curvature sets the speed");
    v.number("end_deceleration", end_deceleration, 0.01, 5.0, "m/s^2",
             "deceleration towards the end of the path");
    v.flag("articulation_rate_limit", articulation_rate_limit,
           "limit speed so the modelled articulation rate can follow the curvature ahead");
  }
  std::vector<std::string> validate() const { return common::validateParams(*this); }
};

/// Closest point on a path.
struct ClosestPoint {
  bool found = false;
  double s = 0.0;               ///< arc length (may be < 0 or > length beyond the ends) [m]
  size_t segment = 0;           ///< segment [i, i+1]
  double cross_track = 0.0;     ///< signed distance, + = point left of the path [m]
  double distance = std::numeric_limits<double>::infinity();  ///< |cross_track| or to the end
};

/// Closest point of `path` to `p` among segments overlapping arc lengths [s_from, s_to];
/// with `heading` finite and `max_heading_error` < pi only segments whose direction is within
/// that of `heading` count.  Beyond either end the end segment is extended.
ClosestPoint closestPoint(const Path& path, const Eigen::Vector2d& p, double s_from,
                          double s_to, double heading = std::numeric_limits<double>::quiet_NaN(),
                          double max_heading_error = M_PI);

/// Map point into the frame of `pose` (x forward, y left).
Eigen::Vector2d toRoverFrame(const common::Pose2D& pose, const Eigen::Vector2d& p);

/// Curvature of the arc through the rover (tangent to its heading) and `goal_rover`
/// (rover frame): C = 2 y / (x^2 + y^2) [1/m]; 0 for a goal at the rover.
double pursuitCurvature(const Eigen::Vector2d& goal_rover);

/// Pose after `dt` [s] at speed v while the articulation swings from gamma at `rate` [rad/s]
/// towards `gamma_target` (then holds): the actuator-delay prediction.
common::Pose2D predictPose(const common::ArticulatedGeometry& g, const common::Pose2D& pose,
                           double v, double gamma, double gamma_target, double rate, double dt);

/// Inputs of one pure pursuit update.
struct PursuitInput {
  double time = 0.0;            ///< [s]
  common::Pose2D pose;          ///< base_link in the path's (map) frame
  double speed = 0.0;           ///< measured ground speed [m/s], + forward
  double articulation = std::numeric_limits<double>::quiet_NaN();  ///< measured [rad], NaN = model
};

/// Result of one update (everything the status and the rviz markers need).
struct PursuitResult {
  bool valid = false;
  std::string message;           ///< why not valid
  size_t closest_point = 0;      ///< index of the nearest path point
  double progress = 0.0;         ///< arc length of the closest point, clamped to [0, length] [m]
  double along = 0.0;            ///< unclamped arc length (> length past the end) [m]
  double remaining = 0.0;        ///< length - along [m]
  double cross_track_error = 0.0;  ///< + = rover left of the path [m]
  double heading_error = 0.0;    ///< rover yaw - path heading [rad]
  SegmentType segment_type = SegmentType::kRow;
  int segment_index = 0;
  double lookahead = 0.0;        ///< L in use [m]
  Eigen::Vector2d goal_on_path = Eigen::Vector2d::Zero();  ///< map [m]
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();          ///< after the K shift, map [m]
  Eigen::Vector2d goal_rover = Eigen::Vector2d::Zero();    ///< shifted goal, rover frame [m]
  common::Pose2D predicted_pose;  ///< pose the goal was computed from
  double curvature = 0.0;        ///< commanded curvature (after the articulation limit) [1/m]
  double curvature_raw = 0.0;    ///< 2y/L^2 before the limit [1/m]
  double articulation = 0.0;     ///< commanded articulation [rad]
  bool saturated = false;        ///< articulation limit reached
  double speed_limit = 0.0;      ///< speed profile at this point [m/s]
};

/// Modified pure pursuit with its closest-point memory and articulation model.
class PurePursuit {
 public:
  PurePursuit(const common::ArticulatedGeometry& geometry, const PurePursuitParams& pursuit,
              const SpeedProfileParams& speed);

  /// Follow `path` (not copied; kept alive by the shared pointer); forgets the progress.
  void setPath(std::shared_ptr<const Path> path);
  const std::shared_ptr<const Path>& path() const { return path_; }
  /// Forget the progress: the next update acquires the closest aligned point anywhere.
  void reset();

  /// Look-ahead for speed v [m/s].
  double lookahead(double speed) const;

  /// One steering update.  `max_speed` > 0 caps the speed profile.
  PursuitResult update(const PursuitInput& in, double max_speed = 0.0);

  /// Track the pose without steering (closest point only, e.g. while creeping or paused).
  PursuitResult track(const PursuitInput& in);

  /// Speed the profile allows at arc length s with articulation gamma now [m/s].
  double profileSpeed(double s, double gamma_now, double lookahead, double max_speed) const;

  /// Modelled articulation at `time` (measured when given to update()).
  double articulationEstimate() const { return gamma_est_; }
  double lastArticulationCommand() const { return gamma_cmd_; }

 private:
  PursuitResult locate(const PursuitInput& in, const common::Pose2D& pose);
  void advanceModel(const PursuitInput& in);

  common::ArticulatedGeometry geometry_;
  PurePursuitParams params_;
  SpeedProfileParams speed_;
  std::shared_ptr<const Path> path_;
  bool acquired_ = false;
  double s_last_ = 0.0;
  double gamma_est_ = 0.0;
  double gamma_cmd_ = 0.0;
  double model_time_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace control
}  // namespace cotton_rover
