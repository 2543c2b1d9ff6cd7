#pragma once
/// @file manipulator_commander.h
/// Turns the harvest task's ManipulatorRequest (absolute targets in metres, repeated every tick,
/// a sequence number per new action) into the manipulator controller's command (the paper's
/// steps + direction per axis, relative to the reported position), exactly once per sequence;
/// every other tick it is the keep-alive (ACTION_NONE with vacuum and brush).  Used by the
/// harvest node (ManipulatorCommand) and the lock-step evaluation (sim::ManipulatorCommandInput).
#include <cstdint>

#include "cotton_rover/common/params.h"
#include "cotton_rover/task/harvest.h"

namespace cotton_rover {
namespace task {

/// Axis scaling of the controller.
struct ManipulatorAxes {
  double horizontal_steps_per_metre = 400.0 / (20 * 0.003);  ///< 400 steps/rev, 20 teeth, 3 mm belt
  double vertical_steps_per_metre = 400.0 / (20 * 0.003);
  double horizontal_travel = 0.60;  ///< [m]
  double vertical_travel = 1.90;    ///< [m]
  double switch_margin = 0.004;     ///< targets stay this far inside the limit switches [m]

  template <class V>
  void visit(V& v) {
    v.number("horizontal_steps_per_metre", horizontal_steps_per_metre, 1.0, 1e6, "steps/m",
             "horizontal axis steps per metre of belt (400 steps/rev / (20 teeth x 3 mm))");
    v.number("vertical_steps_per_metre", vertical_steps_per_metre, 1.0, 1e6, "steps/m",
             "vertical axis steps per metre of belt");
    v.number("horizontal_travel", horizontal_travel, 0.05, 5.0, "m", "horizontal travel (paper: 0.60 used)");
    v.number("vertical_travel", vertical_travel, 0.05, 5.0, "m", "vertical travel (paper: 1.90 used)");
    v.number("switch_margin", switch_margin, 0.0, 0.05, "m",
             "targets stay this far inside the limit switches: a move onto a switch is a LIMIT fault");
  }
  std::vector<std::string> validate() const { return common::validateParams(*this); }
};

/// cotton_rover/ManipulatorCommand without the header.
struct ManipulatorCommandOut {
  enum Action : uint8_t { kNone = 0, kMove = 1, kHome = 2, kStop = 3 };
  uint8_t action = kNone;
  uint32_t horizontal_steps = 0;
  int8_t horizontal_direction = 0;  ///< +1 extend, -1 retract
  uint32_t vertical_steps = 0;
  int8_t vertical_direction = 0;    ///< +1 up, -1 down
  double max_speed = 0.0;           ///< [m/s], 0 = controller default
  bool vacuum = false;
  bool brush = false;
};

class ManipulatorCommander {
 public:
  explicit ManipulatorCommander(const ManipulatorAxes& axes) : axes_(axes) {}

  /// The command for this tick.  `horizontal_steps` / `vertical_steps` / `busy`: what the
  /// controller reports.  The controller adds a move to its current target (ManipulatorCore), so
  /// the steps are counted from the target last commanded while the axes are busy, and from the
  /// reported position once they stand still.  A MOVE_TO target is clamped to the travel less `switch_margin` at both
  /// ends (the firmware faults on a switch it did not expect); a new sequence whose move is zero
  /// steps on both axes is sent as the keep-alive.
  ManipulatorCommandOut command(const ManipulatorRequest& request, int32_t horizontal_steps,
                                int32_t vertical_steps, bool busy);

  /// Forget the sequence seen last (the controller restarted: the next request counts as new).
  void reset() {
    have_sequence_ = false;
    have_goal_ = false;
  }

 private:
  ManipulatorAxes axes_;
  bool have_sequence_ = false;
  uint32_t last_sequence_ = 0;
  bool have_goal_ = false;  // goal_ is the controller's target (a move was sent, not yet idle)
  int32_t goal_[2] = {0, 0};
};

}  // namespace task
}  // namespace cotton_rover
