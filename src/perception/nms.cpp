// IoU and class-aware greedy NMS (see nms.h).
#include "cotton_rover/perception/nms.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace cotton_rover {
namespace perception {

namespace {
bool finiteBox(const cv::Rect2d& r) {
  return std::isfinite(r.x) && std::isfinite(r.y) && std::isfinite(r.width) &&
         std::isfinite(r.height);
}

// Detections as the parallel arrays nmsIndices() takes.
struct Columns {
  std::vector<cv::Rect2d> boxes;
  std::vector<float> scores;
  std::vector<int> classes;
  explicit Columns(const std::vector<Detection>& detections) {
    for (const auto& d : detections) {
      boxes.push_back(d.box);
      scores.push_back(d.confidence);
      classes.push_back(d.class_id);
    }
  }
};

// The confidence-weighted mean of boxes (their corners), as box voting and pass fusion take it.
struct WeightedBox {
  double sum = 0.0, x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
  void add(const cv::Rect2d& b, double w) {
    sum += w;
    x0 += w * b.x;
    y0 += w * b.y;
    x1 += w * (b.x + b.width);
    y1 += w * (b.y + b.height);
  }
  cv::Rect2d mean() const { return cv::Rect2d(x0 / sum, y0 / sum, (x1 - x0) / sum, (y1 - y0) / sum); }
};
}  // namespace

double iou(const cv::Rect2d& a, const cv::Rect2d& b) {
  if (!finiteBox(a) || !finiteBox(b) || a.width <= 0 || a.height <= 0 || b.width <= 0 ||
      b.height <= 0)
    return 0.0;
  const double ix = std::min(a.x + a.width, b.x + b.width) - std::max(a.x, b.x);
  const double iy = std::min(a.y + a.height, b.y + b.height) - std::max(a.y, b.y);
  if (ix <= 0 || iy <= 0) return 0.0;
  const double inter = ix * iy;
  const double uni = a.area() + b.area() - inter;
  return uni > 0 ? inter / uni : 0.0;
}

std::vector<int> nmsIndices(const std::vector<cv::Rect2d>& boxes, const std::vector<float>& scores,
                            const std::vector<int>& class_ids, double iou_threshold) {
  std::vector<int> kept;
  if (boxes.size() != scores.size()) return kept;
  if (!class_ids.empty() && class_ids.size() != boxes.size()) return kept;
  std::vector<int> order;
  for (size_t i = 0; i < boxes.size(); ++i)
    if (std::isfinite(scores[i]) && finiteBox(boxes[i])) order.push_back(static_cast<int>(i));
  // Stable: equal scores keep their input order, so the result is deterministic.
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return scores[a] > scores[b]; });
  for (const int i : order) {
    bool keep = true;
    for (const int k : kept) {
      if (!class_ids.empty() && class_ids[i] != class_ids[k]) continue;
      if (iou(boxes[i], boxes[k]) > iou_threshold) {
        keep = false;
        break;
      }
    }
    if (keep) kept.push_back(i);
  }
  return kept;
}

std::vector<Detection> nms(const std::vector<Detection>& detections, double iou_threshold) {
  const Columns c(detections);
  std::vector<Detection> out;
  for (const int i : nmsIndices(c.boxes, c.scores, c.classes, iou_threshold)) out.push_back(detections[i]);
  return out;
}

std::vector<Detection> voteBoxes(const std::vector<Detection>& kept, const std::vector<Detection>& candidates,
                                 double vote_iou) {
  std::vector<Detection> out = kept;
  for (auto& k : out) {
    WeightedBox voted;
    for (const auto& c : candidates)
      if (c.class_id == k.class_id && c.confidence > 0.0f && iou(c.box, k.box) >= vote_iou)
        voted.add(c.box, c.confidence);
    if (voted.sum > 0.0) k.box = voted.mean();
  }
  return out;
}

std::vector<Detection> fusePasses(const std::vector<std::vector<Detection>>& passes, double nms_iou,
                                  double match_iou, double confidence_threshold, double power) {
  if (passes.empty()) return {};
  if (!(power > 0.0) || !std::isfinite(power)) power = 1.0;
  std::vector<Detection> all;
  std::vector<size_t> pass_of;
  for (size_t p = 0; p < passes.size(); ++p)
    for (const auto& d : passes[p]) {
      all.push_back(d);
      pass_of.push_back(p);
    }
  const Columns c(all);
  const std::vector<cv::Rect2d>& boxes = c.boxes;
  const std::vector<float>& scores = c.scores;
  const std::vector<int>& classes = c.classes;
  const double n = static_cast<double>(passes.size());
  std::vector<Detection> fused;
  for (const int k : nmsIndices(boxes, scores, classes, nms_iou)) {
    WeightedBox object;
    double powered = 0.0;  // sum over the passes of score^power (a pass without a box adds 0)
    for (size_t p = 0; p < passes.size(); ++p) {
      int best = -1;
      for (size_t j = 0; j < all.size(); ++j)
        if (pass_of[j] == p && classes[j] == classes[k] && iou(boxes[j], boxes[k]) >= match_iou &&
            (best < 0 || scores[j] > scores[best]))
          best = static_cast<int>(j);
      if (best >= 0 && scores[best] > 0.0f) {
        object.add(boxes[best], scores[best]);
        powered += std::pow(static_cast<double>(scores[best]), power);
      }
    }
    const double score = std::pow(powered / n, 1.0 / power);  // power 1: exactly object.sum / n
    if (!(object.sum > 0.0) || score < confidence_threshold) continue;
    fused.push_back({object.mean(), static_cast<float>(std::min(1.0, score)), classes[k]});
  }
  return nms(fused, nms_iou);
}

}  // namespace perception
}  // namespace cotton_rover
