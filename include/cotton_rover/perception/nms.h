#pragma once
/// @file nms.h
/// Intersection over union and class-aware greedy non-maximum suppression.

#include <vector>

#include <opencv2/core.hpp>

namespace cotton_rover {
namespace perception {

/// One detected object in image pixels.
struct Detection {
  cv::Rect2d box;          ///< [px] in the original frame
  float confidence = 0.0f;  ///< objectness x class probability, 0..1
  int class_id = 0;
};

/// Intersection over union of two boxes (0 when either is empty or not finite).
double iou(const cv::Rect2d& a, const cv::Rect2d& b);

/// Greedy NMS: boxes in order of decreasing score; a box is dropped when it overlaps a kept box
/// of the same class with IoU > `iou_threshold`.  Returns the kept indices, best score first.
/// `class_ids` may be empty (one class); otherwise it must have one entry per box.  Boxes with a
/// non-finite score or box are dropped.
std::vector<int> nmsIndices(const std::vector<cv::Rect2d>& boxes, const std::vector<float>& scores,
                            const std::vector<int>& class_ids, double iou_threshold);

/// NMS over detections (class-aware); the result is sorted by decreasing confidence.
std::vector<Detection> nms(const std::vector<Detection>& detections, double iou_threshold);

/// Box voting: each kept detection's box becomes the confidence-weighted mean of the boxes of
/// `candidates` of its class that overlap it with IoU >= `vote_iou` (its own among them), so the
/// box of an object several candidates saw is the consensus, not the single best-scoring guess.
/// Confidences and classes are unchanged; a kept box no candidate overlaps stays as it is.
std::vector<Detection> voteBoxes(const std::vector<Detection>& kept, const std::vector<Detection>& candidates,
                                 double vote_iou);

/// Fuses the detections of several passes over one frame (test-time augmentation: a mirrored
/// frame, other input sizes), each already suppressed and in frame pixels.  The union is
/// suppressed at `nms_iou`; each kept box becomes one object whose confidence is the power mean
/// (exponent `power`) over the passes of that pass's best same-class box overlapping it with IoU
/// >= `match_iou` (0 for a pass without one), (sum_p s_p^power / n)^(1/power), and whose box is
/// the confidence-weighted mean of those boxes.  power 1 is the arithmetic mean: an object every
/// pass sees at one score keeps it, one that a single pass of n sees gets 1/n of it.  A power
/// below 1 leans towards the lowest score: passes that disagree (one sure, one doubtful) give
/// less than their mean, so a box only some passes believe costs more.  Returns the objects
/// scoring at least `confidence_threshold`, suppressed again, best first.  `power` <= 0 or not
/// finite is taken as 1.
std::vector<Detection> fusePasses(const std::vector<std::vector<Detection>>& passes, double nms_iou,
                                  double match_iou, double confidence_threshold, double power = 1.0);

}  // namespace perception
}  // namespace cotton_rover
