// Yaw from a measured row direction and the taught path (control/row_yaw.h).
#include <gtest/gtest.h>

#include <cmath>

#include "cotton_rover/control/row_yaw.h"

namespace cc = cotton_rover::control;

namespace {

/// Row 0 east along y = 0 (0..10 m), a headland half circle, row 1 west along y = -2.
cc::Path twoRows() {
  std::vector<cc::PathPoint> pts;
  auto add = [&](double x, double y, cc::SegmentType type, int index) {
    cc::PathPoint p;
    p.x = x;
    p.y = y;
    p.segment_type = type;
    p.segment_index = index;
    pts.push_back(p);
  };
  for (int i = 0; i <= 20; ++i) add(0.5 * i, 0.0, cc::SegmentType::kRow, 0);
  for (int i = 1; i < 10; ++i) {
    const double a = M_PI / 2 - M_PI * i / 10.0;
    add(10.0 + std::cos(a), -1.0 + std::sin(a), cc::SegmentType::kHeadland, 1);
  }
  for (int i = 0; i <= 20; ++i) add(10.0 - 0.5 * i, -2.0, cc::SegmentType::kRow, 2);
  return cc::Path(pts);
}

}  // namespace

TEST(RowYaw, RowHeadingMinusRelativeDirection) {
  const cc::Path path = twoRows();
  const auto a = cc::rowYaw(path, {5.0, 0.05, 0.03}, -0.03, 0.5, 0.0);
  ASSERT_TRUE(a.valid) << a.reason;
  EXPECT_NEAR(a.row_heading, 0.0, 1e-9);
  EXPECT_NEAR(a.yaw, 0.03, 1e-9);
  EXPECT_EQ(a.segment_index, 0);
  const auto b = cc::rowYaw(path, {5.0, -2.0, M_PI - 0.02}, 0.02, 0.5, 0.0);
  ASSERT_TRUE(b.valid) << b.reason;
  EXPECT_NEAR(std::fabs(b.row_heading), M_PI, 1e-9);
  EXPECT_NEAR(std::remainder(b.yaw - (M_PI - 0.02), 2.0 * M_PI), 0.0, 1e-9);
  EXPECT_EQ(b.segment_index, 2);
}

TEST(RowYaw, NoRowNoYaw) {
  const cc::Path path = twoRows();
  EXPECT_FALSE(cc::rowYaw(path, {10.9, -1.0, -M_PI / 2}, 0.0, 0.5, 0.0).valid);  // headland turn
  EXPECT_FALSE(cc::rowYaw(path, {5.0, 1.5, 0.0}, 0.0, 0.5, 0.0).valid);          // off the path
  EXPECT_FALSE(cc::rowYaw(path, {9.8, 0.0, 0.0}, 0.0, 0.5, 0.5).valid);          // within the end margin
  EXPECT_FALSE(cc::rowYaw(path, {5.0, 0.0, 0.0}, std::nan(""), 0.5, 0.0).valid);
  EXPECT_FALSE(cc::rowYaw(cc::Path(), {5.0, 0.0, 0.0}, 0.0, 0.5, 0.0).valid);
}
