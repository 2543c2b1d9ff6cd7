// Front-wheel quadrature encoders: counts against distance, with and without slip.
#include <gtest/gtest.h>

#include <cmath>

#include "cotton_rover/sim/drive.h"
#include "cotton_rover/sim/world.h"

using namespace cotton_rover;
using namespace cotton_rover::sim;

namespace {
Field field(double slip) {
  FieldParams fp;
  fp.terrain.amplitude = 0.0;
  fp.row_count = 0;
  fp.ground.slip_longitudinal = slip;
  return Field(fp, {}, {}, 1);
}
DriveActuatorInputs drive(double swash) {
  DriveActuatorInputs in;
  in.throttle = 1.0;
  in.swashplate = swash;
  return in;
}
constexpr double kTicksPerMetre = 4.0 * 1024 / 1.9151;
}  // namespace

TEST(Encoders, CountsMatchDistanceWithoutSlip) {
  Field f = field(0.0);
  DrivePhysics d(DriveParams{}, common::Pose2D{}, 0.0);
  for (int i = 0; i < 6000; ++i) d.step(drive(0.8), f, 0.005);  // 30 s
  const double dist = d.state().distance;
  ASSERT_GT(dist, 10.0);
  EXPECT_NEAR(d.encoderTicksLeft() / kTicksPerMetre, dist, 1.0 / kTicksPerMetre);
  EXPECT_NEAR(d.encoderTicksRight() / kTicksPerMetre, dist, 1.0 / kTicksPerMetre);
  // Reverse: counts go down by the distance driven back.
  const int32_t before = d.encoderTicksLeft();
  const double x0 = d.state().front.x;
  for (int i = 0; i < 6000; ++i) d.step(drive(-0.8), f, 0.005);
  EXPECT_LT(d.encoderTicksLeft(), before);
  EXPECT_NEAR((before - d.encoderTicksLeft()) / kTicksPerMetre, x0 - d.state().front.x, 2.0 / kTicksPerMetre);
}

TEST(Encoders, CountsExceedDistanceWithSlip) {
  const double s = 0.2;
  Field f = field(s);
  DrivePhysics d(DriveParams{}, common::Pose2D{}, 0.0);
  for (int i = 0; i < 6000; ++i) d.step(drive(0.8), f, 0.005);
  const double dist = d.state().distance;
  const double enc = 0.5 * (d.encoderTicksLeft() + d.encoderTicksRight()) / kTicksPerMetre;
  EXPECT_GT(enc, dist * 1.2);
  EXPECT_NEAR(enc, dist / (1.0 - s), 2.0 / kTicksPerMetre);
}

TEST(Encoders, TurnDifferenceIsTrackTimesHeadingChange) {
  Field f = field(0.0);
  DriveParams p;
  DrivePhysics d(p, common::Pose2D{}, 0.4);
  double yaw_total = 0.0, prev = 0.0;
  for (int i = 0; i < 2000; ++i) {
    d.step(drive(0.8), f, 0.005);
    yaw_total += common::wrapAngle(d.state().front.yaw - prev);
    prev = d.state().front.yaw;
  }
  const double diff = (d.encoderTicksRight() - d.encoderTicksLeft()) / kTicksPerMetre;
  EXPECT_NEAR(diff, p.track_width * yaw_total, 3.0 / kTicksPerMetre);
}

TEST(Encoders, WorldDriveStatusCarriesTheTicks) {
  WorldParams wp;
  wp.noise = false;
  wp.camera.enabled = false;
  wp.field.terrain.amplitude = 0.0;
  wp.field.ground.slip_longitudinal = 0.0;
  World w(wp);
  DriveCommandInput c;
  c.enable = true;
  c.throttle = 1.0;
  c.swashplate = 0.7;
  for (int i = 0; i < 200; ++i) {  // 10 s, commands at 20 Hz
    w.setDriveCommand(c);
    w.advance(0.05);
  }
  const auto st = w.drainDriveStatus();
  ASSERT_NEAR(static_cast<double>(st.size()), 200.0, 1.0);
  const auto t = w.truth();
  EXPECT_NEAR(st.back().encoder_left_ticks, t.encoder_left_ticks, 60);  // status lags <= one loop
  EXPECT_NEAR(t.encoder_left_ticks / kTicksPerMetre, t.drive.distance, 1.0 / kTicksPerMetre);
  EXPECT_GT(st.back().speed, 0.3);
  EXPECT_NEAR(st.back().speed, t.drive.ground_speed, 0.03);
}
