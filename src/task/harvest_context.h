#pragma once
// The harvest machine's shared data and the helpers its states use (internal to src/task).

#include <algorithm>
#include <cmath>
#include <memory>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "cotton_rover/task/boll_memory.h"
#include "cotton_rover/task/harvest.h"

namespace cotton_rover {
namespace task {

/// The boll being worked on (copied, so a pruned track cannot pull it away).
struct PickTarget {
  uint32_t id = 0;
  double along = 0.0, horizontal = 0.0, vertical = 0.0;
};

struct HarvestContext {
  explicit HarvestContext(const HarvestParams& p) : params(p), memory(p) {}

  HarvestParams params;
  HarvestInputs in;
  BollMemory memory;
  double now = 0.0;

  // Outputs of this tick.
  ManipulatorRequest manip;
  std::optional<NavigationRequest> nav_out;
  std::vector<HarvestEvent> events;

  // Arm command tracking.
  bool arm_move_pending = false;  ///< a MOVE_TO has not been seen finished
  double arm_target_h = 0.0, arm_target_v = 0.0;
  double arm_cmd_time = -std::numeric_limits<double>::infinity();
  double home_cmd_time = -std::numeric_limits<double>::infinity();
  double vacuum_on_since = std::numeric_limits<double>::quiet_NaN();

  // Navigation command tracking.
  std::optional<NavigationRequest> last_nav;
  double nav_cmd_time = -std::numeric_limits<double>::infinity();

  // Task state.
  std::optional<PickTarget> target;
  double creep_distance = 0.0;
  double motion_end = -std::numeric_limits<double>::infinity();  ///< rover last stopped [s]
  /// Path progress when FOLLOW paused for a boll (NaN once the rover creeps or follows again):
  /// what the rover rolls while stopping widens max_creep_back, for it was not the task's choice.
  double pause_progress = std::numeric_limits<double>::quiet_NaN();
  double harvest_since = -std::numeric_limits<double>::infinity();  ///< HARVEST entered [s]

  // Operator requests (consumed by the states).
  bool start_requested = false, stop_requested = false, reset_requested = false;
  bool start_waiting = false;  ///< a start made before the first manipulator status
  bool estop = false;
  bool rehome = false;  ///< a fault may have cost the axes their position: HOMING must home
  std::string fault;

  // Hose evidence: the attempts a hose count may belong to, oldest first.  An attempt is open
  // from its EXTEND until hose_grace after its retract (a boll reaches the sensor a transit
  // time after the dwell, when the next attempt may have begun).
  struct HoseWindow {
    uint32_t id = 0;
    double until = std::numeric_limits<double>::infinity();
    bool counted = false;  ///< a hose count was attributed to it
  };
  std::vector<HoseWindow> hose_windows;
  /// The attempt a hose count now belongs to: the oldest open one without a count, else the
  /// newest open one; nullptr outside every attempt.
  HoseWindow* hoseWindowNow() {
    hose_windows.erase(std::remove_if(hose_windows.begin(), hose_windows.end(),
                                      [&](const HoseWindow& w) { return now > w.until; }),
                       hose_windows.end());
    for (auto& w : hose_windows)
      if (!w.counted) return &w;
    return hose_windows.empty() ? nullptr : &hose_windows.back();
  }
  uint32_t hose_seen = 0;  ///< manipulator hose_count already accounted for
  int gone_without_count = 0;  ///< bolls in a row that left their place without a hose count
  bool hose_warned = false;
  bool hose_seen_valid = false;

  // Counters (HarvestStatus).
  uint32_t detected = 0, attempted = 0, picked = 0, failed = 0, dropped = 0, uncertain = 0;
  double distance = 0.0;
  double started_at = std::numeric_limits<double>::quiet_NaN();
  double elapsed = 0.0;
  double last_progress = std::numeric_limits<double>::quiet_NaN();

  void event(HarvestEvent::Type type, uint32_t id, std::string text) {
    events.push_back({type, now, id, std::move(text)});
  }

  // ---- manipulator
  /// New MOVE_TO (clamped to the travel); keeps the tool flags.
  void moveTo(double h, double v) {
    if (!std::isfinite(h) || !std::isfinite(v)) return;
    h = std::clamp(h, 0.0, 0.599);  // inside the travel (0.60 m), rounding included
    v = std::clamp(v, 0.0, 1.899);  // (1.90 m)
    manip.action = ManipulatorRequest::kMoveTo;
    manip.horizontal = h;
    manip.vertical = v;
    manip.max_speed = params.manipulator_speed;
    ++manip.sequence;
    arm_move_pending = true;
    arm_target_h = h;
    arm_target_v = v;
    arm_cmd_time = now;
  }
  void home() {
    manip.action = ManipulatorRequest::kHome;
    manip.max_speed = 0.0;
    ++manip.sequence;
    arm_move_pending = false;
    home_cmd_time = arm_cmd_time = now;
  }
  void stopArm() {
    manip.action = ManipulatorRequest::kStop;
    ++manip.sequence;
    arm_move_pending = false;
    arm_cmd_time = now;
  }
  void setTools(bool vacuum, bool brush) {
    if (vacuum && !manip.vacuum) vacuum_on_since = now;
    if (!vacuum) vacuum_on_since = std::numeric_limits<double>::quiet_NaN();
    manip.vacuum = vacuum;
    manip.brush = brush;
  }
  bool armAt(double h, double v) const {
    return in.manip.valid && std::fabs(in.manip.horizontal - h) <= params.position_tolerance &&
           std::fabs(in.manip.vertical - v) <= params.position_tolerance;
  }
  /// The last MOVE_TO has arrived (updates the tracking).
  bool moveDone() {
    if (arm_move_pending && !in.manip.busy && armAt(arm_target_h, arm_target_v))
      arm_move_pending = false;
    return !arm_move_pending && !in.manip.busy;
  }
  /// No move outstanding and a status newer than the last arm command: a new MOVE_TO may be
  /// issued (one arm action per tick at most, each judged on a status that saw it).
  bool armIdle() { return in.manip.valid && in.manip.stamp > arm_cmd_time && moveDone(); }
  /// Where the arm will be: the pending MOVE_TO target, else its position [m].
  double planH() const { return arm_move_pending ? arm_target_h : in.manip.horizontal; }
  double planV() const { return arm_move_pending ? arm_target_v : in.manip.vertical; }
  /// Time to move an axis by d [m] (trapezoidal profile).
  double axisTime(double d) const {
    d = std::fabs(d);
    const double vmax = params.manipulator_speed, a = params.manipulator_acceleration;
    return d <= vmax * vmax / a ? 2.0 * std::sqrt(d / a) : d / vmax + vmax / a;
  }

  // ---- navigation
  void sendNav(NavigationRequest::Command cmd, double distance = 0.0, double max_speed = 0.0) {
    NavigationRequest r;
    r.command = cmd;
    r.creep_distance = std::isfinite(distance) ? distance : 0.0;
    r.max_speed = max_speed;
    nav_out = r;
    last_nav = r;
    nav_cmd_time = now;
  }
  NavState navState() const { return in.nav.state; }
  bool roverStanding() const {
    const NavState s = in.nav.state;
    return s == NavState::kIdle || s == NavState::kPaused || s == NavState::kCreepDone ||
           s == NavState::kFinished;
  }
  double progress() const { return memory.progressNow(); }
  /// Standing state and the progress still for standstill_time (PAUSED is reported at once,
  /// while the rover still rolls to a stop).
  bool roverStill() const {
    if (!roverStanding()) return false;
    if (params.standstill_time <= 0.0) return true;
    return memory.progressSpan(now - params.standstill_time, now) <= params.standstill_tolerance;
  }
  /// A frame captured after the rover last stopped (plus frame_settle) has arrived.
  bool frameFresh() const { return memory.lastFrameStamp() >= motion_end + params.frame_settle; }

  // ---- picking helpers
  /// Nozzle depth for a path through along [a, b] and heights [va, vb] that touches no other
  /// boll and stays `standoff` short of the target.
  double clearDepth(double a, double b, double va, double vb, const PickTarget& t) const {
    const double d = std::min(memory.clearDepth(a, b, va, vb, t.id), t.horizontal - params.standoff);
    return std::clamp(d, 0.0, std::max(0.0, t.horizontal));
  }
  /// A candidate other than `except` lies within vacuum_hold_distance along x.
  bool candidateNear(uint32_t except) const {
    for (const auto* r : memory.candidates())
      if (r->id != except && std::fabs(memory.relativeX(*r)) <= params.vacuum_hold_distance)
        return true;
    return false;
  }
};

/// The nested HARVEST machine (LOOK, FOLLOW, CREEP, MOVE_VERTICAL, PICK); harvest_states.cpp.
std::unique_ptr<StateMachine<HarvestContext>> buildHarvest(const HarvestParams& params);

/// Top-level machine (IDLE, HOMING, HARVEST, FINISHED, FAULT); `harvest` receives the nested
/// HARVEST machine.  Built even when invalid: check errors().
std::unique_ptr<StateMachine<HarvestContext>> buildHarvestMachine(
    const HarvestParams& params, StateMachine<HarvestContext>** harvest);

/// Why the task cannot run now ("" = fine).  `harvesting`: navigation, localisation and
/// detection count too; `ignored_faults`: manipulator FAULT_* bits not counted;
/// `nav_fault_ok`: navigation in FAULT is not counted (a reset clears it with STOP).
std::string harvestFaultReason(const HarvestContext& c, bool harvesting, uint16_t ignored_faults,
                               bool nav_fault_ok);

}  // namespace task
}  // namespace cotton_rover
