// Host tests of the manipulator firmware logic: stepper motion profile (exact step count,
// acceleration limit, speed limit, retarget, stop), homing, limit switches, command semantics,
// watchdog.
#include <gtest/gtest.h>

#include <cstdlib>

#include "manipulator_core.h"
#include "stepper_axis.h"

using namespace cotton_rover;
using namespace cotton_rover::firmware;
using protocol::ErrorCode;
using protocol::ManipulatorAction;

namespace {

struct Trace {
  int32_t steps = 0;
  uint32_t ticks = 0;
  uint16_t peak_speed = 0;
  int max_dv = 0;
};

/// Run @p ax until idle (or @p max_ticks), recording speed changes per profile update.
Trace run(StepperAxis& ax, uint32_t max_ticks = 20000 * 20) {
  Trace t;
  uint16_t last = ax.speed();
  while (t.ticks < max_ticks && (ax.busy() || ax.speed() != 0)) {
    t.steps += ax.tick();
    ++t.ticks;
    const int dv = std::abs(static_cast<int>(ax.speed()) - static_cast<int>(last));
    if (ax.speed() != 0 && last != 0 && dv > t.max_dv) t.max_dv = dv;
    last = ax.speed();
    if (ax.speed() > t.peak_speed) t.peak_speed = ax.speed();
  }
  return t;
}

}  // namespace

TEST(FirmwareStepper, ExactStepsWithinSpeedAndAccelLimits) {
  for (int32_t n : {1, 7, 100, 1234, 12667}) {
    StepperAxis ax(20000);
    ax.moveTo(n, 6667);
    const Trace t = run(ax);
    EXPECT_EQ(t.steps, n);
    EXPECT_EQ(ax.position(), n);
    EXPECT_FALSE(ax.busy());
    EXPECT_LE(t.peak_speed, 6667);
    EXPECT_LE(t.max_dv, 20) << "20000 steps/s^2 = 20 steps/s per 1 ms update";
  }
  StepperAxis ax;
  ax.moveTo(-12667, 10000);
  const Trace t = run(ax);
  EXPECT_EQ(ax.position(), -12667);
  EXPECT_EQ(t.peak_speed, 10000);
  // Trapezoid: 0.5 s ramp up and down, ~0.77 s cruise: about 1.77 s of ticks.
  EXPECT_NEAR(t.ticks / 20000.0, 1.77, 0.1);
}

TEST(FirmwareStepper, RetargetBehindBrakesThenReverses) {
  StepperAxis ax;
  ax.moveTo(10000, 10000);
  for (int i = 0; i < 20000 / 2; ++i) ax.tick();  // 0.5 s: near full speed
  const int32_t at = ax.position();
  ax.moveTo(0, 10000);
  const Trace t = run(ax);
  EXPECT_EQ(ax.position(), 0);
  EXPECT_LE(t.max_dv, 20) << "no instant reversal";
  EXPECT_GT(at, 1000);
}

TEST(FirmwareStepper, StopDeceleratesAndHaltIsImmediate) {
  StepperAxis ax;
  ax.moveTo(100000, 10000);
  for (int i = 0; i < 20000; ++i) ax.tick();
  const int32_t at = ax.position();
  ax.stop();
  run(ax);
  EXPECT_NEAR(ax.position() - at, 10000 * 10000 / 40000, 300) << "v^2 / 2a";
  ax.moveTo(ax.position() + 50000, 10000);
  for (int i = 0; i < 20000; ++i) ax.tick();
  const int32_t p = ax.position();
  ax.halt();
  for (int i = 0; i < 1000; ++i) EXPECT_EQ(ax.tick(), 0);
  EXPECT_EQ(ax.position(), p);
}

namespace {

/// Run the core for @p ms milliseconds of simulated time with fixed switches.
void runCore(ManipulatorCore& c, uint32_t& now, uint32_t ms, const Switches& sw, bool feed,
             const protocol::ManipulatorCommand& keepalive) {
  for (uint32_t i = 0; i < ms; ++i) {
    for (int k = 0; k < 20; ++k) c.stepTick();
    c.switchTick(sw);
    ++now;
    if (feed && now % 50 == 0) c.handleCommand(keepalive, now);
    c.update(now, false);
  }
}

}  // namespace

TEST(FirmwareManipulator, HomeMoveLimitAndWatchdog) {
  ManipulatorCore c;
  uint32_t now = 0;
  Switches sw;
  protocol::ManipulatorCommand cmd;
  cmd.sequence = 1;
  cmd.action = ManipulatorAction::kMove;
  cmd.horizontal.steps = 100;
  cmd.horizontal.direction = 1;
  EXPECT_EQ(c.handleCommand(cmd, now), ErrorCode::kNotHomed);
  EXPECT_TRUE(c.faults() & protocol::manipulator_fault::kNotHomed);

  cmd.sequence = 2;
  cmd.action = ManipulatorAction::kHome;
  cmd.flags = protocol::ManipulatorCommand::kFlagVacuum;
  EXPECT_EQ(c.handleCommand(cmd, now), ErrorCode::kNone);
  EXPECT_TRUE(c.vacuum());
  runCore(c, now, 200, sw, true, cmd);
  EXPECT_TRUE(c.busy());
  EXPECT_LT(c.axis(ManipulatorCore::kVertical).position(), -100) << "homing runs negative";
  sw.horizontal_home = sw.vertical_home = true;
  runCore(c, now, 5, sw, true, cmd);
  EXPECT_TRUE(c.homed());
  EXPECT_FALSE(c.busy());
  EXPECT_EQ(c.axis(ManipulatorCore::kHorizontal).position(), 0);
  EXPECT_EQ(c.faults() & protocol::manipulator_fault::kNotHomed, 0);

  cmd.sequence = 3;
  cmd.action = ManipulatorAction::kMove;
  cmd.horizontal = {2000, 1};
  cmd.vertical = {5000, 1};
  EXPECT_EQ(c.handleCommand(cmd, now), ErrorCode::kNone);
  runCore(c, now, 3000, sw, true, cmd);  // keep-alive repeats the same sequence: no re-run
  EXPECT_EQ(c.axis(ManipulatorCore::kHorizontal).position(), 2000);
  EXPECT_EQ(c.axis(ManipulatorCore::kVertical).position(), 5000);
  EXPECT_EQ(c.status(now, 0).last_command_sequence, 3);

  cmd.sequence = 4;
  cmd.horizontal = {2001, 1};  // beyond 4000 steps of travel
  EXPECT_EQ(c.handleCommand(cmd, now), ErrorCode::kBadValue);
  EXPECT_FALSE(c.busy());

  // End switch during a move: halt and LIMIT fault.
  cmd.sequence = 5;
  cmd.horizontal = {0, 0};
  cmd.vertical = {7000, 1};
  ASSERT_EQ(c.handleCommand(cmd, now), ErrorCode::kNone);
  runCore(c, now, 300, sw, true, cmd);
  sw.vertical_home = false;
  sw.vertical_end = true;
  runCore(c, now, 2, sw, true, cmd);
  const int32_t stopped = c.axis(ManipulatorCore::kVertical).position();
  runCore(c, now, 100, sw, true, cmd);
  EXPECT_EQ(c.axis(ManipulatorCore::kVertical).position(), stopped);
  EXPECT_TRUE(c.faults() & protocol::manipulator_fault::kLimit);
  sw.vertical_end = false;

  // Watchdog: start a long move, then silence; stepping must stop within 251 ms.
  cmd.sequence = 6;
  cmd.vertical = {5000, -1};
  ASSERT_EQ(c.handleCommand(cmd, now), ErrorCode::kNone);
  runCore(c, now, 100, sw, false, cmd);
  EXPECT_TRUE(c.busy());
  runCore(c, now, 151, sw, false, cmd);
  const int32_t frozen = c.axis(ManipulatorCore::kVertical).position();
  runCore(c, now, 200, sw, false, cmd);
  EXPECT_EQ(c.axis(ManipulatorCore::kVertical).position(), frozen);
  EXPECT_FALSE(c.busy());
  EXPECT_FALSE(c.vacuum());
  EXPECT_TRUE(c.faults() & protocol::manipulator_fault::kWatchdog);
  // The same command again (same sequence) only clears the watchdog; it does not re-run.
  c.handleCommand(cmd, now);
  c.update(now, false);
  EXPECT_EQ(c.faults() & protocol::manipulator_fault::kWatchdog, 0);
  EXPECT_FALSE(c.busy());
}

TEST(FirmwareManipulator, HomingFailsWithoutSwitch) {
  ManipulatorCore c;
  uint32_t now = 0;
  protocol::ManipulatorCommand cmd;
  cmd.sequence = 1;
  cmd.action = ManipulatorAction::kHome;
  c.handleCommand(cmd, now);
  runCore(c, now, 4000, Switches(), true, cmd);
  EXPECT_TRUE(c.faults() & protocol::manipulator_fault::kHomingFailed);
  EXPECT_FALSE(c.homed());
}

// The task sends a HOME (or MOVE) once and then keep-alives with new sequence numbers
// (ACTION_NONE, vacuum and brush only): the action must carry on to its end.
TEST(FirmwareManipulator, NewKeepAliveCommandsDoNotCancelHoming) {
  ManipulatorCore c;
  uint32_t now = 0;
  Switches sw;
  protocol::ManipulatorCommand cmd;
  cmd.sequence = 1;
  cmd.action = ManipulatorAction::kHome;
  ASSERT_EQ(c.handleCommand(cmd, now), ErrorCode::kNone);
  protocol::ManipulatorCommand none;
  none.action = ManipulatorAction::kNone;
  for (int k = 0; k < 10; ++k) {
    none.sequence = static_cast<uint16_t>(2 + k);
    runCore(c, now, 50, sw, false, none);
    EXPECT_EQ(c.handleCommand(none, now), ErrorCode::kNone);
  }
  EXPECT_TRUE(c.busy()) << "homing was cancelled by a keep-alive";
  EXPECT_LT(c.axis(ManipulatorCore::kVertical).position(), -100);
  sw.horizontal_home = sw.vertical_home = true;
  runCore(c, now, 5, sw, false, none);
  EXPECT_TRUE(c.homed());
}

// The hose beam-break input: one count per boll, debounced against short glitches and bouncing.
TEST(FirmwareManipulator, HoseBeamCountsDebouncedInterruptions) {
  ManipulatorCore c;
  Switches sw;
  auto hold = [&](bool blocked, int ticks) {
    sw.hose_beam_blocked = blocked;
    for (int i = 0; i < ticks; ++i) c.switchTick(sw);
  };
  hold(false, 10);
  EXPECT_EQ(c.hoseCount(), 0);
  hold(true, 2);  // a 2 ms glitch: not a boll
  hold(false, 10);
  EXPECT_EQ(c.hoseCount(), 0);
  hold(true, 30);  // a boll passing
  EXPECT_EQ(c.hoseCount(), 1);
  for (int k = 0; k < 5; ++k) {  // bouncing at the end of the pulse: still one boll
    hold(false, 1);
    hold(true, 1);
  }
  hold(false, 10);
  EXPECT_EQ(c.hoseCount(), 1);
  hold(true, 3);  // the next boll
  hold(false, 3);
  EXPECT_EQ(c.hoseCount(), 2);
  EXPECT_EQ(c.status(0, 0).hose_count, 2);
}
