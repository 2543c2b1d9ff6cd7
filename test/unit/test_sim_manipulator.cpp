// Manipulator: steps -> metres, travel limits, homing, faults, watchdog.
#include <gtest/gtest.h>

#include <cmath>

#include "cotton_rover/sim/manipulator.h"

using namespace cotton_rover::sim;

namespace {
// Firmware model + physics wired as in the World, 5 ms loop.
struct Rig {
  ManipulatorParams p;
  ManipulatorPhysics phys{p};
  ManipulatorControllerModel ctrl{p};
  int64_t t = 0;
  explicit Rig(const ManipulatorParams& params = ManipulatorParams()) : p(params), phys(p), ctrl(p) {}
  void run(double seconds) {
    for (int i = 0; i < static_cast<int>(std::lround(seconds / 0.005)); ++i) {
      phys.step(ctrl.update(t, 0.005, phys.switches()), 0.005);
      t += 5000000;
    }
  }
  void send(const ManipulatorCommandInput& c) { ctrl.command(c, t); }
  // Send a command, then keep-alives (ACTION_NONE) at 20 Hz for `seconds`.
  void sendAndRun(const ManipulatorCommandInput& c, double seconds) {
    send(c);
    ManipulatorCommandInput keep;
    keep.vacuum = c.vacuum;
    keep.brush = c.brush;
    for (int i = 0; i < static_cast<int>(std::lround(seconds * 20)); ++i) {
      run(0.05);
      send(keep);
    }
  }
  static ManipulatorCommandInput home() {
    ManipulatorCommandInput c;
    c.action = ManipulatorCommandInput::kHome;
    return c;
  }
  static ManipulatorCommandInput move(int h, int v, double speed = 0.0) {
    ManipulatorCommandInput c;
    c.action = ManipulatorCommandInput::kMove;
    c.horizontal_steps = static_cast<uint32_t>(std::abs(h));
    c.horizontal_direction = h > 0 ? 1 : (h < 0 ? -1 : 0);
    c.vertical_steps = static_cast<uint32_t>(std::abs(v));
    c.vertical_direction = v > 0 ? 1 : (v < 0 ? -1 : 0);
    c.max_speed = speed;
    return c;
  }
};
}  // namespace

TEST(Manipulator, StepsPerMetreFromPulleyAndBelt) {
  AxisParams a;
  EXPECT_NEAR(a.stepsPerMetre(), 400.0 / (20 * 0.003), 1e-9);  // 6666.7 steps/m, 0.15 mm/step
}

TEST(Manipulator, HomingFindsTheSwitchesAndZeroes) {
  Rig r;
  EXPECT_FALSE(r.ctrl.status().homed);
  r.sendAndRun(Rig::home(), 25.0);  // vertical starts 0.3 m up at 0.1 m/s
  const auto s = r.ctrl.status();
  ASSERT_TRUE(s.homed);
  EXPECT_FALSE(s.busy);
  EXPECT_EQ(s.horizontal_position_steps, 0);
  EXPECT_EQ(s.vertical_position_steps, 0);
  const double step = 1.0 / r.p.horizontal.stepsPerMetre();
  EXPECT_NEAR(r.phys.horizontalPosition(), 0.0, 1.5 * step);
  EXPECT_NEAR(r.phys.verticalPosition(), 0.0, 1.5 * step);
  EXPECT_EQ(s.faults & ~kManipFaultNone, 0);
}

TEST(Manipulator, MoveBeforeHomingIsRefused) {
  Rig r;
  r.sendAndRun(Rig::move(1000, 1000), 1.0);
  EXPECT_TRUE(r.ctrl.status().faults & kManipFaultNotHomed);
  EXPECT_DOUBLE_EQ(r.phys.horizontalPosition(), r.p.horizontal.start_position);
}

TEST(Manipulator, MovesConvertStepsToMetresAtTheBeltSpeedLimit) {
  Rig r;
  r.sendAndRun(Rig::home(), 25.0);
  r.sendAndRun(Rig::move(2000, 6667, 1.5), 3.0);
  const auto s = r.ctrl.status();
  EXPECT_EQ(s.horizontal_position_steps, 2000);
  EXPECT_EQ(s.vertical_position_steps, 6667);
  // Homing zeroes within one step (0.15 mm), so the true position is within 1.5 steps.
  const double step = 1.0 / r.p.vertical.stepsPerMetre();
  EXPECT_NEAR(r.phys.horizontalPosition(), 2000 * step, 1.5 * step);
  EXPECT_NEAR(r.phys.verticalPosition(), 6667 * step, 1.5 * step);
  EXPECT_NEAR(s.vertical_position, 1.00005, 1e-4);
  // Timing: 1 m at 1.5 m/s with 3 m/s^2 takes 1/1.5 + 1.5/3 = 1.17 s.
  Rig q;
  q.sendAndRun(Rig::home(), 25.0);
  q.send(Rig::move(0, 6667, 1.5));
  double prev = q.phys.verticalPosition(), vmax = 0.0, t_done = -1.0;
  for (int i = 0; i < 400; ++i) {
    q.run(0.005);
    if (i % 10 == 9) q.send(ManipulatorCommandInput());
    vmax = std::max(vmax, (q.phys.verticalPosition() - prev) / 0.005);
    prev = q.phys.verticalPosition();
    if (t_done < 0 && !q.ctrl.status().busy) t_done = (i + 1) * 0.005;
  }
  EXPECT_LE(vmax, 1.5 + 1.0 / (6666.7 * 0.005));
  EXPECT_NEAR(t_done, 1.0 / 1.5 + 1.5 / 3.0, 0.05);
}

TEST(Manipulator, TravelLimitsRefuseAndHardStopsLoseSteps) {
  Rig r;
  r.sendAndRun(Rig::home(), 25.0);
  const int beyond = static_cast<int>(0.61 * r.p.horizontal.stepsPerMetre());
  r.send(Rig::move(beyond, 0));
  r.run(0.05);
  EXPECT_TRUE(r.ctrl.status().faults & kManipFaultBadCommand);
  r.sendAndRun(ManipulatorCommandInput(), 1.0);
  EXPECT_FALSE(r.ctrl.status().faults & kManipFaultBadCommand) << "a valid command clears it";
  EXPECT_NEAR(r.phys.horizontalPosition(), 0.0, 1e-3);
  // Raw pulses past the end: the carriage stops at the hard stop, the end switch closes.
  ManipulatorPhysics phys(r.p);
  ManipulatorActuatorInputs in;
  in.horizontal_steps = static_cast<int64_t>(1.0 * r.p.horizontal.stepsPerMetre());
  phys.step(in, 0.005);
  EXPECT_DOUBLE_EQ(phys.horizontalPosition(), r.p.horizontal.travel + r.p.horizontal.overtravel);
  EXPECT_TRUE(phys.switches().horizontal_end);
  EXPECT_GT(phys.lostSteps(0), 0);
}

TEST(Manipulator, BrokenHomeSwitchFailsHoming) {
  Rig r;
  r.phys.setHomeSwitchBroken(0, true);
  r.sendAndRun(Rig::home(), 30.0);
  EXPECT_TRUE(r.ctrl.status().faults & kManipFaultHomingFailed);
  EXPECT_FALSE(r.ctrl.status().homed);
}

TEST(Manipulator, WatchdogStopsAndSwitchesVacuumOff) {
  Rig r;
  r.sendAndRun(Rig::home(), 25.0);
  ManipulatorCommandInput c = Rig::move(0, 6000, 0.2);
  c.vacuum = true;
  c.brush = true;
  r.send(c);
  r.run(0.2);
  EXPECT_TRUE(r.ctrl.status().vacuum);
  r.run(1.0);  // no keep-alive
  const auto s = r.ctrl.status();
  EXPECT_TRUE(s.faults & kManipFaultWatchdog);
  EXPECT_FALSE(s.vacuum);
  EXPECT_FALSE(s.brush);
  const double stopped = r.phys.verticalPosition();
  r.run(1.0);
  EXPECT_DOUBLE_EQ(r.phys.verticalPosition(), stopped);
  EXPECT_LT(stopped, 6000 / r.p.vertical.stepsPerMetre());
}

TEST(Manipulator, BadDirectionOrSpeedIsRejected) {
  Rig r;
  ManipulatorCommandInput c = Rig::home();
  c.horizontal_direction = 5;
  r.send(c);
  r.run(0.05);
  EXPECT_TRUE(r.ctrl.status().faults & kManipFaultBadCommand);
  c = Rig::home();
  c.max_speed = std::nan("");
  r.send(c);
  r.run(0.05);
  EXPECT_TRUE(r.ctrl.status().faults & kManipFaultBadCommand);
  EXPECT_FALSE(r.ctrl.status().busy);
}
