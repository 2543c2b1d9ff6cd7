// HARVEST/CRAWL (harvest mode "crawl"): the rover keeps following the row at a speed set from
// the bolls ahead while the arm picks each one as it passes the nozzle plane.  Boll positions
// are row coordinates (BollMemory: along - progress), so the rover's motion is compensated from
// the navigation progress (odometry); the nozzle has no along axis, so the rover's speed is
// what brings a boll to it.  Per boll: PREP (the nozzle to the boll's height, a standoff short
// of it that clears the other bolls the nozzle passes), EXTEND once the boll is a lead time
// ahead, DWELL while the rover crawls at crawl_dwell_speed, RETRACT, then the next.  A boll the
// crawl cannot take (passed, or left behind by a failed pick) falls back to stop and creep:
// the rover stops and LOOK creeps back to it.  docs/harvest.md explains the parameters.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <set>
#include <string>

#include "harvest_context.h"

namespace cotton_rover {
namespace task {

namespace {

using Opt = std::optional<Outcome>;
using Nav = NavigationRequest;

class CrawlState : public State<HarvestContext> {
 public:
  explicit CrawlState(const HarvestParams&)
      : State<HarvestContext>("CRAWL", {"clear", "stopped", "finished", "fault"}) {}

  void onEnter(HarvestContext& c, double) override {
    phase_ = kSelect;
    c.target.reset();
    c.pause_progress = std::numeric_limits<double>::quiet_NaN();
    commanded_ = std::numeric_limits<double>::quiet_NaN();
    stopping_ = false;
    missed_.clear();
  }

  Opt tick(HarvestContext& c, double now) override {
    const HarvestParams& p = c.params;
    const NavState ns = c.navState();
    c.moveDone();
    if (ns == NavState::kFault) return Outcome("fault", "navigation in FAULT while crawling");
    if (ns == NavState::kIdle) return Outcome("clear", "navigation idle: follow the path again");
    if (stopping_) {  // the fallback: wait until the rover stands, then LOOK creeps back
      if (c.roverStill()) {
        c.motion_end = std::min(now, c.memory.stillSince(p.standstill_tolerance));
        return Outcome("stopped", reason_);
      }
      if (ns == NavState::kFollowing && now - c.nav_cmd_time > p.nav_ack_timeout) c.sendNav(Nav::kPause);
      if (now - phase_since_ > p.pause_timeout)
        return Outcome("fault", "rover did not stop within " + mm(p.pause_timeout) + " s of PAUSE");
      return std::nullopt;
    }
    if ((phase_ == kPrep || phase_ == kExtend || phase_ == kDwell || phase_ == kRetry) && !targetValid(c)) {
      // Settled meanwhile (sucked in with a neighbour, given up): back off, take the next.
      if (phase_ == kPrep) {
        c.target.reset();
        phase_ = kSelect;
      } else {
        startRetract(c, now, false);
      }
    }
    switch (phase_) {
      case kSelect: return select(c, now);
      case kPrep: return prep(c, now);
      case kExtend: return extend(c, now);
      case kDwell: return dwell(c, now);
      case kRetry: return retry(c, now);
      case kRetract: return retract(c, now);
    }
    return std::nullopt;
  }

  void onPause(HarvestContext&, double) override { path_.interrupted(); }
  void onResume(HarvestContext& c, double now) override {
    commanded_ = std::numeric_limits<double>::quiet_NaN();  // the pause stopped the rover: send again
    if (phase_ == kExtend || phase_ == kDwell || phase_ == kRetry)
      startRetract(c, now, phase_ == kDwell);  // the boll has moved on
  }

 private:
  enum Phase { kSelect, kPrep, kExtend, kDwell, kRetry, kRetract };

  bool targetValid(const HarvestContext& c) const {
    if (!c.target) return false;
    const BollRecord* r = c.memory.find(c.target->id);
    return r && (r->status == BollRecord::Status::kCandidate || phase_ == kRetract);
  }
  double relX(const HarvestContext& c) const { return c.target->along - c.progress(); }
  /// Measured rover speed along the path over the last 0.25 s [m/s].
  double roverSpeed(const HarvestContext& c) const {
    const double a = c.memory.progressAt(c.now - 0.25), b = c.progress();
    return std::isfinite(a) && std::isfinite(b) ? std::max(0.0, (b - a) / 0.25) : 0.0;
  }
  /// Where the extension towards the target should start (x of the boll) and how long it takes.
  double extendTime(const HarvestContext& c) const {
    return c.axisTime(c.target->horizontal - c.planH()) + c.params.crawl_latency;
  }
  /// The boll's x at which the extension starts: it arrives as the boll is crawl_engage_lead
  /// ahead (the nozzle then engages it as it passes, not while it is still coming).
  double triggerX(const HarvestContext& c) const {
    return c.params.crawl_engage_lead + roverSpeed(c) * extendTime(c);
  }

  /// The rover's speed: below crawl_min_speed it stands (PAUSE); otherwise it follows at `v`.
  /// A command is sent when the wanted speed changes (10 %, at most every 0.2 s) or the
  /// navigation state does not show the last one.
  void setSpeed(HarvestContext& c, double v) {
    const HarvestParams& p = c.params;
    const NavState ns = c.navState();
    // Once the target is at the nozzle, the bolls behind it set how fast the rover may go on.
    if (c.target && phase_ != kPrep) v = std::min(v, queueSpeed(c));
    const bool stand = !(v >= p.crawl_min_speed) || v <= 0.0;
    v = stand ? 0.0 : std::min(v, c.followCap());
    const bool stale = c.now - c.nav_cmd_time > p.nav_ack_timeout;
    if (stand) {
      if (ns == NavState::kFollowing && (commanded_ != 0.0 || stale)) {
        c.sendNav(Nav::kPause);
        commanded_ = 0.0;
      }
      return;
    }
    const bool moving = ns == NavState::kFollowing;
    const bool standing = ns == NavState::kPaused || ns == NavState::kCreepDone;
    if (standing && (!(commanded_ > 0.0) || stale)) {
      c.sendNav(Nav::kResume, 0.0, v);
      commanded_ = v;
    } else if (moving && (!std::isfinite(commanded_) || commanded_ == 0.0 ||
                          (std::fabs(v - commanded_) > 0.1 * commanded_ + 0.003 && c.now - c.nav_cmd_time >= 0.2))) {
      c.sendNav(Nav::kResume, 0.0, v);
      commanded_ = v;
    }
  }

  /// How long the arm is still busy with the target: what is left of its extension, dwell and
  /// the back-off [s].
  double busyTime(const HarvestContext& c) const {
    const HarvestParams& p = c.params;
    const double back = c.axisTime(p.standoff);
    const double ext = c.axisTime(c.target->horizontal - c.in.manip.horizontal) + p.crawl_latency;
    const double in_phase = c.now - phase_since_;
    switch (phase_) {
      case kExtend: return ext + p.dwell_time + back;
      case kDwell: return std::max(0.0, p.dwell_time - in_phase) + back;
      case kRetry: return back + ext + p.dwell_time + back;
      case kRetract: return back;
      case kPrep:
      case kSelect: return 0.0;  // not used: the queue limits the speed once the target is at the nozzle
    }
    return 0.0;
  }

  /// The fastest speed at which every boll beyond the target still finds the arm ready when it
  /// comes to the nozzle (each as if it were next): a boll close behind the target stops the
  /// rover while the arm finishes the target, instead of being carried past.  (Bolls nearer
  /// than the target pass first; the ones the order leaves go to the fallback.)
  double queueSpeed(const HarvestContext& c) const {
    const HarvestParams& p = c.params;
    const double busy = busyTime(c);
    const double x_target = relX(c);
    double v = std::numeric_limits<double>::infinity();
    for (const auto* r : c.memory.candidates()) {
      if (r->id == c.target->id || missed_.count(r->id)) continue;
      const double x = c.memory.relativeX(*r);
      if (x <= x_target || x > p.crawl_lookahead) continue;
      const double move = std::max(c.axisTime(r->vertical - c.target->vertical),
                                   c.axisTime(r->horizontal - c.target->horizontal));
      const double t = busy + move + c.axisTime(p.standoff) + p.crawl_latency;
      v = std::min(v, std::max(0.0, x - p.crawl_engage_lead) / t);
    }
    return v;
  }

  /// The speed that brings the target to the extension point as the arm gets ready there.
  double approachSpeed(const HarvestContext& c, double arm_time) const {
    const HarvestParams& p = c.params;
    // What the rover still rolls while its speed settles counts as covered already.
    const double d = std::max(0.0, relX(c) - triggerX(c) - roverSpeed(c) * p.crawl_stop_lag);
    double v = p.crawl_dwell_speed + d / p.crawl_approach_time;
    if (arm_time > 0.0) v = std::min(v, d / arm_time);
    return v;
  }

  /// The speed while the nozzle is on a boll: the dwell speed, or standing if the rover stands
  /// already with the boll at the nozzle (starting again would cost the dead band for nothing).
  double dwellSpeed(const HarvestContext& c) const {
    const bool following = c.navState() == NavState::kFollowing;
    return following || relX(c) > c.params.crawl_engage_lead ? c.params.crawl_dwell_speed : 0.0;
  }

  Opt select(HarvestContext& c, double now) {
    const HarvestParams& p = c.params;
    const auto cands = c.memory.candidates();
    const double arm_h = c.planH(), arm_v = c.planV();
    const BollRecord* front = nullptr;
    double passed_min = std::numeric_limits<double>::infinity();  // rearmost passed candidate
    uint32_t passed_id = 0;
    bool ahead_any = false;
    for (const auto* r : cands) {
      const double x = c.memory.relativeX(*r);
      if (x < -p.max_creep_back) {
        c.skipBehind(r->id, -x);
        continue;
      }
      if (x > p.crawl_lookahead) continue;
      if (x < -p.along_tolerance || missed_.count(r->id)) {
        if (x < passed_min) {
          passed_min = x;
          passed_id = r->id;
        }
        continue;
      }
      ahead_any = true;
      if (!front || x < c.memory.relativeX(*front)) front = r;
    }
    // A boll the crawl left behind: stop and let LOOK creep back before it is out of reach.
    const bool passed = std::isfinite(passed_min);
    if (passed && (!ahead_any || passed_min <= -p.crawl_fallback_behind)) {
      startStop(c, now, "boll " + std::to_string(passed_id) + " " + mm(-passed_min) +
                            " m behind the nozzle: stop and creep back");
      return std::nullopt;
    }
    if (c.navState() == NavState::kFinished) return Outcome("finished", "path finished while crawling");
    if (!front) {
      if (c.memory.maturing(-p.along_tolerance, p.crawl_lookahead)) {  // the next frame may make it one
        setSpeed(c, p.crawl_dwell_speed);
        return std::nullopt;
      }
      c.setTools(false, false);
      return Outcome("clear", "no candidate within " + mm(p.crawl_lookahead) + " m ahead");
    }
    // Among the bolls close behind the frontmost, the quickest for the arm first.
    const double x0 = c.memory.relativeX(*front);
    const BollRecord* best = nullptr;
    double best_cost = 0.0;
    for (const auto* r : cands) {
      const double x = c.memory.relativeX(*r);
      if (x < -p.along_tolerance || x > x0 + p.crawl_cluster || missed_.count(r->id)) continue;
      const double cost = std::max(c.axisTime(r->vertical - arm_v), c.axisTime(r->horizontal - arm_h));
      if (!best || cost < best_cost) {
        best = r;
        best_cost = cost;
      }
    }
    c.target = targetOf(*best);
    // PREP: to the boll's height at a depth that clears what the nozzle passes on the way.
    const double s = c.progress();
    const double to_go = std::max(0.0, c.memory.relativeX(*best));
    const double depth = c.clearDepth(s, s + to_go, arm_v, c.target->vertical, *c.target);
    path_.set(safePath(c, depth, c.target->vertical));
    c.setTools(true, p.brush);  // the vacuum builds up on the way
    phase_ = kPrep;
    phase_since_ = now;
    return prep(c, now);
  }

  Opt prep(HarvestContext& c, double now) {
    const HarvestParams& p = c.params;
    const bool ready = path_.tick(c);
    const double x = relX(c);
    if (x < -p.along_tolerance) {  // passed before the arm was ready: the fallback takes it
      missed(c, now, "passed the nozzle before the arm was ready");
      return std::nullopt;
    }
    if (c.navState() == NavState::kFinished && x > triggerX(c)) {  // the rover cannot bring it closer
      c.target.reset();
      phase_ = kSelect;
      return Outcome("finished", "path finished while crawling");
    }
    if (ready && x <= triggerX(c)) {
      c.moveTo(c.target->horizontal, c.target->vertical);
      beginPick(c);
      phase_ = kExtend;
      phase_since_ = now;
      setSpeed(c, dwellSpeed(c));
      return std::nullopt;
    }
    if (now - phase_since_ > p.creep_timeout) {  // a guard: the target never came (stop and look)
      missed(c, now, "did not come to the nozzle within creep_timeout");
      return std::nullopt;
    }
    if (!ready && now - phase_since_ > p.move_timeout)
      return Outcome("fault", "arm did not reach the crawl's standoff within " + mm(p.move_timeout) + " s");
    setSpeed(c, approachSpeed(c, ready ? 0.0 : path_.remainingTime(c) + p.crawl_latency));
    return std::nullopt;
  }

  Opt extend(HarvestContext& c, double now) {
    const HarvestParams& p = c.params;
    retarget(c);
    const double dh = c.in.manip.horizontal - c.target->horizontal;
    const double dv = c.in.manip.vertical - c.target->vertical;
    const double x = relX(c);
    if (std::sqrt(dh * dh + dv * dv) <= p.engage_distance && std::fabs(x) <= p.engage_distance) {
      engagePick(c);
      phase_ = kDwell;
      phase_since_ = now;
    } else if (x < -p.engage_distance) {
      c.event(HarvestEvent::kPickFailed, c.target->id,
              bollText(*c.target, x) + " passed before the nozzle engaged it");
      missed_.insert(c.target->id);
      startRetract(c, now, false);  // the nozzle never engaged: nothing to verify
      return std::nullopt;
    } else if (now - phase_since_ > p.move_timeout) {
      return Outcome("fault", "extension onto " + bollText(*c.target, x) + " took over " + mm(p.move_timeout) + " s");
    }
    setSpeed(c, dwellSpeed(c));
    return std::nullopt;
  }

  Opt dwell(HarvestContext& c, double now) {
    const HarvestParams& p = c.params;
    if (retargetOff(c) > p.engage_distance) phase_since_ = now;  // the nozzle was off the boll: dwell anew
    const double x = relX(c);
    const bool built = std::isfinite(c.vacuum_on_since) && now - c.vacuum_on_since >= p.vacuum_build_time;
    if (x < -p.engage_distance) {  // gone past the nozzle
      startRetract(c, now, true);
      return std::nullopt;
    }
    if (now - phase_since_ < p.dwell_time || !built) {
      setSpeed(c, dwellSpeed(c));
      return std::nullopt;
    }
    // The hose sensor's verdict comes a transit time after the pull: wait a little for it, and
    // without it try again at once while the boll is still at the nozzle (the rover stands),
    // instead of creeping back to it later.
    const BollRecord* r = c.memory.find(c.target->id);
    const bool in_hose = r && r->hose_evidence;
    if (p.hose_sensor && !in_hose && p.crawl_retry_in_place) {
      if (now - phase_since_ < p.dwell_time + p.crawl_hose_wait) {
        setSpeed(c, dwellSpeed(c));
        return std::nullopt;
      }
      if (r && r->attempts < p.max_attempts && std::fabs(x) <= 0.5 * p.engage_distance) {
        c.event(HarvestEvent::kPickFailed, c.target->id,
                bollText(*c.target, x) + " not in the hose: trying again in place");
        endPick(c, false);  // this attempt is over; the next one opens its own hose window
        setSpeed(c, 0.0);
        const double s = c.progress();
        const double v = c.target->vertical;
        path_.set({{c.clearDepth(s, s, v, v, *c.target), v}});
        phase_ = kRetry;
        phase_since_ = now;
        return std::nullopt;
      }
    }
    startRetract(c, now, true);
    return std::nullopt;
  }

  /// Off the boll (the simulator, like a real nozzle, engages afresh only after leaving it),
  /// then onto it again: a new attempt.
  Opt retry(HarvestContext& c, double now) {
    const HarvestParams& p = c.params;
    setSpeed(c, 0.0);
    if (!path_.tick(c)) {
      if (now - phase_since_ > p.move_timeout) return Outcome("fault", "crawl retry: the arm did not back off in time");
      return std::nullopt;
    }
    c.moveTo(c.target->horizontal, c.target->vertical);
    beginPick(c);
    phase_ = kExtend;
    phase_since_ = now;
    return std::nullopt;
  }

  /// `verify`: the nozzle engaged the boll (a dwell), so its verification follows the retract.
  void startRetract(HarvestContext& c, double now, bool verify) {
    const HarvestParams& p = c.params;
    const bool hold = p.keep_vacuum_on && c.candidateNear(c.target->id);
    c.setTools(hold, hold && p.brush);
    const double s = c.progress();
    const double v = c.target->vertical;
    const double h = p.retract_policy == "home" ? 0.0 : c.clearDepth(s, s, v, v, *c.target);
    path_.set({{h, v}});
    engaged_ = verify;
    phase_ = kRetract;
    phase_since_ = now;
  }

  Opt retract(HarvestContext& c, double now) {
    const HarvestParams& p = c.params;
    const bool done = path_.tick(c);
    const bool clear = path_.lastIssued() && c.target->horizontal - c.in.manip.horizontal >= p.retract_clear;
    if (done || clear) {
      endPick(c, engaged_);
      c.target.reset();
      phase_ = kSelect;
      return select(c, now);
    }
    if (now - phase_since_ > p.move_timeout) return Outcome("fault", "crawl retract took over " + mm(p.move_timeout) + " s");
    setSpeed(c, p.crawl_dwell_speed);
    return std::nullopt;
  }

  void missed(HarvestContext& c, double now, const std::string& why) {
    c.event(HarvestEvent::kPickFailed, c.target->id, bollText(*c.target, relX(c)) + " " + why);
    missed_.insert(c.target->id);
    c.target.reset();
    phase_ = kSelect;
    phase_since_ = now;
  }
  void startStop(HarvestContext& c, double now, std::string why) {
    c.sendNav(Nav::kPause);
    commanded_ = 0.0;
    stopping_ = true;
    reason_ = std::move(why);
    phase_since_ = now;
  }

  Phase phase_ = kSelect;
  double phase_since_ = 0.0;
  double commanded_ = std::numeric_limits<double>::quiet_NaN();  ///< last speed sent (0 = PAUSE)
  bool stopping_ = false;
  bool engaged_ = false;  ///< the retract follows a dwell (verify), not a missed extension
  std::string reason_;
  std::set<uint32_t> missed_;  ///< bolls this crawl could not take: the fallback's
  Waypoints path_;
};

}  // namespace

std::unique_ptr<State<HarvestContext>> makeCrawlState(const HarvestParams& params) {
  return std::make_unique<CrawlState>(params);
}

}  // namespace task
}  // namespace cotton_rover
