// navsat transform: round trip against GeographicLib, lever arm on a tilted rover, datum, zones.
#include <gtest/gtest.h>

#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/LocalCartesian.hpp>
#include <GeographicLib/UTMUPS.hpp>

#include <cmath>

#include "cotton_rover/localization/navsat_transform.h"

using namespace cotton_rover::localization;

namespace {

FixSample fixAt(double lat, double lon, double alt) {
  FixSample f;
  f.status = 2;
  f.latitude = lat;
  f.longitude = lon;
  f.altitude = alt;
  f.covariance = Eigen::Matrix3d::Identity() * 4e-4;
  f.covariance_type = 2;
  return f;
}

Eigen::Isometry3d pose(double x, double y, double z, double roll, double pitch, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotationFromRpy(roll, pitch, yaw);
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

// Tifton, Georgia (the paper's field is near there).
const double kLat = 31.4746, kLon = -83.5285, kAlt = 110.0;

}  // namespace

TEST(LocalizationNavSat, RoundTripAgreesWithGeographicLibWithinACentimetre) {
  NavSatParams p;
  p.lever_arm = {0.0, 0.0, 0.0};
  NavSatTransform nav(p);
  // On the ellipsoid (h = 0), where the geodesic distance is measured.
  ASSERT_TRUE(nav.initialize(fixAt(kLat, kLon, 0.0), pose(0, 0, 0, 0, 0, 0.3), 0.3));
  const GeographicLib::Geodesic& geod = GeographicLib::Geodesic::WGS84();
  for (int i = 0; i < 40; ++i) {
    // Points up to ~1.5 km away in all directions.
    const double lat = kLat + 0.012 * std::sin(i * 0.7);
    const double lon = kLon + 0.015 * std::cos(i * 1.3);
    const Eigen::Vector3d w = nav.fixToWorld(fixAt(lat, lon, 0.0), Eigen::Matrix3d::Identity());
    // Horizontal distance from the origin agrees with the geodesic distance.
    double s12 = 0;
    geod.Inverse(kLat, kLon, lat, lon, s12);
    EXPECT_NEAR(w.head<2>().norm(), s12, 0.01) << i;
    // Back to geodetic (at 110 m too): the same point within 1 cm.
    const Eigen::Vector3d w_alt =
        nav.fixToWorld(fixAt(lat, lon, kAlt), Eigen::Matrix3d::Identity());
    const Eigen::Vector3d lla = nav.worldToGeodetic(w_alt);
    double back = 0;
    geod.Inverse(lat, lon, lla.x(), lla.y(), back);
    EXPECT_LT(back, 0.01) << i;
    EXPECT_NEAR(lla.z(), kAlt, 0.01);
  }
}

TEST(LocalizationNavSat, WorldFrameFollowsTheFilterHeadingAtTheFirstFix) {
  NavSatParams p;
  p.lever_arm = {0.0, 0.0, 0.0};
  p.magnetic_declination = -0.08;  // about -4.6 deg (west) in Georgia
  NavSatTransform nav(p);
  // Filter: at (5, 2) with yaw 0 in its world frame; IMU says the rover faces north-ish.
  const double imu_yaw = M_PI / 2 + 0.08;  // true heading north after declination
  ASSERT_TRUE(nav.initialize(fixAt(kLat, kLon, kAlt), pose(5, 2, 0, 0, 0, 0), imu_yaw));
  // A point 10 m north (ahead of the rover) is at world (15, 2).
  GeographicLib::LocalCartesian lc(kLat, kLon, kAlt);
  double lat, lon, alt;
  lc.Reverse(0.0, 10.0, 0.0, lat, lon, alt);
  const Eigen::Vector3d w = nav.fixToWorld(fixAt(lat, lon, alt), Eigen::Matrix3d::Identity());
  EXPECT_NEAR(w.x(), 15.0, 0.01);
  EXPECT_NEAR(w.y(), 2.0, 0.01);
}

TEST(LocalizationNavSat, LeverArmIsRemovedOnATiltedRover) {
  NavSatParams p;  // default lever arm: (0.24, 0, 2.46), the 2.46 m mast
  NavSatTransform nav(p);
  const double roll = 0.15, pitch = -0.1, yaw = 0.6;
  const Eigen::Isometry3d start = pose(0, 0, 0, roll, pitch, yaw);
  ASSERT_TRUE(nav.initialize(fixAt(kLat, kLon, kAlt), start, yaw));
  // The rover then stands at (3, -4, 0.2), rolled 0.1 and pitched 0.12, yaw 1.0: the antenna
  // is 2.46 m up the tilted mast.  Where does the fix put base_link?
  const Eigen::Isometry3d now = pose(3, -4, 0.2, 0.1, 0.12, 1.0);
  const Eigen::Vector3d antenna_world = now * Eigen::Vector3d(0.24, 0.0, 2.46);
  const Eigen::Vector3d enu = nav.worldFromEnu().inverse() * antenna_world;
  GeographicLib::LocalCartesian lc(kLat, kLon, kAlt);
  double lat, lon, alt;
  lc.Reverse(enu.x(), enu.y(), enu.z(), lat, lon, alt);
  const Eigen::Vector3d base = nav.fixToWorld(fixAt(lat, lon, alt), now.linear());
  EXPECT_NEAR((base - now.translation()).norm(), 0.0, 1e-3);
  // Ignoring the tilt would be wrong by ~0.38 m: the correction matters.
  const Eigen::Vector3d naive =
      nav.fixToWorld(fixAt(lat, lon, alt), rotationFromRpy(0, 0, 1.0));
  EXPECT_GT((naive - now.translation()).norm(), 0.3);
  // At the first fix itself base_link is where the filter said it was.
  const Eigen::Vector3d first = nav.fixToWorld(fixAt(kLat, kLon, kAlt), start.linear());
  EXPECT_NEAR(first.norm(), 0.0, 1e-6);
}

TEST(LocalizationNavSat, DatumAndUtmZoneBoundary) {
  // A field straddling the UTM zone 16/17 boundary at 84 W: the tangent plane does not care.
  NavSatParams p;
  p.use_datum = true;
  p.datum = {31.5, -84.0005, 100.0, 0.0};
  p.lever_arm = {0.0, 0.0, 0.0};
  NavSatTransform nav(p);
  ASSERT_TRUE(nav.initializeFromDatum());
  const double lon_w = -84.0003, lon_e = -83.9997;  // ~19 m and ~76 m east of the datum
  EXPECT_NE(GeographicLib::UTMUPS::StandardZone(31.5, lon_w),
            GeographicLib::UTMUPS::StandardZone(31.5, lon_e));
  const Eigen::Vector3d a = nav.fixToWorld(fixAt(31.5, lon_w, 100.0), Eigen::Matrix3d::Identity());
  const Eigen::Vector3d b = nav.fixToWorld(fixAt(31.5, lon_e, 100.0), Eigen::Matrix3d::Identity());
  double s12 = 0;
  GeographicLib::Geodesic::WGS84().Inverse(31.5, lon_w, 31.5, lon_e, s12);
  EXPECT_NEAR((b - a).head<2>().norm(), s12, 0.01);
  EXPECT_NEAR(b.y() - a.y(), 0.0, 0.01);  // due east: same world y with datum heading 0
  EXPECT_GT(a.x(), 0.0);
}

TEST(LocalizationNavSat, BadFixesDoNotInitialise) {
  NavSatTransform nav;
  FixSample f = fixAt(kLat, kLon, kAlt);
  f.status = -1;
  EXPECT_FALSE(nav.initialize(f, pose(0, 0, 0, 0, 0, 0), 0.0));
  f = fixAt(std::nan(""), kLon, kAlt);
  EXPECT_FALSE(nav.initialize(f, pose(0, 0, 0, 0, 0, 0), 0.0));
  EXPECT_FALSE(nav.initialized());
}
