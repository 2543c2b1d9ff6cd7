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
