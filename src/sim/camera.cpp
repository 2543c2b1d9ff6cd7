// Stereo canopy renderer (see camera.h).
#include "cotton_rover/sim/camera.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "cotton_rover/sim/rng.h"

namespace cotton_rover {
namespace sim {

namespace {

/// Lift of an open boll's visible lint surface above its centroid, per unit of diameter
/// (2/3 of the radius).
constexpr double kDomeLift = 1.0 / 3.0;

constexpr int kShift = 4;  // sub-pixel bits for OpenCV drawing
constexpr double kSub = 16.0;

cv::Point sub(double u, double v) {
  return cv::Point(static_cast<int>(std::lround(u * kSub)), static_cast<int>(std::lround(v * kSub)));
}
int subLen(double r) { return std::max(1, static_cast<int>(std::lround(r * kSub))); }

struct DrawItem {
  double depth;
  int kind;  // 0 leaf, 1 boll
  int index;
};
}  // namespace

CameraInfo makeCameraInfo(const CameraParams& p, bool right) {
  CameraInfo c;
  c.frame_id = right ? p.right_frame_id : p.left_frame_id;
  c.width = p.width;
  c.height = p.height;
  c.K = {p.fx, 0.0, p.cx, 0.0, p.fy, p.cy, 0.0, 0.0, 1.0};
  c.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  c.P = {p.fx, 0.0, p.cx, right ? -p.fx * p.baseline : 0.0, 0.0, p.fy, p.cy, 0.0, 0.0, 0.0, 1.0, 0.0};
  return c;
}

Eigen::Isometry3d opticalInBase(const CameraParams& p, bool right) {
  Eigen::Matrix3d r;
  // Columns: optical axes expressed in base_link.
  r << 0, -1, 0,
      -1, 0, 0,
       0, 0, -1;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = r;
  const double half = 0.5 * p.baseline;
  t.translation() = Eigen::Vector3d(p.position[0], p.position[1] + (right ? -half : half), p.position[2]);
  return t;
}

StereoRenderer::StereoRenderer(const CameraParams& params, uint64_t seed) : params_(params), seed_(seed) {
  Rng rng(seed, kStreamCamera);
  const bool cloud = params_.lighting == "cloud";
  const double gain = params_.exposure * (cloud ? 0.75 : 1.0);
  // Periodic soil tile: low-frequency mottling + speckle + clods.
  const int n = 512, pad = 64;
  cv::Mat white(n, n, CV_32F);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) white.at<float>(r, c) = static_cast<float>(rng.normal());
  cv::Mat padded, blurred;
  cv::copyMakeBorder(white, padded, pad, pad, pad, pad, cv::BORDER_WRAP);
  cv::GaussianBlur(padded, blurred, cv::Size(0, 0), 14.0);
  cv::Mat low = blurred(cv::Rect(pad, pad, n, n)).clone();
  cv::Scalar mean, stddev;
  cv::meanStdDev(low, mean, stddev);
  low = (low - mean[0]) / std::max(1e-6, stddev[0]);
  cv::Mat soil(n, n, CV_8UC3);
  const double base[3] = {72.0, 98.0, 128.0};  // BGR sandy loam
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) {
      const double m = 20.0 * low.at<float>(r, c) + 10.0 * rng.normal();
      cv::Vec3b& px = soil.at<cv::Vec3b>(r, c);
      for (int k = 0; k < 3; ++k)
        px[k] = cv::saturate_cast<uchar>((base[k] + m * (0.8 + 0.1 * k)) * gain);
    }
  }
  for (int i = 0; i < 350; ++i) {
    const double x = rng.uniform(0, n), y = rng.uniform(0, n), rad = rng.uniform(1.5, 6.0);
    const double d = rng.uniform(-35.0, 25.0);
    const cv::Scalar col((base[0] + d) * gain, (base[1] + d) * gain, (base[2] + d) * gain);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        cv::circle(soil, sub(x + dx * n, y + dy * n), subLen(rad), col, cv::FILLED, cv::LINE_8, kShift);
  }
  // 4 x 4 copies of the periodic tile: views then never need the (slow) BORDER_WRAP.
  cv::Mat row, big;
  cv::hconcat(std::vector<cv::Mat>{soil, soil, soil, soil}, row);
  cv::vconcat(std::vector<cv::Mat>{row, row, row, row}, big);
  soil_ = big;
  soil_period_ = n * soil_res_;
  // Pixel noise, drawn once; each frame uses a stamp-dependent window of it.
  if (params_.noise > 0.0) {
    const int h = params_.height + 64, w = params_.width + 64;
    noise_pos_ = cv::Mat::zeros(h, w, CV_8UC3);
    noise_neg_ = cv::Mat::zeros(h, w, CV_8UC3);
    for (int r = 0; r < h; ++r) {
      cv::Vec3b* pp = noise_pos_.ptr<cv::Vec3b>(r);
      cv::Vec3b* pn = noise_neg_.ptr<cv::Vec3b>(r);
      for (int c = 0; c < w; ++c)
        for (int k = 0; k < 3; ++k) {
          const double v = std::round(params_.noise * rng.normal());
          if (v > 0) pp[c][k] = cv::saturate_cast<uchar>(v);
          else pn[c][k] = cv::saturate_cast<uchar>(-v);
        }
    }
  }
}

StereoFrame StereoRenderer::render(const Field& field, const Eigen::Isometry3d& base_in_map,
                                   int64_t stamp_ns) const {
  StereoFrame f;
  f.stamp_ns = stamp_ns;
  f.left_info = makeCameraInfo(params_, false);
  f.right_info = makeCameraInfo(params_, true);
  const uint64_t key = static_cast<uint64_t>(stamp_ns) * 2;
  const Eigen::Isometry3d left = base_in_map * opticalInBase(params_, false);
  const Eigen::Vector3d eye = left.translation();
  renderView(field, left, key, f.left, params_.labels ? &f.left_labels : nullptr, &eye);
  renderView(field, base_in_map * opticalInBase(params_, true), key + 1, f.right,
             params_.labels ? &f.right_labels : nullptr, &eye);
  return f;
}

void StereoRenderer::renderView(const Field& field, const Eigen::Isometry3d& optical_in_map,
                                uint64_t noise_key, cv::Mat& image, std::vector<BollLabel>* labels,
                                const Eigen::Vector3d* eye) const {
  const CameraParams& p = params_;
  const bool cloud = p.lighting == "cloud";
  const double gain = p.exposure * (cloud ? 0.75 : 1.0);
  const Eigen::Isometry3d to_opt = optical_in_map.inverse();
  const Eigen::Matrix3d R = to_opt.linear();
  const Eigen::Vector3d t = to_opt.translation();
  const Eigen::Vector3d cam = optical_in_map.translation();
  const Eigen::Vector3d eye_pos = eye ? *eye : cam;
  const double z0 = field.height(cam.x(), cam.y());
  const cv::Size size(p.width, p.height);

  // Soil: the ground plane z = z0 maps to the image by a homography.  The texture is periodic,
  // so it is anchored at a whole number of periods below the camera's nadir; the view then lies
  // inside the 4 x 4 tile texture.  Warped at half resolution (texture: 4 mm/px) and upscaled.
  const double x0 = (std::floor(cam.x() / soil_period_) - 2.0) * soil_period_;
  const double y0 = (std::floor(cam.y() / soil_period_) - 2.0) * soil_period_;
  Eigen::Matrix3d K;
  K << 0.5 * p.fx, 0, 0.5 * p.cx, 0, 0.5 * p.fy, 0.5 * p.cy, 0, 0, 1;
  Eigen::Matrix3d M;
  M.col(0) = R.col(0);
  M.col(1) = R.col(1);
  M.col(2) = R.col(2) * z0 + t;
  Eigen::Matrix3d tex;
  tex << soil_res_, 0, x0, 0, soil_res_, y0, 0, 0, 1;
  const Eigen::Matrix3d H = K * M * tex;
  cv::Mat Hcv(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) Hcv.at<double>(r, c) = H(r, c);
  cv::Mat half;
  cv::warpPerspective(soil_, half, Hcv, cv::Size((p.width + 1) / 2, (p.height + 1) / 2), cv::INTER_LINEAR,
                      cv::BORDER_REPLICATE);
  cv::resize(half, image, size, 0, 0, cv::INTER_LINEAR);

  // Collect what is in view.
  const auto& plants = field.plants();
  const auto& leaves = field.leaves();
  const auto& bolls = field.bolls();
  const double cr = field.params().canopy_radius + 0.25;
  std::vector<DrawItem> items;
  auto project = [&](const Eigen::Vector3d& pm, double& u, double& v, double& z) {
    const Eigen::Vector3d q = R * pm + t;
    z = q.z();
    if (z <= 0.05) return false;
    u = p.fx * q.x() / z + p.cx;
    v = p.fy * q.y() / z + p.cy;
    return true;
  };
  for (const Plant& plant : plants) {
    double u, v, z;
    const Eigen::Vector3d top = plant.base + Eigen::Vector3d(0, 0, plant.height);
    if (!project(top, u, v, z)) continue;
    const double margin = p.fx * cr / std::max(0.1, z);
    if (u < -margin || u > p.width + margin || v < -margin || v > p.height + margin) continue;
    for (int i = plant.leaf_begin; i < plant.leaf_end; ++i) {
      const Eigen::Vector3d q = R * leaves[i].position + t;
      if (q.z() > 0.05) items.push_back({q.z(), 0, i});
    }
    for (int i = plant.boll_begin; i < plant.boll_end; ++i) {
      if (bolls[i].state == BollState::kPicked) continue;
      const Eigen::Vector3d pos = bolls[i].state == BollState::kDropped
                                      ? Eigen::Vector3d(bolls[i].position.x(), bolls[i].position.y(),
                                                        field.height(bolls[i].position.x(), bolls[i].position.y()) +
                                                            0.5 * bolls[i].diameter)
                                      : bolls[i].position;
      const Eigen::Vector3d q = R * pos + t;
      if (q.z() > 0.05) items.push_back({q.z(), 1, i});
    }
  }
  std::sort(items.begin(), items.end(), [](const DrawItem& a, const DrawItem& b) {
    if (a.depth != b.depth) return a.depth > b.depth;
    if (a.kind != b.kind) return a.kind < b.kind;
    return a.index < b.index;
  });

  // Leaf ellipse in the image: centre, half axes and angle.
  auto leafShape = [&](const Leaf& l, const Eigen::Vector3d& pos, double& u, double& v, double& a, double& b,
                       double& ang) {
    double z;
    if (!project(pos, u, v, z)) return false;
    const Eigen::Vector3d dir = R * Eigen::Vector3d(std::cos(l.yaw), std::sin(l.yaw), 0.0);
    ang = std::atan2(dir.y(), dir.x()) * 180.0 / M_PI;
    a = p.fx * l.length / z;
    b = p.fx * l.width / z;
    return a > 0.3;
  };

  // Sun: leaf shadows on the soil.
  if (!cloud) {
    const Eigen::Vector3d s(std::cos(p.sun_elevation) * std::cos(p.sun_azimuth),
                            std::cos(p.sun_elevation) * std::sin(p.sun_azimuth), std::sin(p.sun_elevation));
    cv::Mat mask = cv::Mat::zeros(size, CV_8U);
    for (const DrawItem& it : items) {
      if (it.kind != 0) continue;
      const Leaf& l = leaves[it.index];
      const Eigen::Vector3d sp = l.position - s * ((l.position.z() - z0) / s.z());
      double u, v, a, b, ang;
      if (leafShape(l, Eigen::Vector3d(sp.x(), sp.y(), z0), u, v, a, b, ang))
        cv::ellipse(mask, sub(u, v), cv::Size(subLen(a), subLen(b)), ang, 0, 360, 255, cv::FILLED,
                    cv::LINE_8, kShift);
    }
    cv::Mat dark;
    image.convertTo(dark, -1, 0.55);
    dark.copyTo(image, mask);
  }

  cv::Mat ids;
  std::vector<int> slot;  // boll index + 1 -> label index
  if (labels) {
    ids = cv::Mat::zeros(size, CV_32S);
    slot.assign(bolls.size() + 1, -1);
  }
  static const double kLeaf[4][3] = {{40, 118, 52}, {30, 98, 40}, {52, 138, 70}, {36, 112, 78}};
  for (const DrawItem& it : items) {
    if (it.kind == 0) {
      const Leaf& l = leaves[it.index];
      double u, v, a, b, ang;
      if (!leafShape(l, l.position, u, v, a, b, ang)) continue;
      // Lower leaves sit in the canopy's shade.
      const double f = gain * (0.55 + 0.45 * std::min(1.0, std::max(0.0, (l.position.z() - z0) / 1.3)));
      const double* c = kLeaf[l.shade % 4];
      const cv::Scalar col(c[0] * f, c[1] * f, c[2] * f);
      cv::ellipse(image, sub(u, v), cv::Size(subLen(a), subLen(b)), ang, 0, 360, col, cv::FILLED,
                  cv::LINE_8, kShift);
      cv::ellipse(image, sub(u, v), cv::Size(subLen(a), 0), ang, 0, 360, col * 0.8, 1, cv::LINE_8, kShift);
      if (labels)
        cv::ellipse(ids, sub(u, v), cv::Size(subLen(a), subLen(b)), ang, 0, 360, 0, cv::FILLED, cv::LINE_8,
                    kShift);
    } else {
      const Boll& bl = bolls[it.index];
      double z = it.depth;
      // An open boll is a lint dome: what the camera sees (and stereo matches) is its top, on
      // average 2/3 of the radius from the centroid towards the eye (area-weighted over the
      // hemisphere facing it).  The same 3-D point for both views of a pair (`eye` = the left
      // camera), so the disparity is the surface's.
      const Eigen::Vector3d facing = (eye_pos - bl.position).normalized();
      const Eigen::Vector3d seen =
          bl.state == BollState::kOpen ? Eigen::Vector3d(bl.position + kDomeLift * bl.diameter * facing)
                                       : bl.position;
      const Eigen::Vector3d q = R * seen + t;
      if (bl.state == BollState::kOpen) z = q.z();
      double u = p.fx * q.x() / z + p.cx, v = p.fy * q.y() / z + p.cy;
      if (bl.state == BollState::kDropped) {
        const Eigen::Vector3d g(bl.position.x(), bl.position.y(),
                                field.height(bl.position.x(), bl.position.y()) + 0.5 * bl.diameter);
        const Eigen::Vector3d qg = R * g + t;
        u = p.fx * qg.x() / z + p.cx;
        v = p.fy * qg.y() / z + p.cy;
      }
      const double r = 0.5 * p.fx * bl.diameter / z;
      if (u < -r || u > p.width + r || v < -r || v > p.height + r) continue;
      if (bl.state == BollState::kClosed) {
        const cv::Scalar col(58 * gain, 150 * gain, 112 * gain);
        cv::ellipse(image, sub(u, v), cv::Size(subLen(r), subLen(0.8 * r)), 0, 0, 360, col, cv::FILLED,
                    cv::LINE_AA, kShift);
      } else {
        // Open boll: a white lint dome of four locks; symmetric, so the centroid is the centre.
        const double w = gain * (cloud ? 0.92 : 1.0);
        const cv::Scalar rim(196 * w, 204 * w, 208 * w), lint(232 * w, 240 * w, 244 * w);
        cv::circle(image, sub(u, v), subLen(r), rim, cv::FILLED, cv::LINE_AA, kShift);
        const double a0 = (bl.id % 16) * (M_PI / 32.0);
        for (int k = 0; k < 4; ++k) {
          const double ang = a0 + k * M_PI / 2.0;
          cv::circle(image, sub(u + 0.4 * r * std::cos(ang), v + 0.4 * r * std::sin(ang)), subLen(0.5 * r), lint,
                     cv::FILLED, cv::LINE_AA, kShift);
        }
      }
      if (labels) {
        cv::circle(ids, sub(u, v), subLen(r), cv::Scalar(it.index + 1), cv::FILLED, cv::LINE_8, kShift);
        BollLabel lb;
        lb.boll_id = bl.id;
        lb.state = bl.state;
        lb.box = cv::Rect2d(u - r, v - r, 2 * r, 2 * r);
        lb.depth = it.depth;  // the centroid's
        lb.centre = Eigen::Vector2d(u, v);
        slot[it.index + 1] = static_cast<int>(labels->size());
        labels->push_back(lb);
      }
    }
  }

  if (labels && !labels->empty()) {
    // Visible pixels per boll from the id buffer.
    std::vector<int> count(labels->size(), 0), x0(labels->size(), p.width), y0(labels->size(), p.height),
        x1(labels->size(), -1), y1(labels->size(), -1);
    for (int r = 0; r < p.height; ++r) {
      const int32_t* row = ids.ptr<int32_t>(r);
      for (int c = 0; c < p.width; ++c) {
        if (row[c] <= 0) continue;
        const int k = static_cast<size_t>(row[c]) < slot.size() ? slot[row[c]] : -1;
        if (k < 0) continue;
        ++count[k];
        x0[k] = std::min(x0[k], c);
        x1[k] = std::max(x1[k], c);
        y0[k] = std::min(y0[k], r);
        y1[k] = std::max(y1[k], r);
      }
    }
    std::vector<BollLabel> kept;
    for (size_t k = 0; k < labels->size(); ++k) {
      if (!count[k]) continue;
      BollLabel lb = (*labels)[k];
      const double rad = 0.5 * lb.box.width;
      lb.visible_fraction = std::min(1.0, count[k] / (M_PI * rad * rad));
      lb.visible_box = cv::Rect(x0[k], y0[k], x1[k] - x0[k] + 1, y1[k] - y0[k] + 1);
      kept.push_back(lb);
    }
    labels->swap(kept);
  }

  if (!noise_pos_.empty()) {
    Rng key_rng(seed_ ^ noise_key, kStreamCamera + 100);
    const int ox = static_cast<int>(key_rng.uniform(0.0, 64.0)), oy = static_cast<int>(key_rng.uniform(0.0, 64.0));
    const cv::Rect roi(ox, oy, p.width, p.height);
    cv::add(image, noise_pos_(roi), image);
    cv::subtract(image, noise_neg_(roi), image);
  }
}

}  // namespace sim
}  // namespace cotton_rover
