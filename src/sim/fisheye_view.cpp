// Simulated fisheye view of the crop rows (see fisheye_view.h).
#include "cotton_rover/sim/fisheye_view.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cotton_rover/sim/rng.h"

namespace cotton_rover {
namespace sim {

namespace {

/// Deterministic hash of a seed and two integers to [0, 1) (per-cell textures, missing plants).
double hash01(uint64_t seed, int64_t a, int64_t b) {
  uint64_t x = seed ^ (static_cast<uint64_t>(a) * 0x9E3779B97F4A7C15ULL) ^
               (static_cast<uint64_t>(b) * 0xC2B2AE3D27D4EB4FULL);
  x ^= x >> 30;
  x *= 0xBF58476D1CE4E5B9ULL;
  x ^= x >> 27;
  x *= 0x94D049BB133111EBULL;
  x ^= x >> 31;
  return static_cast<double>(x >> 11) * (1.0 / 9007199254740992.0);
}

int64_t cell(double v, double size) { return static_cast<int64_t>(std::floor(v / size)); }

uint8_t toByte(double v) { return static_cast<uint8_t>(std::max(0.0, std::min(255.0, v + 0.5))); }

}  // namespace

std::vector<std::string> FisheyeViewParams::consistency() const {
  std::vector<std::string> errors;
  if (canopy_scale_max < canopy_scale_min)
    errors.push_back("canopy_scale_max = " + std::to_string(canopy_scale_max) + " is below canopy_scale_min");
  return errors;
}

std::vector<std::string> FisheyeViewParams::validate() const {
  auto errors = common::validateParams(*this);
  const auto more = consistency();
  errors.insert(errors.end(), more.begin(), more.end());
  return errors;
}

FisheyeView::FisheyeView(const Field& field, const common::FisheyeCameraParams& camera,
                         const FisheyeViewParams& params, uint64_t seed)
    : field_(field), model_(camera), params_(params), seed_(seed) {
  auto errors = camera.validate();
  const auto more = params.validate();
  errors.insert(errors.end(), more.begin(), more.end());
  if (!errors.empty()) throw std::invalid_argument("bad fisheye parameters:\n" + common::joinErrors(errors));
  rays_.assign(static_cast<size_t>(camera.width) * camera.height, Eigen::Vector3d::Zero());
  for (int v = 0; v < camera.height; ++v)
    for (int u = 0; u < camera.width; ++u) {
      Eigen::Vector3d r;
      if (model_.pixelToRay(u, v, r)) rays_[static_cast<size_t>(v) * camera.width + u] = r;
    }
  const FieldParams& fp = field.params();
  rows_.assign(std::max(0, fp.row_count), {});
  const Eigen::Vector2d start0 = field.rowStart(0), dir = field.rowDirection();
  double sum_h = 0.0;
  int n = 0;
  for (size_t i = 0; i < field.plants().size(); ++i) {
    const Plant& p = field.plants()[i];
    if (p.row < 0 || p.row >= fp.row_count) continue;
    if (hash01(seed_, static_cast<int64_t>(i), 1) < params.missing_plant_probability) continue;
    Canopy c;
    c.centre = p.base.head<2>();
    c.along = (c.centre - start0).dot(dir);
    c.height = p.base.z() + p.height;
    c.radius = fp.canopy_radius *
               (params.canopy_scale_min + (params.canopy_scale_max - params.canopy_scale_min) *
                                              hash01(seed_, static_cast<int64_t>(i), 2));
    max_radius_ = std::max(max_radius_, c.radius);
    sum_h += c.height;
    ++n;
    rows_[p.row].push_back(c);
  }
  if (n > 0) mean_height_ = sum_h / n;
  for (auto& row : rows_)
    std::sort(row.begin(), row.end(), [](const Canopy& a, const Canopy& b) { return a.along < b.along; });
}

bool FisheyeView::hitCanopy(const Eigen::Vector3d& o, const Eigen::Vector3d& d, Eigen::Vector3d& hit) const {
  if (rows_.empty() || d.z() > -1e-3 || o.z() <= mean_height_) return false;
  const double t0 = (mean_height_ - o.z()) / d.z();
  const Eigen::Vector2d p = o.head<2>() + t0 * d.head<2>();
  const Eigen::Vector2d rel = p - field_.rowStart(0);
  const double along = rel.dot(field_.rowDirection());
  const double lat = rel.dot(field_.rowLeft());
  const double spacing = field_.params().row_spacing;
  const int k = static_cast<int>(std::lround(-lat / spacing));
  // Plants differ in height: their canopy planes shift the crossing point by up to `slack`.
  const double slack = std::min(0.6, 0.3 * d.head<2>().norm() / -d.z()) + max_radius_;
  double best_t = 1e300;
  for (int r = std::max(0, k - 1); r <= std::min(static_cast<int>(rows_.size()) - 1, k + 1); ++r) {
    const auto& row = rows_[r];
    auto it = std::lower_bound(row.begin(), row.end(), along - slack,
                               [](const Canopy& c, double a) { return c.along < a; });
    for (; it != row.end() && it->along <= along + slack; ++it) {
      const double t = (it->height - o.z()) / d.z();
      if (t <= 0.0 || t >= best_t) continue;
      const Eigen::Vector2d q = o.head<2>() + t * d.head<2>();
      if ((q - it->centre).squaredNorm() < it->radius * it->radius) {
        best_t = t;
        hit = o + t * d;
      }
    }
  }
  return best_t < 1e299;
}

bool FisheyeView::insideCanopy(double x, double y, double /*z*/) const {
  const Eigen::Vector2d p(x, y);
  const Eigen::Vector2d rel = p - field_.rowStart(0);
  const double along = rel.dot(field_.rowDirection());
  const int k = static_cast<int>(std::lround(-rel.dot(field_.rowLeft()) / field_.params().row_spacing));
  if (k < 0 || k >= static_cast<int>(rows_.size())) return false;
  const auto& row = rows_[k];
  auto it = std::lower_bound(row.begin(), row.end(), along - max_radius_,
                             [](const Canopy& c, double a) { return c.along < a; });
  for (; it != row.end() && it->along <= along + max_radius_; ++it)
    if ((p - it->centre).squaredNorm() < it->radius * it->radius) return true;
  return false;
}

cv::Mat FisheyeView::render(const common::Pose2D& base) {
  const auto& cam = model_.params();
  cv::Mat image(cam.height, cam.width, CV_8UC3, cv::Scalar(0, 0, 0));
  Rng rng(seed_, 1000 + frame_++);
  const double c = std::cos(base.yaw), s = std::sin(base.yaw);
  Eigen::Matrix3d R;
  R << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  const Eigen::Vector3d o = Eigen::Vector3d(base.x, base.y, 0.0) + R * model_.centre();
  const Eigen::Vector3d sun(std::cos(params_.sun_elevation) * std::cos(params_.sun_azimuth),
                            std::cos(params_.sun_elevation) * std::sin(params_.sun_azimuth),
                            std::sin(params_.sun_elevation));
  const double shadow_reach = mean_height_ / std::tan(params_.sun_elevation);
  for (int v = 0; v < cam.height; ++v) {
    auto* row = image.ptr<cv::Vec3b>(v);
    for (int u = 0; u < cam.width; ++u) {
      const Eigen::Vector3d& ray = rays_[static_cast<size_t>(v) * cam.width + u];
      if (ray.isZero()) continue;  // outside the image circle: black
      const Eigen::Vector3d d = R * ray;
      double b, g, r;
      Eigen::Vector3d hit;
      if (hitCanopy(o, d, hit)) {
        const int64_t ix = cell(hit.x(), 0.03), iy = cell(hit.y(), 0.03);
        if (hash01(seed_ + 7, ix, iy) < params_.boll_fraction) {
          b = g = r = 230.0;
        } else {
          const double f = 0.6 + 0.6 * hash01(seed_ + 8, ix, iy);
          b = 45.0 * f, g = 135.0 * f, r = 60.0 * f;
        }
      } else if (d.z() < -0.02 && -o.z() / d.z() < 25.0) {
        const double t = -o.z() / d.z();
        const double x = o.x() + t * d.x(), y = o.y() + t * d.y();
        const int64_t wx = cell(x, 0.1), wy = cell(y, 0.1);
        const double wu = hash01(seed_ + 9, wx, wy);
        const double cxw = (wx + 0.25 + 0.5 * hash01(seed_ + 11, wx, wy)) * 0.1;  // weeds scattered, not on a lattice
        const double cyw = (wy + 0.25 + 0.5 * hash01(seed_ + 12, wx, wy)) * 0.1;
        if (wu < params_.weed_density && std::hypot(x - cxw, y - cyw) < 0.025 + 0.02 * wu / std::max(1e-9, params_.weed_density)) {
          b = 50.0, g = 150.0, r = 85.0;
        } else {
          const double f = 0.75 + 0.4 * hash01(seed_ + 10, cell(x, 0.03), cell(y, 0.03));
          b = 70.0 * f, g = 100.0 * f, r = 135.0 * f;
        }
        if (params_.shadows &&
            insideCanopy(x + shadow_reach * sun.x() / std::max(1e-6, std::hypot(sun.x(), sun.y())) ,
                         y + shadow_reach * sun.y() / std::max(1e-6, std::hypot(sun.x(), sun.y())), 0.0)) {
          b *= 0.55, g *= 0.55, r *= 0.55;
        }
      } else {
        b = 235.0, g = 215.0, r = 190.0;  // sky and far haze
      }
      const double n = params_.noise * rng.normal();
      row[u] = cv::Vec3b(toByte(b + n), toByte(g + n), toByte(r + n));
    }
  }
  return image;
}

}  // namespace sim
}  // namespace cotton_rover
