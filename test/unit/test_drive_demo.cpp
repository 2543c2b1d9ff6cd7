// The foundation demo's state machine driving the simulated rover (no ROS, sim time).
#include <gtest/gtest.h>

#include <cmath>

#include "cotton_rover/control/field_path.h"
#include "cotton_rover/demo/drive_demo.h"
#include "cotton_rover/demo/navigation_demo.h"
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

// The navigation demo's table: a rover 5 cm beside a straight row, then on it.
TEST(NavigationDemo, TableAndTargetsFromTruePoses) {
  cotton_rover::control::FieldDescription f;
  f.row_count = 1;
  f.row_length = 10.0;
  auto path = std::make_shared<cotton_rover::control::Path>(cotton_rover::control::generateFieldPath(
      f, cotton_rover::common::ArticulatedGeometry(), 1.0));
  cd::NavigationDemoParams p;
  cd::NavigationDemo demo(path, p);
  for (int i = 0; i <= 100; ++i) {
    cotton_rover::common::Pose2D pose;
    pose.x = 0.1 * i - 0.5;  // starts before the path: not counted
    pose.y = i < 50 ? 0.05 : 0.0;
    demo.addPose(0.1 * i, pose);
  }
  const auto table = demo.table();
  ASSERT_FALSE(table.empty());
  EXPECT_EQ(table.front().label, "overall");
  EXPECT_NEAR(table.front().stats.max, 0.05, 1e-6);
  EXPECT_LT(demo.samples(), 101u);  // the 5 poses before the path start are left out
  EXPECT_GT(demo.rowMean(), 0.01);
  EXPECT_TRUE(demo.targetsMet());  // 0.05 m max <= 0.25, row mean < 0.05
  p.max_target = 0.04;
  cd::NavigationDemo strict(path, p);
  for (int i = 0; i <= 100; ++i) {
    cotton_rover::common::Pose2D pose;
    pose.x = 0.1 * i;
    pose.y = 0.05;
    strict.addPose(0.1 * i, pose);
  }
  EXPECT_FALSE(strict.targetsMet());
  EXPECT_NE(strict.summary("FINISHED").find("NOT met"), std::string::npos);
}
