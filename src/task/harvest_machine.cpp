// The top level of the harvest machine: IDLE, HOMING, HARVEST (harvest_states.cpp), FINISHED,
// FAULT, and its transition table (see harvest.h and docs/harvest.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "harvest_context.h"

namespace cotton_rover {
namespace task {

namespace {

using HState = State<HarvestContext>;
using Opt = std::optional<Outcome>;
using Nav = NavigationRequest;

/// Park a homed arm out of the row (h = 0, height kept) once it is idle.
struct Parker {
  bool pending = false;
  void request(HarvestContext& c) {
    pending = c.in.manip.valid && c.in.manip.homed &&
              c.in.manip.horizontal > c.params.position_tolerance;
  }
  void tick(HarvestContext& c) {
    if (pending && c.armIdle()) {
      c.moveTo(0.0, c.in.manip.vertical);
      pending = false;
    }
  }
};

/// Start requests in IDLE / FINISHED: refused while a fault homing cannot clear is present;
/// one made before the first manipulator status waits for it.
Opt acceptStart(HarvestContext& c) {
  if (!c.start_requested && !c.start_waiting) return std::nullopt;
  if (c.start_requested && !c.in.manip.valid && !c.start_waiting) {
    c.start_waiting = true;
    c.event(HarvestEvent::kCommand, 0, "start waits for the first manipulator status");
  }
  c.start_requested = false;
  if (!c.in.manip.valid && !c.estop) return std::nullopt;
  c.start_waiting = false;
  const std::string why = harvestFaultReason(
      c, false, kFaultNotHomed | kFaultLimit | kFaultHomingFailed | kFaultBadCommand | kFaultWatchdog, true);
  if (!why.empty()) {
    c.event(HarvestEvent::kCommand, 0, "start refused: " + why);
    return std::nullopt;
  }
  return Outcome("start", "start command");
}

// ---------------------------------------------------------------- top level

class IdleState : public HState {
 public:
  IdleState() : HState("IDLE", {"start"}) {}
  void onEnter(HarvestContext& c, double) override {
    c.setTools(false, false);
    c.target.reset();
    if (c.in.manip.busy || c.arm_move_pending) c.stopArm();  // a preempted move: stop, then park
    parker_.request(c);
    const NavState s = c.navState();
    if (c.in.nav.valid && s != NavState::kIdle && s != NavState::kFinished && s != NavState::kFault)
      c.sendNav(Nav::kStop);
  }
  Opt tick(HarvestContext& c, double) override {
    parker_.tick(c);
    return acceptStart(c);
  }

 private:
  Parker parker_;
};

class HomingState : public HState {
 public:
  explicit HomingState(const HarvestParams& p) : HState("HOMING", {"done", "stopped"}, p.home_timeout) {}
  void onEnter(HarvestContext& c, double) override {
    c.setTools(false, false);
    skip_ = c.in.manip.valid && c.in.manip.homed && !c.in.manip.busy && !c.params.always_home && !c.rehome;
    saw_motion_ = false;
    if (!skip_) c.home();
  }
  Opt tick(HarvestContext& c, double now) override {
    if (c.stop_requested) {
      c.stop_requested = false;
      c.stopArm();
      return Outcome("stopped", "stop command");
    }
    if (!skip_) {
      if (!c.in.manip.homed || c.in.manip.busy) saw_motion_ = true;
      if (!saw_motion_ || !c.in.manip.homed || c.in.manip.busy) return std::nullopt;
    }
    c.rehome = false;
    c.motion_end = now;  // HARVEST starts with a fresh frame
    c.harvest_since = now;
    c.target.reset();
    return Outcome("done", skip_ ? "already homed" : "homed");
  }
  void onResume(HarvestContext& c, double) override {
    if (skip_) return;
    c.home();  // the pause stopped the homing run
    saw_motion_ = false;
  }

 private:
  bool skip_ = false;
  bool saw_motion_ = false;
};

class FinishedState : public HState {
 public:
  FinishedState() : HState("FINISHED", {"start"}) {}
  void onEnter(HarvestContext& c, double) override {
    c.setTools(false, false);
    c.target.reset();
    parker_.request(c);
  }
  Opt tick(HarvestContext& c, double) override {
    parker_.tick(c);
    return acceptStart(c);
  }

 private:
  Parker parker_;
};

class FaultState : public HState {
 public:
  FaultState() : HState("FAULT", {"reset", "start"}) {}
  void onEnter(HarvestContext& c, double) override {
    clearing_nav_ = false;
    c.stopArm();
    c.setTools(false, false);
    c.target.reset();
    const NavState s = c.navState();
    if (c.params.fault_nav_command == "stop") {
      if (s != NavState::kIdle) c.sendNav(Nav::kStop);
    } else if (c.roverMayMove()) {  // also a RESUME still in flight (the crawl sends them often)
      c.sendNav(Nav::kPause);
    }
  }
  Opt tick(HarvestContext& c, double now) override {
    if (clearing_nav_) {  // a start / reset waits for navigation to leave FAULT after the STOP
      if (c.navState() != NavState::kFault) {
        clearing_nav_ = false;
        return leave();
      }
      if (now - clear_sent_ <= c.params.nav_ack_timeout) return std::nullopt;
      clearing_nav_ = false;
      c.event(HarvestEvent::kCommand, 0, std::string(start_ ? "start" : "reset") +
                                             " refused: navigation still in FAULT after STOP");
    }
    if (!c.reset_requested && !c.start_requested) return std::nullopt;
    start_ = c.start_requested;
    c.reset_requested = c.start_requested = false;
    const std::string why = harvestFaultReason(
        c, true, kFaultNotHomed | kFaultLimit | kFaultHomingFailed | kFaultBadCommand | kFaultWatchdog, true);
    if (!why.empty()) {
      c.event(HarvestEvent::kCommand, 0, std::string(start_ ? "start" : "reset") + " refused: " + why);
      return std::nullopt;
    }
    if (c.navState() != NavState::kFault) return leave();
    // STOP clears navigation's fault; HARVEST would abort on the FAULT status still on its way.
    c.sendNav(Nav::kStop);
    clearing_nav_ = true;
    clear_sent_ = now;
    return std::nullopt;
  }

 private:
  Opt leave() const {
    return start_ ? Outcome("start", "start command, faults cleared")
                  : Outcome("reset", "reset command, faults cleared");
  }

  bool clearing_nav_ = false;
  bool start_ = false;
  double clear_sent_ = 0.0;
};

}  // namespace

std::unique_ptr<StateMachine<HarvestContext>> buildHarvestMachine(
    const HarvestParams& p, StateMachine<HarvestContext>** harvest) {
  auto nested = buildHarvest(p);
  if (harvest) *harvest = nested.get();
  StateMachineBuilder<HarvestContext> b("harvest");
  b.addState(std::make_unique<IdleState>(), {{"start", "HOMING"}})
      .addState(std::make_unique<HomingState>(p), {{"done", "HARVEST"}, {"stopped", "IDLE"}, {"timeout", "FAULT"}})
      .addState(std::move(nested), {{"finished", "FINISHED"},
                                    {"fault", "FAULT"},
                                    {"preempted", "IDLE"},
                                    {"aborted", "FAULT"}})
      .addState(std::make_unique<FinishedState>(), {{"start", "HOMING"}})
      .addState(std::make_unique<FaultState>(), {{"reset", "IDLE"}, {"start", "HOMING"}})
      .initial("IDLE")
      .abortState("FAULT")
      .logCapacity(512);
  return b.build();
}

}  // namespace task
}  // namespace cotton_rover
