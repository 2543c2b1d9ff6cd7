// Modified pure pursuit: geometry (gamma for a circle), the articulation limit, the path-error
// gain K in closed loop, the windowed closest-point search and the speed profile.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "cotton_rover/common/articulated_kinematics.h"
#include "cotton_rover/control/field_path.h"
#include "cotton_rover/control/path.h"
#include "cotton_rover/control/pure_pursuit.h"

namespace cc = cotton_rover::control;
namespace cm = cotton_rover::common;

namespace {

/// Circle of radius R through the origin, tangent to +x there, turning left (side = +1) or
/// right (side = -1), sampled every `step` metres, one full turn.
std::shared_ptr<cc::Path> circlePath(double radius, double side, double step) {
  std::vector<cc::PathPoint> pts;
  const int n = static_cast<int>(std::ceil(2.0 * M_PI * radius / step));
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * i / n;
    cc::PathPoint p;
    p.x = radius * std::sin(a);
    p.y = side * radius * (1.0 - std::cos(a));
    pts.push_back(p);
  }
  return std::make_shared<cc::Path>(pts);
}

std::shared_ptr<cc::Path> straightPath(double length, double step) {
  std::vector<cc::PathPoint> pts;
  for (double x = 0.0; x <= length + 1e-9; x += step) {
    cc::PathPoint p;
    p.x = x;
    pts.push_back(p);
  }
  return std::make_shared<cc::Path>(pts);
}

/// First-order plant: articulation swings at a fixed rate behind relays with the drive
/// firmware's hysteresis (on beyond 0.035 rad, off within 0.01 rad), constant speed.
struct ArticulationPlant {
  cm::ArticulatedGeometry g;
  cm::Pose2D pose;
  double gamma = 0.0;
  double rate = 0.15;
  double on_error = 0.035, off_error = 0.01;  // relay hysteresis [rad]
  int relay = 0;
  void step(double target, double v, double dt) {
    const double err = target - gamma;
    if (relay == 0 && std::fabs(err) > on_error) relay = err > 0.0 ? 1 : -1;
    if (relay != 0 && (std::fabs(err) < off_error || err * relay < 0.0)) relay = 0;
    double g1 = gamma + relay * rate * dt;
    if (relay != 0 && (target - g1) * relay < 0.0) g1 = target;
    g1 = std::clamp(g1, -g.max_articulation, g.max_articulation);
    pose = cm::integrateFront(g, pose, v, gamma, g1, dt);
    gamma = g1;
  }
};

struct OffsetRun {
  double settle_distance = 1e9;  ///< distance driven until |e| < 0.03 m for good [m]
  double final_mean = 0.0;       ///< mean signed e over the last 10 m [m]
};

/// Start 0.3 m left of a straight path, drive 40 m at 0.4 m/s with steering at 2 Hz and the
/// paper's 3 m look-ahead; `drift` [m/s] pushes the rover sideways (a side slope, wet ground);
/// `hysteresis` false makes the relays ideal (rate limit only).
OffsetRun runOffset(double k, double drift, bool hysteresis = true) {
  cc::PurePursuitParams pp;
  pp.path_error_gain = k;
  pp.lookahead_base = pp.lookahead_min = pp.lookahead_max = 3.0;
  pp.prediction_time = 0.0;
  cc::SpeedProfileParams sp;
  cm::ArticulatedGeometry g;
  cc::PurePursuit pursuit(g, pp, sp);
  pursuit.setPath(straightPath(60.0, 0.2));
  ArticulationPlant plant;
  plant.pose.y = 0.3;
  if (!hysteresis) plant.on_error = plant.off_error = 1e-4;
  const double v = 0.4, dt = 0.05;
  double target = 0.0, driven = 0.0, sum = 0.0;
  int n = 0;
  OffsetRun run;
  for (int i = 0; driven < 40.0; ++i) {
    cc::PursuitInput in;
    in.time = i * dt;
    in.pose = plant.pose;
    in.speed = v;
    in.articulation = plant.gamma;
    if (i % 10 == 0) {
      const auto r = pursuit.update(in);
      EXPECT_TRUE(r.valid);
      target = r.articulation;
    }
    plant.step(target, v, dt);
    plant.pose.y += drift * dt;
    driven += v * dt;
    const double e = plant.pose.y;
    if (std::fabs(e) >= 0.03) run.settle_distance = 1e9;
    else if (run.settle_distance > 1e8) run.settle_distance = driven;
    if (driven > 30.0) {
      sum += e;
      ++n;
    }
  }
  run.final_mean = sum / n;
  return run;
}

}  // namespace

TEST(PursuitGeometry, CurvatureOfAGoalOnTheCircleIsOneOverR) {
  for (double radius : {2.5, 4.0, 10.0, 50.0}) {
    for (double side : {1.0, -1.0}) {
      for (double arc : {0.5, 1.0, 3.0}) {
        const double a = arc / radius;
        const Eigen::Vector2d goal(radius * std::sin(a), side * radius * (1.0 - std::cos(a)));
        EXPECT_NEAR(cc::pursuitCurvature(goal), side / radius, 1e-12) << radius << " " << arc;
      }
    }
  }
  EXPECT_EQ(cc::pursuitCurvature(Eigen::Vector2d::Zero()), 0.0);
}

TEST(PursuitGeometry, TangentToACircleCommandsTheGammaForR) {
  cm::ArticulatedGeometry g;
  cc::PurePursuitParams pp;
  pp.prediction_time = 0.0;  // geometry only
  cc::SpeedProfileParams sp;
  for (double radius : {2.5, 3.0, 5.0, 10.0, 25.0}) {
    for (double side : {1.0, -1.0}) {
      for (double k : {0.0, 1.5}) {  // on the path: K has nothing to push
        pp.path_error_gain = k;
        cc::PurePursuit pursuit(g, pp, sp);
        pursuit.setPath(circlePath(radius, side, 0.01));
        cc::PursuitInput in;  // at the origin, heading +x: tangent to the circle
        const auto r = pursuit.update(in);
        ASSERT_TRUE(r.valid) << r.message;
        // The goal is on the circle (to the polyline's chord sag, < 2e-6 m at 1 cm sampling).
        EXPECT_NEAR((r.goal - Eigen::Vector2d(0.0, side * radius)).norm(), radius, 1e-5);
        const double gamma_r = side * 2.0 * std::atan(g.front_length / radius);  // Lf cot(g/2)=R
        EXPECT_NEAR(r.articulation, gamma_r, 2e-5) << radius;
        EXPECT_NEAR(cm::turningRadius(g, r.articulation), side * radius, 1e-3 * radius);
        EXPECT_FALSE(r.saturated);
        EXPECT_NEAR(r.cross_track_error, 0.0, 1e-9);
      }
    }
  }
}

TEST(PursuitGeometry, PaperEquationNineWouldCommandADifferentAngle) {
  // Eq. (9) as printed, gamma = 2 atan(2 Lf sin(theta) / L) with sin(theta) = x / L, and
  // eq. (8) tan(gamma) = Lf / r both disagree with r = Lf cot(gamma/2) of eq. (7).
  cm::ArticulatedGeometry g;
  const double radius = 5.0, L = 3.0;
  const double a = L / radius;
  const Eigen::Vector2d goal(radius * std::sin(a), radius * (1.0 - std::cos(a)));
  const double c = cc::pursuitCurvature(goal);
  const double ours = cm::articulationFromCurvature(g, c);
  const double eq8 = std::atan(g.front_length * c);
  const double eq9 = 2.0 * std::atan(2.0 * g.front_length * (goal.y() / goal.norm()) / goal.norm());
  EXPECT_NEAR(cm::turningRadius(g, ours), radius, 1e-9);
  EXPECT_GT(std::fabs(cm::turningRadius(g, eq8) - radius), 4.0);  // about twice R
  EXPECT_NEAR(eq9, ours, 1e-9);  // eq. (9) is right; eq. (8) and its tan(gamma) are not
}

TEST(PursuitGeometry, ArticulationLimit) {
  cm::ArticulatedGeometry g;
  cc::PurePursuitParams pp;
  pp.prediction_time = 0.0;
  cc::SpeedProfileParams sp;
  cc::PurePursuit pursuit(g, pp, sp);
  pursuit.setPath(straightPath(20.0, 0.1));
  for (double side : {1.0, -1.0}) {
    pursuit.reset();
    cc::PursuitInput in;
    in.pose.x = 5.0;
    in.pose.y = -side * 1.2;  // far to the side of the path: a very sharp turn back
    const auto r = pursuit.update(in);
    ASSERT_TRUE(r.valid);
    EXPECT_TRUE(r.saturated);
    EXPECT_DOUBLE_EQ(r.articulation, side * g.max_articulation);
    EXPECT_NEAR(std::fabs(r.curvature), 1.0 / cc::minTurningRadius(g), 1e-12);
    EXPECT_NEAR(cc::minTurningRadius(g), 0.91 / std::tan(M_PI / 8.0), 1e-9);  // 2.197 m
    EXPECT_GT(std::fabs(r.curvature_raw), std::fabs(r.curvature));
  }
}

TEST(PursuitGeometry, PathErrorGainPushesTheGoalAcrossThePath) {
  cm::ArticulatedGeometry g;
  cc::PurePursuitParams pp;
  pp.prediction_time = 0.0;
  pp.lookahead_base = pp.lookahead_min = pp.lookahead_max = 3.0;
  cc::SpeedProfileParams sp;
  for (double k : {0.0, 1.5}) {
    pp.path_error_gain = k;
    cc::PurePursuit pursuit(g, pp, sp);
    pursuit.setPath(straightPath(20.0, 0.1));
    cc::PursuitInput in;
    in.pose.x = 5.0;
    in.pose.y = 0.2;  // left of the path
    const auto r = pursuit.update(in);
    EXPECT_NEAR(r.cross_track_error, 0.2, 1e-12);
    EXPECT_NEAR(r.goal_on_path.x(), 8.0, 1e-9);
    EXPECT_NEAR(r.goal.y(), -k * 0.2, 1e-12);  // eq. (11): pushed K * Pe beyond the path
    EXPECT_NEAR(r.goal_rover.y(), -(1.0 + k) * 0.2, 1e-12);
    EXPECT_LT(r.articulation, 0.0);  // turn right, towards the path
  }
}

TEST(PursuitClosedLoop, GainKConvergesFasterThanKZero) {
  // The relay hysteresis (0.035 rad) swallows the small demands of plain pure pursuit: with
  // K = 0 a 2-3 cm offset never goes away (the paper's Fig. 10 (3)); K = 1.5 settles.
  const OffsetRun k0 = runOffset(0.0, 0.0);
  const OffsetRun k15 = runOffset(1.5, 0.0);
  EXPECT_GT(k0.settle_distance, 40.0);
  EXPECT_LT(k15.settle_distance, 10.0);
  EXPECT_LT(std::fabs(k15.final_mean), 0.03);
  std::printf("offset 0.3 m: last 10 m mean offset %.3f m with K=0 (never within 3 cm for "
              "good), %.3f m with K=1.5 (within 3 cm after %.1f m)\n",
              k0.final_mean, k15.final_mean, k15.settle_distance);
}

TEST(PursuitClosedLoop, GainKShrinksTheOffsetThatADisturbanceHolds) {
  // Sideways drift 2 cm/s at 0.4 m/s: plain pure pursuit settles where the goal's lateral
  // offset (1 + K) e balances the crab angle L drift / v, e = L (drift / v) / (1 + K).
  const double drift = 0.02, expected0 = 3.0 * (drift / 0.4);
  // Ideal relays, so the steady state is clean.
  const OffsetRun k0 = runOffset(0.0, drift, false);
  const OffsetRun k15 = runOffset(1.5, drift, false);
  EXPECT_NEAR(k0.final_mean, expected0, 0.01);          // 0.15 m persists with K = 0
  EXPECT_NEAR(k15.final_mean, expected0 / 2.5, 0.01);   // 0.06 m with K = 1.5
  EXPECT_GT(k0.final_mean, 2.0 * k15.final_mean);
  std::printf("drift 2 cm/s: steady offset %.3f m with K=0, %.3f m with K=1.5\n",
              k0.final_mean, k15.final_mean);
}

TEST(PursuitSearch, ClosestPointNeverJumpsToTheNeighbouringRow) {
  cm::ArticulatedGeometry g;
  cc::FieldDescription f;  // two 18.5 m rows 0.91 m apart (the paper's field)
  const auto path = std::make_shared<cc::Path>(cc::generateFieldPath(f, g));
  cc::PurePursuitParams pp;
  cc::SpeedProfileParams sp;
  cc::PurePursuit pursuit(g, pp, sp);
  pursuit.setPath(path);
  cc::PursuitInput in;
  in.pose.x = 10.0;
  in.pose.y = 0.0;
  auto r = pursuit.track(in);
  ASSERT_TRUE(r.valid);
  EXPECT_EQ(r.segment_index, 0);
  // Drift 0.6 m towards row 1 (0.31 m from it): still row 0, 0.6 m left of it.
  for (double x = 10.0; x <= 17.0; x += 0.5) {
    in.pose.x = x;
    in.pose.y = 0.6;
    in.time += 1.0;
    r = pursuit.track(in);
    ASSERT_TRUE(r.valid);
    EXPECT_EQ(r.segment_index, 0) << x;
    EXPECT_NEAR(r.cross_track_error, 0.6, 1e-9) << x;
    EXPECT_NEAR(r.progress, x, 1e-9);
  }
  // A global search would have picked row 1 (segment 2).
  const auto global = cc::closestPoint(*path, {17.0, 0.6}, -1e9, 1e9);
  EXPECT_EQ(path->point(global.segment).segment_index, 2);
}

TEST(PursuitSearch, AcquisitionIgnoresTheOppositeDirectionRow) {
  cm::ArticulatedGeometry g;
  cc::FieldDescription f;
  const auto path = std::make_shared<cc::Path>(cc::generateFieldPath(f, g));
  cc::PurePursuit pursuit(g, cc::PurePursuitParams(), cc::SpeedProfileParams());
  pursuit.setPath(path);
  cc::PursuitInput in;
  in.pose.x = 5.0;
  in.pose.y = 0.7;  // nearer row 1, but heading along row 0
  in.pose.yaw = 0.0;
  auto r = pursuit.track(in);
  ASSERT_TRUE(r.valid);
  EXPECT_EQ(r.segment_index, 0);
  pursuit.reset();
  in.pose.yaw = M_PI;  // heading along row 1
  r = pursuit.track(in);
  EXPECT_EQ(r.segment_index, 2);
  pursuit.reset();
  in.pose.y = 10.0;  // too far away
  r = pursuit.track(in);
  EXPECT_FALSE(r.valid);
  EXPECT_NE(r.message.find("from the path"), std::string::npos);
}

TEST(PursuitSpeed, SlowsIntoTheHeadlandAndAtTheEnd) {
  cm::ArticulatedGeometry g;
  cc::FieldDescription f;
  const auto path = std::make_shared<cc::Path>(cc::generateFieldPath(f, g));
  cc::SpeedProfileParams sp;
  cc::PurePursuit pursuit(g, cc::PurePursuitParams(), sp);
  pursuit.setPath(path);
  const double mid_row = pursuit.profileSpeed(5.0, 0.0, 2.0, 0.0);
  EXPECT_NEAR(mid_row, sp.cruise_speed, 1e-12);
  const double before_turn = pursuit.profileSpeed(18.0, 0.0, 2.0, 0.0);
  EXPECT_LT(before_turn, 0.75 * sp.cruise_speed);
  // Inside the bulb turn: at most the curvature's share between cruise and turn speed.
  const double in_turn_s = 18.5 + f.headland_straight + 0.5 * f.turn_radius * 3.0;
  const double share = cc::minTurningRadius(g) / f.turn_radius;
  EXPECT_LE(pursuit.profileSpeed(in_turn_s, 0.0, 2.0, 0.0),
            sp.cruise_speed - (sp.cruise_speed - sp.turn_speed) * share + 1e-9);
  EXPECT_NEAR(pursuit.profileSpeed(path->length() - 0.01, 0.0, 2.0, 0.0), sp.min_speed, 1e-12);
  EXPECT_NEAR(pursuit.profileSpeed(5.0, 0.0, 2.0, 0.2), 0.2, 1e-12);  // max_speed cap
}

TEST(PursuitPrediction, PredictPoseFollowsTheArticulationRamp) {
  cm::ArticulatedGeometry g;
  cm::Pose2D p;
  // Already at the target: an exact arc of radius Lf cot(gamma/2).
  const double gamma = 0.4;
  const auto q = cc::predictPose(g, p, 0.5, gamma, gamma, 0.15, 2.0);
  const double r = cm::turningRadius(g, gamma);
  EXPECT_NEAR(std::hypot(q.x, q.y - r), r, 1e-9);
  // Straight with no change: 1 m ahead.
  const auto s = cc::predictPose(g, p, 0.5, 0.0, 0.0, 0.15, 2.0);
  EXPECT_NEAR(s.x, 1.0, 1e-12);
  EXPECT_NEAR(s.y, 0.0, 1e-12);
  // Swinging left: ends left of the straight line, less than on the held arc.
  const auto w = cc::predictPose(g, p, 0.5, 0.0, gamma, 0.15, 2.0);
  EXPECT_GT(w.y, 0.0);
  EXPECT_LT(w.y, q.y);
}
