// Precision, recall and VOC all-point AP on hand-made cases: IoU threshold, classes, difficult boxes.
#include <gtest/gtest.h>

#include "cotton_rover/perception/detection_metrics.h"

using namespace cotton_rover::perception;

namespace {
Detection det(double x, double y, float score, int cls = 0) {
  return Detection{cv::Rect2d(x, y, 20, 20), score, cls};
}
}  // namespace

TEST(DetectionMetrics, HandMadeCase) {
  // Image A: truths T1 (0,0) and T2 (100,0); image B: truth T3 (50,50).
  ImageDetections a, b;
  a.truth = {cv::Rect2d(0, 0, 20, 20), cv::Rect2d(100, 0, 20, 20)};
  b.truth = {cv::Rect2d(50, 50, 20, 20)};
  a.detections = {det(0, 0, 0.9f),     // TP on T1
                  det(300, 300, 0.8f),  // FP: nothing there
                  det(2, 1, 0.7f),      // FP: duplicate of T1 (IoU 0.75 but T1 is taken)
                  det(101, 1, 0.3f)};   // TP on T2 (IoU 0.9)
  b.detections = {det(52, 50, 0.6f)};   // TP on T3 (IoU 0.82)
  // Ranked: TP FP FP TP TP -> recall 1/3 1/3 1/3 2/3 1, precision 1 1/2 1/3 1/2 3/5;
  // envelope 1 .6 .6 .6 .6 -> AP = 1/3 * 1 + 1/3 * 0.6 + 1/3 * 0.6.
  const DetectionMetrics m = evaluateDetections({a, b}, 0.5);
  EXPECT_EQ(m.images, 2);
  EXPECT_EQ(m.truths, 3);
  EXPECT_NEAR(m.map, (1.0 + 0.6 + 0.6) / 3.0, 1e-12);
  EXPECT_NEAR(m.per_class.at(0).ap, m.map, 1e-12);
  // At 0.5: 4 detections, TP 2 -> precision 0.5, recall 2/3.
  EXPECT_EQ(m.detections, 4);
  EXPECT_EQ(m.true_positives, 2);
  EXPECT_EQ(m.false_positives, 2);
  EXPECT_DOUBLE_EQ(m.precision, 0.5);
  EXPECT_DOUBLE_EQ(m.recall, 2.0 / 3.0);
  // A low threshold takes the 0.3 detection in too.
  const DetectionMetrics low = evaluateDetections({a, b}, 0.1);
  EXPECT_DOUBLE_EQ(low.recall, 1.0);
  EXPECT_DOUBLE_EQ(low.precision, 3.0 / 5.0);
}

TEST(DetectionMetrics, IouBelowHalfIsAMissAndClassesAreSeparate) {
  ImageDetections a;
  a.truth = {cv::Rect2d(0, 0, 20, 20), cv::Rect2d(100, 100, 20, 20)};
  a.truth_class = {0, 1};
  a.detections = {det(10, 0, 0.9f, 0),      // IoU 1/3 with T(class 0): FP
                  det(100, 100, 0.8f, 0)};  // right box, wrong class: FP
  const DetectionMetrics m = evaluateDetections({a}, 0.5);
  EXPECT_EQ(m.true_positives, 0);
  EXPECT_DOUBLE_EQ(m.precision, 0.0);
  EXPECT_DOUBLE_EQ(m.recall, 0.0);
  EXPECT_DOUBLE_EQ(m.map, 0.0);
  ASSERT_EQ(m.per_class.size(), 2u);  // both classes with truth count
}

TEST(DetectionMetrics, PerfectAndEmpty) {
  ImageDetections a;
  a.truth = {cv::Rect2d(0, 0, 20, 20)};
  a.detections = {det(0, 0, 0.99f)};
  const DetectionMetrics m = evaluateDetections({a}, 0.5);
  EXPECT_DOUBLE_EQ(m.precision, 1.0);
  EXPECT_DOUBLE_EQ(m.recall, 1.0);
  EXPECT_DOUBLE_EQ(m.map, 1.0);
  const DetectionMetrics none = evaluateDetections({}, 0.5);
  EXPECT_EQ(none.images, 0);
  EXPECT_DOUBLE_EQ(none.map, 0.0);
  EXPECT_DOUBLE_EQ(averagePrecision({}, {}), 0.0);
}

TEST(DetectionMetrics, DifficultBoxesAreNeitherFoundNorFalse) {
  // One boll to find, one difficult boll (a real one the rule does not require), one of another
  // class's difficult box.
  ImageDetections a;
  a.truth = {cv::Rect2d(0, 0, 20, 20)};
  a.ignore = {cv::Rect2d(100, 0, 20, 20), cv::Rect2d(200, 0, 20, 20)};
  a.ignore_class = {0, 1};
  a.detections = {det(0, 0, 0.9f),      // TP
                  det(101, 0, 0.8f),    // on the difficult boll: left out
                  det(200, 0, 0.7f),    // on a difficult box of class 1 only: FP
                  det(1, 0, 0.6f)};     // duplicate of the TP: still FP, the truth is taken
  const DetectionMetrics m = evaluateDetections({a}, 0.5);
  EXPECT_EQ(m.truths, 1);
  EXPECT_EQ(m.ignored, 1);
  EXPECT_EQ(m.detections, 3);
  EXPECT_EQ(m.true_positives, 1);
  EXPECT_EQ(m.false_positives, 2);
  EXPECT_DOUBLE_EQ(m.recall, 1.0);
  // AP: TP first, then two FPs -> 1.0; the ignored detection does not enter the curve.
  EXPECT_DOUBLE_EQ(m.map, 1.0);
  // Without the difficult boxes the same detection is a false positive.
  a.ignore.clear();
  a.ignore_class.clear();
  const DetectionMetrics strict = evaluateDetections({a}, 0.5);
  EXPECT_EQ(strict.false_positives, 3);
  EXPECT_EQ(strict.ignored, 0);
}

TEST(DetectionMetrics, IouThresholdDecidesTheMatch) {
  // A detection 5 px beside its 20x20 truth: intersection 15 x 20 = 300, union 500, IoU 0.6.
  ImageDetections a;
  a.truth = {cv::Rect2d(0, 0, 20, 20)};
  a.detections = {det(5, 0, 0.9f)};
  DetectionEvalOptions o;
  o.confidence_threshold = 0.5;
  o.iou_threshold = 0.5;
  const DetectionMetrics loose = evaluateDetections({a}, o);
  EXPECT_DOUBLE_EQ(loose.iou_threshold, 0.5);
  EXPECT_EQ(loose.true_positives, 1);
  EXPECT_DOUBLE_EQ(loose.recall, 1.0);
  EXPECT_DOUBLE_EQ(loose.map, 1.0);
  o.iou_threshold = 0.6;  // IoU >= threshold matches
  EXPECT_EQ(evaluateDetections({a}, o).true_positives, 1);
  o.iou_threshold = 0.7;
  const DetectionMetrics strict = evaluateDetections({a}, o);
  EXPECT_DOUBLE_EQ(strict.iou_threshold, 0.7);
  EXPECT_EQ(strict.true_positives, 0);
  EXPECT_EQ(strict.false_positives, 1);
  EXPECT_DOUBLE_EQ(strict.recall, 0.0);
  EXPECT_DOUBLE_EQ(strict.map, 0.0);
  // The old signature's third argument is the same threshold.
  EXPECT_EQ(evaluateDetections({a}, 0.5, 0.7).true_positives, 0);
}

TEST(DetectionMetrics, ClassesNotEvaluatedAreExcludedAndCounted) {
  // Two bolls (class 0) and a "cluster" box around both (class 1, as in the CC BY set), found
  // by a one-class model: one boll detected, the other missed.  A two-class model also boxes
  // the cluster.
  ImageDetections a;
  a.truth = {cv::Rect2d(0, 0, 20, 20), cv::Rect2d(22, 0, 20, 20), cv::Rect2d(0, 0, 42, 20)};
  a.truth_class = {0, 0, 1};
  a.detections = {det(0, 0, 0.9f, 0), Detection{cv::Rect2d(0, 0, 42, 20), 0.8f, 1}};
  DetectionEvalOptions o;
  o.confidence_threshold = 0.5;
  o.classes = {0};
  const DetectionMetrics one = evaluateDetections({a}, o);
  EXPECT_EQ(one.truths, 2);  // the cluster is not a boll to find
  ASSERT_EQ(one.excluded_truths.size(), 1u);
  EXPECT_EQ(one.excluded_truths.at(1), 1);
  EXPECT_EQ(one.excluded_detections, 1);  // nor is its detection a false boll
  EXPECT_EQ(one.detections, 1);
  EXPECT_EQ(one.false_positives, 0);
  EXPECT_DOUBLE_EQ(one.precision, 1.0);
  EXPECT_DOUBLE_EQ(one.recall, 0.5);
  ASSERT_EQ(one.per_class.size(), 1u);
  EXPECT_DOUBLE_EQ(one.per_class.at(0).ap, 0.5);
  EXPECT_DOUBLE_EQ(one.map, 0.5);

  // Both classes: per-class figures and the overall line over both.
  o.classes = {0, 1};
  const DetectionMetrics two = evaluateDetections({a}, o);
  EXPECT_TRUE(two.excluded_truths.empty());
  EXPECT_EQ(two.excluded_detections, 0);
  EXPECT_EQ(two.truths, 3);
  ASSERT_EQ(two.per_class.size(), 2u);
  EXPECT_EQ(two.per_class.at(0).truths, 2);
  EXPECT_DOUBLE_EQ(two.per_class.at(0).recall, 0.5);
  EXPECT_EQ(two.per_class.at(1).truths, 1);
  EXPECT_EQ(two.per_class.at(1).true_positives, 1);
  EXPECT_DOUBLE_EQ(two.per_class.at(1).ap, 1.0);
  EXPECT_EQ(two.true_positives, 2);
  EXPECT_DOUBLE_EQ(two.recall, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(two.map, 0.75);
  // Empty = every class present, as with two.
  o.classes.clear();
  EXPECT_DOUBLE_EQ(evaluateDetections({a}, o).map, 0.75);
}
