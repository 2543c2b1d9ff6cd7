// Row direction from a fisheye image (see row_heading.h).
#include "cotton_rover/perception/row_heading.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace cotton_rover {
namespace perception {

namespace {

/// Otsu's threshold of a 256-bin histogram.
int otsu(const std::array<double, 256>& hist) {
  double total = 0.0, sum = 0.0;
  for (int i = 0; i < 256; ++i) {
    total += hist[i];
    sum += i * hist[i];
  }
  double w0 = 0.0, sum0 = 0.0, best = -1.0;
  int threshold = 0;
  for (int i = 0; i < 256; ++i) {
    w0 += hist[i];
    if (w0 <= 0.0) continue;
    const double w1 = total - w0;
    if (w1 <= 0.0) break;
    sum0 += i * hist[i];
    const double m0 = sum0 / w0, m1 = (sum - sum0) / w1;
    const double between = w0 * w1 * (m0 - m1) * (m0 - m1);
    if (between > best) {
      best = between;
      threshold = i;
    }
  }
  return threshold;
}

struct Cell {
  float x, y;  ///< ahead, left [m]
};

/// Lateral histogram of `cells` for the row direction `angle`.
void lateralHistogram(const std::vector<Cell>& cells, double angle, double offset, double bin,
                      std::vector<double>& hist) {
  std::fill(hist.begin(), hist.end(), 0.0);
  const double s = std::sin(angle), c = std::cos(angle);
  const int n = static_cast<int>(hist.size());
  for (const Cell& p : cells) {
    const int k = static_cast<int>(std::floor((-p.x * s + p.y * c - offset) / bin));
    if (k >= 0 && k < n) hist[k] += 1.0;
  }
}

/// Variance over the bins of the vegetation fraction veg / seen (weighted by the seen cells), so
/// that the grid's own outline does not favour any direction.  Rows aligned with the direction
/// give full bins over the rows and empty ones over the furrows.  Bins with few seen cells (the
/// grid's corners) are left out.
double fractionVariance(const std::vector<double>& veg, const std::vector<double>& seen) {
  double peak = 0.0;
  for (double a : seen) peak = std::max(peak, a);
  double w = 0.0, sum = 0.0, sum2 = 0.0;
  for (size_t k = 0; k < veg.size(); ++k) {
    if (seen[k] < 0.25 * peak) continue;
    const double f = veg[k] / seen[k];
    w += seen[k];
    sum += seen[k] * f;
    sum2 += seen[k] * f * f;
  }
  if (w <= 0.0) return 0.0;
  const double mean = sum / w;
  return std::max(0.0, sum2 / w - mean * mean);
}

}  // namespace

std::vector<std::string> RowHeadingParams::consistency() const {
  std::vector<std::string> errors;
  if (ahead_max <= ahead_min) errors.push_back("ahead_max must exceed ahead_min");
  if (max_vegetation <= min_vegetation) errors.push_back("max_vegetation must exceed min_vegetation");
  return errors;
}

std::vector<std::string> RowHeadingParams::validate() const {
  auto errors = common::validateParams(*this);
  const auto more = consistency();
  errors.insert(errors.end(), more.begin(), more.end());
  return errors;
}

RowHeadingEstimator::RowHeadingEstimator(const common::FisheyeCameraParams& camera, const RowHeadingParams& params)
    : camera_(camera), params_(params) {
  auto errors = camera.validate();
  const auto more = params.validate();
  errors.insert(errors.end(), more.begin(), more.end());
  if (!errors.empty()) throw std::invalid_argument("bad row heading parameters:\n" + common::joinErrors(errors));
  const common::FisheyeModel model(camera);
  const int rows = static_cast<int>(std::ceil((params.ahead_max - params.ahead_min) / params.cell));
  const int cols = static_cast<int>(std::ceil(2.0 * params.half_width / params.cell));
  map_x_.create(rows, cols, CV_32F);
  map_y_.create(rows, cols, CV_32F);
  valid_ = cv::Mat::zeros(rows, cols, CV_8U);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) {
      const double x = params.ahead_max - (i + 0.5) * params.cell;
      const double y = params.half_width - (j + 0.5) * params.cell;
      double u = -1.0, v = -1.0;
      const bool ok = model.pointToPixel(Eigen::Vector3d(x, y, params.plane_height), u, v);
      map_x_.at<float>(i, j) = ok ? static_cast<float>(u) : -1.0f;
      map_y_.at<float>(i, j) = ok ? static_cast<float>(v) : -1.0f;
      if (ok) {
        valid_.at<uint8_t>(i, j) = 255;
        ++valid_count_;
      }
    }
  // The seen cells' lateral histogram per search angle (the same for every image).
  std::vector<Cell> seen;
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j)
      if (valid_.at<uint8_t>(i, j))
        seen.push_back({static_cast<float>(params.ahead_max - (i + 0.5) * params.cell),
                        static_cast<float>(params.half_width - (j + 0.5) * params.cell)});
  reach_ = params.half_width + params.ahead_max * std::sin(params.max_angle) + params.bin;
  const size_t bins = static_cast<size_t>(std::ceil(2.0 * reach_ / params.bin));
  steps_ = static_cast<int>(std::ceil(params.max_angle / params.angle_step));
  seen_hist_.assign(2 * steps_ + 1, std::vector<double>(bins, 0.0));
  for (int k = -steps_; k <= steps_; ++k)
    lateralHistogram(seen, k * params.angle_step, -reach_, params.bin, seen_hist_[k + steps_]);
}

cv::Mat RowHeadingEstimator::topDown(const cv::Mat& bgr) const {
  cv::Mat top;
  cv::remap(bgr, top, map_x_, map_y_, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0, 0, 0));
  return top;
}

RowHeading RowHeadingEstimator::estimate(const cv::Mat& bgr) const {
  RowHeading out;
  if (bgr.empty() || bgr.type() != CV_8UC3 || bgr.cols != camera_.width || bgr.rows != camera_.height) {
    out.reason = "not a BGR image of the camera's size";
    return out;
  }
  if (valid_count_ == 0) {
    out.reason = "the grid is not in view";
    return out;
  }
  const cv::Mat top = topDown(bgr);
  // Excess green on chromaticities (robust to shadows); dark pixels count as soil.
  std::vector<float> exg;
  std::vector<Cell> seen;  // in the same order as the constructor's
  exg.reserve(valid_count_);
  seen.reserve(valid_count_);
  std::array<double, 256> hist{};
  for (int i = 0; i < top.rows; ++i) {
    const auto* px = top.ptr<cv::Vec3b>(i);
    const auto* ok = valid_.ptr<uint8_t>(i);
    for (int j = 0; j < top.cols; ++j) {
      if (!ok[j]) continue;
      const double b = px[j][0], g = px[j][1], r = px[j][2];
      const double sum = b + g + r;
      const float e = sum < 30.0 ? 0.0f : static_cast<float>((2.0 * g - r - b) / sum);
      exg.push_back(e);
      seen.push_back({static_cast<float>(params_.ahead_max - (i + 0.5) * params_.cell),
                      static_cast<float>(params_.half_width - (j + 0.5) * params_.cell)});
      hist[std::max(0, std::min(255, static_cast<int>((e + 1.0f) * 127.5f)))] += 1.0;
    }
  }
  const double threshold = std::max(params_.min_exg, otsu(hist) / 127.5 - 1.0);
  std::vector<Cell> cells;
  for (size_t k = 0; k < exg.size(); ++k)
    if (exg[k] > threshold) cells.push_back(seen[k]);
  out.vegetation = static_cast<double>(cells.size()) / valid_count_;
  if (out.vegetation < params_.min_vegetation || out.vegetation > params_.max_vegetation) {
    out.reason = out.vegetation < params_.min_vegetation ? "too little vegetation in view" : "vegetation everywhere";
    return out;
  }
  // The rows must run through the whole grid: not ending (headland) or broken off in its far half.
  const double mid = 0.5 * (params_.ahead_min + params_.ahead_max);
  double near_seen = 0.0, far_seen = 0.0, near_veg = 0.0, far_veg = 0.0;
  for (const Cell& p : seen) (p.x > mid ? far_seen : near_seen) += 1.0;
  for (const Cell& p : cells) (p.x > mid ? far_veg : near_veg) += 1.0;
  const double near_fraction = near_seen > 0.0 ? near_veg / near_seen : 0.0;
  const double far_fraction = far_seen > 0.0 ? far_veg / far_seen : 0.0;
  out.far_ratio = near_fraction > 0.0 ? far_fraction / near_fraction : 0.0;
  if (out.far_ratio < params_.min_far_ratio) {
    out.reason = "the rows end in view";
    return out;
  }

  // Radon-style search: the direction whose lateral projection is sharpest; every 4th angle,
  // then every angle around the best.
  const double reach = reach_;
  const int steps = steps_;
  const int count = 2 * steps + 1;
  std::vector<double> bins(seen_hist_.front().size(), 0.0);
  std::vector<double> scores(count, -1.0);
  auto score = [&](int k) {
    if (scores[k] < 0.0) {
      lateralHistogram(cells, (k - steps) * params_.angle_step, -reach, params_.bin, bins);
      scores[k] = fractionVariance(bins, seen_hist_[k]);
    }
    return scores[k];
  };
  constexpr int kCoarse = 4;
  int best = 0;
  double coarse_sum = 0.0;
  int coarse_n = 0;
  for (int k = 0; k < count; k += kCoarse) {
    coarse_sum += score(k);
    ++coarse_n;
    if (score(k) > score(best)) best = k;
  }
  for (int k = std::max(0, best - kCoarse + 1); k <= std::min(count - 1, best + kCoarse - 1); ++k)
    if (score(k) > score(best)) best = k;
  const double mean = coarse_sum / std::max(1, coarse_n);
  out.contrast = mean > 0.0 ? scores[best] / mean : 0.0;
  if (!(out.contrast >= params_.min_contrast)) {
    out.reason = "no row structure in view";
    return out;
  }
  double delta = 0.0;
  if (best > 0 && best + 1 < count) {
    const double a = score(best - 1), b = score(best), c = score(best + 1);
    const double den = a - 2.0 * b + c;
    if (den < 0.0) delta = std::max(-0.5, std::min(0.5, 0.5 * (a - c) / den));
  }
  const double angle0 = (best - steps + delta) * params_.angle_step;

  // Row bands: peaks of the lateral histogram at angle0, then a line fit through each.
  lateralHistogram(cells, angle0, -reach, params_.bin, bins);
  const double peak_max = *std::max_element(bins.begin(), bins.end());
  const int half = std::max(1, static_cast<int>(std::round(params_.band_half_width / params_.bin)));
  const double s0 = std::sin(angle0), c0 = std::cos(angle0);
  double info = 0.0;
  for (int k = 0; k < static_cast<int>(bins.size()); ++k) {
    if (bins[k] < 0.25 * peak_max) continue;
    bool is_max = true;
    for (int j = std::max(0, k - 2 * half); j <= std::min(static_cast<int>(bins.size()) - 1, k + 2 * half); ++j)
      if (bins[j] > bins[k] || (bins[j] == bins[k] && j < k)) is_max = false;
    if (!is_max) continue;
    const double centre = -reach + (k + 0.5) * params_.bin;
    double n = 0.0, sa = 0.0, sl = 0.0, saa = 0.0, sal = 0.0, sll = 0.0;
    for (const Cell& p : cells) {
      const double l = -p.x * s0 + p.y * c0;
      if (std::fabs(l - centre) > params_.band_half_width) continue;
      const double a = p.x * c0 + p.y * s0;
      n += 1.0, sa += a, sl += l, saa += a * a, sal += a * l, sll += l * l;
    }
    if (n < 20.0) continue;
    const double sxx = saa - sa * sa / n, sxy = sal - sa * sl / n, syy = sll - sl * sl / n;
    if (sxx < 0.25 * n) continue;  // the band's cells span less than ~1.7 m along the row
    const double slope = sxy / sxx;
    const double residual = std::max(1e-6, (syy - slope * sxy) / std::max(1.0, n - 2.0));
    const double w = sxx / residual;  // 1 / standard error^2 of the slope
    info += w;
    ++out.rows;
  }
  if (out.rows == 0 || !(info > 0.0)) {
    out.reason = "no row band long enough for a line fit";
    return out;
  }
  // The estimate is the search's (the line fits' slopes are biased where the grid's outline cuts
  // a band); the fits' scatter gives its uncertainty.
  double yaw = angle0;
  yaw = std::remainder(yaw, M_PI);  // a line: direction mod pi
  const double std_dev = std::max(params_.min_std, params_.std_scale * std::sqrt(1.0 / info));
  out.relative_yaw = yaw;
  out.variance = std_dev * std_dev;
  out.valid = std::isfinite(yaw) && std::isfinite(out.variance);
  if (!out.valid) out.reason = "estimate not finite";
  return out;
}

}  // namespace perception
}  // namespace cotton_rover
