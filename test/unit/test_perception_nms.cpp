// IoU and class-aware greedy NMS.
#include <gtest/gtest.h>

#include <cmath>

#include "cotton_rover/perception/nms.h"

using namespace cotton_rover::perception;

TEST(Nms, IouOfKnownBoxes) {
  EXPECT_DOUBLE_EQ(iou(cv::Rect2d(0, 0, 10, 10), cv::Rect2d(0, 0, 10, 10)), 1.0);
  EXPECT_DOUBLE_EQ(iou(cv::Rect2d(0, 0, 10, 10), cv::Rect2d(5, 0, 10, 10)), 50.0 / 150.0);
  EXPECT_DOUBLE_EQ(iou(cv::Rect2d(0, 0, 10, 10), cv::Rect2d(10, 0, 10, 10)), 0.0);  // touching
  EXPECT_DOUBLE_EQ(iou(cv::Rect2d(0, 0, 0, 10), cv::Rect2d(0, 0, 10, 10)), 0.0);
  EXPECT_DOUBLE_EQ(iou(cv::Rect2d(NAN, 0, 10, 10), cv::Rect2d(0, 0, 10, 10)), 0.0);
}

TEST(Nms, SuppressesOverlapsOfTheSameClassOnly) {
  std::vector<Detection> d = {
      {cv::Rect2d(0, 0, 10, 10), 0.6f, 0},
      {cv::Rect2d(1, 1, 10, 10), 0.9f, 0},     // best; suppresses the first (IoU 0.68)
      {cv::Rect2d(2, 0, 10, 10), 0.7f, 1},     // other class: kept
      {cv::Rect2d(50, 50, 10, 10), 0.3f, 0},   // far away: kept
      {cv::Rect2d(6, 0, 10, 10), 0.8f, 0},     // IoU with the best 0.29 < 0.45: kept
      {cv::Rect2d(0, 0, 10, 10), NAN, 0},      // not finite: dropped
  };
  const auto kept = nms(d, 0.45);
  ASSERT_EQ(kept.size(), 4u);
  EXPECT_FLOAT_EQ(kept[0].confidence, 0.9f);
  EXPECT_FLOAT_EQ(kept[1].confidence, 0.8f);
  EXPECT_FLOAT_EQ(kept[2].confidence, 0.7f);
  EXPECT_EQ(kept[2].class_id, 1);
  EXPECT_FLOAT_EQ(kept[3].confidence, 0.3f);
  // Class-agnostic indices: the class-1 box (IoU 0.68 with the best) goes too.
  std::vector<cv::Rect2d> boxes;
  std::vector<float> scores;
  for (size_t i = 0; i < 5; ++i) {
    boxes.push_back(d[i].box);
    scores.push_back(d[i].confidence);
  }
  const auto idx = nmsIndices(boxes, scores, {}, 0.45);
  EXPECT_EQ(idx, (std::vector<int>{1, 4, 3}));
  EXPECT_TRUE(nmsIndices(boxes, {0.5f}, {}, 0.45).empty());  // size mismatch
}

TEST(Nms, FusedPassesAverageScoresAndBoxes) {
  // Pass A: a boll at 0.8 and a second one only it sees (0.9); pass B: the first boll at 0.6,
  // shifted 2 px, and a class-1 box on it that must not join it.
  const std::vector<Detection> a{{cv::Rect2d(10, 10, 40, 40), 0.8f, 0}, {cv::Rect2d(200, 10, 40, 40), 0.9f, 0}};
  const std::vector<Detection> b{{cv::Rect2d(12, 10, 40, 40), 0.6f, 0}, {cv::Rect2d(11, 10, 40, 40), 0.7f, 1}};
  const auto fused = fusePasses({a, b}, 0.3, 0.55, 0.3);
  ASSERT_EQ(fused.size(), 3u);
  EXPECT_NEAR(fused[0].confidence, 0.7, 1e-6);  // (0.8 + 0.6) / 2, best first
  EXPECT_EQ(fused[0].class_id, 0);
  EXPECT_NEAR(fused[0].box.x, (0.8 * 10 + 0.6 * 12) / 1.4, 1e-6);  // float scores
  EXPECT_NEAR(fused[0].box.width, 40.0, 1e-6);
  EXPECT_NEAR(fused[1].confidence, 0.45, 1e-6);  // 0.9 seen once of two passes
  EXPECT_NEAR(fused[1].box.x, 200.0, 1e-6);
  EXPECT_EQ(fused[2].class_id, 1);
  EXPECT_NEAR(fused[2].confidence, 0.35, 1e-6);
  // A threshold above the one-pass box drops it; no passes or empty passes give nothing.
  EXPECT_EQ(fusePasses({a, b}, 0.3, 0.55, 0.5).size(), 1u);
  EXPECT_TRUE(fusePasses({}, 0.3, 0.55, 0.1).empty());
  EXPECT_TRUE(fusePasses({{}, {}}, 0.3, 0.55, 0.1).empty());
}

TEST(Nms, FusedPassesPowerMeanPenalisesDisagreement) {
  // Three passes: boll 1 seen at 0.81 / 0.49 / 0.25 (disagreeing), boll 2 at 0.5 by every pass.
  // At exponent 1 both score their mean; at 0.5 boll 1 scores ((0.9 + 0.7 + 0.5) / 3)^2 = 0.49,
  // under boll 2's unchanged 0.5, and a box only one pass sees far less than a third.
  const cv::Rect2d b1(10, 10, 40, 40), b2(200, 10, 40, 40), b3(400, 10, 40, 40);
  const std::vector<Detection> a{{b1, 0.81f, 0}, {b2, 0.5f, 0}, {b3, 0.64f, 0}};
  const std::vector<Detection> b{{b1, 0.49f, 0}, {b2, 0.5f, 0}};
  const std::vector<Detection> c{{b1, 0.25f, 0}, {b2, 0.5f, 0}};
  const auto mean = fusePasses({a, b, c}, 0.3, 0.55, 0.0, 1.0);
  ASSERT_EQ(mean.size(), 3u);
  EXPECT_NEAR(mean[0].confidence, (0.81 + 0.49 + 0.25) / 3, 1e-6);
  EXPECT_NEAR(mean[0].box.x, 10.0, 1e-6);
  EXPECT_NEAR(mean[1].confidence, 0.5, 1e-6);
  EXPECT_NEAR(mean[2].confidence, 0.64 / 3, 1e-6);
  const auto root = fusePasses({a, b, c}, 0.3, 0.55, 0.0, 0.5);
  ASSERT_EQ(root.size(), 3u);
  EXPECT_NEAR(root[0].confidence, 0.5, 1e-6);  // boll 2 now first
  EXPECT_NEAR(root[0].box.x, 200.0, 1e-6);
  EXPECT_NEAR(root[1].confidence, 0.49, 1e-6);
  EXPECT_NEAR(root[1].box.x, 10.0, 1e-6);       // the box is still the score-weighted mean
  EXPECT_NEAR(root[2].confidence, 0.64 / 9, 1e-6);  // (0.8 / 3)^2
  // The threshold applies to the fused score; a bad exponent is the arithmetic mean.
  EXPECT_EQ(fusePasses({a, b, c}, 0.3, 0.55, 0.495, 0.5).size(), 1u);
  const auto bad = fusePasses({a, b, c}, 0.3, 0.55, 0.0, std::nan(""));
  ASSERT_EQ(bad.size(), 3u);
  EXPECT_NEAR(bad[0].confidence, mean[0].confidence, 1e-6);
}

TEST(Nms, BoxVotingAveragesTheOverlappingCandidates) {
  // A kept box at 0.8 and two weaker guesses of the same boll, one shifted 10 px right (IoU 0.6),
  // one 30 px right (IoU 0.14: another boll's, it must not vote), and a class-1 box that must not.
  const Detection kept{cv::Rect2d(0, 0, 40, 40), 0.8f, 0};
  const std::vector<Detection> candidates{kept,
                                          {cv::Rect2d(10, 0, 40, 40), 0.4f, 0},
                                          {cv::Rect2d(30, 0, 40, 40), 0.7f, 0},
                                          {cv::Rect2d(5, 0, 40, 40), 0.9f, 1}};
  const auto voted = voteBoxes({kept}, candidates, 0.5);
  ASSERT_EQ(voted.size(), 1u);
  EXPECT_NEAR(voted[0].box.x, 0.4 * 10 / 1.2, 1e-5);  // (0.8 * 0 + 0.4 * 10) / 1.2
  EXPECT_NEAR(voted[0].box.width, 40.0, 1e-9);
  EXPECT_FLOAT_EQ(voted[0].confidence, 0.8f);  // the score is not voted
  // At a stricter IoU only the box itself votes; with no overlapping candidate the box stays.
  EXPECT_NEAR(voteBoxes({kept}, candidates, 0.7)[0].box.x, 0.0, 1e-9);
  EXPECT_NEAR(voteBoxes({kept}, {}, 0.5)[0].box.x, 0.0, 1e-9);
}
