// Precision, recall and VOC all-point AP at an IoU threshold (see detection_metrics.h).
#include "cotton_rover/perception/detection_metrics.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace cotton_rover {
namespace perception {

namespace {
int truthClass(const ImageDetections& im, size_t k) {
  return im.truth_class.size() == im.truth.size() ? im.truth_class[k] : 0;
}

int ignoreClass(const ImageDetections& im, size_t k) {
  return im.ignore_class.size() == im.ignore.size() ? im.ignore_class[k] : 0;
}

/// The detection overlaps a difficult box of its class by IoU >= `iou_threshold`.
bool onDifficult(const ImageDetections& im, const Detection& d, double iou_threshold) {
  for (size_t k = 0; k < im.ignore.size(); ++k)
    if (ignoreClass(im, k) == d.class_id && iou(d.box, im.ignore[k]) >= iou_threshold) return true;
  return false;
}

/// Per detection (image, index), in order of decreasing score, whether it is a true positive.
struct Scored {
  float score;
  size_t image, index;
};

/// (score, true positive) per counted detection; `ignored` counts those left out on difficult boxes.
std::vector<std::pair<float, bool>> matchClass(const std::vector<ImageDetections>& images, int cls,
                                               double iou_threshold, double min_score, int* ignored = nullptr) {
  std::vector<Scored> order;
  for (size_t i = 0; i < images.size(); ++i)
    for (size_t k = 0; k < images[i].detections.size(); ++k) {
      const Detection& d = images[i].detections[k];
      if (d.class_id == cls && std::isfinite(d.confidence) && d.confidence >= min_score)
        order.push_back({d.confidence, i, k});
    }
  std::stable_sort(order.begin(), order.end(),
                   [](const Scored& a, const Scored& b) { return a.score > b.score; });
  std::vector<std::vector<bool>> taken(images.size());
  for (size_t i = 0; i < images.size(); ++i) taken[i].assign(images[i].truth.size(), false);
  std::vector<std::pair<float, bool>> out;
  for (const Scored& s : order) {
    const ImageDetections& im = images[s.image];
    double best = 0.0;
    int best_k = -1;
    for (size_t k = 0; k < im.truth.size(); ++k) {
      if (truthClass(im, k) != cls) continue;
      const double o = iou(im.detections[s.index].box, im.truth[k]);
      if (o > best) {
        best = o;
        best_k = static_cast<int>(k);
      }
    }
    bool tp = false;
    if (best_k >= 0 && best >= iou_threshold && !taken[s.image][best_k]) {
      taken[s.image][best_k] = true;
      tp = true;
    } else if (onDifficult(im, im.detections[s.index], iou_threshold)) {
      if (ignored) ++*ignored;
      continue;
    }
    out.emplace_back(s.score, tp);
  }
  return out;
}
}  // namespace

double averagePrecision(const std::vector<double>& recall, const std::vector<double>& precision) {
  if (recall.empty() || recall.size() != precision.size()) return 0.0;
  std::vector<double> r{0.0}, p{0.0};
  r.insert(r.end(), recall.begin(), recall.end());
  p.insert(p.end(), precision.begin(), precision.end());
  r.push_back(1.0);
  p.push_back(0.0);
  for (size_t i = p.size() - 1; i > 0; --i) p[i - 1] = std::max(p[i - 1], p[i]);
  double ap = 0.0;
  for (size_t i = 1; i < r.size(); ++i) ap += (r[i] - r[i - 1]) * p[i];
  return ap;
}

DetectionMetrics evaluateDetections(const std::vector<ImageDetections>& images,
                                    const DetectionEvalOptions& options) {
  DetectionMetrics m;
  m.images = static_cast<int>(images.size());
  m.confidence_threshold = options.confidence_threshold;
  m.iou_threshold = options.iou_threshold;
  const auto evaluated = [&](int cls) { return options.classes.empty() || options.classes.count(cls) > 0; };
  std::set<int> classes;
  for (const auto& im : images) {
    for (size_t k = 0; k < im.truth.size(); ++k) {
      const int cls = truthClass(im, k);
      if (evaluated(cls)) {
        ++m.per_class[cls].truths;
        classes.insert(cls);
      } else {
        ++m.excluded_truths[cls];
      }
    }
    for (const auto& d : im.detections) {
      if (evaluated(d.class_id)) classes.insert(d.class_id);
      else ++m.excluded_detections;
    }
  }

  double ap_sum = 0.0;
  int ap_classes = 0;
  for (const int cls : classes) {
    ClassMetrics& c = m.per_class[cls];
    // Precision / recall at the threshold (matching only among detections above it).
    for (const auto& [score, tp] :
         matchClass(images, cls, options.iou_threshold, options.confidence_threshold, &c.ignored)) {
      (void)score;
      ++c.detections;
      if (tp) ++c.true_positives;
      else ++c.false_positives;
    }
    c.precision = c.detections ? static_cast<double>(c.true_positives) / c.detections : 0.0;
    c.recall = c.truths ? static_cast<double>(c.true_positives) / c.truths : 0.0;
    m.truths += c.truths;
    m.detections += c.detections;
    m.true_positives += c.true_positives;
    m.false_positives += c.false_positives;
    m.ignored += c.ignored;
    if (c.truths == 0) continue;
    // AP over every detection.
    const auto all = matchClass(images, cls, options.iou_threshold, -1e30);
    std::vector<double> rec, prec;
    int tp = 0, fp = 0;
    for (const auto& [score, is_tp] : all) {
      (void)score;
      if (is_tp) ++tp;
      else ++fp;
      rec.push_back(static_cast<double>(tp) / c.truths);
      prec.push_back(static_cast<double>(tp) / (tp + fp));
    }
    c.ap = averagePrecision(rec, prec);
    ap_sum += c.ap;
    ++ap_classes;
  }
  m.precision = m.detections ? static_cast<double>(m.true_positives) / m.detections : 0.0;
  m.recall = m.truths ? static_cast<double>(m.true_positives) / m.truths : 0.0;
  m.map = ap_classes ? ap_sum / ap_classes : 0.0;
  m.ap = m.map;
  return m;
}

DetectionMetrics evaluateDetections(const std::vector<ImageDetections>& images, double threshold,
                                    double iou_threshold) {
  DetectionEvalOptions options;
  options.confidence_threshold = threshold;
  options.iou_threshold = iou_threshold;
  return evaluateDetections(images, options);
}

}  // namespace perception
}  // namespace cotton_rover
