// Row heading from simulated fisheye images with known yaw offsets (perception/row_heading.h,
// sim/fisheye_view.h, common/fisheye_model.h).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <opencv2/imgcodecs.hpp>

#include "cotton_rover/common/fisheye_model.h"
#include "cotton_rover/perception/row_heading.h"
#include "cotton_rover/sim/fisheye_view.h"

namespace cr = cotton_rover;

namespace {

cr::sim::FieldParams paperRows(int rows = 3) {
  cr::sim::FieldParams f;
  f.row_count = rows;
  f.row_length = 18.5;
  f.row_spacing = 0.91;
  f.leaves_per_plant = 0;
  f.bolls_per_plant = 0;
  return f;
}

struct Rig {
  explicit Rig(const cr::sim::FieldParams& fp, const cr::sim::FisheyeViewParams& vp = {}, uint64_t seed = 3)
      : field(fp, {}, {}, seed), view(field, camera, vp, seed), estimator(camera, {}) {}
  cr::common::FisheyeCameraParams camera;
  cr::sim::Field field;
  cr::sim::FisheyeView view;
  cr::perception::RowHeadingEstimator estimator;
};

}  // namespace

TEST(FisheyeModel, ProjectionRoundTrip) {
  const cr::common::FisheyeModel m{cr::common::FisheyeCameraParams()};
  for (double u : {60.0, 100.0, 128.0, 190.0})
    for (double v : {30.0, 96.0, 160.0}) {
      Eigen::Vector3d ray;
      ASSERT_TRUE(m.pixelToRay(u, v, ray));
      double u2 = 0.0, v2 = 0.0;
      ASSERT_TRUE(m.rayToPixel(ray, u2, v2));
      EXPECT_NEAR(u2, u, 1e-6);
      EXPECT_NEAR(v2, v, 1e-6);
    }
  // The principal point looks forward and `pitch` down; a point to the left is left in the image.
  Eigen::Vector3d axis;
  ASSERT_TRUE(m.pixelToRay(128.0, 96.0, axis));
  EXPECT_NEAR(axis.x(), std::cos(0.6), 1e-9);
  EXPECT_NEAR(axis.z(), -std::sin(0.6), 1e-9);
  double u = 0.0, v = 0.0;
  ASSERT_TRUE(m.pointToPixel(Eigen::Vector3d(3.0, 1.0, 0.0), u, v));
  EXPECT_LT(u, 128.0);
}

TEST(RowHeading, KnownYawOffsets) {
  Rig rig(paperRows());
  double worst = 0.0;
  for (double yaw : {-0.25, -0.12, -0.04, 0.0, 0.02, 0.08, 0.2}) {
    const cr::common::Pose2D pose{4.0, -0.91, yaw};  // over the middle row, heading along it +- yaw
    const cv::Mat image = rig.view.render(pose);
    if (const char* dir = std::getenv("COTTON_ROVER_FISHEYE_DEBUG_DIR")) {
      cv::imwrite(std::string(dir) + "/view_" + std::to_string(yaw) + ".png", image);
      cv::imwrite(std::string(dir) + "/top_" + std::to_string(yaw) + ".png", rig.estimator.topDown(image));
    }
    const auto h = rig.estimator.estimate(image);
    EXPECT_TRUE(h.valid) << "yaw " << yaw << ": " << h.reason;
    if (!h.valid) continue;
    EXPECT_NEAR(h.relative_yaw, -yaw, 0.02) << "yaw " << yaw;
    EXPECT_GT(h.contrast, 1.4);
    EXPECT_GT(h.far_ratio, 0.6);
    EXPECT_GE(h.rows, 2);
    EXPECT_GT(std::sqrt(h.variance), std::fabs(h.relative_yaw + yaw) / 3.0) << "std too optimistic";
    worst = std::max(worst, std::fabs(h.relative_yaw + yaw));
  }
  RecordProperty("worst_error_mrad", static_cast<int>(worst * 1000.0));
}

TEST(RowHeading, RobustToGapsWeedsAndNoise) {
  cr::sim::FisheyeViewParams vp;
  vp.missing_plant_probability = 0.35;
  vp.weed_density = 0.15;
  vp.noise = 20.0;
  vp.boll_fraction = 0.2;
  Rig rig(paperRows(), vp, 11);
  for (double yaw : {-0.1, 0.05, 0.15}) {
    const auto h = rig.estimator.estimate(rig.view.render({6.0, -0.91, yaw}));
    ASSERT_TRUE(h.valid) << h.reason;
    EXPECT_NEAR(h.relative_yaw, -yaw, 0.04) << "yaw " << yaw;
  }
}

TEST(RowHeading, RowsRunningTheOtherWay) {
  // Driving back along a row (yaw ~ pi): a line's direction is defined mod pi.
  Rig rig(paperRows());
  const auto h = rig.estimator.estimate(rig.view.render({14.0, -0.91, M_PI - 0.07}));
  ASSERT_TRUE(h.valid) << h.reason;
  EXPECT_NEAR(h.relative_yaw, 0.07, 0.02);
}

TEST(RowHeading, NoRowsNoEstimate) {
  Rig rig(paperRows());
  // In the headland beyond the row ends, looking away from the field.
  const auto headland = rig.estimator.estimate(rig.view.render({22.0, -0.91, 0.0}));
  EXPECT_FALSE(headland.valid);
  EXPECT_FALSE(headland.reason.empty());
  // A field without rows (weeds only).
  cr::sim::FisheyeViewParams weedy;
  weedy.weed_density = 0.3;
  Rig bare(paperRows(0), weedy);
  const auto weeds = bare.estimator.estimate(bare.view.render({4.0, 0.0, 0.0}));
  EXPECT_FALSE(weeds.valid);
}

TEST(RowHeading, BadImagesGiveNoEstimateAndNoNaN) {
  Rig rig(paperRows());
  EXPECT_FALSE(rig.estimator.estimate(cv::Mat()).valid);
  EXPECT_FALSE(rig.estimator.estimate(cv::Mat(10, 10, CV_8UC3, cv::Scalar(0, 255, 0))).valid);
  EXPECT_FALSE(rig.estimator.estimate(cv::Mat(192, 256, CV_8UC1, cv::Scalar(0))).valid);
  EXPECT_FALSE(rig.estimator.estimate(cv::Mat(192, 256, CV_8UC3, cv::Scalar(0, 0, 0))).valid);
  EXPECT_FALSE(rig.estimator.estimate(cv::Mat(192, 256, CV_8UC3, cv::Scalar(0, 255, 0))).valid);
  cv::Mat noise(192, 256, CV_8UC3);
  cv::RNG rng(5);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
  const auto h = rig.estimator.estimate(noise);
  EXPECT_TRUE(std::isfinite(h.relative_yaw));
  EXPECT_TRUE(std::isfinite(h.variance));
}

TEST(FisheyeView, DeterministicFromTheSeed) {
  Rig a(paperRows()), b(paperRows());
  const cv::Mat ia = a.view.render({3.0, -0.91, 0.05});
  const cv::Mat ib = b.view.render({3.0, -0.91, 0.05});
  EXPECT_EQ(cv::norm(ia, ib, cv::NORM_INF), 0.0);
}

TEST(RowHeading, BadParametersThrow) {
  cr::perception::RowHeadingParams p;
  p.ahead_max = 0.5;
  p.ahead_min = 1.0;
  EXPECT_THROW(cr::perception::RowHeadingEstimator(cr::common::FisheyeCameraParams(), p), std::invalid_argument);
}

TEST(RowHeading, PaperFieldTwoRows) {
  // The paper's field: two rows; on row 0 only row 1 is beside the rover (to its right).
  Rig rig(paperRows(2));
  int valid = 0, total = 0;
  double sum2 = 0.0;
  for (double yaw : {-0.06, -0.03, 0.0, 0.03, 0.06})
    for (double x : {3.0, 8.0, 12.0}) {
      const auto h = rig.estimator.estimate(rig.view.render({x, 0.0, yaw}));
      ++total;
      if (!h.valid) continue;
      ++valid;
      sum2 += (h.relative_yaw + yaw) * (h.relative_yaw + yaw);
      EXPECT_NEAR(h.relative_yaw, -yaw, 0.025) << "x " << x << " yaw " << yaw;
      EXPECT_GE(h.variance, 0.02 * 0.02);
    }
  EXPECT_GE(valid, total - 2);
  EXPECT_LT(std::sqrt(sum2 / std::max(1, valid)), 0.015);
}

TEST(RowHeading, RowEndInViewNoEstimate) {
  Rig rig(paperRows(2));
  // 2.5 m before the row end: the grid's far half (3.1 .. 5 m ahead) is beyond the row.
  const auto h = rig.estimator.estimate(rig.view.render({16.0, 0.0, 0.0}));
  EXPECT_FALSE(h.valid);
  EXPECT_LT(h.far_ratio, 0.6);
  EXPECT_TRUE(rig.estimator.estimate(rig.view.render({10.0, 0.0, 0.0})).valid);
}
