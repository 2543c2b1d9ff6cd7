// Dual filter on synthetic drives: GPS fusion with lever arm, map->odom, parameter filter
// convergence (odometry scale, gyro bias), sensor timeouts, shipped configs.
#include <gtest/gtest.h>

#include <GeographicLib/LocalCartesian.hpp>

#include <cmath>

#include "cotton_rover/localization/dual_filter.h"
#include "cotton_rover/localization/replay.h"

#ifdef COTTON_ROVER_SOURCE_DIR
#include "cotton_rover/common/yaml_param_reader.h"
#endif

using namespace cotton_rover::localization;

namespace {

const double kLat = 31.4746, kLon = -83.5285, kAlt = 110.0;

/// Deterministic noise in [-1, 1].
struct Noise {
  unsigned long s = 12345;
  double next() {
    s = s * 6364136223846793005UL + 1442695040888963407UL;
    return static_cast<double>((s >> 11) & 0xFFFFF) / 0x7FFFF - 1.0;
  }
};

/// Rows of a field: straight 30 m, U-turn of radius 3 m, back, ... at 1 m/s.
struct Truth {
  double x = 0, y = 0, yaw = 0, v = 1.0, w = 0.0;
};

Truth truthAt(double t) {
  // Piecewise: 30 s straight, pi*3 s turning (w = 1/3), repeated with alternating direction.
  Truth s;
  const double straight = 30.0, turn = M_PI * 3.0;
  double x = 0, y = 0, yaw = 0, left = t;
  int leg = 0;
  while (left > 0) {
    const bool is_turn = leg % 2 == 1;
    const double len = is_turn ? turn : straight;
    const double dt = std::min(left, len);
    if (!is_turn) {
      x += std::cos(yaw) * dt;
      y += std::sin(yaw) * dt;
      s.w = 0.0;
    } else {
      const double w = 1.0 / 3.0, r = 3.0;
      x += r * (std::sin(yaw + w * dt) - std::sin(yaw));
      y -= r * (std::cos(yaw + w * dt) - std::cos(yaw));
      yaw += w * dt;
      s.w = w;
    }
    left -= dt;
    ++leg;
  }
  s.x = x;
  s.y = y;
  s.yaw = wrapAngle(yaw);
  return s;
}

LocalizationParams roverParams(bool estimate) {
  LocalizationParams p;
  p.imu0.topic = "/imu_link1/data";
  p.imu0.config = {0, 0, 0, 1, 1, 1, 0, 0, 0, 1, 1, 1, 0, 0, 0};
  p.imu1.enabled = false;
  p.odom0.topic = "/wheel_odom";
  p.odom0.config = {0, 0, 0, 0, 0, 0, 1, 1, 1, 0, 0, 0, 0, 0, 0};
  p.gps0.topic = "/gps/fix";
  p.gps0.config = {1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  p.gps0.use_in_local = false;
  p.gps0.timeout = 1.0;
  p.navsat.lever_arm = {0.24, 0.0, 2.46};
  p.parameter_estimation.enabled = estimate;
  return p;
}

struct DriveResult {
  double scale = 1.0, bias = 0.0;
  double global_rms = 0.0, global_max = 0.0;
  double local_drift = 0.0;  ///< odom-frame displacement error over the last 60 s [m]
};

/// Drive `duration` s: IMU 50 Hz, odometry 50 Hz reading `odom_factor` x the true speed,
/// gyro z biased by `gyro_bias`, RTK fixes at 5 Hz (2 cm noise) unless in [gap0, gap1).
/// In [float0, float1) the fixes are RTK float: status 1, 0.25 m std reported, and 0.3 m off to
/// the left all the time (a correlated error, as a float solution's is).
DriveResult drive(const LocalizationParams& params, double duration, double odom_factor,
                  double gyro_bias, double gap0 = -1, double gap1 = -1, double float0 = -1,
                  double float1 = -1) {
  DualFilter f(params);
  GeographicLib::LocalCartesian enu(kLat, kLon, kAlt);
  Noise noise;
  DriveResult r;
  double sum2 = 0;
  int n = 0;
  Eigen::Vector2d local_mark = Eigen::Vector2d::Zero();
  const double dt = 0.02;
  for (int k = 0; k * dt <= duration; ++k) {
    const double t = 100.0 + k * dt;
    const Truth s = truthAt(k * dt);
    ImuSample imu;
    imu.stamp = t;
    imu.orientation = quaternionFromRpy(0, 0, s.yaw + 0.002 * noise.next());
    imu.orientation_covariance = Eigen::Matrix3d::Identity() * 1e-4;
    imu.angular_velocity = Eigen::Vector3d(0, 0, s.w + gyro_bias + 0.002 * noise.next());
    imu.angular_velocity_covariance = Eigen::Matrix3d::Identity() * 1e-4;
    imu.linear_acceleration = Eigen::Vector3d(0, 0, 9.80665);
    imu.linear_acceleration_covariance = Eigen::Matrix3d::Identity() * 1e-2;
    f.addImu(0, imu);
    OdomSample odom;
    odom.stamp = t + 0.001;
    odom.linear_velocity = Eigen::Vector3d(s.v * odom_factor + 0.01 * noise.next(), 0, 0);
    odom.twist_covariance = Eigen::Matrix<double, 6, 6>::Identity() * 1e-3;
    f.addOdometry(odom);
    if (k % 10 == 5 && !(k * dt >= gap0 && k * dt < gap1)) {
      // Antenna 2.46 m up the mast, in ENU (truth frame = ENU here, rover level).
      const Eigen::Vector3d ant(s.x + 0.24 * std::cos(s.yaw) + 0.02 * noise.next(),
                                s.y + 0.24 * std::sin(s.yaw) + 0.02 * noise.next(), 2.46);
      FixSample fix;
      fix.stamp = t + 0.002;
      const bool floating = k * dt >= float0 && k * dt < float1;
      fix.status = floating ? 1 : 2;
      const double off = floating ? 0.3 : 0.0;
      enu.Reverse(ant.x() - off * std::sin(s.yaw), ant.y() + off * std::cos(s.yaw), ant.z(), fix.latitude,
                  fix.longitude, fix.altitude);
      fix.covariance = Eigen::Matrix3d::Identity() * (floating ? 0.0625 : 4e-4);
      fix.covariance_type = 2;
      f.addFix(fix);
    }
    if (std::fabs(k * dt - (duration - 60.0)) < 1e-9)
      local_mark = f.local().state().head<2>();
    if (f.gpsFused() && k * dt > 20.0) {
      // World frame = ENU (rover started at the origin facing east): compare directly.
      const double e = std::hypot(f.global().state()(kX) - s.x, f.global().state()(kY) - s.y);
      sum2 += e * e;
      ++n;
      r.global_max = std::max(r.global_max, e);
    }
  }
  const Truth end = truthAt(duration), mark = truthAt(duration - 60.0);
  const Eigen::Vector2d local_d = f.local().state().head<2>() - local_mark;
  r.local_drift = (local_d - Eigen::Vector2d(end.x - mark.x, end.y - mark.y)).norm();
  r.global_rms = n ? std::sqrt(sum2 / n) : 1e9;
  r.scale = f.parameters().odometryScale();
  r.bias = f.parameters().gyroBias(0).z();
  // map -> odom composes the two filters.
  const Eigen::Isometry3d map_base = f.mapToOdom() * f.odomToBase();
  EXPECT_NEAR((map_base.translation() - f.global().state().segment<3>(kX)).norm(), 0.0, 1e-9);
  EXPECT_EQ(f.monitor(SensorId::kGps0).level(100.0 + duration), SensorMonitor::Level::kOk);
  return r;
}

}  // namespace

TEST(LocalizationDual, GpsFusionWithLeverArmTracksTheTruth) {
  const DriveResult r = drive(roverParams(false), 90.0, 1.0, 0.0);
  std::cout << "[ gps      ] global RMS " << r.global_rms << " m, max " << r.global_max << " m\n";
  EXPECT_LT(r.global_rms, 0.05) << "max " << r.global_max;
}

TEST(LocalizationDual, ParameterFilterLearnsTheOdometryScale) {
  // Encoders read 10 % short (wheel slip on wet ground): true/encoder = 1/0.9.
  const DriveResult off = drive(roverParams(false), 240.0, 0.9, 0.0);
  const DriveResult on = drive(roverParams(true), 240.0, 0.9, 0.0);
  std::cout << "[ params   ] scale " << on.scale << " (true 1.1111); odom drift over 60 s "
            << on.local_drift << " m (off: " << off.local_drift << " m); global RMS "
            << on.global_rms << " m (off: " << off.global_rms << " m)\n";
  EXPECT_NEAR(on.scale, 1.0 / 0.9, 0.02);
  EXPECT_DOUBLE_EQ(off.scale, 1.0);
  // Fed back, it shrinks the odom-frame drift and the global error.
  EXPECT_LT(on.local_drift, 0.25 * off.local_drift) << on.local_drift << " vs " << off.local_drift;
  EXPECT_LT(on.global_rms, off.global_rms);
}

TEST(LocalizationDual, ParameterFilterLearnsTheGyroBias) {
  const DriveResult on = drive(roverParams(true), 240.0, 1.0, 0.02);
  std::cout << "[ params   ] gyro bias z " << on.bias << " rad/s (true 0.02)\n";
  EXPECT_NEAR(on.bias, 0.02, 0.005);
}

TEST(LocalizationDual, GpsOutageAndNoFixAreHandled) {
  const DriveResult r = drive(roverParams(true), 120.0, 0.9, 0.0, 60.0, 70.0);
  std::cout << "[ outage   ] max global error with a 10 s GPS outage " << r.global_max << " m\n";
  EXPECT_LT(r.global_max, 0.5);
  DualFilter f(roverParams(false));
  FixSample fix;
  fix.stamp = 1.0;
  fix.status = -1;
  EXPECT_EQ(f.addFix(fix).global, RejectReason::kNoFix);
  fix.status = 0;
  fix.latitude = kLat;
  fix.longitude = kLon;
  EXPECT_EQ(f.addFix(fix).global, RejectReason::kNotReady);  // no state or heading yet
  EXPECT_EQ(f.monitor(SensorId::kGps0).rejected(), 2);
}

// A 15 s RTK-float stretch whose error is a steady 0.3 m: fused as white noise it drags the
// pose towards it; with degraded_hold_time the filter dead-reckons through it.
TEST(LocalizationDual, DegradedHoldDeadReckonsThroughAFloatStretch) {
  LocalizationParams p = roverParams(false);
  p.navsat.degraded_hold_time = 0.0;
  const DriveResult fused = drive(p, 90.0, 1.0, 0.0, -1, -1, 40.0, 55.0);
  p.navsat.degraded_hold_time = 20.0;
  const DriveResult held = drive(p, 90.0, 1.0, 0.0, -1, -1, 40.0, 55.0);
  EXPECT_GT(fused.global_max, 0.15);
  EXPECT_LT(held.global_max, 0.10);
  // A stretch longer than the hold: the float fixes are fused again after it.
  const DriveResult long_float = drive(p, 90.0, 1.0, 0.0, -1, -1, 30.0, 80.0);
  EXPECT_GT(long_float.global_max, 0.15);
}

TEST(LocalizationDual, StaleMeasurementsAndTimeouts) {
  DualFilter f(roverParams(false));
  OdomSample o;
  o.twist_covariance = Eigen::Matrix<double, 6, 6>::Identity() * 1e-3;
  o.stamp = 10.0;
  EXPECT_EQ(f.addOdometry(o).overall(), RejectReason::kAccepted);
  o.stamp = 8.5;  // 1.5 s older than the newest data (max_age 1 s)
  EXPECT_EQ(f.addOdometry(o).overall(), RejectReason::kStale);
  o.stamp = 9.9;  // late but not stale: out of order for the filters
  EXPECT_EQ(f.addOdometry(o).overall(), RejectReason::kOutOfOrder);
  o.stamp = 10.1;
  o.linear_velocity.x() = std::nan("");
  EXPECT_EQ(f.addOdometry(o).overall(), RejectReason::kNotFinite);
  EXPECT_FALSE(f.monitor(SensorId::kOdom0).timedOut(10.4));
  EXPECT_TRUE(f.monitor(SensorId::kOdom0).timedOut(10.6));
  EXPECT_TRUE(std::isfinite(f.local().state().sum()));
}

TEST(LocalizationDual, ReplayerSortsByStampAndSummarises) {
  LocalizationParams p = roverParams(false);
  p.reorder_window = 0.1;
  Replayer rep(p);
  OdomSample o;
  o.twist_covariance = Eigen::Matrix<double, 6, 6>::Identity() * 1e-3;
  o.linear_velocity.x() = 1.0;
  for (double t : {1.00, 1.04, 1.02, 1.06, 1.08, 1.10, 1.12}) {  // one out of order
    o.stamp = t;
    rep.addOdometry(o);
  }
  rep.flush();
  EXPECT_EQ(rep.messages(), 7);
  EXPECT_EQ(rep.filter().monitor(SensorId::kOdom0).rejected(), 0);
  ASSERT_EQ(rep.localTrajectory().size(), 7u);
  EXPECT_NEAR(rep.localTrajectory().back().x(kX), 0.12, 1e-6);
  const std::string json = rep.summaryJson(0.5);
  EXPECT_NE(json.find("\"messages\": 7"), std::string::npos);
  EXPECT_NE(json.find("\"local\""), std::string::npos);
  EXPECT_EQ(json.find("\"global\""), std::string::npos);  // no GPS fused
}

#ifdef COTTON_ROVER_SOURCE_DIR
TEST(LocalizationDual, ShippedConfigsLoadCleanly) {
  for (const char* file : {"localization.yaml", "localization_jackal.yaml"}) {
    const auto reader = cotton_rover::common::YamlParamReader::fromFile(
        std::string(COTTON_ROVER_SOURCE_DIR) + "/config/" + file);
    LocalizationParams p;
    const auto errors = cotton_rover::common::loadParams(reader, p);
    EXPECT_TRUE(errors.empty()) << file << ":\n" << cotton_rover::common::joinErrors(errors);
    const auto keys = cotton_rover::common::declaredKeys(p);
    EXPECT_EQ(keys.size(), reader.keys().size()) << file;
  }
}
#endif
