// EKF core: prediction, each update type, gravity removal, gating, bad input, planar mode.
#include <gtest/gtest.h>

#include <cmath>

#include "cotton_rover/localization/ekf.h"
#include "cotton_rover/localization/sensors.h"

using namespace cotton_rover::localization;

namespace {

Measurement twistMeasurement(double stamp, double vx, double vyaw, double var = 1e-4) {
  Measurement m;
  m.stamp = stamp;
  m.z(kVx) = vx;
  m.z(kVyaw) = vyaw;
  for (int i : {kVx, kVy, kVz, kVyaw}) {
    m.mask[i] = true;
    m.covariance(i, i) = var;
  }
  return m;
}

Measurement positionMeasurement(double stamp, double x, double y, double var = 1e-4) {
  Measurement m;
  m.stamp = stamp;
  m.z(kX) = x;
  m.z(kY) = y;
  m.mask[kX] = m.mask[kY] = true;
  m.covariance(kX, kX) = m.covariance(kY, kY) = var;
  return m;
}

SensorParams imuParams() {
  SensorParams p;
  p.config = {0, 0, 0, 1, 1, 1, 0, 0, 0, 1, 1, 1, 1, 1, 1};
  return p;
}

ImuSample levelImu(double stamp, double yaw = 0.0) {
  ImuSample s;
  s.stamp = stamp;
  s.orientation = quaternionFromRpy(0.0, 0.0, yaw);
  s.orientation_covariance = Eigen::Matrix3d::Identity() * 1e-4;
  s.angular_velocity_covariance = Eigen::Matrix3d::Identity() * 1e-4;
  s.linear_acceleration = Eigen::Vector3d(0.0, 0.0, 9.80665);
  s.linear_acceleration_covariance = Eigen::Matrix3d::Identity() * 1e-3;
  return s;
}

}  // namespace

TEST(LocalizationEkf, PredictionIntegratesVelocityInTheWorldFrame) {
  Ekf ekf;
  StateVector x = StateVector::Zero();
  x(kYaw) = M_PI / 2;  // facing +y
  x(kVx) = 1.0;
  ekf.setState(x, StateMatrix::Identity() * 1e-6, 10.0);
  ekf.predictTo(12.0);
  EXPECT_NEAR(ekf.state()(kX), 0.0, 1e-9);
  EXPECT_NEAR(ekf.state()(kY), 2.0, 1e-9);
  EXPECT_NEAR(ekf.time(), 12.0, 1e-12);
  // Uncertainty grows by Q dt (x: 0.05/s default) and through the velocity.
  EXPECT_GT(ekf.covariance()(kY, kY), 1e-6 + 4 * 1e-6);
  EXPECT_NEAR(ekf.covariance()(kZ, kZ), 1e-6 + 0.06 * 2.0, 1e-4);
}

TEST(LocalizationEkf, PredictionWithAccelerationPitchAndYawRate) {
  Ekf ekf;
  StateVector x = StateVector::Zero();
  x(kPitch) = -0.1;  // nose up (REP-103: positive pitch = nose down)
  x(kAx) = 0.5;
  x(kVyaw) = 0.2;
  ekf.setState(x, StateMatrix::Identity() * 1e-6, 0.0);
  for (int i = 1; i <= 100; ++i) ekf.predictTo(i * 0.01);  // 1 s in small steps
  EXPECT_NEAR(ekf.state()(kVx), 0.5, 1e-9);
  // Euler rates of a body yaw rate on a pitched body: yaw ~ 0.2 / cos(pitch) (roll drifts a bit).
  EXPECT_NEAR(ekf.state()(kYaw), 0.2 / std::cos(0.1), 1e-3);
  EXPECT_GT(ekf.state()(kZ), 0.0);  // climbing
  EXPECT_NEAR(ekf.state().segment<3>(kX).norm(), 0.25, 0.01);
}

TEST(LocalizationEkf, FirstMeasurementInitialisesOnlyItsVariables) {
  Ekf ekf;
  EXPECT_FALSE(ekf.initialized());
  EXPECT_EQ(ekf.process(twistMeasurement(5.0, 1.0, 0.1)), RejectReason::kAccepted);
  EXPECT_TRUE(ekf.initialized());
  EXPECT_DOUBLE_EQ(ekf.state()(kVx), 1.0);
  EXPECT_DOUBLE_EQ(ekf.state()(kX), 0.0);
  EXPECT_DOUBLE_EQ(ekf.covariance()(kVx, kVx), 1e-4);
}

TEST(LocalizationEkf, TwistUpdatesDriveTheRoverAroundACircle) {
  Ekf ekf;
  const double v = 1.0, w = 0.25;
  for (int i = 0; i <= 50 * 8; ++i) ekf.process(twistMeasurement(i * 0.02, v, w));
  // 8 s at 1 m/s, 0.25 rad/s: yaw 2 rad on a 4 m circle.
  const double yaw = w * 8.0;
  EXPECT_NEAR(ekf.state()(kYaw), yaw, 0.02);
  EXPECT_NEAR(ekf.state()(kX), 4.0 * std::sin(yaw), 0.05);
  EXPECT_NEAR(ekf.state()(kY), 4.0 * (1 - std::cos(yaw)), 0.05);
}

TEST(LocalizationEkf, PositionUpdatePullsTheStateWithTheRightGain) {
  Ekf ekf;
  StateVector x = StateVector::Zero();
  StateMatrix P = StateMatrix::Identity() * 1e-2;
  ekf.setState(x, P, 0.0);
  EXPECT_EQ(ekf.process(positionMeasurement(0.0, 1.0, -1.0, 1e-2)), RejectReason::kAccepted);
  EXPECT_NEAR(ekf.state()(kX), 0.5, 1e-9);  // equal variances: half way
  EXPECT_NEAR(ekf.state()(kY), -0.5, 1e-9);
  EXPECT_NEAR(ekf.covariance()(kX, kX), 0.5e-2, 1e-9);
  EXPECT_NEAR(ekf.lastMahalanobis2(), 2 * 1.0 / 2e-2, 1e-6);
}

TEST(LocalizationEkf, YawInnovationIsWrapped) {
  Ekf ekf;
  StateVector x = StateVector::Zero();
  x(kYaw) = 3.1;
  ekf.setState(x, StateMatrix::Identity() * 1e-2, 0.0);
  Measurement m;
  m.stamp = 0.0;
  m.z(kYaw) = -3.1;  // 0.083 rad away across +-pi
  m.mask[kYaw] = true;
  m.covariance(kYaw, kYaw) = 1e-2;
  ekf.process(m);
  EXPECT_GT(std::fabs(ekf.state()(kYaw)), 3.1);
  EXPECT_LE(std::fabs(ekf.state()(kYaw)), M_PI);
}

TEST(LocalizationEkf, MahalanobisGateRejectsAnOutlier) {
  Ekf ekf;
  ekf.setState(StateVector::Zero(), StateMatrix::Identity() * 1e-2, 0.0);
  Measurement m = positionMeasurement(0.0, 5.0, 0.0, 1e-2);
  m.mahalanobis_threshold = 3.0;
  EXPECT_EQ(ekf.process(m), RejectReason::kGated);
  EXPECT_DOUBLE_EQ(ekf.state()(kX), 0.0);
  m.z(kX) = 0.2;  // 1.4 sigma
  EXPECT_EQ(ekf.process(m), RejectReason::kAccepted);
  EXPECT_GT(ekf.state()(kX), 0.05);
}

TEST(LocalizationEkf, BadInputIsRejectedWithAReason) {
  Ekf ekf;
  ekf.setState(StateVector::Zero(), StateMatrix::Identity() * 1e-2, 1.0);
  Measurement m = positionMeasurement(1.1, 0.1, 0.1);
  m.z(kX) = std::nan("");
  EXPECT_EQ(ekf.process(m), RejectReason::kNotFinite);
  m = positionMeasurement(1.1, 0.1, 0.1);
  m.z(kY) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(ekf.process(m), RejectReason::kNotFinite);
  m = positionMeasurement(1.1, 0.1, 0.1);
  m.covariance(kX, kX) = -1.0;
  EXPECT_EQ(ekf.process(m), RejectReason::kBadCovariance);
  m.covariance(kX, kX) = 0.0;
  EXPECT_EQ(ekf.process(m), RejectReason::kBadCovariance);
  m.covariance(kX, kX) = std::nan("");
  EXPECT_EQ(ekf.process(m), RejectReason::kBadCovariance);
  m = positionMeasurement(0.5, 0.1, 0.1);  // older than the filter time
  EXPECT_EQ(ekf.process(m), RejectReason::kOutOfOrder);
  m = positionMeasurement(1.1, 0.1, 0.1);
  m.mask = UpdateMask{};
  EXPECT_EQ(ekf.process(m), RejectReason::kEmpty);
  m.stamp = std::nan("");
  EXPECT_EQ(ekf.process(m), RejectReason::kNotFinite);
  // Nothing of the above touched the state or the time.
  EXPECT_EQ(ekf.state(), StateVector::Zero());
  EXPECT_DOUBLE_EQ(ekf.time(), 1.0);
}

TEST(LocalizationEkf, SlightlyLateMeasurementIsFusedWithinTheTolerance) {
  FilterParams p;
  p.out_of_order_tolerance = 0.05;
  Ekf ekf(p);
  ekf.setState(StateVector::Zero(), StateMatrix::Identity() * 1e-2, 1.0);
  EXPECT_EQ(ekf.process(positionMeasurement(0.97, 0.1, 0.0)), RejectReason::kAccepted);
  EXPECT_DOUBLE_EQ(ekf.time(), 1.0);
  EXPECT_EQ(ekf.process(positionMeasurement(0.90, 0.1, 0.0)), RejectReason::kOutOfOrder);
}

TEST(LocalizationEkf, PlanarModeHoldsTheThreeDVariablesAtZero) {
  FilterParams p;
  p.two_d_mode = true;
  Ekf ekf(p);
  Measurement m = twistMeasurement(0.0, 1.0, 0.1);
  m.z(kVz) = 0.5;
  for (int i = 1; i <= 100; ++i) {
    m.stamp = i * 0.02;
    ekf.process(m);
  }
  EXPECT_DOUBLE_EQ(ekf.state()(kZ), 0.0);
  EXPECT_DOUBLE_EQ(ekf.state()(kVz), 0.0);
  EXPECT_DOUBLE_EQ(ekf.state()(kPitch), 0.0);
  EXPECT_NEAR(ekf.state()(kX), 2.0, 0.05);
}

TEST(LocalizationSensors, GravityIsRemovedInTheImuFrame) {
  // Rover pitched 0.2 rad nose down and rolled 0.1 rad, at rest: the accelerometer reads the
  // reaction to gravity rotated into the IMU; after removal nothing is left.
  const Eigen::Quaterniond q = quaternionFromRpy(0.1, 0.2, 0.7);
  ImuSample s = levelImu(1.0);
  s.orientation = q;
  s.linear_acceleration = q.toRotationMatrix().transpose() * Eigen::Vector3d(0, 0, 9.80665);
  s.linear_acceleration.x() += 0.3;  // plus a real forward acceleration
  const SensorMeasurements sm =
      imuMeasurements(s, imuParams(), Eigen::Isometry3d::Identity(), 9.80665);
  ASSERT_EQ(sm.parts.size(), 3u);
  const Measurement& acc = sm.parts[2];
  EXPECT_NEAR(acc.z(kAx), 0.3, 1e-9);
  EXPECT_NEAR(acc.z(kAy), 0.0, 1e-9);
  EXPECT_NEAR(acc.z(kAz), 0.0, 1e-9);
  const Measurement& ori = sm.parts[0];
  EXPECT_NEAR(ori.z(kRoll), 0.1, 1e-9);
  EXPECT_NEAR(ori.z(kPitch), 0.2, 1e-9);
  EXPECT_NEAR(ori.z(kYaw), 0.7, 1e-9);
}

TEST(LocalizationSensors, ImuMountedSidewaysIsRotatedIntoBaseLink) {
  // IMU yawed +90 deg on the rover: its x axis points to the rover's left.
  Eigen::Isometry3d mount = Eigen::Isometry3d::Identity();
  mount.linear() = rotationFromRpy(0, 0, M_PI / 2);
  ImuSample s = levelImu(1.0);
  s.orientation = quaternionFromRpy(0, 0, 0.5 + M_PI / 2);  // rover yaw 0.5
  s.angular_velocity = Eigen::Vector3d(0.1, 0.0, 0.3);  // about the IMU x = rover y
  const SensorMeasurements sm = imuMeasurements(s, imuParams(), mount, 9.80665);
  ASSERT_EQ(sm.parts.size(), 3u);
  EXPECT_NEAR(sm.parts[0].z(kYaw), 0.5, 1e-9);
  EXPECT_NEAR(sm.parts[1].z(kVroll), 0.0, 1e-9);
  EXPECT_NEAR(sm.parts[1].z(kVpitch), 0.1, 1e-9);
  EXPECT_NEAR(sm.parts[1].z(kVyaw), 0.3, 1e-9);
}

TEST(LocalizationSensors, ImuUpdatesConvergeOrientationAndRates) {
  Ekf ekf;
  for (int i = 0; i < 100; ++i) {
    ImuSample s = levelImu(i * 0.02, 1.0);
    s.angular_velocity.z() = 0.0;
    for (const auto& m :
         imuMeasurements(s, imuParams(), Eigen::Isometry3d::Identity(), 9.80665).parts)
      ASSERT_EQ(ekf.process(m), RejectReason::kAccepted);
  }
  EXPECT_NEAR(ekf.state()(kYaw), 1.0, 1e-3);
  EXPECT_NEAR(ekf.state()(kAz), 0.0, 1e-3);
}

TEST(LocalizationSensors, MissingOrientationAndOverrides) {
  ImuSample s = levelImu(1.0);
  s.orientation_covariance(0, 0) = -1.0;  // "no orientation" (REP-145)
  SensorParams p = imuParams();
  SensorMeasurements sm = imuMeasurements(s, p, Eigen::Isometry3d::Identity(), 9.80665);
  EXPECT_EQ(sm.reason, RejectReason::kNotReady);  // no orientation to remove gravity with
  ASSERT_EQ(sm.parts.size(), 1u);                 // only the rates remain
  EXPECT_TRUE(sm.parts[0].mask[kVyaw]);
  // A zero covariance with an override becomes usable.
  s = levelImu(1.0);
  s.angular_velocity_covariance.setZero();
  p.covariance_override[kVyaw] = 0.02;
  sm = imuMeasurements(s, p, Eigen::Isometry3d::Identity(), 9.80665);
  Ekf ekf;
  ekf.setState(StateVector::Zero(), StateMatrix::Identity(), 1.0);
  EXPECT_DOUBLE_EQ(sm.parts[1].covariance(kVyaw, kVyaw), 0.02);
  EXPECT_EQ(ekf.check(sm.parts[1]), RejectReason::kBadCovariance);  // vroll, vpitch still 0
  p.covariance_override[kVroll] = p.covariance_override[kVpitch] = 0.02;
  sm = imuMeasurements(s, p, Eigen::Isometry3d::Identity(), 9.80665);
  EXPECT_EQ(ekf.check(sm.parts[1]), RejectReason::kAccepted);
}

TEST(LocalizationSensors, OdometryScaleSlipAndLeverArm) {
  SensorParams p;
  p.config = {0, 0, 0, 0, 0, 0, 1, 1, 0, 0, 0, 1, 0, 0, 0};
  OdomSample o;
  o.stamp = 2.0;
  o.linear_velocity = Eigen::Vector3d(1.0, 0.0, 0.0);
  o.angular_velocity = Eigen::Vector3d(0.0, 0.0, 0.5);
  o.twist_covariance = Eigen::Matrix<double, 6, 6>::Identity() * 1e-3;
  Eigen::Isometry3d mount = Eigen::Isometry3d::Identity();
  mount.translation() = Eigen::Vector3d(0.0, 1.0, 0.0);  // odometry point 1 m to the left
  const SensorMeasurements sm = odomMeasurements(o, p, mount, 1.1, 0.2);
  ASSERT_EQ(sm.parts.size(), 1u);
  // base vx = 1 - (w x r).x = 1 - (-0.5 * 1) = 1.5, scaled 1.65; vy += 0.2 * 1.65 * 0.5
  EXPECT_NEAR(sm.parts[0].z(kVx), 1.65, 1e-9);
  EXPECT_NEAR(sm.parts[0].z(kVy), 0.2 * 1.65 * 0.5, 1e-9);
  EXPECT_NEAR(sm.parts[0].covariance(kVx, kVx), 1.21e-3, 1e-12);
}

TEST(LocalizationSensors, MonitorCountsReasonsAndTimesOut) {
  SensorMonitor mon("imu0", 0.5);
  EXPECT_EQ(mon.level(0.0), SensorMonitor::Level::kError);  // no data yet
  mon.record(1.0, RejectReason::kAccepted);
  EXPECT_EQ(mon.level(1.2), SensorMonitor::Level::kOk);
  mon.record(1.1, RejectReason::kBadCovariance);
  EXPECT_TRUE(mon.shouldWarn());
  mon.record(1.2, RejectReason::kBadCovariance);
  EXPECT_FALSE(mon.shouldWarn());  // same reason again: no new warning
  EXPECT_EQ(mon.level(1.3), SensorMonitor::Level::kWarn);
  EXPECT_EQ(mon.count(RejectReason::kBadCovariance), 2);
  EXPECT_TRUE(mon.timedOut(1.6));
  EXPECT_EQ(mon.level(1.6), SensorMonitor::Level::kError);
  EXPECT_NE(mon.summary(1.6).find("timed out"), std::string::npos);
}
