// The heading input (heading0) of the dual filter: fused in the global filter only, gated, a
// line's direction resolved towards the filter's yaw, and the IMU compass offsets learned.
#include <gtest/gtest.h>

#include <cmath>

#include "cotton_rover/localization/dual_filter.h"

using namespace cotton_rover::localization;

namespace {

LocalizationParams params(bool heading) {
  LocalizationParams p;
  p.imu0.config = {0, 0, 0, 1, 1, 1, 0, 0, 0, 1, 1, 1, 0, 0, 0};
  p.imu1.enabled = false;
  p.odom0.enabled = false;
  p.gps0.enabled = false;
  p.heading0.enabled = heading;
  return p;
}

/// A standing rover at `yaw` whose compass reads `bias` too much.
ImuSample imu(double stamp, double yaw, double bias) {
  ImuSample s;
  s.stamp = stamp;
  s.orientation = quaternionFromRpy(0.0, 0.0, yaw + bias);
  s.orientation_covariance = Eigen::Matrix3d::Identity() * 1e-3;
  s.angular_velocity_covariance = Eigen::Matrix3d::Identity() * 1e-4;
  s.linear_acceleration_covariance = Eigen::Matrix3d::Identity() * 1e-2;
  s.linear_acceleration = Eigen::Vector3d(0.0, 0.0, 9.80665);
  return s;
}

/// 30 s of IMU at 100 Hz and, when `heading`, row headings at 5 Hz (given mod pi).
void run(DualFilter& f, double yaw, double bias, bool heading, double heading_error = 0.0) {
  for (int k = 0; k < 3000; ++k) {
    const double t = 0.01 * k;
    f.addImu(0, imu(t, yaw, bias));
    if (heading && k % 20 == 10) {
      HeadingSample h;
      h.stamp = t;
      h.yaw = yaw + heading_error + M_PI;  // a line: pi off is the same row
      h.variance = 1e-4;
      h.axial = true;
      EXPECT_EQ(f.addHeading(h).global, RejectReason::kAccepted) << t;
    }
  }
  f.predictTo(30.0);
}

}  // namespace

TEST(HeadingInput, OffByDefault) {
  LocalizationParams p;
  EXPECT_FALSE(p.heading0.enabled);
  DualFilter f(params(false));
  HeadingSample h;
  h.stamp = 1.0;
  h.variance = 1e-4;
  EXPECT_EQ(f.addHeading(h).global, RejectReason::kDisabled);
}

TEST(HeadingInput, LearnsTheCompassOffset) {
  const double yaw = 0.2, bias = 0.03;
  DualFilter without(params(false));
  run(without, yaw, bias, false);
  EXPECT_NEAR(without.global().state()(kYaw), yaw + bias, 0.003);  // pinned by the compass

  DualFilter with(params(true));
  run(with, yaw, bias, true);
  EXPECT_NEAR(with.imuYawOffset(0), bias, 0.003);
  EXPECT_LT(with.imuYawOffsetVariance(0), 1e-4);
  EXPECT_NEAR(with.global().state()(kYaw), yaw, 0.005);
  EXPECT_NEAR(with.local().state()(kYaw), yaw + bias, 0.003);  // the local filter is untouched
  EXPECT_GT(with.monitor(SensorId::kHeading0).accepted(), 100);
}

TEST(HeadingInput, OffsetsOffKeepsTheCompass) {
  LocalizationParams p = params(true);
  p.imu_yaw_offset.enabled = false;
  DualFilter f(p);
  run(f, 0.2, 0.03, true);
  EXPECT_EQ(f.imuYawOffset(0), 0.0);
  // Fused, but outweighed by 100 compass samples per second.
  EXPECT_GT(f.global().state()(kYaw), 0.2 + 0.02);
}

TEST(HeadingInput, GatesAndRejectsBadSamples) {
  DualFilter f(params(true));
  HeadingSample h;
  h.stamp = 0.0;
  h.variance = 1e-4;
  EXPECT_EQ(f.addHeading(h).global, RejectReason::kNotReady);  // no state yet
  for (int k = 0; k < 100; ++k) f.addImu(0, imu(0.01 * k, 0.0, 0.0));
  h.stamp = 1.0;
  h.yaw = 0.5;  // 0.5 rad off: far outside 5 sigma
  EXPECT_EQ(f.addHeading(h).global, RejectReason::kGated);
  h.yaw = std::nan("");
  EXPECT_EQ(f.addHeading(h).global, RejectReason::kNotFinite);
  h.yaw = 0.0;
  h.variance = 0.0;
  EXPECT_EQ(f.addHeading(h).global, RejectReason::kBadCovariance);
  EXPECT_EQ(f.imuYawOffset(0), 0.0);
  EXPECT_TRUE(std::isfinite(f.global().state()(kYaw)));
}
