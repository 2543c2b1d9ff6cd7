#pragma once
/// @file detection_metrics.h
/// Detection quality over a set of images: precision and recall at a confidence threshold, and
/// average precision at an IoU threshold (0.5 by default; PASCAL VOC 2010+ all-point
/// interpolation), per class and their mean (mAP@IoU).  Matching as in VOC: detections in order
/// of decreasing score, each matched to the unmatched ground-truth box of its class with the
/// highest IoU >= the IoU threshold; a detection whose best box is already taken is a false
/// positive.  "Difficult" boxes (VOC's difficult flag, COCO's ignore regions: here the real bolls
/// the labelling rule does not require) are neither: a detection that matches no ground truth but
/// overlaps one of them by IoU >= the threshold is left out of the counts and of AP, and they are
/// never missed.
///
/// Only the evaluated classes count (DetectionEvalOptions::classes, e.g. those the model has):
/// label boxes of other classes are excluded (counted per class in
/// DetectionMetrics::excluded_truths), and so are detections of other classes.

#include <map>
#include <set>
#include <vector>

#include <opencv2/core.hpp>

#include "cotton_rover/perception/nms.h"

namespace cotton_rover {
namespace perception {

/// Ground truth and detections of one image.
struct ImageDetections {
  std::vector<cv::Rect2d> truth;    ///< ground-truth boxes [px]
  std::vector<int> truth_class;     ///< one per box; empty = every box class 0
  std::vector<cv::Rect2d> ignore;   ///< difficult boxes [px]: neither to find nor false
  std::vector<int> ignore_class;    ///< one per ignore box; empty = every box class 0
  std::vector<Detection> detections;  ///< every detection, any score (AP uses them all)
};

/// How to evaluate.
struct DetectionEvalOptions {
  double confidence_threshold = 0.5;  ///< precision and recall use detections scoring at least this
  double iou_threshold = 0.5;         ///< a detection matches a box with IoU >= this
  std::set<int> classes;              ///< classes evaluated; empty = every class present
};

/// Figures of one class (or of all evaluated classes together).
struct ClassMetrics {
  int truths = 0;           ///< ground-truth boxes
  int detections = 0;       ///< detections at or above the threshold, less the ignored
  int true_positives = 0;   ///< at the threshold
  int false_positives = 0;  ///< at the threshold
  int ignored = 0;          ///< detections at the threshold on difficult boxes (not counted)
  double precision = 0.0;   ///< TP / detections at the threshold (0 when none)
  double recall = 0.0;      ///< TP / truths (0 when no truth)
  double ap = 0.0;          ///< average precision at the IoU threshold (0 when no truth)
};

/// Figures of one evaluation.  The ClassMetrics part is over every evaluated class (micro
/// average), except `ap`, which equals `map`: the mean of the per-class AP over the evaluated
/// classes with ground truth.
struct DetectionMetrics : ClassMetrics {
  int images = 0;
  double confidence_threshold = 0.0;  ///< as evaluated
  double iou_threshold = 0.5;         ///< as evaluated
  double map = 0.0;                   ///< mean AP over classes with ground truth (mAP@IoU)
  std::map<int, ClassMetrics> per_class;  ///< every evaluated class with truth or detections
  std::map<int, int> excluded_truths;     ///< label boxes of classes not evaluated, per class
  int excluded_detections = 0;            ///< detections of classes not evaluated (any score)
};

/// Average precision from a precision/recall curve (points in order of decreasing score),
/// all-point interpolated: the area under the monotone precision envelope.
double averagePrecision(const std::vector<double>& recall, const std::vector<double>& precision);

/// Evaluate; precision and recall use detections with confidence >= the threshold, AP uses all.
DetectionMetrics evaluateDetections(const std::vector<ImageDetections>& images,
                                    const DetectionEvalOptions& options);

/// Same with every class present evaluated.
DetectionMetrics evaluateDetections(const std::vector<ImageDetections>& images, double threshold,
                                    double iou_threshold = 0.5);

}  // namespace perception
}  // namespace cotton_rover
