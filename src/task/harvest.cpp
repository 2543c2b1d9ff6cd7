// The harvest task's public side: parameters, safety checks, operator commands, outputs
// (see harvest.h; the states are in harvest_states.cpp).
#include "cotton_rover/task/harvest.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "harvest_context.h"

namespace cotton_rover {
namespace task {

namespace {

std::string faultBitsText(uint16_t bits) {
  static const char* names[] = {"ESTOP", "WATCHDOG", "LIMIT", "NOT_HOMED", "HOMING_FAILED", "LINK",
                                "BAD_COMMAND"};
  std::string out;
  for (int i = 0; i < 16; ++i) {
    if (!(bits & (1u << i))) continue;
    if (!out.empty()) out += "|";
    out += i < 7 ? names[i] : "BIT" + std::to_string(i);
  }
  return out;
}

std::string seconds(double s) {
  std::ostringstream o;
  o.precision(3);
  o << s;
  return o.str();
}

bool topIs(const StateMachine<HarvestContext>& root, const char* name) {
  const auto* a = root.active();
  return a && a->name() == name;
}

}  // namespace

std::vector<std::string> HarvestParams::validate() const {
  std::vector<std::string> errors = common::validateParams(*this);
  if (vertical_min >= vertical_max)
    errors.push_back("vertical_min = " + std::to_string(vertical_min) + " must be below vertical_max = " +
                     std::to_string(vertical_max));
  if (approach_distance > max_creep)
    errors.push_back("approach_distance = " + std::to_string(approach_distance) +
                     " must not exceed max_creep = " + std::to_string(max_creep));
  if (crawl_min_speed > crawl_dwell_speed)
    errors.push_back("crawl_min_speed = " + std::to_string(crawl_min_speed) +
                     " must not exceed crawl_dwell_speed = " + std::to_string(crawl_dwell_speed));
  if (retarget_distance > 0.0 && retarget_distance <= position_tolerance)
    errors.push_back("retarget_distance = " + std::to_string(retarget_distance) +
                     " must be 0 (off) or exceed position_tolerance = " + std::to_string(position_tolerance) +
                     " (a status from before a re-aim could otherwise pass for its arrival)");
  if (pick_timeout <= dwell_time)
    errors.push_back("pick_timeout = " + std::to_string(pick_timeout) + " must exceed dwell_time");
  return errors;
}

bool AutoStartRule::due(const HarvestInputs& in) {
  const bool ready = in.manip.valid && in.manip.link_ok && in.nav.valid && in.localization_ok &&
                     in.now - in.bolls_stamp < 1.0;
  if (!ready) {
    ready_since_ = std::numeric_limits<double>::quiet_NaN();
    return false;
  }
  if (!std::isfinite(ready_since_)) ready_since_ = in.now;
  return in.now - ready_since_ >= start_delay_;
}

const char* eventTypeName(HarvestEvent::Type t) {
  switch (t) {
    case HarvestEvent::kTransition: return "transition";
    case HarvestEvent::kBollDetected: return "boll detected";
    case HarvestEvent::kPickStarted: return "pick started";
    case HarvestEvent::kPickConfirmed: return "pick confirmed";
    case HarvestEvent::kPickFailed: return "pick failed";
    case HarvestEvent::kBollSkipped: return "boll skipped";
    case HarvestEvent::kFault: return "fault";
    case HarvestEvent::kCommand: return "command";
    case HarvestEvent::kWarning: return "warning";
  }
  return "?";
}

std::string harvestFaultReason(const HarvestContext& c, bool harvesting, uint16_t ignored_faults,
                               bool nav_fault_ok) {
  const HarvestParams& p = c.params;
  const HarvestInputs& in = c.in;
  if (c.estop) return "e-stop";
  if (!in.manip.valid) return "no manipulator status";
  if (!std::isfinite(in.manip.stamp) || c.now - in.manip.stamp > p.input_timeout)
    return "manipulator status stale (" + seconds(c.now - in.manip.stamp) + " s old)";
  if (!in.manip.link_ok) return "manipulator link down";
  const uint16_t faults = in.manip.faults & static_cast<uint16_t>(~ignored_faults);
  if (faults) return "manipulator fault " + faultBitsText(faults);
  if (!std::isfinite(in.manip.horizontal) || !std::isfinite(in.manip.vertical))
    return "manipulator position not finite";
  if (!harvesting) return "";
  if (!in.nav.valid) return "no navigation status";
  if (!std::isfinite(in.nav.stamp) || c.now - in.nav.stamp > p.input_timeout)
    return "navigation status stale (" + seconds(c.now - in.nav.stamp) + " s old)";
  if (!std::isfinite(in.nav.progress)) return "navigation progress not finite";
  if (in.nav.state == NavState::kFault && !nav_fault_ok) return "navigation fault";
  if (in.drive.valid && (!std::isfinite(in.drive.stamp) || c.now - in.drive.stamp > p.input_timeout))
    return "drive status stale (" + seconds(c.now - in.drive.stamp) + " s old)";
  if (in.drive.valid && !in.drive.ok) return "drive link down or drive fault";
  if (!in.localization_ok) return "localisation not ok";
  if (!in.detection_ok) return "boll detection not ok";
  // The first frame may come up to detection_timeout after HARVEST started.
  const double frame = std::isfinite(in.bolls_stamp) ? std::max(in.bolls_stamp, c.harvest_since) : c.harvest_since;
  if (!std::isfinite(frame) || c.now - frame > p.detection_timeout)
    return std::isfinite(in.bolls_stamp) ? "boll detection stale (" + seconds(c.now - in.bolls_stamp) + " s old)"
                                         : "no boll detection frame";
  return "";
}

HarvestMachine::HarvestMachine(const HarvestParams& params) {
  const auto errors = params.validate();
  if (!errors.empty()) throw std::invalid_argument("bad harvest parameters:\n" + common::joinErrors(errors));
  ctx_ = std::make_unique<HarvestContext>(params);
  root_ = buildHarvestMachine(params, &harvest_);
  if (!root_->valid())
    throw std::logic_error("harvest state machine table:\n" + common::joinErrors(root_->errors()));
  root_->setTransitionObserver([this](const TransitionRecord& r) {
    HarvestContext& c = *ctx_;
    c.event(HarvestEvent::kTransition, 0,
            (r.from.empty() ? std::string("(start)") : r.from) + " -" + r.outcome + "-> " + r.to +
                (r.reason.empty() ? "" : ": " + r.reason));
    if (r.to == "FAULT") {
      c.fault = r.reason.empty() ? r.outcome : r.reason;
      if (c.in.manip.faults & (kFaultLimit | kFaultHomingFailed | kFaultNotHomed | kFaultEstop)) c.rehome = true;
      c.event(HarvestEvent::kFault, 0, c.fault);
    } else if (r.from == "FAULT") {
      c.fault.clear();
    }
    if (r.to == "HOMING" && r.from != "FAULT") {  // a new run
      c.memory.forgetBolls();
      c.detected = c.attempted = c.picked = c.failed = c.uncertain = 0;
      c.hose_windows.clear();
      c.distance = 0.0;
      c.started_at = c.now;
    }
    if (r.to == "HOMING" && !std::isfinite(c.started_at)) c.started_at = c.now;
  });
}

HarvestMachine::~HarvestMachine() = default;

void HarvestMachine::start() { pending_start_ = true; }
void HarvestMachine::stop() { pending_stop_ = true; }
void HarvestMachine::pause() { pending_pause_ = true; pending_resume_ = false; }
void HarvestMachine::resume() { pending_resume_ = true; pending_pause_ = false; }
void HarvestMachine::reset() { pending_reset_ = true; }
void HarvestMachine::setEstop(bool active) { pending_estop_ = active; }

const HarvestParams& HarvestMachine::params() const { return ctx_->params; }
std::string HarvestMachine::activeState() const { return root_->activeLeafPath(); }
MachineStructure HarvestMachine::structure() const { return root_->structure(); }
std::vector<TransitionRecord> HarvestMachine::transitionLog() const { return root_->transitionLog(); }

void HarvestMachine::applyCommands() {
  HarvestContext& c = *ctx_;
  const double now = c.now;
  if (pending_estop_) {
    const bool on = *pending_estop_;
    pending_estop_.reset();
    if (on && !c.estop) {
      c.estop = true;
      c.event(HarvestEvent::kCommand, 0, "e-stop");
      if (!root_->abort(c, now, "e-stop")) c.fault = "e-stop";
    } else if (!on && c.estop) {
      c.estop = false;
      c.event(HarvestEvent::kCommand, 0, "e-stop released (reset or start to continue)");
    }
  }
  const bool active = topIs(*root_, "HOMING") || topIs(*root_, "HARVEST");
  if (pending_stop_) {
    pending_stop_ = false;
    c.start_waiting = false;
    if (root_->paused()) root_->resume(c, now);
    if (topIs(*root_, "HARVEST")) harvest_->requestPreempt();
    else if (topIs(*root_, "HOMING")) c.stop_requested = true;
    c.event(HarvestEvent::kCommand, 0, active ? "stop" : "stop ignored: not running");
  }
  if (pending_pause_) {
    pending_pause_ = false;
    if (active && root_->pause(c, now)) {
      c.stopArm();
      c.setTools(false, false);
      if (c.roverMayMove()) c.sendNav(NavigationRequest::kPause);
      c.event(HarvestEvent::kCommand, 0, "pause");
    }
  }
  if (pending_resume_ || pending_start_) {
    const bool was_paused = root_->paused();
    if (was_paused && root_->resume(c, now)) {
      c.event(HarvestEvent::kCommand, 0, "resume");
      pending_start_ = false;
    }
    pending_resume_ = false;
  }
  if (pending_start_) {
    pending_start_ = false;
    c.start_requested = true;
  }
  if (pending_reset_) {
    pending_reset_ = false;
    c.reset_requested = true;
  }
}

HarvestOutputs HarvestMachine::update(const HarvestInputs& inputs) {
  HarvestContext& c = *ctx_;
  HarvestOutputs out;
  c.events.clear();
  c.nav_out.reset();
  if (!std::isfinite(inputs.now) || (started_ && inputs.now < c.now)) {
    out.manip = c.manip;
    out.events.push_back({HarvestEvent::kCommand, c.now, 0, "update rejected: time not finite or going back"});
    out.status = status();
    return out;
  }
  c.now = inputs.now;
  c.in = inputs;
  if (!started_) {
    started_ = true;
    root_->start(c, c.now);
  }
  const bool running = topIs(*root_, "HOMING") || topIs(*root_, "HARVEST");
  // Navigation progress: history for the boll positions, distance travelled.
  if (inputs.nav.valid && std::isfinite(inputs.nav.progress) && std::isfinite(inputs.nav.stamp)) {
    c.memory.addProgress(inputs.nav.stamp, inputs.nav.progress);
    if (running && std::isfinite(c.last_progress)) c.distance += std::fabs(inputs.nav.progress - c.last_progress);
    c.last_progress = inputs.nav.progress;
  }
  // Hose sensor: each new count is a boll in the hose, the only evidence of a pick. Counted in
  // every state once a run has begun: a boll still in transit when a fault or a stop ends the
  // pick, or sucked in while the link was down, is in the basket all the same.
  // The count is read only from a status of a live link: a bridge that has just (re)started
  // reports 0 until the controller's first status, which is no count going back and forth.
  const bool counting = std::isfinite(c.started_at);  // set on the first HOMING, so while running too
  if (inputs.manip.valid && inputs.manip.link_ok && !(inputs.manip.faults & kFaultLink)) {
    const uint32_t count = inputs.manip.hose_count;
    constexpr uint32_t kMaxCountsPerUpdate = 10;  // more bolls in one status period is no reading
    if (c.hose_seen_valid && count > c.hose_seen && count - c.hose_seen > kMaxCountsPerUpdate) {
      c.event(HarvestEvent::kWarning, 0, "hose count jumped by " + std::to_string(count - c.hose_seen) +
                                             " at once: not counted (bridge restarted?)");
    } else if (c.hose_seen_valid && count > c.hose_seen && counting && c.params.hose_sensor) {
      c.gone_without_count = 0;
      c.hose_warned = false;
      for (uint32_t k = c.hose_seen; k < count; ++k) {
        ++c.picked;
        if (HarvestContext::HoseWindow* w = c.hoseWindowNow()) {
          const uint32_t other = w->counted ? c.memory.claimNeighbour(w->id, c.params.hose_neighbour_radius) : 0;
          if (other != 0) {
            c.event(HarvestEvent::kPickConfirmed, other,
                    "boll " + std::to_string(other) + " picked: went into the hose with boll " + std::to_string(w->id));
            continue;
          }
          w->counted = true;
          c.memory.hoseEvidence(w->id);
          c.event(HarvestEvent::kPickConfirmed, w->id,
                  "boll " + std::to_string(w->id) + " picked: passed the hose sensor");
        } else {
          c.event(HarvestEvent::kPickConfirmed, 0, "a boll passed the hose sensor outside a pick");
        }
      }
    }
    if (count < c.hose_seen && c.hose_seen_valid)
      c.event(HarvestEvent::kWarning, 0, "hose count went back (" + std::to_string(c.hose_seen) + " -> " +
                                             std::to_string(count) + "): bridge restarted?");
    c.hose_seen = count;
    c.hose_seen_valid = true;
  }
  // A fresh frame: remember the bolls, settle pending verifications.
  if (std::isfinite(inputs.bolls_stamp) && inputs.bolls_stamp > c.memory.lastFrameStamp() &&
      inputs.bolls_stamp <= c.now + 1.0) {
    const FrameUpdate u = c.memory.addFrame(inputs.bolls, inputs.bolls_stamp, inputs.bolls_pose);
    for (uint32_t id : u.detected) {
      ++c.detected;
      const BollRecord* r = c.memory.find(id);
      c.event(HarvestEvent::kBollDetected, id,
              r ? "boll " + std::to_string(id) + " detected: " + bollText(targetOf(*r), c.memory.relativeX(*r))
                : "boll " + std::to_string(id) + " detected");
    }
    for (uint32_t id : u.confirmed) {
      if (c.params.hose_sensor) continue;  // counted when it passed the hose
      ++c.picked;
      c.event(HarvestEvent::kPickConfirmed, id, "boll " + std::to_string(id) + " gone from the frames: picked");
    }
    if (c.params.hose_sensor) {
      c.gone_without_count += static_cast<int>(u.unseen.size());  // a boll's last attempt only
      if (c.params.hose_check_attempts > 0 && c.gone_without_count >= c.params.hose_check_attempts &&
          !c.hose_warned) {
        c.hose_warned = true;
        c.event(HarvestEvent::kWarning, 0,
                std::to_string(c.gone_without_count) +
                    " bolls in a row left their place without a hose count: check the hose sensor "
                    "(unplugged, dirty or blocked hose?)");
      }
    }
    // Not in the hose and not seen again: no evidence of where it is (mostly still on the plant,
    // hidden from the stereo; sometimes knocked off), so neither picked nor dropped.
    for (uint32_t id : u.unseen) {
      ++c.uncertain;
      c.event(HarvestEvent::kPickFailed, id,
              "boll " + std::to_string(id) +
                  " not through the hose and not seen again at its place: uncertain (on the plant out of "
                  "view, or knocked off)");
    }
    for (uint32_t id : u.uncertain) {
      ++c.uncertain;
      c.event(HarvestEvent::kPickFailed, id,
              "boll " + std::to_string(id) + ": neither the hose nor the frames settled the pick: uncertain");
    }
    for (const auto& [id, was] : u.reappeared) {
      uint32_t* n = was == BollRecord::Status::kUncertain ? &c.uncertain
                    : c.params.hose_sensor                  ? nullptr  // the hose's count stands
                                                            : &c.picked;
      if (n && *n > 0) --*n;
      c.event(HarvestEvent::kPickFailed, id,
              "boll " + std::to_string(id) + " (" + bollStatusName(was) + ") seen again at its place");
    }
    for (uint32_t id : u.retry)
      c.event(HarvestEvent::kPickFailed, id, "boll " + std::to_string(id) + " not picked: retry");
    for (uint32_t id : u.given_up) {
      ++c.failed;
      c.event(HarvestEvent::kPickFailed, id, "boll " + std::to_string(id) + " still there: given up");
    }
    std::vector<uint32_t> unreachable;
    for (const auto& r : c.memory.records())
      if (!r.reach_reported && c.memory.isCandidate(r) && !c.memory.inReach(r)) unreachable.push_back(r.id);
    for (uint32_t id : unreachable) {
      BollRecord* r = c.memory.find(id);
      r->reach_reported = true;
      c.event(HarvestEvent::kBollSkipped, id,
              "boll " + std::to_string(id) + " out of reach (h " + std::to_string(r->horizontal) +
                  ", v " + std::to_string(r->vertical) + " m)");
    }
  }
  // The rover's motion since each boll was seen, and the boll worked on at its newest place.
  if (c.params.motion_compensation) c.memory.compensate(inputs.pose);
  if (c.target && !c.target->locked) {
    const BollRecord* r = c.memory.find(c.target->id);
    if (c.params.refresh_target && r && r->status == BollRecord::Status::kCandidate)
      c.target = targetOf(*r);
    else if (c.params.motion_compensation && c.target->has_odom)
      targetsFromOdom(c.target->odom, inputs.pose, c.params, c.target->horizontal, c.target->vertical);
  }
  applyCommands();
  // Safety: any fault aborts to FAULT (paused or not).
  std::string why;
  if (topIs(*root_, "HOMING")) {
    uint16_t ignored = kFaultNotHomed;
    if (c.now - c.home_cmd_time < c.params.input_timeout)
      ignored |= kFaultLimit | kFaultHomingFailed | kFaultBadCommand | kFaultWatchdog;
    why = harvestFaultReason(c, false, ignored, false);
  } else if (topIs(*root_, "HARVEST")) {
    why = harvestFaultReason(c, true, 0, false);
  }
  if (!why.empty()) root_->abort(c, c.now, why);
  root_->tick(c, c.now);
  c.start_requested = c.stop_requested = c.reset_requested = false;
  if ((topIs(*root_, "HOMING") || topIs(*root_, "HARVEST")) && std::isfinite(c.started_at))
    c.elapsed = c.now - c.started_at;
  // Outputs, checked finite.
  out.manip = c.manip;
  if (!std::isfinite(out.manip.horizontal) || !std::isfinite(out.manip.vertical) ||
      !std::isfinite(out.manip.max_speed)) {
    out.manip.action = ManipulatorRequest::kStop;
    out.manip.horizontal = out.manip.vertical = out.manip.max_speed = 0.0;
  }
  out.nav = c.nav_out;
  if (out.nav && (!std::isfinite(out.nav->creep_distance) || !std::isfinite(out.nav->max_speed)))
    out.nav = NavigationRequest{NavigationRequest::kPause, 0.0, 0.0};
  out.events = std::move(c.events);
  c.events.clear();
  out.status = status();
  return out;
}

HarvestStatus HarvestMachine::status() const {
  const HarvestContext& c = *ctx_;
  HarvestStatus s;
  s.state = root_->activeLeafPath();
  if (const auto last = root_->lastTransition()) {
    s.previous_state = last->from;
    s.last_outcome = last->outcome;
    s.last_transition_reason = last->reason;
    s.last_transition_stamp = last->stamp;
  }
  s.running = topIs(*root_, "HOMING") || topIs(*root_, "HARVEST");
  s.paused = root_->paused();
  s.estop = c.estop;
  s.fault = topIs(*root_, "FAULT") ? c.fault : "";
  s.bolls_detected = c.detected;
  s.bolls_attempted = c.attempted;
  s.bolls_picked = c.picked;
  s.bolls_failed = c.failed;
  s.bolls_dropped = 0;  // no shipped sensor sees a boll fall (HarvestStatus::bolls_dropped)
  s.bolls_uncertain = c.uncertain;
  s.distance_travelled = c.distance;
  s.elapsed = c.elapsed;
  return s;
}

MachineStructure harvestStructure(const HarvestParams& params) {
  StateMachine<HarvestContext>* nested = nullptr;
  return buildHarvestMachine(params, &nested)->structure();
}

}  // namespace task
}  // namespace cotton_rover
