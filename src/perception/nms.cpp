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
  std::vector<cv::Rect2d> boxes;
  std::vector<float> scores;
  std::vector<int> classes;
  for (const auto& d : detections) {
    boxes.push_back(d.box);
    scores.push_back(d.confidence);
    classes.push_back(d.class_id);
  }
  std::vector<Detection> out;
  for (const int i : nmsIndices(boxes, scores, classes, iou_threshold)) out.push_back(detections[i]);
  return out;
}

}  // namespace perception
}  // namespace cotton_rover
