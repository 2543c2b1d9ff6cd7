// The foundation's fake drive and its demo, run without ROS on a fake clock.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "cotton_rover/fake/drive_demo.h"
#include "cotton_rover/fake/fake_drive.h"

namespace cf = cotton_rover::fake;

namespace {
cf::DriveInput forward(double swash, double articulation = 0.0) {
  cf::DriveInput in;
  in.enable = true;
  in.throttle = 1.0;
  in.swashplate = swash;
  in.articulation = articulation;
  return in;
}
}  // namespace

TEST(FakeDrive, DefaultParamsValid) {
  EXPECT_TRUE(cf::FakeHardwareParams().validate().empty());
  EXPECT_TRUE(cf::DriveDemoParams().validate().empty());
}

TEST(FakeDrive, InsideDeadBandDoesNotMove) {
  cf::FakeDriveParams p;
  cf::FakeDrive drive(p);
  for (int i = 1; i <= 500; ++i) {
    const double t = i * 0.01;
    drive.command(forward(0.9 * p.swashplate_deadband), t);
    drive.update(t);
  }
  EXPECT_EQ(drive.state().speed, 0.0);
  EXPECT_EQ(drive.state().encoder_ticks, 0);
}

TEST(FakeDrive, EncodersCountDistance) {
  cf::FakeDriveParams p;
  cf::FakeDrive drive(p);
  for (int i = 1; i <= 1000; ++i) {
    const double t = i * 0.01;
    drive.command(forward(1.0), t);
    drive.update(t);
  }
  const double counts_per_m = 4.0 * p.encoder_pulses / p.wheel_circumference;
  EXPECT_NEAR(drive.state().encoder_ticks / counts_per_m, drive.state().front.x, 1e-3);
  EXPECT_GT(drive.state().front.x, 8.0);  // ~1 m/s for 10 s minus the lag
}

TEST(FakeDrive, NonFiniteCommandRejectedAndWatchdogStops) {
  cf::FakeDriveParams p;
  cf::FakeDrive drive(p);
  double t = 0.0;
  for (int i = 0; i < 300; ++i) {
    t += 0.01;
    drive.command(forward(1.0), t);
    drive.update(t);
  }
  ASSERT_GT(drive.state().speed, 0.5);
  cf::DriveInput bad = forward(std::numeric_limits<double>::quiet_NaN());
  EXPECT_FALSE(drive.command(bad, t));
  // No further valid command: outputs go safe once the timeout passes.
  const double silent_from = t;
  while (!drive.state().watchdog_tripped) {
    t += 0.01;
    drive.update(t);
  }
  EXPECT_LE(t - silent_from, p.command_timeout + 0.011);
  EXPECT_EQ(drive.state().swashplate, 0.0);
  EXPECT_EQ(drive.state().relay, 0);
  for (int i = 0; i < 500; ++i) {
    t += 0.01;
    drive.update(t);
  }
  EXPECT_LT(std::fabs(drive.state().speed), 1e-3);
}

TEST(FakeDrive, ArticulationSwingsAtFiniteRateAndHolds) {
  cf::FakeDriveParams p;
  cf::FakeDrive drive(p);
  double t = 0.0;
  for (int i = 0; i < 100; ++i) {  // 1 s towards 0.5 rad: still swinging at the hydraulic rate
    t += 0.01;
    drive.command(forward(0.0, 0.5), t);
    drive.update(t);
  }
  EXPECT_NEAR(drive.state().articulation, p.articulation_rate * 1.0, 1e-9);
  EXPECT_EQ(drive.state().relay, 1);
  for (int i = 0; i < 400; ++i) {  // reaches the target and holds with the relays off
    t += 0.01;
    drive.command(forward(0.0, 0.5), t);
    drive.update(t);
  }
  EXPECT_EQ(drive.state().relay, 0);
  EXPECT_NEAR(drive.state().articulation, 0.5, p.articulation_hysteresis);
}

TEST(FakeDrive, DemoMeasuresPaperGeometry) {
  cf::FakeHardwareParams hw;
  cf::FakeDrive drive(hw.drive);
  cf::DriveDemoParams dp;
  cf::DriveDemo demo(dp);
  double t = 0.0;
  while (demo.phase() != cf::DriveDemo::Phase::Done && t < 120.0) {
    t += 0.05;
    drive.update(t);
    const auto& s = drive.state();
    cf::DemoObservation obs;
    obs.time = t;
    obs.truth = s.front;
    obs.articulation = s.articulation;
    obs.speed = s.speed;
    obs.encoder_ticks = s.encoder_ticks;
    obs.watchdog_tripped = s.watchdog_tripped;
    obs.swashplate = s.swashplate;
    bool send = false;
    const cf::DriveInput cmd = demo.step(obs, send);
    if (send) drive.command(cmd, t);
  }
  const auto& sum = demo.summary();
  ASSERT_TRUE(sum.finished);
  EXPECT_TRUE(sum.passed) << sum.text();
  EXPECT_NEAR(sum.radius_expected, 0.91 / std::tan(sum.articulation_held / 2.0), 1e-9);
  EXPECT_NEAR(sum.articulation_held, dp.articulation, hw.drive.articulation_hysteresis + 1e-9);
  EXPECT_NEAR(sum.radius_measured, sum.radius_expected, 0.005 * sum.radius_expected);
  EXPECT_NEAR(sum.encoder_distance, sum.true_distance, 0.01);
  EXPECT_LE(sum.safe_time, dp.watchdog_limit);
}
