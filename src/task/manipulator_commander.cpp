// Task requests -> manipulator controller commands (see manipulator_commander.h).
#include "cotton_rover/task/manipulator_commander.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace cotton_rover {
namespace task {

namespace {

/// Goal of one axis in steps: the target clamped to the travel less the margin at both ends.
int32_t axisGoal(double target, double travel, double margin, double steps_per_metre) {
  const double lo = std::min(margin, 0.5 * travel), hi = std::max(lo, travel - margin);
  const double clamped = std::min(hi, std::max(lo, std::isfinite(target) ? target : lo));
  return static_cast<int32_t>(std::lround(clamped * steps_per_metre));
}

void axisMove(int32_t goal, int32_t from, uint32_t& steps, int8_t& direction) {
  const long delta = static_cast<long>(goal) - static_cast<long>(from);
  steps = static_cast<uint32_t>(std::labs(delta));
  direction = delta > 0 ? 1 : (delta < 0 ? -1 : 0);
}

}  // namespace

ManipulatorCommandOut ManipulatorCommander::command(const ManipulatorRequest& request,
                                                    int32_t horizontal_steps, int32_t vertical_steps,
                                                    bool busy) {
  // Standing still, the controller's target is where it stands.
  if (!busy) have_goal_ = false;
  const int32_t from_h = have_goal_ ? goal_[0] : horizontal_steps;
  const int32_t from_v = have_goal_ ? goal_[1] : vertical_steps;
  ManipulatorCommandOut out;
  out.vacuum = request.vacuum;
  out.brush = request.brush;
  out.max_speed = request.max_speed;
  const bool fresh = !have_sequence_ || request.sequence != last_sequence_;
  have_sequence_ = true;
  last_sequence_ = request.sequence;
  if (!fresh) return out;  // keep-alive
  switch (request.action) {
    case ManipulatorRequest::kMoveTo: {
      const int32_t gh = axisGoal(request.horizontal, axes_.horizontal_travel, axes_.switch_margin,
                                  axes_.horizontal_steps_per_metre);
      const int32_t gv = axisGoal(request.vertical, axes_.vertical_travel, axes_.switch_margin,
                                  axes_.vertical_steps_per_metre);
      axisMove(gh, from_h, out.horizontal_steps, out.horizontal_direction);
      axisMove(gv, from_v, out.vertical_steps, out.vertical_direction);
      if (out.horizontal_steps > 0 || out.vertical_steps > 0) {
        out.action = ManipulatorCommandOut::kMove;
        goal_[0] = gh;
        goal_[1] = gv;
        have_goal_ = true;
      }
      break;
    }
    case ManipulatorRequest::kHome:
      out.action = ManipulatorCommandOut::kHome;
      have_goal_ = false;
      break;
    case ManipulatorRequest::kStop:
      out.action = ManipulatorCommandOut::kStop;  // it stops where it can: position once idle
      have_goal_ = false;
      break;
    default: break;
  }
  return out;
}

}  // namespace task
}  // namespace cotton_rover
