// Wheel odometry from ticks and articulation: speed, yaw rate, wrap-around, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "cotton_rover/common/wheel_odometry.h"

namespace cr = cotton_rover::common;

TEST(WheelOdometry, SpeedAndYawRateOnAHeldArticulation) {
  cr::WheelOdometryParams p;
  cr::WheelOdometry odo(p);
  cr::WheelTwist tw;
  const double gamma = 0.3, v = 0.5;
  const double ticks_per_m = p.ticks_per_revolution / p.wheel_circumference;
  EXPECT_EQ(odo.update(1.0, 0, 0, gamma, tw), cr::WheelOdometry::Result::kFirst);
  for (int i = 1; i <= 20; ++i) {
    const int32_t ticks = static_cast<int32_t>(std::lround(v * 0.05 * i * ticks_per_m));
    ASSERT_EQ(odo.update(1.0 + 0.05 * i, ticks, ticks, gamma, tw), cr::WheelOdometry::Result::kOk);
  }
  EXPECT_NEAR(tw.speed, v, 0.01);
  EXPECT_NEAR(tw.yaw_rate, v / cr::turningRadius(p.geometry, gamma), 0.002);
  EXPECT_NEAR(tw.distance, 0.5, 1e-3);
}

TEST(WheelOdometry, CountersWrapAround) {
  cr::WheelOdometryParams p;
  cr::WheelOdometry odo(p);
  cr::WheelTwist tw;
  const int32_t near_max = std::numeric_limits<int32_t>::max() - 10;
  odo.update(0.0, near_max, near_max, 0.0, tw);
  const int32_t wrapped = static_cast<int32_t>(static_cast<uint32_t>(near_max) + 100u);
  ASSERT_EQ(odo.update(0.1, wrapped, wrapped, 0.0, tw), cr::WheelOdometry::Result::kOk);
  EXPECT_NEAR(tw.speed, 100 * p.wheel_circumference / p.ticks_per_revolution / 0.1, 1e-9);
}

TEST(WheelOdometry, RejectsBadInputAndRestartsAfterGaps) {
  cr::WheelOdometryParams p;
  cr::WheelOdometry odo(p);
  cr::WheelTwist tw;
  odo.update(1.0, 0, 0, 0.0, tw);
  EXPECT_EQ(odo.update(0.9, 10, 10, 0.0, tw), cr::WheelOdometry::Result::kOutOfOrder);
  EXPECT_EQ(odo.update(1.0, 10, 10, 0.0, tw), cr::WheelOdometry::Result::kOutOfOrder);
  EXPECT_EQ(odo.update(1.1, 10, 10, std::nan(""), tw), cr::WheelOdometry::Result::kNotFinite);
  EXPECT_EQ(odo.update(5.0, 5000, 5000, 0.0, tw), cr::WheelOdometry::Result::kRestarted);
  ASSERT_EQ(odo.update(5.1, 5010, 4990, 0.0, tw), cr::WheelOdometry::Result::kOk);
  EXPECT_NEAR(tw.speed, 0.0, 1e-12);
}

TEST(WheelOdometry, DifferentialYawRate) {
  cr::WheelOdometryParams p;
  p.yaw_rate_source = "differential";
  cr::WheelOdometry odo(p);
  cr::WheelTwist tw;
  odo.update(0.0, 0, 0, 0.0, tw);
  ASSERT_EQ(odo.update(0.25, 0, 1024, 0.0, tw), cr::WheelOdometry::Result::kOk);
  EXPECT_NEAR(tw.yaw_rate, 0.25 * p.wheel_circumference / p.track / 0.25, 1e-9);
}
