// Boll positions from the left camera's motion: the views of a boll along the row place it once
// they span the baseline; two bolls in one frame stay apart; a standing camera never places one;
// stale views go; stamps must not go backwards.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>

#include "cotton_rover/perception/motion_triangulator.h"

using namespace cotton_rover::perception;

namespace {

MotionTriangulationParams on() {
  MotionTriangulationParams p;
  p.enabled = true;  // off in the shipped configs
  return p;
}

StereoCamera camera() {
  StereoCamera c;
  c.fx = c.fy = 700.0;
  c.cx = 640.0;
  c.cy = 360.0;
  c.baseline = 0.12;
  c.width = 1280;
  c.height = 720;
  return c;
}

/// The left optical frame of a rover at `x` along the row: 1.83 m up, looking down, image top forward.
Eigen::Isometry3d cameraAt(double x) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d r;
  r << 0, -1, 0, -1, 0, 0, 0, 0, -1;
  t.linear() = r;
  t.translation() = Eigen::Vector3d(x + 0.54, 0.06, 1.83);
  return t;
}

/// The box of a 65 mm boll at `boll` in the left image of a camera at `odom_from_left`.
MotionBox project(const Eigen::Vector3d& boll, const Eigen::Isometry3d& odom_from_left, double noise = 0.0,
                  std::mt19937* rng = nullptr) {
  const Eigen::Vector3d p = odom_from_left.inverse() * boll;
  const StereoCamera c = camera();
  MotionBox b;
  b.centre = Eigen::Vector2d(c.fx * p.x() / p.z() + c.cx, c.fy * p.y() / p.z() + c.cy);
  b.width = b.height = c.fx * 0.065 / p.norm();
  if (rng) {
    std::normal_distribution<double> n(0.0, noise);
    b.centre += Eigen::Vector2d(n(*rng), n(*rng));
  }
  return b;
}

}  // namespace

TEST(PerceptionMotion, ViewsAlongTheRowPlaceTheBollOnceTheySpanTheBaseline) {
  MotionTriangulationParams p = on();  // min_baseline 0.08 m, min_rays 3, max_std 0.02 m
  MotionTriangulator tri(p);
  const Eigen::Vector3d boll(1.2, 0.35, 0.45);  // 1.4 m below the camera, beside the row line
  MotionFix last;
  int placed_at = -1;
  for (int k = 0; k < 10; ++k) {  // 3 cm per frame: 0.3 m/s at 10 Hz
    const Eigen::Isometry3d cam = cameraAt(0.4 + 0.03 * k);
    const auto fixes = tri.update(0.1 * k, {project(boll, cam)}, camera(), cam);
    ASSERT_EQ(fixes.size(), 1u);
    if (fixes[0].valid && placed_at < 0) placed_at = k;
    last = fixes[0];
  }
  EXPECT_EQ(placed_at, 5) << "the sixth view spans 0.15 m: depth std 1.4^2 x 1 px / (700 x 0.15) = 1.9 cm, within "
                             "max_std (at 0.12 m it is 2.3 cm)";
  ASSERT_TRUE(last.valid);
  EXPECT_EQ(last.rays, 10);
  EXPECT_NEAR(last.baseline, 0.27, 1e-9);
  EXPECT_LT((last.point - boll).norm(), 1e-6);
  EXPECT_EQ(tri.sets(), 1u) << "one boll, one set of views";
  // The covariance is widest along the view (depth) and shrinks with the baseline.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(last.covariance);
  EXPECT_GT(eig.eigenvalues()(2), 4.0 * eig.eigenvalues()(0));
  const double along = 1.4 * 1.4 * p.pixel_std / (700.0 * 0.27);
  EXPECT_NEAR(std::sqrt(eig.eigenvalues()(2)), along, 0.15 * along);
}

TEST(PerceptionMotion, WithoutTheStdLimitTheBaselineAndTheViewCountDecide) {
  MotionTriangulationParams p = on();
  p.max_std = 1.0;
  MotionTriangulator tri(p);
  const Eigen::Vector3d boll(1.2, 0.35, 0.45);
  int placed_at = -1;
  for (int k = 0; k < 6 && placed_at < 0; ++k) {
    const Eigen::Isometry3d cam = cameraAt(0.4 + 0.03 * k);
    if (tri.update(0.1 * k, {project(boll, cam)}, camera(), cam)[0].valid) placed_at = k;
  }
  EXPECT_EQ(placed_at, 3) << "the fourth view spans 0.09 m, the third only 0.06 m (min_baseline 0.08)";
}

TEST(PerceptionMotion, NoisyCentresPlaceTheBollWithinTheCapture) {
  MotionTriangulator tri(on());
  std::mt19937 rng(7);
  const Eigen::Vector3d boll(1.0, 0.30, 0.35);
  MotionFix last;
  for (int k = 0; k < 15; ++k) {
    const Eigen::Isometry3d cam = cameraAt(0.3 + 0.02 * k);
    last = tri.update(0.1 * k, {project(boll, cam, 1.0, &rng)}, camera(), cam)[0];
  }
  ASSERT_TRUE(last.valid);
  EXPECT_LT((last.point - boll).norm(), 0.03) << "1 px of centre noise over 0.28 m of travel";
}

TEST(PerceptionMotion, TwoBollsInOneFrameStayApart) {
  MotionTriangulator tri(on());
  const Eigen::Vector3d a(1.0, 0.30, 0.40), b(1.06, 0.25, 0.80);
  std::vector<MotionFix> fixes;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Isometry3d cam = cameraAt(0.3 + 0.03 * k);
    // Box order changes between frames: the association, not the order, keeps them apart.
    std::vector<MotionBox> centres = {project(a, cam), project(b, cam)};
    if (k % 2) std::swap(centres[0], centres[1]);
    fixes = tri.update(0.1 * k, centres, camera(), cam);
    if (k % 2) std::swap(fixes[0], fixes[1]);
  }
  EXPECT_EQ(tri.sets(), 2u);
  ASSERT_TRUE(fixes[0].valid && fixes[1].valid);
  EXPECT_LT((fixes[0].point - a).norm(), 1e-6);
  EXPECT_LT((fixes[1].point - b).norm(), 1e-6);
}

TEST(PerceptionMotion, AStandingCameraNeverPlacesABoll) {
  MotionTriangulator tri(on());
  const Eigen::Vector3d boll(1.0, 0.30, 0.40);
  const Eigen::Isometry3d cam = cameraAt(0.5);
  for (int k = 0; k < 40; ++k) {
    const auto fixes = tri.update(0.1 * k, {project(boll, cam)}, camera(), cam);
    EXPECT_FALSE(fixes[0].valid) << k;
  }
  EXPECT_EQ(tri.sets(), 1u) << "the same view joins its set, it starts no new one";
  // Driving on after the stand: the views taken before it still count.
  MotionFix f;
  for (int k = 1; k <= 6; ++k) {
    const Eigen::Isometry3d moved = cameraAt(0.5 + 0.03 * k);
    f = tri.update(4.0 + 0.1 * k, {project(boll, moved)}, camera(), moved)[0];
  }
  EXPECT_TRUE(f.valid);
  EXPECT_EQ(f.rays, 7) << "the 40 views from one place are one view";
}

TEST(PerceptionMotion, StaleViewsGoAndStampsMustNotGoBack) {
  MotionTriangulationParams p = on();
  p.max_age = 1.0;
  MotionTriangulator tri(p);
  const Eigen::Vector3d boll(1.0, 0.30, 0.40);
  tri.update(0.0, {project(boll, cameraAt(0.3))}, camera(), cameraAt(0.3));
  tri.update(0.1, {project(boll, cameraAt(0.33))}, camera(), cameraAt(0.33));
  EXPECT_EQ(tri.sets(), 1u);
  EXPECT_FALSE(tri.update(0.05, {project(boll, cameraAt(0.36))}, camera(), cameraAt(0.36))[0].valid);
  tri.update(1.5, {}, camera(), cameraAt(0.36));
  EXPECT_EQ(tri.sets(), 0u) << "no view for 1.4 s > max_age";
  // Non-finite input places nothing and does not throw.
  MotionBox nan;
  nan.centre = Eigen::Vector2d(std::nan(""), 1.0);
  EXPECT_FALSE(tri.update(1.6, {nan}, camera(), cameraAt(0.4))[0].valid);
  Eigen::Isometry3d bad = cameraAt(0.4);
  bad.translation().x() = std::nan("");
  EXPECT_FALSE(tri.update(1.7, {project(boll, cameraAt(0.4))}, camera(), bad)[0].valid);
}

TEST(PerceptionMotion, ABoxTooBigOrSmallForABollAtThePointPlacesNothing) {
  // The rays meet, but at that distance the boxes would be a 0.2 m (or a 1 cm) boll: a ghost or
  // a leaf, not a boll.
  for (const double diameter : {0.2, 0.01}) {
    MotionTriangulator tri(on());
    const Eigen::Vector3d boll(1.0, 0.30, 0.40);
    MotionFix f;
    for (int k = 0; k < 6; ++k) {
      const Eigen::Isometry3d cam = cameraAt(0.3 + 0.03 * k);
      MotionBox b = project(boll, cam);
      b.width *= diameter / 0.065;
      b.height = b.width;
      f = tri.update(0.1 * k, {b}, camera(), cam)[0];
    }
    EXPECT_FALSE(f.valid) << diameter;
    EXPECT_EQ(tri.sets(), 6u) << "no view joins another: each would be a boll of " << diameter << " m";
  }
}

TEST(PerceptionMotion, AnElongatedBoxIsNotUsed) {
  // A partly hidden boll's box follows its visible part: 40 x 20 px is not a whole boll.
  MotionTriangulator tri(on());
  const Eigen::Vector3d boll(1.0, 0.30, 0.40);
  for (int k = 0; k < 8; ++k) {
    const Eigen::Isometry3d cam = cameraAt(0.3 + 0.03 * k);
    MotionBox b = project(boll, cam);
    b.height = 0.5 * b.width;
    EXPECT_FALSE(tri.update(0.1 * k, {b}, camera(), cam)[0].valid);
  }
  EXPECT_EQ(tri.sets(), 0u);
}

TEST(PerceptionMotion, OffItPlacesNothing) {
  MotionTriangulator tri(MotionTriangulationParams{});
  const Eigen::Vector3d boll(1.0, 0.30, 0.40);
  for (int k = 0; k < 10; ++k) {
    const Eigen::Isometry3d cam = cameraAt(0.3 + 0.03 * k);
    EXPECT_FALSE(tri.update(0.1 * k, {project(boll, cam)}, camera(), cam)[0].valid);
  }
  EXPECT_EQ(tri.sets(), 0u);
}

TEST(PerceptionMotion, BadParametersAreRefused) {
  MotionTriangulationParams p;
  p.min_depth = 2.0;
  p.max_depth = 1.0;
  EXPECT_THROW(MotionTriangulator{p}, std::invalid_argument);
  p = MotionTriangulationParams{};
  p.min_rays = 40;
  EXPECT_THROW(MotionTriangulator{p}, std::invalid_argument);
  p = MotionTriangulationParams{};
  p.min_diameter = 0.2;
  EXPECT_THROW(MotionTriangulator{p}, std::invalid_argument);
}
