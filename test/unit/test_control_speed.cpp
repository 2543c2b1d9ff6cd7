// Speed PID (feed-forward, anti-windup, dead band) and the creep controller on a drive plant
// with a slow swashplate servo, a no-flow dead band, a speed lag and quantised encoders.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <deque>

#include "cotton_rover/control/speed_pid.h"

namespace cc = cotton_rover::control;

namespace {

/// Hydrostatic drive: servo slews to the command, no flow inside +-deadband, first-order speed
/// lag; encoder counts of 1.87 mm and a windowed speed estimate like the firmware's.
struct DrivePlant {
  double deadband = 0.246;    // sim: 0.0125 m of 0.0508 m half stroke
  double slew = 0.49;         // sim: 0.025 m/s over 0.0508 m [1/s]
  double full_speed = 1.2;    // [m/s]
  double tau = 0.5;           // [s]
  double tick = 1.9151 / 1024.0;
  double swash = 0.0, speed = 0.0, distance = 0.0;
  std::deque<std::pair<double, double>> history;  // (time, measured distance)
  double time = 0.0;

  void step(double cmd, double dt) {
    swash += std::clamp(cmd - swash, -slew * dt, slew * dt);
    const double a = std::fabs(swash);
    const double disp = a <= deadband ? 0.0 : std::copysign((a - deadband) / (1.0 - deadband), swash);
    speed += (disp * full_speed - speed) * (1.0 - std::exp(-dt / tau));
    distance += speed * dt;
    time += dt;
    history.emplace_back(time, measuredDistance());
    while (history.size() > 1 && history.front().first < time - 0.2) history.pop_front();
  }
  double measuredDistance() const { return std::floor(distance / tick) * tick; }
  double measuredSpeed() const {
    if (history.size() < 2) return 0.0;
    return (history.back().second - history.front().second) /
           (history.back().first - history.front().first);
  }
};

/// Run creep by `distance` with the PID at 50 Hz; returns the final position error [m].
double runCreep(double distance, DrivePlant plant, double* time_taken = nullptr,
                cc::Creep::State* final_state = nullptr) {
  cc::Creep creep{cc::CreepParams(), cc::SpeedPidParams()};
  const double dt = 0.02;
  const double start = plant.measuredDistance();
  creep.start(distance, start, 0.0);
  double t = 0.0;
  for (; t < 60.0; t += dt) {
    creep.update(plant.measuredDistance(), plant.measuredSpeed(), t);
    for (int k = 0; k < 4; ++k) plant.step(creep.swashplate(), dt / 4);
    if (creep.state() == cc::Creep::State::kDone || creep.state() == cc::Creep::State::kFailed)
      break;
  }
  // Hold a little longer: the rover must not drift.
  for (int i = 0; i < 100; ++i) {
    creep.update(plant.measuredDistance(), plant.measuredSpeed(), t);
    for (int k = 0; k < 4; ++k) plant.step(creep.swashplate(), dt / 4);
    t += dt;
  }
  if (time_taken) *time_taken = t;
  if (final_state) *final_state = creep.state();
  return plant.distance - distance;
}

}  // namespace

TEST(SpeedPid, DeadbandCompensation) {
  EXPECT_EQ(cc::deadbandCompensate(0.0, 0.25), 0.0);
  EXPECT_NEAR(cc::deadbandCompensate(0.1, 0.25), 0.25 + 0.75 * 0.1, 1e-12);
  EXPECT_NEAR(cc::deadbandCompensate(-0.1, 0.25), -(0.25 + 0.75 * 0.1), 1e-12);
  EXPECT_NEAR(cc::deadbandCompensate(1.0, 0.25), 1.0, 1e-12);
  EXPECT_NEAR(cc::deadbandCompensate(2.0, 0.25), 1.0, 1e-12);
  EXPECT_EQ(cc::deadbandCompensate(NAN, 0.25), 0.0);
}

TEST(SpeedPid, FeedForwardGivesTheSteadyCommandAtOnce) {
  cc::SpeedPidParams p;
  p.kp = p.ki = p.kd = 0.0;
  cc::SpeedPid pid(p);
  const double sw = pid.update(0.6, 0.6, 0.02);  // no error: feed-forward only
  EXPECT_NEAR(pid.demand(), 0.6 / p.full_speed, 1e-12);
  EXPECT_NEAR(sw, p.deadband + (1.0 - p.deadband) * 0.5, 1e-12);
  EXPECT_LT(pid.update(-0.3, -0.3, 0.02), 0.0);
}

TEST(SpeedPid, ZeroSetpointAndBadInputGiveNeutral) {
  cc::SpeedPid pid{cc::SpeedPidParams()};
  EXPECT_GT(pid.update(0.4, 0.0, 0.02), 0.0);
  EXPECT_EQ(pid.update(0.0, 0.4, 0.02), 0.0);
  EXPECT_EQ(pid.integral(), 0.0);
  EXPECT_EQ(pid.update(NAN, 0.0, 0.02), 0.0);
  EXPECT_EQ(pid.update(0.4, INFINITY, 0.02), 0.0);
  EXPECT_EQ(pid.update(0.4, 0.0, NAN), 0.0);
  // Never against the set-point's direction: braking is the neutral swashplate.
  EXPECT_EQ(pid.update(0.1, 0.8, 0.02), 0.0);
  EXPECT_EQ(pid.update(-0.1, -0.8, 0.02), 0.0);
}

TEST(SpeedPid, AntiWindupRecoversQuicklyAfterSaturation) {
  cc::SpeedPidParams p;
  p.integral_limit = 1.0;  // let the clamp, not the limit, do the work
  cc::SpeedPid pid(p);
  // Stalled rover (measured 0) asking for 1.0 m/s for 20 s: the output saturates.
  for (int i = 0; i < 1000; ++i) EXPECT_LE(pid.update(1.0, 0.0, 0.02), 1.0);
  EXPECT_NEAR(pid.demand(), 1.0, 1e-12);
  // The integral stopped growing once saturated (feed-forward 0.83 + kp 0.6 already > 1).
  EXPECT_LT(pid.integral(), 0.05);
  // The rover breaks free and overshoots: the demand drops at once below feed-forward.
  pid.update(1.0, 1.3, 0.02);
  EXPECT_LT(pid.demand(), 1.0 / p.full_speed);
}

TEST(SpeedPid, TracksSpeedOnThePlantDespiteDeadbandAndModelError) {
  DrivePlant plant;
  plant.full_speed = 1.0;  // 17 % slower than the feed-forward believes
  cc::SpeedPid pid{cc::SpeedPidParams()};
  const double dt = 0.02;
  for (double target : {0.4, 0.1, 0.05}) {
    for (int i = 0; i < 1000; ++i) {
      const double cmd = pid.update(target, plant.measuredSpeed(), dt);
      for (int k = 0; k < 4; ++k) plant.step(cmd, dt / 4);
    }
    EXPECT_NEAR(plant.speed, target, 0.01 * target + 0.002) << target;
  }
  // Without dead-band compensation 0.05 m/s would need |swashplate| 0.29 from a 0.04 demand.
  EXPECT_GT(plant.swash, plant.deadband);
}

TEST(Creep, StopsWithinOneCentimetreForwardAndBack) {
  for (double d : {0.05, 0.12, 0.3, 0.8, 2.0, -0.05, -0.25, -1.0}) {
    DrivePlant plant;
    double t = 0.0;
    cc::Creep::State state;
    const double err = runCreep(d, plant, &t, &state);
    EXPECT_EQ(state, cc::Creep::State::kDone) << d;
    EXPECT_LE(std::fabs(err), 0.01) << d;
    EXPECT_LT(t, 40.0) << d;
    std::printf("creep %+.2f m: error %+.4f m in %.1f s\n", d, err, t);
  }
}

TEST(Creep, CorrectsWhenTheCoastIsMisjudged) {
  DrivePlant plant;
  plant.tau = 1.0;  // the drive coasts twice as far as stop_lag assumes: overshoot, come back
  cc::Creep::State state;
  const double err = runCreep(0.5, plant, nullptr, &state);
  EXPECT_EQ(state, cc::Creep::State::kDone);
  EXPECT_LE(std::fabs(err), 0.01);
  plant = DrivePlant();
  plant.tau = 0.2;  // stops short: creeps up to it
  EXPECT_LE(std::fabs(runCreep(0.5, plant, nullptr, &state)), 0.01);
  EXPECT_EQ(state, cc::Creep::State::kDone);
}

TEST(Creep, BadInputFailsWithoutMotion) {
  cc::Creep creep{cc::CreepParams(), cc::SpeedPidParams()};
  creep.start(NAN, 0.0, 0.0);
  EXPECT_EQ(creep.state(), cc::Creep::State::kFailed);
  EXPECT_EQ(creep.update(0.0, 0.0, 0.1), 0.0);
  creep.start(100.0, 0.0, 0.0);  // above max_distance
  EXPECT_EQ(creep.state(), cc::Creep::State::kFailed);
  creep.start(0.5, 0.0, 0.0);
  EXPECT_GT(creep.update(0.0, 0.0, 0.1), 0.0);
  EXPECT_EQ(creep.update(NAN, 0.0, 0.2), 0.0);
  EXPECT_EQ(creep.state(), cc::Creep::State::kFailed);
  // A rover that never moves times out.
  cc::CreepParams p;
  p.timeout = 5.0;
  cc::Creep stuck(p, cc::SpeedPidParams());
  stuck.start(0.5, 0.0, 0.0);
  for (double t = 0.0; t < 6.0; t += 0.1) stuck.update(0.0, 0.0, t);
  EXPECT_EQ(stuck.state(), cc::Creep::State::kFailed);
  EXPECT_NE(stuck.message().find("timed out"), std::string::npos);
}
