// Navigator state machine: following the paper's field in closed loop on a simple plant,
// pause / resume / creep / stop, end of path, faults (stale or non-finite pose, drive fault)
// and refusing commands that make no sense.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <vector>

#include "cotton_rover/common/articulated_kinematics.h"
#include "cotton_rover/control/navigator.h"

namespace cc = cotton_rover::control;
namespace cm = cotton_rover::common;

namespace {

/// Rover plant: relay articulation with hysteresis at a fixed swing rate, slewing swashplate
/// with a dead band, first-order speed lag, articulated kinematics.
struct RoverPlant {
  cm::ArticulatedGeometry g;
  cm::Pose2D pose;
  double gamma = 0.0, speed = 0.0, odometer = 0.0, swash = 0.0;
  int relay = 0;
  void step(const cc::DriveCommandOut& c, double dt) {
    const double target = c.enable ? c.articulation : gamma;
    const double cmd = c.enable ? c.swashplate : 0.0;
    const double err = target - gamma;
    if (relay == 0 && std::fabs(err) > 0.035) relay = err > 0.0 ? 1 : -1;
    if (relay != 0 && (std::fabs(err) < 0.01 || err * relay < 0.0)) relay = 0;
    double g1 = gamma + relay * 0.15 * dt;
    if (relay != 0 && (target - g1) * relay < 0.0) g1 = target;
    g1 = std::clamp(g1, -g.max_articulation, g.max_articulation);
    swash += std::clamp(cmd - swash, -0.49 * dt, 0.49 * dt);
    const double a = std::fabs(swash);
    const double disp = a <= 0.246 ? 0.0 : std::copysign((a - 0.246) / (1.0 - 0.246), swash);
    speed += (disp * 1.2 - speed) * (1.0 - std::exp(-dt / 0.5));
    pose = cm::integrateFront(g, pose, speed, gamma, g1, dt);
    gamma = g1;
    odometer += speed * dt;
  }
};

struct Harness {
  cc::NavigatorParams params;
  std::unique_ptr<cc::Navigator> nav;
  RoverPlant plant;
  double t = 0.0;
  cc::NavigatorOutput out;

  explicit Harness(const cc::NavigatorParams& p = cc::NavigatorParams()) : params(p) {
    nav = std::make_unique<cc::Navigator>(params);
  }
  cc::NavigatorInput input() const {
    cc::NavigatorInput in;
    in.time = t;
    in.pose = plant.pose;
    in.pose_time = t;
    in.speed = plant.speed;
    in.odometer = plant.odometer;
    in.articulation = plant.gamma;
    return in;
  }
  /// One 20 Hz control step and the plant in 5 sub-steps.
  const cc::NavigatorOutput& step(const cc::NavigatorInput& in) {
    out = nav->update(in);
    for (int k = 0; k < 5; ++k) plant.step(out.command, 0.01);
    t += 0.05;
    return out;
  }
  const cc::NavigatorOutput& step() { return step(input()); }
};

std::shared_ptr<cc::Path> paperField(const cc::NavigatorParams& p) {
  return std::make_shared<cc::Path>(cc::generateFieldPath(cc::FieldDescription(), p.geometry));
}

bool safe(const cc::DriveCommandOut& c) { return !c.enable && c.swashplate == 0.0; }

}  // namespace

TEST(Navigator, FollowsThePaperFieldToTheEnd) {
  Harness h;
  ASSERT_TRUE(h.nav->setPath(paperField(h.params)).empty());
  ASSERT_TRUE(h.nav->follow());
  std::map<uint32_t, std::vector<double>> errors;
  double last_progress = 0.0;
  bool saw_headland = false;
  while (h.t < 400.0) {
    const auto& o = h.step();
    if (o.status.state != cc::NavState::kFollowing) break;
    EXPECT_GE(o.status.progress, last_progress - 0.05);  // never jumps back
    last_progress = o.status.progress;
    if (o.status.segment_type == cc::SegmentType::kHeadland) {
      saw_headland = true;
      EXPECT_EQ(o.status.segment_index, 1u);
    }
    EXPECT_TRUE(o.command.enable);
    EXPECT_GE(o.command.swashplate, 0.0);
    EXPECT_LE(std::fabs(o.command.articulation), h.params.geometry.max_articulation);
    errors[o.status.segment_index].push_back(std::fabs(o.status.cross_track_error));
  }
  EXPECT_EQ(h.nav->state(), cc::NavState::kFinished) << h.nav->message();
  EXPECT_TRUE(saw_headland);
  ASSERT_EQ(errors.size(), 3u);
  std::vector<double> all;
  for (const auto& [segment, e] : errors) {
    double mean = 0.0, mx = 0.0;
    for (double v : e) {
      mean += v;
      mx = std::max(mx, v);
    }
    mean /= e.size();
    std::printf("segment %u: mean %.3f m, max %.3f m\n", segment, mean, mx);
    if (segment != 1) {
      EXPECT_LT(mean, 0.05) << segment;
    }
    EXPECT_LT(mx, 0.30) << segment;
    all.insert(all.end(), e.begin(), e.end());
  }
  // After FINISHED the drive is disabled and the status says why.
  const auto& o = h.step();
  EXPECT_TRUE(safe(o.command));
  EXPECT_EQ(o.status.message, "end of path reached");
  EXPECT_NEAR(o.status.path_length, paperField(h.params)->length(), 1e-9);
}

TEST(Navigator, StalePoseFaultsAndStops) {
  Harness h;
  ASSERT_TRUE(h.nav->setPath(paperField(h.params)).empty());
  h.nav->follow();
  for (int i = 0; i < 100; ++i) h.step();
  EXPECT_EQ(h.nav->state(), cc::NavState::kFollowing);
  EXPECT_TRUE(h.out.command.enable);
  auto in = h.input();
  in.pose_time = h.t - 1.0;  // localisation stopped a second ago
  const auto& o = h.step(in);
  EXPECT_EQ(o.status.state, cc::NavState::kFault);
  EXPECT_TRUE(safe(o.command));
  EXPECT_NE(o.status.message.find("pose stale"), std::string::npos) << o.status.message;
  // Good poses alone do not restart it; resume does, from the kept progress.
  EXPECT_TRUE(safe(h.step().command));
  const double progress = h.out.status.progress;
  EXPECT_TRUE(h.nav->resume());
  const auto& r = h.step();
  EXPECT_EQ(r.status.state, cc::NavState::kFollowing);
  EXPECT_NEAR(r.status.progress, progress, 0.1);
}

TEST(Navigator, NonFiniteInputNeverMoves) {
  for (int which = 0; which < 4; ++which) {
    Harness h;
    ASSERT_TRUE(h.nav->setPath(paperField(h.params)).empty());
    h.nav->follow();
    for (int i = 0; i < 40; ++i) h.step();
    auto in = h.input();
    if (which == 0) in.pose.x = NAN;
    if (which == 1) in.pose.yaw = INFINITY;
    if (which == 2) in.speed = NAN;
    if (which == 3) in.time = NAN;
    const auto& o = h.step(in);
    EXPECT_EQ(o.status.state, cc::NavState::kFault) << which;
    EXPECT_TRUE(safe(o.command)) << which;
    EXPECT_TRUE(std::isfinite(o.command.articulation) && std::isfinite(o.command.throttle));
  }
}

TEST(Navigator, DriveFaultStops) {
  Harness h;
  ASSERT_TRUE(h.nav->setPath(paperField(h.params)).empty());
  h.nav->follow();
  h.step();
  auto in = h.input();
  in.drive_ok = false;
  EXPECT_TRUE(safe(h.step(in).command));
  EXPECT_EQ(h.nav->state(), cc::NavState::kFault);
}

TEST(Navigator, PauseHoldsResumeContinuesCreepAligns) {
  Harness h;
  ASSERT_TRUE(h.nav->setPath(paperField(h.params)).empty());
  h.nav->follow();
  for (int i = 0; i < 200; ++i) h.step();  // 10 s: cruising on row 0
  EXPECT_GT(h.plant.speed, 0.2);
  ASSERT_TRUE(h.nav->pause());
  for (int i = 0; i < 100; ++i) {
    const auto& o = h.step();
    EXPECT_EQ(o.status.state, cc::NavState::kPaused);
    EXPECT_EQ(o.command.swashplate, 0.0);
    EXPECT_TRUE(o.command.enable);
  }
  EXPECT_LT(std::fabs(h.plant.speed), 1e-3);
  const double paused_at = h.out.status.progress;

  // Creep 0.25 m forward (picking alignment), then 0.1 m back.
  for (double d : {0.25, -0.1}) {
    const double odo = h.plant.odometer;
    ASSERT_TRUE(h.nav->creep(d));
    int n = 0;
    while (h.nav->state() == cc::NavState::kCreeping && n++ < 1200) h.step();
    EXPECT_EQ(h.nav->state(), cc::NavState::kCreepDone) << h.nav->message();
    EXPECT_NEAR(h.plant.odometer - odo, d, 0.01) << d;
    for (int i = 0; i < 20; ++i) EXPECT_EQ(h.step().command.swashplate, 0.0);
  }
  EXPECT_NEAR(h.out.status.progress, paused_at + 0.15, 0.03);

  ASSERT_TRUE(h.nav->resume());
  for (int i = 0; i < 100; ++i) h.step();
  EXPECT_EQ(h.nav->state(), cc::NavState::kFollowing);
  EXPECT_GT(h.out.status.progress, paused_at + 0.5);
}

// Stop-and-creep harvesting: paused with a large articulation held (the rover was correcting an
// offset), a series of forward creeps must steer back to the row, not drive the held arc.
TEST(Navigator, ForwardCreepsSteerBackToTheRow) {
  for (bool steer : {true, false}) {
    cc::NavigatorParams p;
    p.steer_while_creeping = steer;
    Harness h(p);
    ASSERT_TRUE(h.nav->setPath(paperField(h.params)).empty());
    h.nav->follow();
    for (int i = 0; i < 60; ++i) h.step();  // 3 s on row 0
    ASSERT_TRUE(h.nav->pause());
    for (int i = 0; i < 40; ++i) h.step();
    h.plant.pose.y += 0.15;   // the rover stands 15 cm left of the row...
    h.plant.gamma = 0.3;      // ...with the front half turned further left
    for (int k = 0; k < 12; ++k) {  // twelve 0.25 m creeps, as between bolls
      ASSERT_TRUE(h.nav->creep(0.25));
      int n = 0;
      while (h.nav->state() == cc::NavState::kCreeping && n++ < 1200) h.step();
      ASSERT_EQ(h.nav->state(), cc::NavState::kCreepDone) << h.nav->message();
    }
    const double off = std::fabs(h.out.status.cross_track_error);
    if (steer)
      EXPECT_LT(off, 0.08) << "creeps that steer come back towards the row";
    else
      EXPECT_GT(off, 0.2) << "holding the articulation drives the arc further off the row";
  }
}

TEST(Navigator, RefusesCommandsThatMakeNoSense) {
  Harness h;
  EXPECT_FALSE(h.nav->follow());  // no path
  EXPECT_NE(h.nav->message().find("no path"), std::string::npos);
  EXPECT_FALSE(h.nav->resume());
  EXPECT_FALSE(h.nav->pause());
  EXPECT_FALSE(h.nav->creep(0.2));  // idle
  EXPECT_TRUE(safe(h.step().command));
  // An invalid path is refused with the validation errors and the old one kept.
  std::vector<cc::PathPoint> pts(3);
  pts[1].x = 1.0;
  pts[2].x = 1.0;  // duplicate
  const auto errors = h.nav->setPath(std::make_shared<cc::Path>(pts));
  ASSERT_FALSE(errors.empty());
  EXPECT_NE(errors[0].find("point 2 duplicates point 1"), std::string::npos);
  EXPECT_FALSE(h.nav->path());
  ASSERT_TRUE(h.nav->setPath(paperField(h.params)).empty());
  ASSERT_TRUE(h.nav->follow());
  EXPECT_FALSE(h.nav->creep(NAN));
  EXPECT_FALSE(h.nav->creep(1000.0));
  // Too far from the path to start: fault, no motion.
  h.plant.pose.y = 20.0;
  const auto& o = h.step();
  EXPECT_EQ(o.status.state, cc::NavState::kFault);
  EXPECT_TRUE(safe(o.command));
}

TEST(Navigator, StopDropsThePath) {
  Harness h;
  ASSERT_TRUE(h.nav->setPath(paperField(h.params)).empty());
  h.nav->follow();
  for (int i = 0; i < 40; ++i) h.step();
  h.nav->stop();
  const auto& o = h.step();
  EXPECT_EQ(o.status.state, cc::NavState::kIdle);
  EXPECT_TRUE(safe(o.command));
  EXPECT_FALSE(h.nav->path());
  EXPECT_FALSE(h.nav->follow());
}

TEST(Navigator, SteeringRunsAtTheConfiguredRate) {
  cc::NavigatorParams p;
  p.steering_rate = 2.0;
  Harness h(p);
  ASSERT_TRUE(h.nav->setPath(paperField(h.params)).empty());
  h.nav->follow();
  int updates = 0;
  for (int i = 0; i < 200; ++i) updates += h.step().steering_updated ? 1 : 0;  // 10 s at 20 Hz
  EXPECT_EQ(updates, 20);
}

TEST(Navigator, OffPathFaults) {
  Harness h;
  ASSERT_TRUE(h.nav->setPath(paperField(h.params)).empty());
  h.nav->follow();
  h.step();
  h.plant.pose.y = 2.0;  // a localisation jump sideways
  const auto& o = h.step();
  EXPECT_EQ(o.status.state, cc::NavState::kFault);
  EXPECT_NE(o.status.message.find("off the path"), std::string::npos) << o.status.message;
}

TEST(Navigator, WaitForDriveHoldsTheTargetUntilTheDriveTookTheLastOne) {
  cc::NavigatorParams p;
  p.steering_rate = 10.0;
  p.wait_for_drive = true;
  p.drive_wait_timeout = 1.0;
  Harness h(p);
  ASSERT_TRUE(h.nav->setPath(paperField(h.params)).empty());
  h.nav->follow();
  // A drive that reports an old target: after the first update the navigator waits, then steers
  // once a second (the timeout).
  int updates = 0;
  for (int i = 0; i < 200; ++i) {  // 10 s at 20 Hz
    cc::NavigatorInput in = h.input();
    in.drive_target = 0.5;
    updates += h.step(in).steering_updated ? 1 : 0;
  }
  EXPECT_GE(updates, 10);
  EXPECT_LE(updates, 11);
  // A drive that takes every target at once: the configured rate; unknown target (NaN): too.
  Harness fast(p);
  ASSERT_TRUE(fast.nav->setPath(paperField(fast.params)).empty());
  fast.nav->follow();
  updates = 0;
  for (int i = 0; i < 200; ++i) {
    cc::NavigatorInput in = fast.input();
    in.drive_target = fast.out.command.articulation;
    updates += fast.step(in).steering_updated ? 1 : 0;
  }
  EXPECT_EQ(updates, 100);
  Harness unknown(p);
  ASSERT_TRUE(unknown.nav->setPath(paperField(unknown.params)).empty());
  unknown.nav->follow();
  updates = 0;
  for (int i = 0; i < 200; ++i) updates += unknown.step().steering_updated ? 1 : 0;
  EXPECT_EQ(updates, 100);
}

// The harvest crawl: RESUME while following replaces the speed cap, so the rover slows to a
// crawl and speeds up again without stopping (no pause, no dead band to cross again).
TEST(Navigator, ResumeWhileFollowingChangesTheSpeedCap) {
  Harness h;
  ASSERT_TRUE(h.nav->setPath(paperField(h.params)).empty());
  ASSERT_TRUE(h.nav->follow(0.3));
  for (int i = 0; i < 200; ++i) h.step();  // 10 s at the 0.3 m/s cap
  EXPECT_NEAR(h.plant.speed, 0.3, 0.03);
  ASSERT_TRUE(h.nav->resume(0.05));
  EXPECT_EQ(h.nav->state(), cc::NavState::kFollowing);
  double slowest = 1.0;
  for (int i = 0; i < 100; ++i) {
    h.step();
    slowest = std::min(slowest, h.plant.speed);
  }
  EXPECT_NEAR(h.plant.speed, 0.05, 0.015);  // crawling, still moving
  EXPECT_GT(slowest, 0.02);
  EXPECT_EQ(h.nav->state(), cc::NavState::kFollowing);
  ASSERT_TRUE(h.nav->resume(0.0));  // 0 keeps the cap
  for (int i = 0; i < 40; ++i) h.step();
  EXPECT_NEAR(h.plant.speed, 0.05, 0.015);
  ASSERT_TRUE(h.nav->resume(0.3));
  for (int i = 0; i < 100; ++i) h.step();
  EXPECT_NEAR(h.plant.speed, 0.3, 0.03);
}
