// Boll positions from the left camera's motion (see motion_triangulator.h).
#include "cotton_rover/perception/motion_triangulator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Dense>

namespace cotton_rover {
namespace perception {

namespace {
/// Below this span a set's rays count as taken from one place (association by angle).
constexpr double kOnePlace = 0.02;  // [m]
}  // namespace

std::vector<std::string> MotionTriangulationParams::validate() const {
  std::vector<std::string> e = common::validateParams(*this);
  if (!(min_depth < max_depth))
    e.push_back("min_depth = " + std::to_string(min_depth) + " must be below max_depth = " + std::to_string(max_depth));
  if (!(min_diameter < max_diameter))
    e.push_back("min_diameter = " + std::to_string(min_diameter) + " must be below max_diameter = " +
                std::to_string(max_diameter));
  if (min_rays > max_rays)
    e.push_back("min_rays = " + std::to_string(min_rays) + " must not exceed max_rays = " + std::to_string(max_rays));
  return e;
}

MotionTriangulator::MotionTriangulator(const MotionTriangulationParams& params) : params_(params) {
  const auto errors = params.validate();
  if (!errors.empty()) throw std::invalid_argument("MotionTriangulator: " + common::joinErrors(errors));
}

bool MotionTriangulator::solve(const std::vector<Ray>& rays, const Ray* extra, Eigen::Vector3d& point) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  auto add = [&](const Ray& r) {
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - r.direction * r.direction.transpose();
    A += P;
    b += P * r.origin;
  };
  for (const Ray& r : rays) add(r);
  if (extra) add(*extra);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(A);
  if (eig.info() != Eigen::Success || !(eig.eigenvalues()(0) > 1e-9)) return false;
  point = A.ldlt().solve(b);
  return point.allFinite();
}

double MotionTriangulator::span(const std::vector<Ray>& rays, const Ray* extra) {
  double s = 0.0;
  if (rays.empty()) return s;
  const Eigen::Vector3d& o0 = rays.front().origin;
  for (const Ray& r : rays) s = std::max(s, (r.origin - o0).norm());
  if (extra) s = std::max(s, (extra->origin - o0).norm());
  return s;
}

double MotionTriangulator::residual(const std::vector<Ray>& rays, const Ray* extra, const Eigen::Vector3d& p) const {
  double worst = 0.0;
  auto check = [&](const Ray& r) {
    const Eigen::Vector3d v = p - r.origin;
    const double depth = v.dot(r.direction);
    if (!(depth >= params_.min_depth && depth <= params_.max_depth)) return false;
    if (r.angular_size > 0.0) {
      const double diameter = r.angular_size * depth;
      if (!(diameter >= params_.min_diameter && diameter <= params_.max_diameter)) return false;
    }
    worst = std::max(worst, (v - depth * r.direction).norm());
    return true;
  };
  for (const Ray& r : rays)
    if (!check(r)) return std::numeric_limits<double>::infinity();
  if (extra && !check(*extra)) return std::numeric_limits<double>::infinity();
  return worst;
}

MotionFix MotionTriangulator::fix(const RaySet& s, double fx) const {
  MotionFix f;
  f.rays = static_cast<int>(s.rays.size());
  f.baseline = span(s.rays, nullptr);
  if (f.rays < params_.min_rays || f.baseline < params_.min_baseline) return f;
  Eigen::Vector3d p;
  if (!solve(s.rays, nullptr, p) || !(residual(s.rays, nullptr, p) <= params_.gate)) return f;
  // Across the rays: the pixel noise at the boll's distance; along them: over the baseline.
  // The centre noise: pixel_std, or what the views' scatter about their point shows if more.
  Eigen::Vector3d mean_dir = Eigen::Vector3d::Zero();
  double depth = 0.0, sum2 = 0.0;
  for (const Ray& r : s.rays) {
    const Eigen::Vector3d v = p - r.origin;
    mean_dir += r.direction;
    depth += v.norm();
    sum2 += (v - v.dot(r.direction) * r.direction).squaredNorm();
  }
  depth /= s.rays.size();
  mean_dir.normalize();
  const double scatter = std::sqrt(sum2 / s.rays.size()) * fx / depth;
  const double pixel = std::max(params_.pixel_std, scatter);
  const double across = depth * pixel / fx;
  const double along = depth * depth * pixel / (fx * f.baseline);
  if (!(along <= params_.max_std)) return f;
  f.covariance = across * across * Eigen::Matrix3d::Identity() +
                 (along * along - across * across) * mean_dir * mean_dir.transpose();
  f.point = p;
  f.valid = f.covariance.allFinite();
  return f;
}

std::vector<MotionFix> MotionTriangulator::update(double stamp, const std::vector<MotionBox>& boxes,
                                                  const StereoCamera& cam, const Eigen::Isometry3d& odom_from_left) {
  std::vector<MotionFix> out(boxes.size());
  if (!params_.enabled || !std::isfinite(stamp) || stamp < last_stamp_ || !cam.valid() ||
      !odom_from_left.matrix().allFinite())
    return out;
  last_stamp_ = stamp;
  sets_.erase(std::remove_if(sets_.begin(), sets_.end(),
                             [&](const RaySet& s) { return stamp - s.last > params_.max_age; }),
              sets_.end());
  std::vector<bool> used(sets_.size(), false);  // one box per boll and frame
  const size_t existing = sets_.size();
  for (size_t k = 0; k < boxes.size(); ++k) {
    const Eigen::Vector2d& c = boxes[k].centre;
    if (!c.allFinite()) continue;
    const double w = boxes[k].width, h = boxes[k].height;
    if (w > 0.0 && h > 0.0 && std::max(w, h) > params_.max_aspect * std::min(w, h)) continue;
    Ray ray;
    ray.angular_size = std::isfinite(w) && w > 0.0 ? w / cam.fx : 0.0;
    ray.origin = odom_from_left.translation();
    ray.direction = (odom_from_left.linear() * Eigen::Vector3d((c.x() - cam.cx) / cam.fx, (c.y() - cam.cy) / cam.fy, 1.0))
                        .normalized();
    size_t best = existing;
    double best_score = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < existing; ++i) {
      if (used[i]) continue;
      const RaySet& s = sets_[i];
      double score = std::numeric_limits<double>::infinity();
      if (span(s.rays, &ray) >= kOnePlace) {
        Eigen::Vector3d p;
        if (solve(s.rays, &ray, p)) score = residual(s.rays, &ray, p);
        if (!(score <= params_.gate)) continue;
      } else {
        const double angle = std::acos(std::clamp(ray.direction.dot(s.rays.back().direction), -1.0, 1.0));
        if (!(angle <= params_.angle_gate)) continue;
        score = angle * 0.5 * (params_.min_depth + params_.max_depth);  // as a distance, to compare
      }
      if (score < best_score) best = i, best_score = score;
    }
    if (best == existing) {
      sets_.push_back(RaySet{{ray}, stamp});
      out[k] = fix(sets_.back(), cam.fx);
      continue;
    }
    RaySet& s = sets_[best];
    used[best] = true;
    // A view from where the last one was taken adds nothing (the rover stands while it picks)
    // and would push the views that span the baseline out.
    if ((ray.origin - s.rays.back().origin).norm() >= 0.25 * kOnePlace) s.rays.push_back(ray);
    if (static_cast<int>(s.rays.size()) > params_.max_rays) s.rays.erase(s.rays.begin());
    s.last = stamp;
    out[k] = fix(s, cam.fx);
  }
  return out;
}

}  // namespace perception
}  // namespace cotton_rover
