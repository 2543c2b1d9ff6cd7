// The HARVEST sub-machine: LOOK, FOLLOW, CREEP, MOVE_VERTICAL and PICK (EXTEND, DWELL, RETRACT,
// VERIFY), the paper's Algorithm 1 (see harvest.h and docs/harvest.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>

#include "harvest_context.h"

namespace cotton_rover {
namespace task {

namespace {

using HState = State<HarvestContext>;
using Opt = std::optional<Outcome>;
using Nav = NavigationRequest;



// ---------------------------------------------------------------- HARVEST

/// LOOK: the paper's state 0.  With a fresh frame taken while the rover stands, choose the
/// nearest candidate: level with the nozzle (pick it, or move the arm up / down first), ahead
/// or behind (creep), or none near (follow the path).
class LookState : public HState {
 public:
  explicit LookState(const HarvestParams& p)
      : HState("LOOK", {"no_boll", "ahead", "behind", "above", "below", "level", "finished", "crawl"},
               p.frame_timeout) {}
  Opt tick(HarvestContext& c, double) override {
    const HarvestParams& p = c.params;
    const NavState ns = c.navState();
    if (ns == NavState::kFollowing) return Outcome("no_boll", "rover following: look while driving");
    if (ns == NavState::kCreeping) return std::nullopt;  // a creep still finishing
    if (!c.frameFresh() || !c.in.manip.valid) return std::nullopt;
    c.moveDone();  // a retract may still be finishing: plan from where the arm will be
    const double arm_h = c.planH(), arm_v = c.planV();
    const auto cands = c.memory.candidates();
    const bool finished = ns == NavState::kFinished;
    const bool can_creep = ns == NavState::kPaused || ns == NavState::kCreepDone;  // not from IDLE
    const bool pending = c.memory.verificationPending();
    // How far back a boll may be: max_creep_back, plus what the rover rolled after FOLLOW paused
    // (a boll that became a candidate as the nozzle passed it is not lost to the stopping distance).
    const double rolled = p.stop_roll_allowance && std::isfinite(c.pause_progress)
                              ? std::max(0.0, c.progress() - c.pause_progress)
                              : 0.0;
    const double max_back = p.max_creep_back + rolled;
    const double room_ahead = c.in.nav.path_length > 0.0 ? c.in.nav.path_length - c.progress()
                                                         : std::numeric_limits<double>::infinity();
    // Leaving by FOLLOW or finishing waits for the last verdict (a retry would need the rover
    // here); short creeps go on while it is verified.
    if (finished && pending) return std::nullopt;
    // Nearest first, by estimated time: the arm's travel, or the creep when that is longer
    // (the arm moves while the rover creeps).  The boll already chosen keeps a little
    // hysteresis on the along tolerance, so noise cannot make the machine thrash.
    const double creep_speed = p.creep_speed > 0.0 ? p.creep_speed : 0.15;
    const BollRecord* best = nullptr;
    double best_cost = 0.0;
    bool best_level = false;
    for (const auto* r : cands) {
      const double x = c.memory.relativeX(*r);
      const bool current = c.target && c.target->id == r->id;
      const bool level = std::fabs(x) <= p.along_tolerance * (current ? 1.3 : 1.0);
      if (!level && x < -max_back) {
        c.skipBehind(r->id, -x);
        continue;
      }
      // Past the path's end the progress stops growing (the projection onto the path clamps),
      // so a creep towards such a boll moves the rover while its relative position stays: it
      // could never come level.
      if (!level && x > room_ahead + p.along_tolerance) {
        c.memory.markSkipped(r->id);
        c.event(HarvestEvent::kBollSkipped, r->id,
                "boll " + std::to_string(r->id) + " skipped: " + mm(x - room_ahead) + " m beyond the path's end");
        continue;
      }
      if (!level && finished) {  // navigation cannot creep after FINISHED
        c.memory.markSkipped(r->id);
        c.event(HarvestEvent::kBollSkipped, r->id,
                "boll " + std::to_string(r->id) + " skipped: path finished " + mm(x) + " m away");
        continue;
      }
      if (!level && (x > p.max_creep || !can_creep)) continue;  // follow to it
      const double arm = std::max(c.axisTime(r->horizontal - arm_h), c.axisTime(r->vertical - arm_v));
      double cost = level ? arm : std::max(arm, p.creep_overhead + std::fabs(x) / creep_speed);
      // A sweep: every level boll first, then the rearmost, so moving on abandons none (always
      // when crawling: LOOK is the crawl's fallback for the bolls it left behind).
      if (!level && (p.sweep_order || p.mode == "crawl")) cost = 1e3 + x;
      if (!best || cost < best_cost) {
        best = r;
        best_cost = cost;
        best_level = level;
      }
    }
    if (!best) {
      if (finished) return Outcome("finished", "path finished, no boll left in reach");
      if (pending) return std::nullopt;
      // Tracks near the nozzle seen too few times yet: the next frame may make them candidates.
      if (c.memory.maturing(-max_back, p.max_creep)) return std::nullopt;
      return Outcome("no_boll", cands.empty() ? "no candidate boll" : "no candidate boll near");
    }
    c.target = targetOf(*best);
    const double x0 = c.memory.relativeX(*best);
    if (best_level) {
      const std::string what = bollText(*c.target, x0);
      const double dv = best->vertical - arm_v;
      if (std::fabs(dv) <= p.vertical_tolerance) return Outcome("level", what + " level and in reach");
      return dv > 0.0 ? Outcome("above", what + " above the nozzle") : Outcome("below", what + " below the nozzle");
    }
    // Crawling: a boll ahead is picked as it passes, the rover moving (CRAWL).
    if (x0 > 0.0 && p.mode == "crawl")
      return Outcome("crawl", bollText(*c.target, x0) + " ahead: crawl to it");
    // Creep to it, or to the middle of it and the candidates within cluster_window beyond it
    // (ahead of it in a sweep: the rearmost boll has none behind it).
    const bool forward = x0 > 0.0 || p.sweep_order;
    double far = x0;
    for (const auto* r : cands) {
      const double x = c.memory.relativeX(*r);
      if (forward && x >= x0 && x <= x0 + p.cluster_window) far = std::max(far, x);
      if (!forward && x <= x0 && x >= x0 - p.cluster_window) far = std::min(far, x);
    }
    c.creep_distance = 0.5 * (x0 + far);
    const std::string what = bollText(*c.target, x0) + ", creep " + mm(c.creep_distance) + " m";
    return x0 > 0.0 ? Outcome("ahead", what + " ahead") : Outcome("behind", what + " behind");
  }
};

/// FOLLOW: keep following the path (pure pursuit) until a candidate comes within
/// approach_distance, then PAUSE and wait for the rover to stand.
class FollowState : public HState {
 public:
  FollowState() : HState("FOLLOW", {"candidate", "crawl", "finished", "fault"}) {}
  void onEnter(HarvestContext& c, double) override {
    phase_ = kStart;
    c.setTools(false, false);
    park_ = true;
    c.target.reset();
    c.pause_progress = std::numeric_limits<double>::quiet_NaN();
  }
  Opt tick(HarvestContext& c, double now) override {
    const HarvestParams& p = c.params;
    const NavState ns = c.navState();
    if (ns == NavState::kFinished) return Outcome("finished", "path finished");
    if (park_) {  // out of the row (h = 0) before the rover drives; the ready height on the way
      if (!c.armIdle()) return std::nullopt;
      if (c.in.manip.horizontal > p.position_tolerance) {
        c.moveTo(0.0, c.in.manip.vertical);
        return std::nullopt;
      }
      park_ = false;
      if (!c.armAt(0.0, p.ready_height)) c.moveTo(0.0, p.ready_height);
    }
    switch (phase_) {
      case kStart:
        if (ns == NavState::kFollowing) {
          // After a crawl the speed cap is the crawl's: back to follow_speed.
          if (p.mode == "crawl") c.sendNav(Nav::kResume, 0.0, c.followCap());
          phase_ = kFollowing;
        } else if (ns == NavState::kPaused || ns == NavState::kCreepDone) {
          c.sendNav(Nav::kResume, 0.0, p.follow_speed);
          phase_ = kAwaitFollow;
        } else if (ns == NavState::kIdle) {
          c.sendNav(Nav::kFollow, 0.0, p.follow_speed);
          phase_ = kAwaitFollow;
        }
        return std::nullopt;
      case kAwaitFollow:
        if (ns == NavState::kFollowing) phase_ = kFollowing;
        else if (now - c.nav_cmd_time > p.nav_ack_timeout)
          return Outcome("fault", "navigation did not start following within " + mm(p.nav_ack_timeout) + " s");
        return std::nullopt;
      case kFollowing: {
        if (ns != NavState::kFollowing) {  // paused by someone else: follow again
          phase_ = kStart;
          return std::nullopt;
        }
        for (const auto* r : c.memory.candidates()) {
          const double x = c.memory.relativeX(*r);
          if (p.mode == "crawl" && x >= -p.max_creep_back && x <= p.crawl_lookahead)
            return Outcome("crawl", "boll " + std::to_string(r->id) + " " + mm(x) + " m ahead: crawl");
          if (x >= -p.max_creep_back && x <= p.approach_distance) {
            c.sendNav(Nav::kPause);
            c.pause_progress = c.progress();
            phase_ = kAwaitPause;
            reason_ = "boll " + std::to_string(r->id) + " " + mm(x) + " m ahead: rover paused";
            break;
          }
        }
        return std::nullopt;
      }
      case kAwaitPause:
        if (c.roverStill()) {
          c.motion_end = std::min(now, c.memory.stillSince(c.params.standstill_tolerance));
          return Outcome("candidate", reason_);
        }
        if (now - c.nav_cmd_time > p.pause_timeout)
          return Outcome("fault", "rover did not stop within " + mm(p.pause_timeout) + " s of PAUSE");
        return std::nullopt;
    }
    return std::nullopt;
  }
  void onResume(HarvestContext&, double) override {
    if (phase_ != kAwaitPause) phase_ = kStart;
  }

 private:
  enum Phase { kStart, kAwaitFollow, kFollowing, kAwaitPause };
  Phase phase_ = kStart;
  bool park_ = false;
  std::string reason_;
};

/// CREEP: move the rover by the residual along the path (+ forward, - back).  The nozzle first
/// retracts to a depth that clears every boll near the swept box (along x and height); with
/// move_during_creep it then goes to the target's height while the rover moves.
class CreepState : public HState {
 public:
  explicit CreepState(const HarvestParams& p) : HState("CREEP", {"done", "fault"}, p.creep_timeout) {}
  void onEnter(HarvestContext& c, double) override {
    c.pause_progress = std::numeric_limits<double>::quiet_NaN();  // the task moves the rover now
    const double s = c.progress();
    goal_ = s + c.creep_distance;
    const double v0 = c.planV();
    const double v1 = c.target && c.params.move_during_creep ? c.target->vertical : v0;
    PickTarget t;  // without a target: stay as deep as the bolls on the way allow
    t.id = c.target ? c.target->id : 0;
    t.horizontal = c.target ? c.target->horizontal : c.planH() + c.params.standoff;
    depth_ = c.clearDepth(s, goal_, v0, v1, t);
    sent_ = -std::numeric_limits<double>::infinity();
    acked_ = false;
    if (c.target && c.params.keep_vacuum_on) c.setTools(true, c.params.brush);  // builds up on the way
    // The arm is much faster than the creep: it reaches depth_ while the rover covers `lead`,
    // so only bolls near the start of the path must be clear at the present depth.
    const double h0 = c.planH();
    const double speed = c.params.creep_speed > 0.0 ? c.params.creep_speed : 0.15;
    const double lead = speed * std::max(c.axisTime(h0 - depth_), c.axisTime(v1 - v0)) + 0.01;
    const double start_depth =
        c.memory.clearDepth(s, s + std::copysign(lead, c.creep_distance), v0, v1, t.id);
    if (h0 > depth_ + c.params.position_tolerance && h0 > start_depth + c.params.position_tolerance) {
      retract_.set({{depth_, v0}});  // clear first, then drive
    } else {
      retract_.set({});
      startCreep(c);
    }
  }
  Opt tick(HarvestContext& c, double now) override {
    if (!std::isfinite(sent_)) {
      if (!retract_.tick(c)) return std::nullopt;
      startCreep(c);
      return std::nullopt;
    }
    const NavState ns = c.navState();
    if (preposition_.tick(c) && ns == NavState::kCreeping && c.target && c.params.move_during_creep) {
      // A pick verified meanwhile may free the way: go deeper for the rest of the creep.
      const double deeper = c.clearDepth(c.progress(), goal_, c.in.manip.vertical, c.target->vertical, *c.target);
      if (deeper > c.in.manip.horizontal + 0.01) preposition_.set({{deeper, c.target->vertical}});
    }
    if (ns == NavState::kCreeping) acked_ = true;
    const bool arrived = c.in.nav.stamp > sent_ && std::fabs(c.progress() - goal_) <= 0.03;
    if (ns == NavState::kCreepDone && (acked_ || arrived)) {
      c.motion_end = std::min(now, c.memory.stillSince(c.params.standstill_tolerance));
      return Outcome("done", "creep done, progress " + mm(c.progress()) + " m");
    }
    if (!acked_ && now - sent_ > c.params.nav_ack_timeout)
      return Outcome("fault", "navigation did not start the creep within " +
                                  mm(c.params.nav_ack_timeout) + " s");
    if (acked_ && ns != NavState::kCreeping && ns != NavState::kCreepDone)
      return Outcome("fault", std::string("creep ended without CREEP_DONE"));
    return std::nullopt;
  }
  void onPause(HarvestContext&, double) override {
    retract_.interrupted();
    preposition_.interrupted();
  }
  void onResume(HarvestContext& c, double) override {
    if (std::isfinite(sent_)) send(c, goal_ - c.progress());
  }

 private:
  void startCreep(HarvestContext& c) {
    send(c, goal_ - c.progress());
    if (!c.params.move_during_creep || !c.target) {
      preposition_.set({});
      return;
    }
    // To the target's height as deep as the whole swept box allows, then deeper as the box at
    // that height allows.
    const double v1 = c.target->vertical;
    const double end = c.clearDepth(c.progress(), goal_, v1, v1, *c.target);
    std::vector<std::pair<double, double>> pts{{depth_, v1}};
    if (end > depth_ + c.params.position_tolerance) pts.emplace_back(end, v1);
    preposition_.set(pts);
  }
  void send(HarvestContext& c, double d) {
    c.sendNav(Nav::kCreep, d, c.params.creep_speed);
    sent_ = c.now;
    acked_ = false;
  }
  double goal_ = 0.0, depth_ = 0.0;
  double sent_ = 0.0;
  bool acked_ = false;
  Waypoints retract_, preposition_;
};

/// A state that moves the arm along waypoints planned at entry.
class ArmMoveState : public HState {
 public:
  ArmMoveState(std::string name, std::vector<std::string> outcomes, double timeout)
      : HState(std::move(name), std::move(outcomes), timeout) {}
  void onEnter(HarvestContext& c, double) override {
    path_.set(plan(c));
    path_.tick(c);
  }
  void onPause(HarvestContext&, double) override { path_.interrupted(); }

 protected:
  virtual std::vector<std::pair<double, double>> plan(HarvestContext& c) = 0;
  /// True once the last waypoint has arrived.
  bool arrived(HarvestContext& c) { return path_.tick(c); }

  Waypoints path_;
};

/// MOVE_VERTICAL: the paper's "move the arm up / down": the nozzle goes level with the boll at
/// a depth that clears the bolls near its vertical path (both axes together when it does not
/// have to retract first); suction starts.
class MoveVerticalState : public ArmMoveState {
 public:
  explicit MoveVerticalState(const HarvestParams& p)
      : ArmMoveState("MOVE_VERTICAL", {"done"}, p.move_timeout) {}
  Opt tick(HarvestContext& c, double) override {
    if (!arrived(c)) return std::nullopt;
    return Outcome("done", "nozzle at " + mm(c.in.manip.vertical) + " m");
  }

 protected:
  std::vector<std::pair<double, double>> plan(HarvestContext& c) override {
    if (!c.target) return {};
    const double s = c.progress();
    c.setTools(true, c.params.brush);
    const double h = c.clearDepth(s, s, c.planV(), c.target->vertical, *c.target);
    return safePath(c, h, c.target->vertical);
  }
};

/// PICK/EXTEND: the nozzle onto the boll, suction and brush on.  The dwell starts once the
/// nozzle is within engage_distance (the move finishes during the dwell).
class ExtendState : public ArmMoveState {
 public:
  explicit ExtendState(const HarvestParams& p) : ArmMoveState("EXTEND", {"reached"}, p.move_timeout) {}
  void onEnter(HarvestContext& c, double now) override {
    beginPick(c);
    ArmMoveState::onEnter(c, now);
  }
  Opt tick(HarvestContext& c, double) override {
    bool done = arrived(c);
    if (!path_.lastIssued()) return std::nullopt;  // an earlier move is still finishing
    if (retarget(c)) done = false;
    if (!c.target || !c.arm_move_pending) return done ? Opt(Outcome("reached", "nozzle at the target")) : std::nullopt;
    const double dh = c.in.manip.horizontal - c.target->horizontal;
    const double dv = c.in.manip.vertical - c.target->vertical;
    if (std::sqrt(dh * dh + dv * dv) <= c.params.engage_distance)
      return Outcome("reached", "nozzle engaging the boll");
    return std::nullopt;
  }

 protected:
  std::vector<std::pair<double, double>> plan(HarvestContext& c) override {
    if (!c.target) return {};
    c.setTools(true, c.params.brush);
    return {{c.target->horizontal, c.target->vertical}};
  }
};

/// PICK/DWELL: hold the nozzle on the boll with suction for dwell_time (and until the vacuum
/// has built up).
class DwellState : public HState {
 public:
  DwellState() : HState("DWELL", {"done"}) {}
  void onEnter(HarvestContext& c, double now) override {
    since_ = now;
    engagePick(c);
  }
  Opt tick(HarvestContext& c, double now) override {
    const HarvestParams& p = c.params;
    c.moveDone();  // the extension may still be finishing
    if (retargetOff(c) > p.engage_distance) since_ = now;  // the nozzle was off the boll: dwell anew
    if (now - since_ < p.dwell_time) return std::nullopt;
    if (!std::isfinite(c.vacuum_on_since) || now - c.vacuum_on_since < p.vacuum_build_time)
      return std::nullopt;
    return Outcome("done", "dwelt " + mm(now - since_) + " s with suction");
  }
  void onResume(HarvestContext& c, double now) override {
    c.setTools(true, c.params.brush);  // the pause switched suction off: start over
    since_ = now;
  }

 private:
  double since_ = 0.0;
};

/// PICK/RETRACT: back by the standoff, or farther if a boll near the nozzle's height is in the
/// way (home with retract_policy "home"); suction stays on while other candidates are near.
/// Finishes even when preempted.
class RetractState : public ArmMoveState {
 public:
  explicit RetractState(const HarvestParams& p) : ArmMoveState("RETRACT", {"done"}, p.move_timeout) {}
  Opt tick(HarvestContext& c, double) override {
    if (arrived(c)) return Outcome("done", "nozzle retracted to h " + mm(c.in.manip.horizontal) + " m");
    // Out of the boll's reach: the next step may be planned while the retract finishes (not
    // when stopping: IDLE would stop the arm half-way).
    if (c.target && !preemptRequested() && path_.lastIssued() && c.arm_move_pending &&
        c.target->horizontal - c.in.manip.horizontal >= c.params.retract_clear)
      return Outcome("done", "nozzle off the boll, retracting to h " + mm(c.arm_target_h) + " m");
    return std::nullopt;
  }
  bool finishOnPreempt() const override { return true; }

 protected:
  std::vector<std::pair<double, double>> plan(HarvestContext& c) override {
    if (!c.target) return {};
    const bool hold = c.params.keep_vacuum_on && !preemptRequested() && c.candidateNear(c.target->id);
    c.setTools(hold, hold && c.params.brush);
    const double s = c.progress();
    const double v = c.target->vertical;
    const double h = c.params.retract_policy == "home" ? 0.0 : c.clearDepth(s, s, v, v, *c.target);
    return {{h, v}};
  }
};

/// PICK/VERIFY: hand the boll to the verification of the next fresh frames; wait for the
/// verdict unless verify_in_background.
class VerifyState : public HState {
 public:
  VerifyState() : HState("VERIFY", {"picked", "failed", "pending"}) {}
  void onEnter(HarvestContext& c, double) override { endPick(c); }
  Opt tick(HarvestContext& c, double) override {
    if (!c.target) return Outcome("failed", "no target");
    if (c.params.verify_in_background) return Outcome("pending", "verifying in the background");
    const BollRecord* r = c.memory.find(c.target->id);
    if (r && r->status == BollRecord::Status::kPending) return std::nullopt;
    if (!r || r->status == BollRecord::Status::kPicked)
      return Outcome("picked", c.params.hose_sensor ? "boll through the hose" : "boll gone from the frames");
    if (r->status == BollRecord::Status::kUncertain) return Outcome("failed", "not through the hose, not seen again");
    return Outcome("failed", "boll still there");
  }
  bool finishOnPreempt() const override { return true; }
};

std::unique_ptr<StateMachine<HarvestContext>> buildPick(const HarvestParams& p) {
  StateMachineBuilder<HarvestContext> b("PICK");
  b.addState(std::make_unique<ExtendState>(p), {{"reached", "DWELL"}, {"timeout", "fault"}})
      .addState(std::make_unique<DwellState>(), {{"done", "RETRACT"}})
      .addState(std::make_unique<RetractState>(p), {{"done", "VERIFY"}, {"timeout", "fault"}})
      .addState(std::make_unique<VerifyState>(),
                {{"picked", "picked"}, {"failed", "failed"}, {"pending", "pending"}})
      .initial("EXTEND")
      .outcomes({"picked", "failed", "pending", "fault"})
      .timeout(p.pick_timeout);
  return b.build();
}

}  // namespace

void beginPick(HarvestContext& c) {
  if (!c.target) return;
  c.event(HarvestEvent::kPickStarted, c.target->id,
          "pick started: " + bollText(*c.target, c.target->along - c.progress()));
  c.target->locked = true;
  c.memory.beginAttempt(c.target->id);
  c.hose_windows.push_back({c.target->id, std::numeric_limits<double>::infinity(), false});
}

double retargetOff(HarvestContext& c) {
  const double h = c.arm_target_h, v = c.arm_target_v;
  if (!retarget(c)) return 0.0;
  return std::hypot(c.arm_target_h - h, c.arm_target_v - v);
}

bool retarget(HarvestContext& c) {
  const HarvestParams& p = c.params;
  if (!(p.retarget_distance > 0.0) || !c.target || !c.target->has_odom) return false;
  // Only from an arm that stands at its last goal, as a status newer than that command shows
  // (armIdle): the controller's moves are relative, and a move composed with one still in
  // flight, or on its way over the link, would be off by that move if either were lost or the
  // status had not seen it yet.  retarget_distance > position_tolerance, so a status from
  // before the last re-aim cannot pass for its arrival.
  if (!c.armIdle()) return false;
  double h = 0.0, v = 0.0;
  if (!targetsFromOdom(c.target->odom, c.in.pose, p, h, v)) return false;
  if (std::fabs(h - c.arm_target_h) <= p.retarget_distance && std::fabs(v - c.arm_target_v) <= p.retarget_distance)
    return false;
  c.target->horizontal = h;
  c.target->vertical = v;
  c.moveTo(h, v);
  return true;
}

void engagePick(HarvestContext& c) {
  if (!c.target) return;
  BollRecord* r = c.memory.find(c.target->id);
  if (r && r->attempts == 0) ++c.attempted;
  c.memory.countAttempt(c.target->id);
}

void endPick(HarvestContext& c, bool verify) {
  if (!c.target) return;
  if (verify) c.memory.startVerification(c.target->id, c.now + c.params.verify_delay);
  for (auto& w : c.hose_windows)
    if (w.id == c.target->id && w.until == std::numeric_limits<double>::infinity())
      w.until = c.now + c.params.hose_grace;
}

std::unique_ptr<StateMachine<HarvestContext>> buildHarvest(const HarvestParams& p) {
  StateMachineBuilder<HarvestContext> b("HARVEST");
  b.addState(std::make_unique<LookState>(p), {{"no_boll", "FOLLOW"},
                                              {"ahead", "CREEP"},
                                              {"behind", "CREEP"},
                                              {"above", "MOVE_VERTICAL"},
                                              {"below", "MOVE_VERTICAL"},
                                              {"level", "PICK"},
                                              {"finished", "finished"},
                                              {"crawl", "CRAWL"},
                                              {"timeout", "fault"}})
      .addState(std::make_unique<FollowState>(),
                {{"candidate", "LOOK"}, {"crawl", "CRAWL"}, {"finished", "LOOK"}, {"fault", "fault"}})
      .addState(makeCrawlState(p),
                {{"clear", "FOLLOW"}, {"stopped", "LOOK"}, {"finished", "LOOK"}, {"fault", "fault"}})
      .addState(std::make_unique<CreepState>(p), {{"done", "LOOK"}, {"fault", "fault"}, {"timeout", "fault"}})
      .addState(std::make_unique<MoveVerticalState>(p), {{"done", "LOOK"}, {"timeout", "fault"}})
      .addState(buildPick(p), {{"picked", "LOOK"},
                               {"failed", "LOOK"},
                               {"pending", "LOOK"},
                               {"fault", "fault"},
                               {"timeout", "fault"},
                               {"preempted", "preempted"},
                               {"aborted", "fault"}})
      .initial("LOOK")
      .outcomes({"finished", "fault"});
  return b.build();
}

}  // namespace task
}  // namespace cotton_rover
