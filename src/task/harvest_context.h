#pragma once
// The harvest machine's shared data and the helpers its states use (internal to src/task).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "cotton_rover/task/boll_memory.h"
#include "cotton_rover/task/harvest.h"

namespace cotton_rover {
namespace task {

/// Metres with three decimals, for event texts.
inline std::string mm(double metres) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3f", metres);
  return buf;
}

/// The boll being worked on (copied, so a pruned track cannot pull it away).  Until its pick
/// starts (`locked`) its h and v follow the rover's motion (motion_compensation), or it takes
/// its record's newest place (refresh_target).
struct PickTarget {
  uint32_t id = 0;
  double along = 0.0, horizontal = 0.0, vertical = 0.0;
  bool has_odom = false;
  Eigen::Vector3d odom = Eigen::Vector3d::Zero();  ///< its place in odom (BollRecord::odom)
  bool locked = false;  ///< the extension was commanded: the place stays as it was aimed at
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
  uint32_t detected = 0, attempted = 0, picked = 0, failed = 0, uncertain = 0;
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
  /// The speed cap while following in the harvest: follow_speed, or 0.3 m/s when that is 0
  /// (a RESUME needs a value to replace a crawl's slower cap).
  double followCap() const { return params.follow_speed > 0.0 ? params.follow_speed : 0.3; }
  /// Never chase this boll again: it is `behind` [m] behind the nozzle, out of the creep's reach.
  /// (evaluate harvest tells the reach causes apart by this text.)
  void skipBehind(uint32_t id, double behind) {
    memory.markSkipped(id);
    event(HarvestEvent::kBollSkipped, id, "boll " + std::to_string(id) + " skipped: " + mm(behind) + " m behind");
  }
  /// The rover may be moving or about to: following or creeping, or the last command sent was
  /// FOLLOW / RESUME / CREEP (the status may not show it yet: a PAUSE must still go out).
  bool roverMayMove() const {
    const NavState s = in.nav.state;
    if (s == NavState::kFollowing || s == NavState::kCreeping) return true;
    if (!last_nav) return false;
    const auto cmd = last_nav->command;
    return cmd == NavigationRequest::kFollow || cmd == NavigationRequest::kResume || cmd == NavigationRequest::kCreep;
  }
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

inline PickTarget targetOf(const BollRecord& r) {
  return {r.id, r.along, r.horizontal, r.vertical, r.has_odom, r.odom, false};
}

inline std::string bollText(const PickTarget& t, double x) {
  return "boll " + std::to_string(t.id) + " (x " + mm(x) + ", h " + mm(t.horizontal) + ", v " +
         mm(t.vertical) + " m)";
}

/// Arm moves through waypoints, each issued once the arm is idle (a MOVE_TO only follows a
/// finished move); after a pause the current waypoint is issued again.
class Waypoints {
 public:
  void set(std::vector<std::pair<double, double>> points) {
    points_ = std::move(points);
    next_ = 0;
    issued_ = false;
  }
  /// Drive the moves; true once the last waypoint has arrived.
  bool tick(HarvestContext& c) {
    if (issued_ && c.moveDone()) {
      issued_ = false;
      ++next_;
    }
    if (!issued_ && next_ < points_.size() && c.armIdle()) {
      c.moveTo(points_[next_].first, points_[next_].second);
      issued_ = true;
    }
    return next_ >= points_.size() && c.armIdle();
  }
  void interrupted() { issued_ = false; }  // the pause stopped the arm: issue again
  /// Estimated time until the last waypoint arrives, from where the arm is [s].
  double remainingTime(const HarvestContext& c) const {
    double h = c.in.manip.horizontal, v = c.in.manip.vertical, t = 0.0;
    for (size_t k = next_; k < points_.size(); ++k) {
      t += std::max(c.axisTime(points_[k].first - h), c.axisTime(points_[k].second - v));
      h = points_[k].first;
      v = points_[k].second;
    }
    return t;
  }
  /// The last waypoint has been issued (it may still be moving).
  bool lastIssued() const { return next_ >= points_.size() || (issued_ && next_ + 1 == points_.size()); }

 private:
  std::vector<std::pair<double, double>> points_;
  size_t next_ = 0;
  bool issued_ = false;
};

/// A path from the arm's position to (h, v) that never goes deeper than `h` where it changes
/// height: retract first if the arm is deeper.
inline std::vector<std::pair<double, double>> safePath(const HarvestContext& c, double h, double v) {
  std::vector<std::pair<double, double>> pts;
  if (c.planH() > h + c.params.position_tolerance) pts.emplace_back(h, c.planV());
  pts.emplace_back(h, v);
  return pts;
}

/// The bookkeeping of a pick attempt on c.target, shared by PICK and CRAWL: it begins (event,
/// the attempt's hose window), the nozzle engages the boll (attempted, the boll's attempt
/// count), the nozzle is off the boll (verification starts, the hose window closes after
/// hose_grace).  harvest_states.cpp.
void beginPick(HarvestContext& c);
void engagePick(HarvestContext& c);
/// `verify` false: the nozzle never engaged (a crawl that missed its boll): the hose window
/// closes, nothing is verified.
void endPick(HarvestContext& c, bool verify = true);

/// retarget_distance (> 0, the pose inputs there): during the extension and the dwell the aimed
/// boll's place in odom is re-expressed through the pose now; when it is more than
/// retarget_distance from the arm's goal in h or v, c.target takes it and a MOVE_TO follows,
/// only from an arm standing at its last goal (armIdle: never composed with a move in flight).
/// True if one was sent.
bool retarget(HarvestContext& c);
/// retarget(); how far the re-aim moved the arm's goal [m] (0: none was sent).  The dwells start
/// over after one beyond engage_distance: the nozzle was not on the boll.
double retargetOff(HarvestContext& c);

/// CRAWL (mode crawl): pick the bolls as they pass the nozzle while the rover moves;
/// harvest_crawl.cpp.
std::unique_ptr<State<HarvestContext>> makeCrawlState(const HarvestParams& params);

/// The nested HARVEST machine (LOOK, FOLLOW, CRAWL, CREEP, MOVE_VERTICAL, PICK); harvest_states.cpp.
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
