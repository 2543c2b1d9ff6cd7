// Geometry of the centre-articulated rover: r = Lf cot(gamma/2) and its inverse.
#include <gtest/gtest.h>

#include <cmath>

#include "cotton_rover/common/articulated_kinematics.h"

namespace cr = cotton_rover::common;

TEST(Kinematics, EqualHalvesRadiusIsLfCotHalfGamma) {
  cr::ArticulatedGeometry g;  // Lf = 0.91 both halves
  for (double deg : {5.0, 10.0, 20.0, 30.0, 45.0}) {
    const double gamma = deg * M_PI / 180.0;
    EXPECT_NEAR(cr::turningRadius(g, gamma), 0.91 / std::tan(gamma / 2.0), 1e-12) << deg;
    EXPECT_NEAR(cr::turningRadius(g, -gamma), -0.91 / std::tan(gamma / 2.0), 1e-12) << deg;
  }
  // The paper's printed eq. (8), tan(gamma) = Lf / r, is not the same thing.
  const double gamma = 30.0 * M_PI / 180.0;
  EXPECT_GT(std::fabs(cr::turningRadius(g, gamma) - 0.91 / std::tan(gamma)), 1.0);
}

TEST(Kinematics, CurvatureRoundTrip) {
  cr::ArticulatedGeometry g;
  g.front_length = 0.8;
  g.rear_length = 1.1;  // unequal halves use the general formula
  for (double gamma = -0.78; gamma <= 0.78; gamma += 0.06) {
    const double kappa = cr::curvatureFromArticulation(g, gamma);
    EXPECT_NEAR(cr::articulationFromCurvature(g, kappa), gamma, 1e-9);
  }
  cr::ArticulatedGeometry equal;
  EXPECT_NEAR(cr::articulationFromCurvature(equal, 0.5), 2.0 * std::atan(0.91 * 0.5), 1e-12);
  EXPECT_DOUBLE_EQ(cr::curvatureFromArticulation(equal, 0.0), 0.0);
}

TEST(Kinematics, HeldArticulationDrivesACircle) {
  cr::ArticulatedGeometry g;
  const double gamma = 0.4;
  const double r = cr::turningRadius(g, gamma);
  cr::Pose2D p;  // at origin, heading +x: circle centre at (0, r)
  cr::Pose2D rear = cr::rearPose(g, p, gamma);
  const double rear_r0 = std::hypot(rear.x, rear.y - r);
  for (int i = 0; i < 200; ++i) {
    p = cr::integrateFront(g, p, 0.5, gamma, gamma, 0.05);
    EXPECT_NEAR(std::hypot(p.x, p.y - r), r, 1e-9);
    rear = cr::rearPose(g, p, gamma);
    // Equal halves: the rear axle runs on the same circle as the front.
    EXPECT_NEAR(std::hypot(rear.x, rear.y - r), rear_r0, 1e-9);
  }
  EXPECT_NEAR(rear_r0, r, 1e-9);
}

TEST(Kinematics, ArticulatingAtStandstillTurnsTheFront) {
  cr::ArticulatedGeometry g;
  // v = 0, gamma from 0 to 0.2: yaw_front changes by l2/(l1+l2) of the swing for small angles
  const cr::Pose2D p = cr::integrateFront(g, cr::Pose2D(), 0.0, 0.0, 0.2, 1.0);
  EXPECT_NEAR(p.x, 0.0, 1e-12);
  EXPECT_NEAR(p.y, 0.0, 1e-12);
  EXPECT_NEAR(p.yaw, 0.1, 2e-3);
}

TEST(Kinematics, WrapAngle) {
  EXPECT_NEAR(cr::wrapAngle(3.0 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(cr::wrapAngle(-M_PI), M_PI, 1e-12);
  EXPECT_NEAR(cr::wrapAngle(0.5), 0.5, 1e-15);
  EXPECT_NEAR(cr::wrapAngle(-7.0), -7.0 + 2.0 * M_PI, 1e-12);
}
