// ManipulatorCommander: absolute task targets become one relative steps + direction move per new
// request, keep-alives otherwise.
#include <gtest/gtest.h>

#include <cmath>

#include "cotton_rover/task/manipulator_commander.h"

namespace tk = cotton_rover::task;

namespace {

tk::ManipulatorRequest moveTo(double h, double v, uint32_t seq) {
  tk::ManipulatorRequest r;
  r.action = tk::ManipulatorRequest::kMoveTo;
  r.horizontal = h;
  r.vertical = v;
  r.max_speed = 1.5;
  r.vacuum = true;
  r.brush = true;
  r.sequence = seq;
  return r;
}

}  // namespace

TEST(ManipulatorCommander, MoveToBecomesOneRelativeMoveThenKeepAlives) {
  tk::ManipulatorAxes axes;  // 6666.67 steps/m
  tk::ManipulatorCommander c(axes);
  // From h = 0.1 m (667 steps), v = 0.5 m (3333 steps) to h = 0.3 m, v = 0.2 m.
  const auto first = c.command(moveTo(0.3, 0.2, 1), 667, 3333, false);
  EXPECT_EQ(first.action, tk::ManipulatorCommandOut::kMove);
  EXPECT_EQ(first.horizontal_direction, 1);
  EXPECT_EQ(first.horizontal_steps, 2000u - 667u);
  EXPECT_EQ(first.vertical_direction, -1);
  EXPECT_EQ(first.vertical_steps, 3333u - 1333u);
  EXPECT_DOUBLE_EQ(first.max_speed, 1.5);
  EXPECT_TRUE(first.vacuum);
  EXPECT_TRUE(first.brush);
  // The same request again (the task repeats it every tick): keep-alive only.
  const auto again = c.command(moveTo(0.3, 0.2, 1), 1000, 2000, true);
  EXPECT_EQ(again.action, tk::ManipulatorCommandOut::kNone);
  EXPECT_EQ(again.horizontal_steps, 0u);
  EXPECT_TRUE(again.vacuum);
  // A new sequence moves again.
  EXPECT_EQ(c.command(moveTo(0.0, 0.2, 2), 2000, 1333, false).action, tk::ManipulatorCommandOut::kMove);
}

TEST(ManipulatorCommander, TargetsStayInsideTheSwitchesAndNonFiniteIsHome) {
  tk::ManipulatorAxes axes;  // switch_margin 4 mm = 27 steps
  tk::ManipulatorCommander c(axes);
  const auto out = c.command(moveTo(0.9, -0.5, 1), 0, 1000, false);
  EXPECT_EQ(out.horizontal_steps, static_cast<uint32_t>(std::lround(0.596 * axes.horizontal_steps_per_metre)));
  EXPECT_EQ(out.horizontal_direction, 1);
  EXPECT_EQ(out.vertical_steps, 1000u - 27u);  // to the margin above the home switch, not onto it
  EXPECT_EQ(out.vertical_direction, -1);
  const auto nan = c.command(moveTo(std::nan(""), 0.15, 2), 500, 1000, false);
  EXPECT_EQ(nan.horizontal_direction, -1);  // NaN target = next to home, never a wild move
  EXPECT_EQ(nan.horizontal_steps, 500u - 27u);
  axes.switch_margin = 0.0;
  tk::ManipulatorCommander exact(axes);
  EXPECT_EQ(exact.command(moveTo(0.0, 0.15, 1), 500, 1000, false).horizontal_steps, 500u);
}

TEST(ManipulatorCommander, ZeroMoveIsAKeepAliveAndHomeStopPassThrough) {
  tk::ManipulatorCommander c{tk::ManipulatorAxes()};
  const auto zero = c.command(moveTo(0.15, 0.15, 1), 1000, 1000, false);
  EXPECT_EQ(zero.action, tk::ManipulatorCommandOut::kNone);
  tk::ManipulatorRequest home;
  home.action = tk::ManipulatorRequest::kHome;
  home.sequence = 2;
  EXPECT_EQ(c.command(home, 0, 0, false).action, tk::ManipulatorCommandOut::kHome);
  EXPECT_EQ(c.command(home, 0, 0, false).action, tk::ManipulatorCommandOut::kNone);
  tk::ManipulatorRequest stop;
  stop.action = tk::ManipulatorRequest::kStop;
  stop.sequence = 3;
  const auto s = c.command(stop, 0, 0, false);
  EXPECT_EQ(s.action, tk::ManipulatorCommandOut::kStop);
  EXPECT_FALSE(s.vacuum);
  // After reset() (controller restarted) the same sequence counts as new.
  c.reset();
  EXPECT_EQ(c.command(stop, 0, 0, false).action, tk::ManipulatorCommandOut::kStop);
}

TEST(ManipulatorCommander, AMoveSentWhileBusyCountsFromTheLastTarget) {
  tk::ManipulatorAxes axes;
  axes.switch_margin = 0.0;
  tk::ManipulatorCommander c(axes);
  // To h = 0.3 m (2000 steps) from 0.
  EXPECT_EQ(c.command(moveTo(0.3, 0.0, 1), 0, 0, false).horizontal_steps, 2000u);
  // Still finishing (reported 1990 steps, busy): the next goal 0.33 m (2200) adds 200 to the
  // controller's target, not 210 to the stale position.
  const auto next = c.command(moveTo(0.33, 0.0, 2), 1990, 0, true);
  EXPECT_EQ(next.horizontal_steps, 200u);
  EXPECT_EQ(next.horizontal_direction, 1);
  // Once standing still, the reported position is the reference again.
  const auto idle = c.command(moveTo(0.3, 0.0, 3), 2195, 0, false);
  EXPECT_EQ(idle.horizontal_steps, 195u);
  EXPECT_EQ(idle.horizontal_direction, -1);
}
