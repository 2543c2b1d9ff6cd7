// Modified pure pursuit for the centre-articulated rover (see pure_pursuit.h).
#include "cotton_rover/control/pure_pursuit.h"

#include <algorithm>
#include <cmath>

namespace cotton_rover {
namespace control {

using common::Pose2D;

ClosestPoint closestPoint(const Path& path, const Eigen::Vector2d& p, double s_from,
                          double s_to, double heading, double max_heading_error) {
  ClosestPoint best;
  const size_t n = path.size();
  if (n < 2 || !p.allFinite()) return best;
  const size_t first = s_from <= 0.0 ? 0 : path.segmentAt(s_from);
  const size_t last = s_to >= path.length() ? n - 2 : path.segmentAt(s_to);
  const bool filter = std::isfinite(heading) && max_heading_error < M_PI;
  for (size_t i = first; i <= last; ++i) {
    const Eigen::Vector2d a = path.position(i), b = path.position(i + 1);
    const Eigen::Vector2d ab = b - a;
    const double len = ab.norm();
    if (len < 1e-12) continue;
    if (filter &&
        std::fabs(common::wrapAngle(heading - std::atan2(ab.y(), ab.x()))) > max_heading_error)
      continue;
    double t = (p - a).dot(ab) / (len * len);
    if (i > 0) t = std::max(t, 0.0);          // the first segment extends backwards
    if (i + 2 < n) t = std::min(t, 1.0);      // the last segment extends forwards
    const Eigen::Vector2d proj = a + t * ab;
    const double dist = (p - proj).norm();
    if (dist < best.distance) {
      best.found = true;
      best.distance = dist;
      best.segment = i;
      best.s = path.arcLength(i) + t * len;
      const double cross = (ab.x() * (p - a).y() - ab.y() * (p - a).x()) / len;
      best.cross_track = cross >= 0.0 ? dist : -dist;
    }
  }
  return best;
}

Eigen::Vector2d toRoverFrame(const Pose2D& pose, const Eigen::Vector2d& p) {
  const double dx = p.x() - pose.x, dy = p.y() - pose.y;
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  return {c * dx + s * dy, -s * dx + c * dy};
}

double pursuitCurvature(const Eigen::Vector2d& goal_rover) {
  const double d2 = goal_rover.squaredNorm();
  if (d2 < 1e-12) return 0.0;
  return 2.0 * goal_rover.y() / d2;
}

Pose2D predictPose(const common::ArticulatedGeometry& g, const Pose2D& pose, double v,
                   double gamma, double gamma_target, double rate, double dt) {
  if (!(dt > 0.0)) return pose;
  const double delta = gamma_target - gamma;
  const double t_reach = rate > 0.0 ? std::fabs(delta) / rate : 0.0;
  if (t_reach >= dt) {
    const double g1 = gamma + (delta > 0.0 ? 1.0 : -1.0) * rate * dt;
    return common::integrateFront(g, pose, v, gamma, g1, dt);
  }
  Pose2D p = pose;
  if (t_reach > 0.0) p = common::integrateFront(g, p, v, gamma, gamma_target, t_reach);
  return common::integrateFront(g, p, v, gamma_target, gamma_target, dt - t_reach);
}

// ---------------------------------------------------------------------------------------------
PurePursuit::PurePursuit(const common::ArticulatedGeometry& geometry,
                         const PurePursuitParams& pursuit, const SpeedProfileParams& speed)
    : geometry_(geometry), params_(pursuit), speed_(speed) {}

void PurePursuit::setPath(std::shared_ptr<const Path> path) {
  path_ = std::move(path);
  reset();
}

void PurePursuit::reset() {
  acquired_ = false;
  s_last_ = 0.0;
}

double PurePursuit::lookahead(double speed) const {
  const double l = params_.lookahead_base + params_.lookahead_gain * std::fabs(speed);
  return std::clamp(l, params_.lookahead_min, std::max(params_.lookahead_min,
                                                       params_.lookahead_max));
}

void PurePursuit::advanceModel(const PursuitInput& in) {
  if (std::isfinite(in.articulation)) {
    gamma_est_ = in.articulation;
  } else if (std::isfinite(model_time_) && in.time > model_time_) {
    const double step = params_.articulation_rate * (in.time - model_time_);
    gamma_est_ += std::clamp(gamma_cmd_ - gamma_est_, -step, step);
  }
  model_time_ = in.time;
}

PursuitResult PurePursuit::locate(const PursuitInput& in, const Pose2D& pose) {
  PursuitResult r;
  r.predicted_pose = pose;
  if (!path_ || path_->size() < 2) {
    r.message = "no path";
    return r;
  }
  if (!std::isfinite(in.time) || !std::isfinite(pose.x) || !std::isfinite(pose.y) ||
      !std::isfinite(pose.yaw) || !std::isfinite(in.speed)) {
    r.message = "non-finite pose or speed";
    return r;
  }
  const Path& path = *path_;
  const Eigen::Vector2d p(pose.x, pose.y);
  ClosestPoint cp;
  if (!acquired_) {
    cp = closestPoint(path, p, -1e300, 1e300, pose.yaw, params_.acquire_heading);
    if (!cp.found || cp.distance > params_.acquire_distance) {
      r.message = cp.found ? "rover is " + std::to_string(cp.distance) +
                                 " m from the path (acquire_distance " +
                                 std::to_string(params_.acquire_distance) + " m)"
                           : "no path segment within acquire_heading of the rover's heading";
      return r;
    }
    acquired_ = true;
  } else {
    cp = closestPoint(path, p, s_last_ - params_.search_behind, s_last_ + params_.search_ahead);
    if (!cp.found) {
      r.message = "closest point not found";
      return r;
    }
  }
  s_last_ = cp.s;
  r.valid = true;
  r.along = cp.s;
  r.progress = std::clamp(cp.s, 0.0, path.length());
  r.remaining = path.length() - cp.s;
  const size_t i = cp.segment;
  r.closest_point = (cp.s - path.arcLength(i) <= path.arcLength(i + 1) - cp.s) ? i : i + 1;
  r.cross_track_error = cp.cross_track;
  r.heading_error = common::wrapAngle(pose.yaw - path.headingAt(cp.s));
  r.segment_type = path.point(r.closest_point).segment_type;
  r.segment_index = path.point(r.closest_point).segment_index;
  r.articulation = gamma_cmd_;
  r.curvature = common::curvatureFromArticulation(geometry_, gamma_cmd_);
  return r;
}

PursuitResult PurePursuit::track(const PursuitInput& in) {
  advanceModel(in);
  return locate(in, in.pose);
}

PursuitResult PurePursuit::update(const PursuitInput& in, double max_speed) {
  advanceModel(in);
  PursuitResult r = locate(in, in.pose);
  if (!r.valid) return r;
  const Path& path = *path_;

  // Step 1': where the rover will be once the articulation has had time to respond.
  Pose2D pose = in.pose;
  double s_pred = r.along, e_pred = r.cross_track_error;
  if (params_.prediction_time > 0.0) {
    pose = predictPose(geometry_, in.pose, in.speed, gamma_est_, gamma_cmd_,
                       params_.articulation_rate, params_.prediction_time);
    const ClosestPoint cp = closestPoint(path, {pose.x, pose.y}, r.along - params_.search_behind,
                                         r.along + params_.search_ahead);
    if (cp.found) {
      s_pred = cp.s;
      e_pred = cp.cross_track;
    }
  }
  r.predicted_pose = pose;

  // Steps 3-4: goal L along the path, pushed K * Pe across it (eq. 11), into the rover frame.
  r.lookahead = lookahead(in.speed);
  const double s_goal = s_pred + r.lookahead;
  r.goal_on_path = path.positionAt(s_goal);
  const double h = path.headingAt(s_goal);
  const Eigen::Vector2d left(-std::sin(h), std::cos(h));
  r.goal = r.goal_on_path - params_.path_error_gain * e_pred * left;
  r.goal_rover = toRoverFrame(pose, r.goal);

  // Steps 5-6: curvature, articulation, limit.
  r.curvature_raw = pursuitCurvature(r.goal_rover);
  double gamma = common::articulationFromCurvature(geometry_, r.curvature_raw);
  const double lim = geometry_.max_articulation;
  r.saturated = std::fabs(gamma) >= lim;
  gamma = std::clamp(gamma, -lim, lim);
  r.articulation = gamma;
  r.curvature = common::curvatureFromArticulation(geometry_, gamma);
  gamma_cmd_ = gamma;
  r.speed_limit = profileSpeed(r.along, gamma_est_, r.lookahead, max_speed);
  return r;
}

double PurePursuit::profileSpeed(double s, double gamma_now, double lookahead,
                                 double max_speed) const {
  double cruise = speed_.cruise_speed;
  if (max_speed > 0.0) cruise = std::min(cruise, max_speed);
  const double floor_speed = std::min(speed_.min_speed, cruise);
  if (!path_ || path_->size() < 2) return floor_speed;
  const Path& path = *path_;
  const double k_lim = 1.0 / minTurningRadius(geometry_);
  double v = cruise;
  const size_t first = path.segmentAt(std::max(s, 0.0));
  for (size_t j = first; j < path.size(); ++j) {
    const double ds = path.arcLength(j) - s;
    if (ds > speed_.preview_distance) break;
    const double k = std::fabs(path.curvature(j));
    // Curvature: linear from cruise on a straight to turn_speed at the articulation limit.
    const double frac = std::min(1.0, k / k_lim);
    v = std::min(v, cruise - (cruise - std::min(cruise, speed_.turn_speed)) * frac);
    // Articulation rate: swing to gamma_j before reaching it (pure pursuit starts turning
    // about L/2 early).
    if (speed_.articulation_rate_limit && ds > -0.5 * lookahead) {
      const double gamma_j = std::clamp(
          common::articulationFromCurvature(geometry_, path.curvature(j)),
          -geometry_.max_articulation, geometry_.max_articulation);
      const double dgamma = std::fabs(gamma_j - gamma_now);
      if (dgamma > 1e-3)
        v = std::min(v, params_.articulation_rate * std::max(0.0, ds + 0.5 * lookahead) / dgamma);
    }
  }
  const double remaining = std::max(0.0, path.length() - s);
  v = std::min(v, std::sqrt(2.0 * speed_.end_deceleration * remaining));
  return std::max(v, floor_speed);
}

}  // namespace control
}  // namespace cotton_rover
