// Drive physics: articulated turning radius, swashplate dead band, hydraulics, bad inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "cotton_rover/sim/drive.h"
#include "cotton_rover/sim/world.h"

using namespace cotton_rover;
using namespace cotton_rover::sim;

namespace {
// Flat field without slip or zones.
Field flatField(double slip = 0.0) {
  FieldParams fp;
  fp.terrain.amplitude = 0.0;
  fp.ground.slip_longitudinal = slip;
  fp.row_count = 0;
  return Field(fp, {}, {}, 1);
}

// Algebraic (Kasa) circle fit; returns the radius.
double fitRadius(const std::vector<Eigen::Vector2d>& pts) {
  Eigen::MatrixXd A(pts.size(), 3);
  Eigen::VectorXd b(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) {
    A(i, 0) = 2 * pts[i].x();
    A(i, 1) = 2 * pts[i].y();
    A(i, 2) = 1.0;
    b(i) = pts[i].squaredNorm();
  }
  const Eigen::Vector3d s = A.colPivHouseholderQr().solve(b);
  return std::sqrt(s(2) + s(0) * s(0) + s(1) * s(1));
}

DriveActuatorInputs full(double swash = 1.0) {
  DriveActuatorInputs in;
  in.throttle = 1.0;
  in.swashplate = swash;
  return in;
}
}  // namespace

class HeldArticulation : public ::testing::TestWithParam<double> {};

TEST_P(HeldArticulation, BothHalvesFollowArcOfRadiusLfCotHalfGamma) {
  const double gamma = GetParam();
  Field field = flatField();
  DriveParams p;
  DrivePhysics d(p, common::Pose2D{}, gamma);
  std::vector<Eigen::Vector2d> front, rear;
  for (int i = 0; i < 40000; ++i) {  // 200 s at 5 ms
    d.step(full(), field, 0.005);
    if (i > 2000 && i % 50 == 0) {
      front.emplace_back(d.state().front.x, d.state().front.y);
      rear.emplace_back(d.state().rear.x, d.state().rear.y);
    }
  }
  EXPECT_DOUBLE_EQ(d.state().articulation, gamma) << "relays off: the articulation must hold";
  const double expected = p.geometry.front_length / std::tan(std::fabs(gamma) / 2.0);
  EXPECT_NEAR(fitRadius(front), expected, 1e-3);
  EXPECT_NEAR(fitRadius(rear), expected, 1e-3);
  // Turning direction: positive gamma turns left (yaw increases).
  EXPECT_GT(d.state().yaw_rate * gamma, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Angles, HeldArticulation, ::testing::Values(0.2, 0.45, -0.6, 0.785));

TEST(DriveDeadBand, InsideDeadBandTheRoverDoesNotMove) {
  Field field = flatField();
  DriveParams p;
  const double edge = 0.5 * p.swashplate_dead_band / (0.5 * p.swashplate_travel);  // command at the edge
  for (double cmd : {0.0, 0.5 * edge, 0.99 * edge, -0.99 * edge}) {
    DrivePhysics d(p, common::Pose2D{}, 0.0);
    for (int i = 0; i < 4000; ++i) d.step(full(cmd), field, 0.005);
    EXPECT_EQ(d.state().distance, 0.0) << "cmd " << cmd;
    EXPECT_EQ(d.state().front.x, 0.0);
    EXPECT_EQ(d.encoderTicksLeft(), 0);
    EXPECT_NEAR(std::fabs(d.state().swashplate_position), std::fabs(cmd) * 0.5 * p.swashplate_travel, 1e-12);
  }
  // Just outside the dead band it moves.
  DrivePhysics d(p, common::Pose2D{}, 0.0);
  for (int i = 0; i < 4000; ++i) d.step(full(1.2 * edge), field, 0.005);
  EXPECT_GT(d.state().distance, 0.01);
}

TEST(DriveHydraulics, ServoSlewSpeedLagAndEngine) {
  Field field = flatField();
  DriveParams p;
  DrivePhysics d(p, common::Pose2D{}, 0.0);
  for (int i = 0; i < 200; ++i) d.step(full(), field, 0.005);  // 1 s
  EXPECT_NEAR(d.state().swashplate_position, p.swashplate_slew_rate * 1.0, 1e-9);
  for (int i = 0; i < 4000; ++i) d.step(full(), field, 0.005);  // 20 s more
  EXPECT_NEAR(d.state().swashplate_position, 0.5 * p.swashplate_travel, 1e-12);
  EXPECT_NEAR(d.state().engine_rpm, p.engine_max_rpm, 1.0);
  EXPECT_NEAR(d.state().wheel_speed, p.max_speed, 1e-3 * p.max_speed);
  // At idle the pump gives proportionally less flow.
  DriveActuatorInputs idle = full();
  idle.throttle = 0.0;
  for (int i = 0; i < 4000; ++i) d.step(idle, field, 0.005);
  EXPECT_NEAR(d.state().wheel_speed, p.max_speed * p.engine_idle_rpm / p.engine_max_rpm, 1e-3);
}

TEST(DriveArticulation, SwingsAtFiniteRateHoldsAndStopsAtLimit) {
  Field field = flatField();
  DriveParams p;
  DrivePhysics d(p, common::Pose2D{}, 0.0);
  for (int i = 0; i < 2000; ++i) d.step(full(0.0), field, 0.005);  // engine to max rpm
  DriveActuatorInputs left = full(0.0);
  left.relay_left = true;
  const double g0 = d.state().articulation;
  for (int i = 0; i < 200; ++i) d.step(left, field, 0.005);  // 1 s
  EXPECT_NEAR(d.state().articulation - g0, p.articulation_rate, 0.002);
  const double held = d.state().articulation;
  for (int i = 0; i < 2000; ++i) d.step(full(0.0), field, 0.005);
  EXPECT_EQ(d.state().articulation, held);
  DriveActuatorInputs both = left;
  both.relay_right = true;  // both relays: spool centred, holds
  for (int i = 0; i < 200; ++i) d.step(both, field, 0.005);
  EXPECT_EQ(d.state().articulation, held);
  for (int i = 0; i < 4000; ++i) d.step(left, field, 0.005);
  EXPECT_DOUBLE_EQ(d.state().articulation, p.geometry.max_articulation);
}

TEST(DriveBadInput, NaNInputsNeverMoveTheRover) {
  Field field = flatField();
  DriveParams p;
  DrivePhysics d(p, common::Pose2D{}, 0.0);
  DriveActuatorInputs bad;
  bad.throttle = std::nan("");
  bad.swashplate = std::nan("");
  for (int i = 0; i < 2000; ++i) d.step(bad, field, 0.005);
  EXPECT_EQ(d.state().distance, 0.0);
  EXPECT_TRUE(std::isfinite(d.state().engine_rpm));
  d.step(full(), field, std::nan(""));  // a NaN step does nothing
  EXPECT_EQ(d.state().distance, 0.0);
  bad.swashplate = std::numeric_limits<double>::infinity();  // infinite: clamps? no: not finite -> centre
  for (int i = 0; i < 2000; ++i) d.step(bad, field, 0.005);
  EXPECT_EQ(d.state().distance, 0.0);
}

TEST(DriveSlip, WetZoneWidensTheTurnAndSkidsOutward) {
  DriveParams p;
  auto run = [&](const GroundParams& g) {
    FieldParams fp;
    fp.terrain.amplitude = 0.0;
    fp.row_count = 0;
    fp.ground = g;
    Field field(fp, {}, {}, 1);
    DrivePhysics d(p, common::Pose2D{}, 0.5);
    std::vector<Eigen::Vector2d> pts;
    for (int i = 0; i < 30000; ++i) {
      d.step(full(), field, 0.005);
      if (i > 3000 && i % 50 == 0) pts.emplace_back(d.state().front.x, d.state().front.y);
    }
    return fitRadius(pts);
  };
  GroundParams dry;
  dry.slip_longitudinal = 0.0;
  GroundParams wet;
  wet.slip_longitudinal = 0.15;
  wet.slip_lateral = 0.3;
  wet.slip_yaw = 0.2;
  const double r_dry = run(dry), r_wet = run(wet);
  EXPECT_NEAR(r_dry, 0.91 / std::tan(0.25), 1e-3);
  EXPECT_GT(r_wet, r_dry * 1.2);
}
