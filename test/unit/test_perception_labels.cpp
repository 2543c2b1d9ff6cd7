// YOLO label lines: boxes, segmentation polygons (their bounding box), malformed lines skipped
// and counted.
#include <gtest/gtest.h>

#include <fstream>

#include "cotton_rover/perception/yolo_labels.h"

using namespace cotton_rover::perception;

TEST(YoloLabels, BoxLine) {
  YoloLabel l;
  ASSERT_EQ(parseYoloLabelLine("0 0.5 0.25 0.2 0.1", l), YoloLineKind::kBox);
  EXPECT_EQ(l.class_id, 0);
  EXPECT_FALSE(l.polygon);
  EXPECT_DOUBLE_EQ(l.box.x, 0.4);
  EXPECT_DOUBLE_EQ(l.box.y, 0.2);
  EXPECT_DOUBLE_EQ(l.box.width, 0.2);
  EXPECT_DOUBLE_EQ(l.box.height, 0.1);
  // Tabs, trailing spaces, a carriage return (files written on Windows).
  ASSERT_EQ(parseYoloLabelLine("\t2  0.5 0.5 1 1 \r", l), YoloLineKind::kBox);
  EXPECT_EQ(l.class_id, 2);
}

TEST(YoloLabels, PolygonLineBecomesItsBoundingBox) {
  // A diamond: (0.3, 0.2) (0.5, 0.1) (0.7, 0.2) (0.5, 0.4).
  YoloLabel l;
  ASSERT_EQ(parseYoloLabelLine("1 0.3 0.2 0.5 0.1 0.7 0.2 0.5 0.4", l), YoloLineKind::kPolygon);
  EXPECT_EQ(l.class_id, 1);
  EXPECT_TRUE(l.polygon);
  EXPECT_NEAR(l.box.x, 0.3, 1e-12);
  EXPECT_NEAR(l.box.y, 0.1, 1e-12);
  EXPECT_NEAR(l.box.width, 0.4, 1e-12);
  EXPECT_NEAR(l.box.height, 0.3, 1e-12);
  // The smallest polygon, a triangle (7 fields); vertices a hair outside the image are clipped.
  ASSERT_EQ(parseYoloLabelLine("0 -0.01 0.5 0.2 0.9 0.2 1.02", l), YoloLineKind::kPolygon);
  EXPECT_DOUBLE_EQ(l.box.x, 0.0);
  EXPECT_DOUBLE_EQ(l.box.width, 0.2);
  EXPECT_DOUBLE_EQ(l.box.y, 0.5);
  EXPECT_DOUBLE_EQ(l.box.y + l.box.height, 1.0);
}

TEST(YoloLabels, MalformedLines) {
  YoloLabel l;
  EXPECT_EQ(parseYoloLabelLine("", l), YoloLineKind::kEmpty);
  EXPECT_EQ(parseYoloLabelLine("   \r", l), YoloLineKind::kEmpty);
  for (const char* bad : {
           "0 0.5 0.5 0.2",                 // 4 fields
           "0 0.5 0.5 0.2 0.2 0.9",         // 6 fields (a detection with its score)
           "0 0.1 0.1 0.2 0.2 0.3 0.3 0.4",  // 8 fields: even
           "0 0.1 0.1",                      // 3 fields
           "x 0.5 0.5 0.2 0.2",             // class not a number
           "0.5 0.5 0.5 0.2 0.2",           // class not whole
           "-1 0.5 0.5 0.2 0.2",            // negative class
           "0 0.5 0.5 0.2 0.2x",            // trailing garbage
           "0 0.5 nan 0.2 0.2",             // not finite
           "0 0.5 0.5 inf 0.2",
           "0 0.5 0.5 0 0.2",               // empty box
           "0 0.5 0.5 0.2 -0.1",
           "0 0.2 0.2 0.2 0.2 0.2 0.2",     // degenerate polygon: no area
           "0 0.1 0.5 0.3 0.5 0.2 0.5",     // collinear: zero height
       })
    EXPECT_EQ(parseYoloLabelLine(bad, l), YoloLineKind::kMalformed) << bad;
}

TEST(YoloLabels, FileCountsKindsAndSkipsBadLines) {
  const std::string text =
      "0 0.5 0.5 0.2 0.2\n"
      "\n"
      "0 0.5 0.5 0.2\n"                                // malformed, line 3
      "1 0.1 0.1 0.3 0.1 0.3 0.3 0.1 0.3\n"
      "garbage\n"
      "0 0.9 0.9 0.05 0.05";                           // no final newline
  const YoloLabelFile f = parseYoloLabels(text);
  ASSERT_EQ(f.labels.size(), 3u);
  EXPECT_EQ(f.boxes, 2);
  EXPECT_EQ(f.polygons, 1);
  EXPECT_EQ(f.malformed, 2);
  EXPECT_EQ(f.first_malformed_line, 3);
  EXPECT_EQ(f.labels[1].class_id, 1);
  EXPECT_TRUE(f.labels[1].polygon);
  const cv::Rect2d px = toPixels(f.labels[1].box, cv::Size(1000, 500));
  EXPECT_NEAR(px.x, 100.0, 1e-9);
  EXPECT_NEAR(px.y, 50.0, 1e-9);
  EXPECT_NEAR(px.width, 200.0, 1e-9);
  EXPECT_NEAR(px.height, 100.0, 1e-9);

  const std::string path = testing::TempDir() + "labels_test.txt";
  std::ofstream(path) << text;
  YoloLabelFile g;
  ASSERT_TRUE(readYoloLabelFile(path, g));
  EXPECT_EQ(g.labels.size(), 3u);
  EXPECT_EQ(g.malformed, 2);
  EXPECT_FALSE(readYoloLabelFile(testing::TempDir() + "no_such_labels.txt", g));
}
