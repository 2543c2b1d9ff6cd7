// Fields that push back (issue 16): side slope and its downhill drift, ruts and clods, per-row
// slip, multipath under canopy, GPS outages, the IMUs' heading bias; and the hydraulics' delays
// (relay transport delay, pot lag, minimum relay off time, the paper's queueing firmware).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "cotton_rover/sim/drive.h"
#include "cotton_rover/sim/world.h"

using namespace cotton_rover;
using namespace cotton_rover::sim;

namespace {
constexpr double kDeg = M_PI / 180.0;

// Flat rows heading east from the origin, no undulation, no slip.
FieldParams flatRows() {
  FieldParams fp;
  fp.terrain.amplitude = 0.0;
  fp.ground.slip_longitudinal = 0.0;
  fp.row_count = 4;
  fp.row_length = 100.0;
  fp.leaves_per_plant = 0;
  fp.bolls_per_plant = 0.0;
  return fp;
}

DriveActuatorInputs ahead(double swash = 1.0) {
  DriveActuatorInputs in;
  in.throttle = 1.0;
  in.swashplate = swash;
  return in;
}

WorldParams quiet() {
  WorldParams wp;
  wp.noise = false;
  wp.camera.enabled = false;
  wp.field = flatRows();
  wp.start_pose = {1.0, 0.0, 0.0};
  return wp;
}

DriveCommandInput cmd(double swash, double art) {
  DriveCommandInput c;
  c.enable = true;
  c.throttle = 1.0;
  c.swashplate = swash;
  c.articulation = art;
  return c;
}
}  // namespace

TEST(SideSlope, RollsTheRoverAndTheImusSeeIt) {
  FieldParams fp = flatRows();
  fp.slope.cross_slope = 3.0 * kDeg;  // ground rises to the rows' left (north)
  const Field f(fp, {}, {}, 1);
  double roll = 0.0, pitch = 0.0;
  f.attitude(10.0, -1.0, 0.0, roll, pitch);
  EXPECT_NEAR(roll, 3.0 * kDeg, 1e-9) << "heading east, higher on the left: positive roll";
  EXPECT_NEAR(pitch, 0.0, 1e-12);
  EXPECT_NEAR(f.height(10.0, 1.0) - f.height(10.0, 0.0), std::tan(3.0 * kDeg), 1e-9);

  WorldParams wp = quiet();
  wp.field = fp;
  World w(wp);
  w.advance(0.5);
  const auto imu = w.drainImu();
  ASSERT_FALSE(imu.empty());
  // Gravity's share along the IMU's y axis: g sin(roll), towards the uphill side (left).
  EXPECT_NEAR(imu.back().linear_acceleration.y(), 9.80665 * std::sin(3.0 * kDeg), 1e-6);
}

TEST(SideSlope, StandingStillDoesNotDriftDrivingDriftsDownhillInProportion) {
  FieldParams fp = flatRows();
  fp.slope.cross_slope = 3.0 * kDeg;
  fp.slope.drift_gain = 0.15;
  const Field f(fp, {}, {}, 1);
  DriveParams p;
  DrivePhysics standing(p, common::Pose2D{1.0, 0.0, 0.0}, 0.0);
  standing.settle(f);
  for (int i = 0; i < 2000; ++i) standing.step(DriveActuatorInputs{}, f, 0.005);  // 10 s, idle
  EXPECT_NEAR(standing.state().front.y, 0.0, 1e-12) << "tyres hold the rover when it stands";

  DrivePhysics d(p, common::Pose2D{1.0, 0.0, 0.0}, 0.0);
  d.settle(f);
  for (int i = 0; i < 6000; ++i) d.step(ahead(), f, 0.005);  // 30 s flat out
  const double expected_rate = -0.15 * std::sin(3.0 * kDeg);  // m of drift per m driven, + = left
  EXPECT_NEAR(d.state().drift_speed / d.state().ground_speed, expected_rate, 1e-6);
  EXPECT_LT(d.state().front.y, 0.0) << "downhill is to the right (south)";
  EXPECT_NEAR(d.state().front.y / (d.state().front.x - 1.0), expected_rate, 0.1 * std::fabs(expected_rate));
  EXPECT_NEAR(d.state().front.yaw, 0.0, 1e-9) << "the drift is sideways, not a turn";

  // Opposite slope, opposite drift; no gain, no drift.
  fp.slope.cross_slope = -3.0 * kDeg;
  const Field g(fp, {}, {}, 1);
  DrivePhysics e(p, common::Pose2D{1.0, 0.0, 0.0}, 0.0);
  e.settle(g);
  for (int i = 0; i < 6000; ++i) e.step(ahead(), g, 0.005);
  EXPECT_GT(e.state().front.y, 0.0);
  fp.slope.drift_gain = 0.0;
  const Field h(fp, {}, {}, 1);
  DrivePhysics n(p, common::Pose2D{1.0, 0.0, 0.0}, 0.0);
  n.settle(h);
  for (int i = 0; i < 6000; ++i) n.step(ahead(), h, 0.005);
  EXPECT_NEAR(n.state().front.y, 0.0, 1e-9);
}

TEST(Ruts, KickHeadingAndLateralAtTheRatePerMetreAndReplayWithTheSeed) {
  FieldParams fp = flatRows();
  fp.ruts.rate = 0.5;
  fp.ruts.heading_std = 0.02;
  fp.ruts.lateral_std = 0.02;
  const Field f(fp, {}, {}, 1);
  DriveParams p;
  auto drive = [&](uint64_t seed) {
    DrivePhysics d(p, common::Pose2D{1.0, 0.0, 0.0}, 0.0, seed);
    double max_rate = 0.0;
    while (d.state().distance < 60.0) {
      d.step(ahead(), f, 0.005);
      max_rate = std::max(max_rate, std::fabs(d.state().yaw_rate));
    }
    EXPECT_GT(max_rate, 0.0) << "the gyros see the kicks";
    return d.state();
  };
  const DriveState a = drive(7), b = drive(7), c = drive(8);
  // 60 m at 0.5 per m (each kick spread over 0.3 m): about 26 events; Poisson bounds.
  EXPECT_GE(a.ruts, 12);
  EXPECT_LE(a.ruts, 45);
  EXPECT_NE(a.front.yaw, 0.0);
  EXPECT_NE(a.front.y, 0.0);
  EXPECT_EQ(a.front.x, b.front.x);
  EXPECT_EQ(a.front.y, b.front.y);
  EXPECT_EQ(a.ruts, b.ruts);
  EXPECT_NE(a.front.y, c.front.y);

  fp.ruts.rate = 0.0;
  const Field smooth(fp, {}, {}, 1);
  DrivePhysics d(p, common::Pose2D{1.0, 0.0, 0.0}, 0.0, 7);
  for (int i = 0; i < 4000; ++i) d.step(ahead(), smooth, 0.005);
  EXPECT_EQ(d.state().ruts, 0);
  EXPECT_NEAR(d.state().front.y, 0.0, 1e-12);
}

TEST(RowSlip, EachRowDrawsItsOwnSlipAroundTheZones) {
  FieldParams fp = flatRows();
  fp.ground.slip_longitudinal = 0.05;
  fp.row_slip_std = 0.02;
  const Field f(fp, {}, {}, 3);
  ASSERT_EQ(f.rowSlipOffsets().size(), 4u);
  EXPECT_NE(f.rowSlipOffsets()[0], f.rowSlipOffsets()[1]);
  for (int r = 0; r < 4; ++r) {
    const Eigen::Vector2d p = f.rowStart(r) + f.rowDirection() * 50.0;
    EXPECT_EQ(f.rowAt(p.x(), p.y()), r);
    EXPECT_NEAR(f.tractionAt(p.x(), p.y()).slip_longitudinal,
                std::max(0.0, 0.05 + f.rowSlipOffsets()[r]), 1e-12);
  }
  EXPECT_EQ(f.rowAt(-2.0, 0.0), -1) << "the headland is no row";
  EXPECT_DOUBLE_EQ(f.tractionAt(-2.0, 0.0).slip_longitudinal, 0.05);
  // The crop does not change with the std (its own random stream).
  fp.row_slip_std = 0.0;
  fp.leaves_per_plant = 2;
  fp.bolls_per_plant = 2.0;
  const Field g(fp, {}, {}, 3);
  fp.row_slip_std = 0.05;
  const Field h(fp, {}, {}, 3);
  ASSERT_EQ(g.bolls().size(), h.bolls().size());
  EXPECT_EQ(g.bolls().back().position, h.bolls().back().position);
  EXPECT_EQ(g.rowSlipOffsets()[2], 0.0);
  // Slower on a slippier row: the ground distance per wheel distance is 1 - s.
  DriveParams p;
  DrivePhysics d(p, common::Pose2D{f.rowStart(1).x() + 1.0, f.rowStart(1).y(), 0.0}, 0.0);
  for (int i = 0; i < 2000; ++i) d.step(ahead(), f, 0.005);
  EXPECT_NEAR(d.state().slip_longitudinal, std::max(0.0, 0.05 + f.rowSlipOffsets()[1]), 1e-12);
}

TEST(GpsUnderCanopy, MultipathAddsACorrelatedErrorOnlyInsideItsZone) {
  WorldParams wp = quiet();
  wp.noise = true;
  wp.gps.rtk_fixed_std = 0.01;
  GpsZone canopy;
  canopy.name = "canopy";
  canopy.polygon = {0.0, -5.0, 50.0, 5.0};
  canopy.fix = "rtk_fixed";
  canopy.multipath_std = 0.2;
  canopy.multipath_time_constant = 5.0;
  auto errors = [&](const std::vector<GpsZone>& zones, double& rms, double& step_rms) {
    WorldParams w = wp;
    w.gps_zones = zones;
    World world(w);
    world.advance(600.0);  // standing, 3000 fixes
    const auto fixes = world.drainGps();
    double sum = 0.0, sum_step = 0.0;
    for (size_t i = 0; i < fixes.size(); ++i) {
      const Eigen::Vector2d e = (fixes[i].enu - fixes[i].truth_enu).head<2>();
      sum += e.squaredNorm();
      if (i > 0) sum_step += (e - (fixes[i - 1].enu - fixes[i - 1].truth_enu).head<2>()).squaredNorm();
    }
    rms = std::sqrt(sum / fixes.size());
    step_rms = std::sqrt(sum_step / (fixes.size() - 1));
  };
  double clear = 0.0, clear_step = 0.0, under = 0.0, under_step = 0.0;
  errors({}, clear, clear_step);
  errors({canopy}, under, under_step);
  EXPECT_LT(clear, 0.03);
  EXPECT_GT(under, 0.1) << "2-D rms of a 0.2 m per-axis process";
  EXPECT_LT(under, 0.45);
  // Gauss-Markov over 0.2 s with tau 5 s: step std = sqrt(2 (1 - exp(-0.04))) = 0.28 of the
  // error (white noise: 1.41).
  EXPECT_LT(under_step, 0.4 * under) << "correlated: fix-to-fix steps are small";
}

TEST(GpsOutage, NoFixesInsideANoneZoneAndTheTruthSaysSo) {
  WorldParams wp = quiet();
  GpsZone none;
  none.name = "outage";
  none.polygon = {0.0, -5.0, 3.0, 5.0};
  none.fix = "none";
  none.dropout_probability = 1.0;
  wp.gps_zones = {none};
  World w(wp);
  EXPECT_TRUE(w.truth().gps_outage);
  w.advance(2.0);
  EXPECT_TRUE(w.drainGps().empty());
  w.setPose(common::Pose2D{5.0, 0.0, 0.0}, 0.0);
  EXPECT_FALSE(w.truth().gps_outage);
  w.advance(2.0);
  EXPECT_GE(w.drainGps().size(), 9u);
}

TEST(ImuHeadingBias, TheOrientationCarriesTheCompassBias) {
  WorldParams wp = quiet();
  wp.noise = true;
  wp.imu1.heading_noise = 0.0;
  wp.imu1.heading_bias = 0.03;
  wp.imu2.enabled = false;
  wp.start_pose = {1.0, 0.0, 0.4};
  World w(wp);
  w.advance(1.0);
  const auto s = w.drainImu();
  ASSERT_FALSE(s.empty());
  const Eigen::Matrix3d r = s.back().orientation.toRotationMatrix();
  EXPECT_NEAR(std::atan2(r(1, 0), r(0, 0)), 0.4 + 0.03, 1e-9);
}

TEST(Hydraulics, RelayDelayHoldsTheCylinderThenKeepsItMovingAfterRelease) {
  const Field f(flatRows(), {}, {}, 1);
  DriveParams p;
  p.relay_delay = 0.2;
  DrivePhysics d(p, common::Pose2D{}, 0.0);
  DriveActuatorInputs left = ahead(0.0);
  left.relay_left = true;
  for (int i = 0; i < 39; ++i) d.step(left, f, 0.005);  // 0.195 s
  EXPECT_EQ(d.state().articulation, 0.0) << "nothing moves before the delay";
  for (int i = 0; i < 61; ++i) d.step(left, f, 0.005);  // to 0.5 s
  const double on = d.state().articulation;
  EXPECT_GT(on, 0.0);
  for (int i = 0; i < 30; ++i) d.step(ahead(0.0), f, 0.005);  // released 0.15 s ago
  EXPECT_GT(d.state().articulation, on) << "the valve is still open";
  for (int i = 0; i < 40; ++i) d.step(ahead(0.0), f, 0.005);
  const double held = d.state().articulation;
  for (int i = 0; i < 40; ++i) d.step(ahead(0.0), f, 0.005);
  EXPECT_EQ(d.state().articulation, held);
}

TEST(Hydraulics, PotLagsTheArticulation) {
  const Field f(flatRows(), {}, {}, 1);
  DriveParams p;
  p.pot_time_constant = 0.2;
  p.pot.noise_counts = 0.0;
  DrivePhysics d(p, common::Pose2D{}, 0.0);
  DriveActuatorInputs left = ahead(0.0);
  left.relay_left = true;
  for (int i = 0; i < 200; ++i) d.step(left, f, 0.005);  // 1 s at ramp rate r: lag ~ r * tau
  const DriveState& s = d.state();
  EXPECT_NEAR(s.articulation - s.pot_angle, s.articulation_rate * 0.2, 0.2 * s.articulation_rate * 0.2);
  Rng rng(1);
  EXPECT_EQ(d.potCounts(rng), static_cast<int>(std::round(512.0 + s.pot_angle * 300.0)));
}

TEST(DriveFirmware, MinimumOffTimeDelaysTheNextSwitchOn) {
  WorldParams wp = quiet();
  wp.drive_controller.min_off_time = 0.5;
  wp.drive.pot.noise_counts = 0.0;
  World w(wp);
  auto step = [&](double art) {
    w.setDriveCommand(cmd(0.0, art));
    w.advance(0.05);
  };
  for (int i = 0; i < 20; ++i) step(0.1);  // reach 0.1 rad, relays off
  ASSERT_EQ(w.drainDriveStatus().back().articulation_relay, 0);
  step(-0.1);  // a new target right after the switch-off
  for (int i = 0; i < 4; ++i) step(-0.1);
  auto st = w.drainDriveStatus();
  bool switched = false;
  for (const auto& s : st) switched = switched || s.articulation_relay != 0;
  EXPECT_FALSE(switched) << "within 0.5 s of switching off";
  for (int i = 0; i < 10; ++i) step(-0.1);
  st = w.drainDriveStatus();
  switched = false;
  for (const auto& s : st) switched = switched || s.articulation_relay < 0;
  EXPECT_TRUE(switched);
}

TEST(DriveFirmware, QueuedTargetsFallBehindWhenTheyArriveFasterThanTheMachineReacts) {
  auto run = [](int queue, double rate) {
    WorldParams wp = quiet();
    wp.drive_controller.articulation_queue = queue;
    wp.drive_controller.articulation_move_time = 0.25;
    World w(wp);
    double target = 0.0;
    double t_next = 0.0;
    for (int i = 0; i < 200; ++i) {  // 10 s at 20 Hz, a new target every 1/rate s
      if (w.time() >= t_next - 1e-9) {
        target += 0.001;
        t_next += 1.0 / rate;
      }
      w.setDriveCommand(cmd(0.0, target));
      w.advance(0.05);
    }
    return target - w.drainDriveStatus().back().articulation_target;
  };
  EXPECT_NEAR(run(0, 10.0), 0.0, 1e-12) << "the newest target wins";
  EXPECT_LE(run(8, 3.0), 0.001 + 1e-12) << "3 Hz: slower than the 0.25 s move time, no backlog";
  EXPECT_GE(run(8, 10.0), 0.0079) << "10 Hz: 8 targets behind (the queue is full)";
}
