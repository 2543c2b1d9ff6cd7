// Local stereo for a box: boll pixels (white mask), SGBM of the box's rows or ZNCC along them,
// right-view visibility check, back-projection with covariance (see stereo.h).
#include "cotton_rover/perception/stereo.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace cotton_rover {
namespace perception {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool finite(double x) { return std::isfinite(x); }

double fail(std::string* reason, const char* why) {
  if (reason) *reason = why;
  return kNaN;
}

/// Grey float copy of `roi` of `image` (1 or 3 channels, 8 bit).
cv::Mat greyRoi(const cv::Mat& image, const cv::Rect& roi) {
  cv::Mat grey, out;
  if (image.channels() == 3) cv::cvtColor(image(roi), grey, cv::COLOR_BGR2GRAY);
  else grey = image(roi);
  grey.convertTo(out, CV_32F);
  return out;
}

/// Lint colour: near-neutral and bright enough.
bool isWhite(const cv::Vec3b& px, double min_whiteness, double min_grey) {
  const int lo = std::min({px[0], px[1], px[2]}), hi = std::max({px[0], px[1], px[2]});
  const double grey = 0.114 * px[0] + 0.587 * px[1] + 0.299 * px[2];
  return hi > 0 && lo >= min_whiteness * hi && grey >= min_grey;
}

/// The boll's pixels in the left image.
struct Patch {
  int xs = 0, ys = 0, pw = 0, ph = 0;  // patch rectangle (image px)
  cv::Mat grey;                        // CV_32F grey of the patch
  std::vector<cv::Point> pixels;       // boll pixels, patch coordinates
  std::vector<cv::Point> ellipse;      // every ellipse pixel
  bool white = false;                  // pixels are the white ones
  double min_grey = 0.0;               // brightness threshold used for white
};

bool buildPatch(const cv::Mat& left, const cv::Rect2d& box, const StereoParams& p, Patch& out,
                std::string* reason) {
  const double cu = box.x + 0.5 * box.width, cv_ = box.y + 0.5 * box.height;
  const double hw = 0.5 * p.patch_fraction * box.width, hh = 0.5 * p.patch_fraction * box.height;
  out.xs = std::max(0, static_cast<int>(std::lround(cu - hw)));
  out.ys = std::max(0, static_cast<int>(std::lround(cv_ - hh)));
  const int xe = std::min(left.cols, static_cast<int>(std::lround(cu + hw)));
  const int ye = std::min(left.rows, static_cast<int>(std::lround(cv_ + hh)));
  out.pw = xe - out.xs;
  out.ph = ye - out.ys;
  if (out.pw < p.min_patch_size || out.ph < p.min_patch_size) {
    fail(reason, "box too small or outside the image");
    return false;
  }
  out.grey = greyRoi(left, cv::Rect(out.xs, out.ys, out.pw, out.ph));
  for (int r = 0; r < out.ph; ++r)
    for (int c = 0; c < out.pw; ++c) {
      const double du = (out.xs + c - cu) / hw, dv = (out.ys + r - cv_) / hh;
      if (du * du + dv * dv <= 1.0) out.ellipse.emplace_back(c, r);
    }
  const size_t min_pixels = static_cast<size_t>(p.min_patch_size * p.min_patch_size) / 2;
  if (out.ellipse.size() < min_pixels) {
    fail(reason, "box too small or outside the image");
    return false;
  }
  // Texture of the whole ellipse (the boll's lint and outline): flat patches do not match.
  double sum = 0.0, sum2 = 0.0;
  for (const auto& q : out.ellipse) {
    const double g = out.grey.at<float>(q);
    sum += g;
    sum2 += g * g;
  }
  const double n = static_cast<double>(out.ellipse.size());
  if (!(std::sqrt(std::max(0.0, sum2 / n - (sum / n) * (sum / n))) >= p.min_texture)) {
    fail(reason, "too little texture");
    return false;
  }
  out.pixels = out.ellipse;
  if (p.mask == "white" && left.channels() == 3) {
    std::vector<float> g;
    g.reserve(out.ellipse.size());
    for (const auto& q : out.ellipse) g.push_back(out.grey.at<float>(q));
    const size_t k = std::min(g.size() - 1, static_cast<size_t>(0.95 * g.size()));
    std::nth_element(g.begin(), g.begin() + k, g.end());
    out.min_grey = p.min_brightness * g[k];
    std::vector<cv::Point> white;
    for (const auto& q : out.ellipse)
      if (isWhite(left.at<cv::Vec3b>(out.ys + q.y, out.xs + q.x), p.min_whiteness, out.min_grey))
        white.push_back(q);
    if (white.size() >= std::max(min_pixels, static_cast<size_t>(p.min_mask_fraction * out.ellipse.size()))) {
      out.pixels.swap(white);
      out.white = true;
    }
  }
  return true;
}

/// Share of the white boll pixels that are white in the right image at disparity d.
double rightWhiteShare(const cv::Mat& right, const Patch& patch, double d, const StereoParams& p) {
  const int di = static_cast<int>(std::lround(d));
  size_t white = 0;
  for (const auto& q : patch.pixels) {
    const int x = patch.xs + q.x - di, y = patch.ys + q.y;
    if (x >= 0 && x < right.cols && isWhite(right.at<cv::Vec3b>(y, x), p.min_whiteness, patch.min_grey))
      ++white;
  }
  return patch.pixels.empty() ? 0.0 : static_cast<double>(white) / patch.pixels.size();
}

/// SGBM over the box's strip; the mode of the boll pixels' disparities.
double sgbmDisparity(const cv::Mat& left, const cv::Mat& right, const Patch& patch, const StereoParams& p,
                     double* support, std::string* reason) {
  const int min_d = static_cast<int>(std::floor(p.min_disparity));
  const int bs = p.block_size;
  // SGBM leaves the first min_d + num_d columns of its input without a disparity: the strip
  // starts that far left of the patch, and near the image's left edge fewer disparities are
  // searched (a boll there cannot have a larger one: it would be outside the right image).
  int num_d = ((static_cast<int>(std::ceil(p.max_disparity)) - min_d + 15) / 16) * 16;
  num_d = std::min(num_d, ((patch.xs - bs - min_d) / 16) * 16);
  if (num_d < 16) return fail(reason, "patch leaves the right image");
  const int x0 = std::max(0, patch.xs - min_d - num_d - bs), x1 = std::min(left.cols, patch.xs + patch.pw + bs);
  const int y0 = std::max(0, patch.ys - bs), y1 = std::min(left.rows, patch.ys + patch.ph + bs);
  const cv::Rect strip(x0, y0, x1 - x0, y1 - y0);
  const int cn = left.channels();
  cv::Ptr<cv::StereoSGBM> sgbm = cv::StereoSGBM::create(
      min_d, num_d, bs, 8 * cn * bs * bs, 32 * cn * bs * bs, /*disp12MaxDiff=*/1, /*preFilterCap=*/63,
      static_cast<int>(std::lround(100.0 * p.uniqueness_ratio)), /*speckleWindowSize=*/0, /*speckleRange=*/0,
      cv::StereoSGBM::MODE_SGBM);
  cv::Mat disp;
  try {
    sgbm->compute(left(strip), right(strip), disp);  // CV_16S, 1/16 px
  } catch (const cv::Exception&) {
    return fail(reason, "stereo matcher failed on this box");
  }
  std::vector<double> d;
  d.reserve(patch.pixels.size());
  for (const auto& q : patch.pixels) {
    const int16_t v = disp.at<int16_t>(patch.ys + q.y - y0, patch.xs + q.x - x0);
    const double dv = v / 16.0;
    if (v >= min_d * 16 && dv <= p.max_disparity) d.push_back(dv);
  }
  if (d.size() < 3) return fail(reason, "no disparity (occluded or textureless)");
  const double lo = min_d + 1.0, hi = std::min(p.max_disparity, static_cast<double>(min_d + num_d - 1)) - 1.0;
  // Densest window of +-1 px, re-centred on its mean.
  std::sort(d.begin(), d.end());
  size_t best_i = 0, best_n = 0;
  for (size_t i = 0, j = 0; i < d.size(); ++i) {
    while (j < d.size() && d[j] <= d[i] + 2.0) ++j;
    if (j - i > best_n) {
      best_n = j - i;
      best_i = i;
    }
  }
  double centre = d[best_i] + 1.0, mean = centre;
  size_t n = 0;
  for (int it = 0; it < 3; ++it) {
    double sum = 0.0;
    n = 0;
    for (const double v : d)
      if (std::abs(v - centre) <= 1.0) {
        sum += v;
        ++n;
      }
    if (n == 0) break;
    mean = sum / n;
    centre = mean;
  }
  const double share = static_cast<double>(n) / patch.pixels.size();
  if (support) *support = share;
  if (share < p.min_support) return fail(reason, "no consistent disparity (occluded or textureless)");
  if (mean < lo || mean > hi) return fail(reason, "match at the edge of the disparity range");
  return mean;
}

/// ZNCC of the (dilated) boll pixels along the rows; parabola peak.
double znccDisparity(const cv::Mat& right, const Patch& patch, const StereoParams& p, double* score_out,
                     std::string* reason) {
  const int dmin = std::max(0, static_cast<int>(std::ceil(p.min_disparity)));
  const int dmax = std::min(static_cast<int>(std::floor(p.max_disparity)), patch.xs);
  if (dmax - dmin < 2) return fail(reason, "patch leaves the right image");
  std::vector<cv::Point> pixels = patch.pixels;
  if (patch.white && p.mask_dilation > 0) {
    cv::Mat m = cv::Mat::zeros(patch.ph, patch.pw, CV_8U);
    for (const auto& q : patch.pixels) m.at<uint8_t>(q) = 1;
    const int k = 2 * p.mask_dilation + 1;
    cv::dilate(m, m, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(k, k)));
    pixels.clear();
    for (const auto& q : patch.ellipse)
      if (m.at<uint8_t>(q)) pixels.push_back(q);
  }
  const size_t n = pixels.size();
  std::vector<double> t(n);
  double mean_t = 0.0;
  for (size_t k = 0; k < n; ++k) mean_t += (t[k] = patch.grey.at<float>(pixels[k]));
  mean_t /= n;
  double norm_t = 0.0;
  for (auto& x : t) {
    x -= mean_t;
    norm_t += x * x;
  }
  const double std_t = std::sqrt(norm_t / n);
  if (!(std_t >= p.min_texture) || std_t <= 0.0) return fail(reason, "too little texture");
  norm_t = std::sqrt(norm_t);
  const cv::Mat strip = greyRoi(right, cv::Rect(patch.xs - dmax, patch.ys, patch.pw + (dmax - dmin), patch.ph));
  const int count = dmax - dmin + 1;
  std::vector<double> score(count, -1.0);
  for (int i = 0; i < count; ++i) {
    const int off = dmax - (dmin + i);  // right patch at x = xs - d
    double s = 0.0, s2 = 0.0, st = 0.0;
    for (size_t k = 0; k < n; ++k) {
      const double r = strip.at<float>(pixels[k].y, pixels[k].x + off);
      s += r;
      s2 += r * r;
      st += t[k] * r;
    }
    const double var = s2 - s * s / n;
    score[i] = var > 1e-9 ? st / (norm_t * std::sqrt(var)) : -1.0;
  }
  const int best = static_cast<int>(std::max_element(score.begin(), score.end()) - score.begin());
  const double s1 = score[best];
  if (score_out) *score_out = s1;
  if (!finite(s1) || s1 < p.min_score) return fail(reason, "no match (low correlation)");
  if (best == 0 || best == count - 1) return fail(reason, "match at the edge of the disparity range");
  for (int i = 0; i < count; ++i) {  // every other local peak must be clearly worse
    if (std::abs(i - best) <= 1) continue;
    const bool peak = (i == 0 || score[i] >= score[i - 1]) && (i == count - 1 || score[i] >= score[i + 1]);
    if (peak && (1.0 - score[i]) <= (1.0 + p.uniqueness_ratio) * (1.0 - s1))
      return fail(reason, "ambiguous match");
  }
  const double a = score[best - 1], b = s1, c = score[best + 1];
  const double denom = a - 2.0 * b + c;
  const double delta = denom < 0.0 ? std::max(-0.5, std::min(0.5, 0.5 * (a - c) / denom)) : 0.0;
  return dmin + best + delta;
}
}  // namespace

bool StereoCamera::valid() const {
  return finite(fx) && finite(fy) && finite(cx) && finite(cy) && finite(baseline) && fx > 0 &&
         fy > 0 && baseline > 0 && width > 0 && height > 0;
}

StereoCamera StereoCamera::fromCameraInfo(const double* K, const double* P, int width, int height) {
  StereoCamera c;
  if (!K || !P) return c;
  c.fx = K[0];
  c.fy = K[4];
  c.cx = K[2];
  c.cy = K[5];
  c.baseline = P[0] != 0.0 ? -P[3] / P[0] : 0.0;
  c.width = width;
  c.height = height;
  return c;
}

double depthFromDisparity(double fx, double baseline, double d) {
  if (!finite(fx) || !finite(baseline) || !finite(d) || d <= 0.0) return kNaN;
  return fx * baseline / d;
}

std::vector<std::string> StereoParams::validate() const {
  std::vector<std::string> errors = common::validateParams(*this);
  if (!(min_disparity < max_disparity))
    errors.push_back("min_disparity = " + std::to_string(min_disparity) +
                     " must be below max_disparity = " + std::to_string(max_disparity));
  if (block_size % 2 == 0) errors.push_back("block_size = " + std::to_string(block_size) + " must be odd");
  return errors;
}

StereoLocator::StereoLocator(const StereoParams& params)
    : params_(params), params_ok_(params.validate().empty()) {}

double StereoLocator::disparity(const cv::Mat& left, const cv::Mat& right, const cv::Rect2d& box,
                                double* score_out, std::string* reason, double* mask_out) const {
  if (score_out) *score_out = 0.0;
  if (mask_out) *mask_out = 0.0;
  if (reason) reason->clear();
  if (left.empty() || right.empty()) return fail(reason, "empty image");
  if (left.size() != right.size() || left.type() != right.type())
    return fail(reason, "left and right images differ in size or type");
  if (left.depth() != CV_8U || (left.channels() != 1 && left.channels() != 3))
    return fail(reason, "images must be 8-bit grey or BGR");
  if (!finite(box.x) || !finite(box.y) || !finite(box.width) || !finite(box.height) || box.width <= 0 ||
      box.height <= 0)
    return fail(reason, "invalid box");
  if (box.width > params_.max_box_size || box.height > params_.max_box_size)
    return fail(reason, "box too large for a boll");
  if (!params_ok_) return fail(reason, "invalid stereo parameters");
  Patch patch;
  if (!buildPatch(left, box, params_, patch, reason)) return kNaN;
  if (mask_out) *mask_out = patch.white ? static_cast<double>(patch.pixels.size()) / patch.ellipse.size() : 0.0;
  const double d = params_.method == "zncc" ? znccDisparity(right, patch, params_, score_out, reason)
                                            : sgbmDisparity(left, right, patch, params_, score_out, reason);
  if (!finite(d)) return kNaN;
  if (patch.white && params_.min_right_white > 0.0 &&
      rightWhiteShare(right, patch, d, params_) < params_.min_right_white)
    return fail(reason, "boll hidden in the right image");
  return d;
}

StereoPoint StereoLocator::fromDisparity(double u, double v, double d, const StereoCamera& cam) const {
  StereoPoint p;
  p.disparity = d;
  if (!cam.valid()) {
    p.reason = "invalid camera";
    return p;
  }
  if (!finite(u) || !finite(v) || !finite(d) || d <= 0.0) {
    p.reason = "invalid disparity";
    return p;
  }
  const double radius = params_.boll_radius;
  auto centroid = [&](double uu, double vv, double dd) {
    const Eigen::Vector3d ray((uu - cam.cx) / cam.fx, (vv - cam.cy) / cam.fy, 1.0);
    const double z = cam.fx * cam.baseline / dd;
    return Eigen::Vector3d(z * ray + radius * ray.normalized());
  };
  p.depth = depthFromDisparity(cam.fx, cam.baseline, d);
  p.point = centroid(u, v, d);
  // Covariance: numerical Jacobian with respect to (u, v, d).
  Eigen::Matrix3d J;
  const double hu = 1e-3, hd = 1e-3 * std::max(1.0, d * 1e-2);
  J.col(0) = (centroid(u + hu, v, d) - centroid(u - hu, v, d)) / (2 * hu);
  J.col(1) = (centroid(u, v + hu, d) - centroid(u, v - hu, d)) / (2 * hu);
  J.col(2) = (centroid(u, v, d + hd) - centroid(u, v, d - hd)) / (2 * hd);
  const Eigen::Vector3d var(params_.centre_std * params_.centre_std, params_.centre_std * params_.centre_std,
                            params_.disparity_std * params_.disparity_std);
  p.covariance = J * var.asDiagonal() * J.transpose();
  if (!p.point.allFinite() || !p.covariance.allFinite()) {
    p.reason = "non-finite result";
    return p;
  }
  p.valid = true;
  return p;
}

StereoPoint StereoLocator::locate(const cv::Mat& left, const cv::Mat& right, const cv::Rect2d& box,
                                  const StereoCamera& cam) const {
  StereoPoint p;
  if (!cam.valid()) {
    p.reason = "invalid camera";
    return p;
  }
  if (!left.empty() && (left.cols != cam.width || left.rows != cam.height)) {
    p.reason = "image size does not match the camera info";
    return p;
  }
  double score = 0.0, mask_fraction = 0.0;
  std::string reason;
  const double d = disparity(left, right, box, &score, &reason, &mask_fraction);
  if (!finite(d)) {
    p.reason = reason;
    p.score = score;
    p.mask_fraction = mask_fraction;
    return p;
  }
  p = fromDisparity(box.x + 0.5 * box.width, box.y + 0.5 * box.height, d, cam);
  p.score = score;
  p.mask_fraction = mask_fraction;
  return p;
}

}  // namespace perception
}  // namespace cotton_rover
