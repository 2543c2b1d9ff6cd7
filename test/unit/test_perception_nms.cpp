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
