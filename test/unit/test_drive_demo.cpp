// The foundation demo's state machine driving the simulated rover (no ROS, sim time).
#include <gtest/gtest.h>

#include <cmath>

#include "cotton_rover/demo/drive_demo.h"
#include "cotton_rover/sim/scenario_file.h"
#include "cotton_rover/sim/world.h"

namespace cd = cotton_rover::demo;
namespace cs = cotton_rover::sim;

namespace {

cd::DemoSummary runDemo(const std::string& scenario, const cd::DriveDemoParams& dp) {
  cs::WorldParams wp;
  const auto errors = cs::loadScenarioFile(
      std::string(COTTON_ROVER_SOURCE_DIR) + "/config/scenarios/" + scenario, wp);
  EXPECT_TRUE(errors.empty());
  cs::World world(wp);
  cd::DriveDemo demo(dp);
  cs::DriveControllerStatus status;
  bool have_status = false;
  while (demo.phase() != cd::DriveDemo::Phase::Done && world.time() < 120.0) {
    world.advance(0.02);
    for (const auto& s : world.drainDriveStatus()) {
      status = s;
      have_status = true;
    }
    if (!have_status) continue;
    const cs::RoverTruth truth = world.truth();
    cd::DemoObservation obs;
    obs.time = world.time();
    obs.status_time = status.stamp_ns * 1e-9;
    obs.truth = truth.drive.front;
    obs.articulation = status.articulation;
    obs.speed = status.speed;
    obs.encoder_left_ticks = status.encoder_left_ticks;
    obs.encoder_right_ticks = status.encoder_right_ticks;
    obs.motion_allowed = status.motion_allowed;
    obs.throttle = status.throttle;
    obs.swashplate = status.swashplate;
    bool send = false;
    const cd::DriveInput cmd = demo.step(obs, send);
    if (send) {
      cs::DriveCommandInput in;
      in.enable = cmd.enable;
      in.throttle = cmd.throttle;
      in.swashplate = cmd.swashplate;
      in.articulation = cmd.articulation;
      world.setDriveCommand(in);
    }
  }
  return demo.summary();
}

}  // namespace

TEST(DriveDemo, DefaultParamsValid) { EXPECT_TRUE(cd::DriveDemoParams().validate().empty()); }

TEST(DriveDemo, MeasuresThePaperGeometryOnTheSimulatedRover) {
  cd::DriveDemoParams dp;
  const cd::DemoSummary sum = runDemo("paper_field.yaml", dp);
  ASSERT_TRUE(sum.finished) << sum.text();
  EXPECT_TRUE(sum.passed) << sum.text();
  EXPECT_NEAR(sum.radius_expected, 0.91 / std::tan(sum.articulation_held / 2.0), 1e-9);
  EXPECT_NEAR(sum.articulation_held, dp.articulation, 0.03);
  EXPECT_NEAR(sum.radius_measured, sum.radius_expected, 0.02 * sum.radius_expected) << sum.text();
  EXPECT_GT(sum.encoder_distance, dp.straight_distance);
  EXPECT_LE(sum.safe_time, dp.watchdog_limit + dp.status_period + 1e-6);
  EXPECT_GE(sum.safe_time, 0.25 - 1e-6);  // the simulated controller's 250 ms watchdog
  // Encoders over-read the true distance by the ground's longitudinal slip (a few %).
  EXPECT_GT(sum.encoder_distance, sum.true_distance);
  EXPECT_LT(sum.encoder_distance, 1.06 * sum.true_distance);
}

TEST(DriveDemo, CircleFit) {
  std::vector<cotton_rover::common::Pose2D> pts;
  for (int i = 0; i < 20; ++i) {
    cotton_rover::common::Pose2D p;
    p.x = 1.0 + 3.0 * std::cos(0.1 * i);
    p.y = -2.0 + 3.0 * std::sin(0.1 * i);
    pts.push_back(p);
  }
  EXPECT_NEAR(cd::fitCircleRadius(pts), 3.0, 1e-9);
  pts.resize(2);
  EXPECT_TRUE(std::isnan(cd::fitCircleRadius(pts)));
}
