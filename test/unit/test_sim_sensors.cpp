// IMUs and GPS: gravity, lever arms, biases, geodesy, fix modes, rates.
#include <gtest/gtest.h>

#include <cmath>

#include "cotton_rover/sim/world.h"

using namespace cotton_rover;
using namespace cotton_rover::sim;

namespace {
WorldParams quiet() {
  WorldParams wp;
  wp.noise = false;
  wp.camera.enabled = false;
  wp.field.terrain.amplitude = 0.0;
  wp.start_pose = {0.0, 0.0, 0.5};
  return wp;
}
}  // namespace

TEST(Imu, AtRestMeasuresGravityAndHeading) {
  World w(quiet());
  w.advance(1.0);
  const auto s = w.drainImu();
  ASSERT_FALSE(s.empty());
  const ImuSample& a = s.back();
  EXPECT_NEAR(a.linear_acceleration.z(), 9.80665, 1e-9);
  EXPECT_NEAR(a.linear_acceleration.head<2>().norm(), 0.0, 1e-9);
  EXPECT_NEAR(a.angular_velocity.norm(), 0.0, 1e-12);
  const Eigen::Vector3d fwd = a.orientation * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(std::atan2(fwd.y(), fwd.x()), 0.5, 1e-9);
}

TEST(Imu, RatesFramesAndCentripetalLeverArm) {
  WorldParams wp = quiet();
  wp.start_articulation = 0.5;
  World w(wp);
  DriveCommandInput c;
  c.enable = true;
  c.throttle = 1.0;
  c.swashplate = 1.0;
  c.articulation = 0.5;
  for (int i = 0; i < 400; ++i) {
    w.setDriveCommand(c);
    w.advance(0.05);
  }
  const auto s = w.drainImu();
  int n1 = 0, n2 = 0;
  for (const auto& x : s) (x.frame_id == "imu1_link" ? n1 : n2)++;
  EXPECT_NEAR(n1, 2000, 2);  // 100 Hz for 20 s
  EXPECT_NEAR(n2, 2000, 2);
  // Steady turn: yaw rate v/r and centripetal acceleration towards the centre (+y).
  const RoverTruth t = w.truth();
  const double r = 0.91 / std::tan(0.25);
  const ImuSample& a = s.back();
  EXPECT_NEAR(a.angular_velocity.z(), t.drive.ground_speed / r, 1e-4);
  EXPECT_GT(a.linear_acceleration.y(), 0.5 * t.drive.ground_speed * t.drive.ground_speed / r);
}

TEST(Imu, GyroBiasAndNoiseWhenOn) {
  WorldParams wp = quiet();
  wp.noise = true;
  World w(wp);
  w.advance(20.0);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  int n = 0;
  for (const auto& x : w.drainImu())
    if (x.frame_id == "imu1_link") {
      mean += x.angular_velocity;
      ++n;
    }
  mean /= n;
  EXPECT_GT(std::fabs(mean.z()), 1e-5);
  EXPECT_LT(std::fabs(mean.z()), 5 * wp.imu1.gyro_bias + 0.001);
}

TEST(Gps, AntennaOnTheMastMovesWithRollAndPitch) {
  WorldParams wp = quiet();
  wp.field.terrain.amplitude = 0.05;  // a tilted ground
  wp.field.terrain.wavelength = 3.0;
  World w(wp);
  w.advance(1.0);
  const auto g = w.drainGps();
  ASSERT_EQ(g.size(), 6u);  // 5 Hz: t = 0.005 (first step), 0.2, ..., 1.0
  const RoverTruth t = w.truth();
  const Eigen::Vector3d expect = t.base_in_map * Eigen::Vector3d(0.24, 0.0, 2.46);
  EXPECT_NEAR((g.back().truth_enu - expect).norm(), 0.0, 1e-9);
  const Eigen::Vector3d level = t.base_in_map.translation() +
                                Eigen::AngleAxisd(t.drive.front.yaw, Eigen::Vector3d::UnitZ()) * Eigen::Vector3d(0.24, 0, 2.46);
  const double tilt = std::hypot(t.drive.roll, t.drive.pitch);
  ASSERT_GT(tilt, 0.005);
  EXPECT_NEAR((expect - level).head<2>().norm(), 2.46 * std::sin(tilt), 0.02);
  // lat/lon round trip through GeographicLib.
  const Eigen::Vector3d back = w.geodetic().toLocal(g.back().latitude, g.back().longitude, g.back().altitude);
  EXPECT_NEAR((back - g.back().enu).norm(), 0.0, 1e-6);
  EXPECT_EQ(g.back().status, 2);
  EXPECT_EQ(g.back().frame_id, "gps_link");
}

TEST(Gps, OriginIsThePaperField) {
  World w(quiet());
  double lat, lon, alt;
  w.geodetic().toGeodetic(Eigen::Vector3d::Zero(), lat, lon, alt);
  EXPECT_NEAR(lat, 31.472985, 1e-9);
  EXPECT_NEAR(lon, -83.531228, 1e-9);
  // 1 m north is ~1/111 km of latitude.
  w.geodetic().toGeodetic(Eigen::Vector3d(0, 1, 0), lat, lon, alt);
  EXPECT_NEAR((lat - 31.472985) * 110860.0, 1.0, 0.01);
}

TEST(Gps, DegradedZonesFloatAndDropouts) {
  WorldParams wp = quiet();
  wp.noise = true;
  GpsZone fl;
  fl.name = "trees";
  fl.polygon = {-10, -10, 10, 10};
  fl.fix = "rtk_float";
  fl.dropout_probability = 0.5;
  wp.gps_zones = {fl};
  World w(wp);
  w.advance(100.0);
  const auto g = w.drainGps();
  EXPECT_GT(g.size(), 180u);  // ~250 of 500
  EXPECT_LT(g.size(), 320u);
  EXPECT_EQ(g.back().fix_mode, FixMode::kRtkFloat);
  EXPECT_EQ(g.back().status, 1);  // SBAS_FIX, as gps_node reports RTK float (RTK fixed = 2)
  EXPECT_NEAR(g.back().position_covariance[0], 0.25 * 0.25, 1e-12);
  double max_err = 0.0;
  for (const auto& s : g) max_err = std::max(max_err, (s.enu - s.truth_enu).head<2>().norm());
  EXPECT_GT(max_err, 0.05);
  // No fix at all inside a "none" zone.
  wp.gps_zones[0].fix = "none";
  World w2(wp);
  w2.advance(5.0);
  EXPECT_TRUE(w2.drainGps().empty());
}
