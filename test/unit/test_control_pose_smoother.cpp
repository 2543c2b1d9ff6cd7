// PoseSmoother: the steering pose's complementary filter with the encoders.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cotton_rover/control/pose_smoother.h"

namespace cc = cotton_rover::control;
namespace cm = cotton_rover::common;

namespace {

cm::Pose2D pose(double x, double y, double yaw) {
  cm::Pose2D p;
  p.x = x;
  p.y = y;
  p.yaw = yaw;
  return p;
}

}  // namespace

TEST(PoseSmoother, OffPassesThePoseThrough) {
  cc::PoseSmoother s(cm::ArticulatedGeometry(), 0.0, 0.3);
  const cm::Pose2D out = s.update(1.0, pose(1.0, 2.0, 0.3), 5.0, 0.0);
  EXPECT_DOUBLE_EQ(out.x, 1.0);
  EXPECT_DOUBLE_EQ(out.y, 2.0);
  EXPECT_DOUBLE_EQ(out.yaw, 0.3);
}

TEST(PoseSmoother, RealMotionPassesWithoutLag) {
  // Straight at 0.4 m/s, the encoders agree with the poses: the output is the pose itself.
  cc::PoseSmoother s(cm::ArticulatedGeometry(), 0.5, 0.3);
  for (int k = 0; k <= 100; ++k) {
    const double t = 0.05 * k, x = 0.4 * t;
    const cm::Pose2D out = s.update(t, pose(x, 0.0, 0.0), x, 0.0);
    EXPECT_NEAR(out.x, x, 1e-9);
    EXPECT_NEAR(out.y, 0.0, 1e-9);
  }
}

TEST(PoseSmoother, FollowsAnArcFromTheArticulation) {
  // On a held articulation the prediction follows the arc: a pose on that arc is not corrected.
  const cm::ArticulatedGeometry g;
  const double gamma = 0.3, c = cm::curvatureFromArticulation(g, gamma);
  cc::PoseSmoother s(g, 0.5, 0.3);
  cm::Pose2D out;
  double max_gap = 0.0;
  for (int k = 0; k <= 100; ++k) {
    const double d = 0.02 * k, yaw = d * c;
    const cm::Pose2D truth = pose(std::sin(yaw) / c, (1.0 - std::cos(yaw)) / c, yaw);
    out = s.update(0.05 * k, truth, d, gamma);
    max_gap = std::max(max_gap, std::hypot(out.x - truth.x, out.y - truth.y));
  }
  EXPECT_LT(max_gap, 1e-4);
}

TEST(PoseSmoother, AveragesWhiteNoise) {
  // 1 cm white noise on a rover standing still: the smoothed pose moves far less.
  cc::PoseSmoother s(cm::ArticulatedGeometry(), 0.5, 0.3);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.01);
  double sum2_in = 0.0, sum2_out = 0.0;
  int n = 0;
  for (int k = 0; k < 2000; ++k) {
    const cm::Pose2D m = pose(noise(rng), noise(rng), 0.0);
    const cm::Pose2D out = s.update(0.05 * k, m, 0.0, 0.0);
    if (k < 100) continue;
    sum2_in += m.y * m.y;
    sum2_out += out.y * out.y;
    ++n;
  }
  EXPECT_LT(std::sqrt(sum2_out / n), 0.4 * std::sqrt(sum2_in / n));
}

TEST(PoseSmoother, AJumpOrAGapOrNaNResets) {
  cc::PoseSmoother s(cm::ArticulatedGeometry(), 0.5, 0.3);
  s.update(0.0, pose(0.0, 0.0, 0.0), 0.0, 0.0);
  cm::Pose2D out = s.update(0.05, pose(0.0, 0.5, 0.0), 0.0, 0.0);  // 0.5 m > reset distance
  EXPECT_DOUBLE_EQ(out.y, 0.5);
  out = s.update(3.0, pose(1.0, 0.6, 0.0), 0.0, 0.0);  // a 3 s gap
  EXPECT_DOUBLE_EQ(out.x, 1.0);
  out = s.update(3.05, pose(NAN, 0.0, 0.0), 0.0, 0.0);
  EXPECT_TRUE(std::isnan(out.x));  // passed through; the navigator rejects it
  out = s.update(3.1, pose(2.0, 0.0, 0.0), 0.0, 0.0);
  EXPECT_DOUBLE_EQ(out.x, 2.0);  // re-initialised
}

TEST(PoseSmoother, SlowMotionIsSmoothedPerMetreDriven) {
  // 1 cm white noise on the pose.  Crawling at 5 cm/s with distance 0.1 m the time constant is
  // 2 s (0.5 s without it), so the noise that reaches the steering is about half; at 0.4 m/s
  // (above distance / time_constant = 0.2 m/s) both pull alike; standing, the pull is 1/max.
  const auto residual = [](double speed, double distance) {
    cc::PoseSmoother s(cm::ArticulatedGeometry(), 0.5, 0.3, distance, 5.0);
    std::mt19937 rng(5);
    std::normal_distribution<double> noise(0.0, 0.01);
    double sum2 = 0.0;
    int n = 0;
    for (int k = 0; k < 4000; ++k) {
      const double t = 0.02 * k, x = speed * t;
      const cm::Pose2D out = s.update(t, pose(x + noise(rng), noise(rng), 0.0), x, 0.0);
      if (k < 500) continue;
      sum2 += out.y * out.y;
      ++n;
    }
    return std::sqrt(sum2 / n);
  };
  EXPECT_LT(residual(0.05, 0.1), 0.6 * residual(0.05, 0.0));
  EXPECT_NEAR(residual(0.4, 0.1), residual(0.4, 0.0), 1e-12);
  EXPECT_LT(residual(0.0, 0.1), 0.4 * residual(0.0, 0.0));
  // Real motion still passes without lag: the encoders carry it.
  cc::PoseSmoother s(cm::ArticulatedGeometry(), 0.5, 0.3, 0.1, 5.0);
  for (int k = 0; k <= 200; ++k) {
    const double t = 0.02 * k, x = 0.05 * t;
    EXPECT_NEAR(s.update(t, pose(x, 0.0, 0.0), x, 0.0).x, x, 1e-9);
  }
}
