#pragma once
/// @file state_machine.h
/// A small hierarchical task state machine in the spirit of SMACH / BehaviorTree.CPP, written for
/// the harvest task (docs/harvest.md).  Header-only; std only; time is passed in.
///
/// - `State<Ctx>`: a named, non-blocking state with declared outcomes.  `tick()` returns an empty
///   optional while the state is still running, or the outcome it finished with.  A state may
///   have a timeout; it then also declares the outcome "timeout", produced by its machine.
/// - `StateMachine<Ctx>` is itself a State (its terminal outcomes are its outcomes), so machines
///   nest and state paths read "HARVEST/PICK/EXTEND" (the root's own name is not in the paths).
///   Build one with `StateMachineBuilder`; `build()` checks the whole table (unmapped or
///   undeclared outcomes, unknown targets, unreachable states, duplicates, no initial state,
///   nested machines' own errors) and a machine with any error refuses to start.
/// - Preemption (`requestPreempt()`): active states that `finishOnPreempt()` are ticked until
///   they finish, others are left at once; the machine then ends with "preempted".
/// - Pause: no ticks reach the states (and their timeouts stand still); `onPause` / `onResume`
///   let them make their outputs safe and re-issue their actions.
/// - Abort (`abort(reason)`, for e-stop and faults): leaves the active states and goes straight
///   to the declared abort state, or ends the machine with "aborted" when it has none.
/// - Every transition is logged (time, from, outcome, to, reason) in a bounded ring at the root
///   and reported to an optional observer; `structure()` gives every state path, every
///   transition and the active leaf (cotton_rover/StateMachineStructure).
///
/// Every machine's outcomes are its declared terminal outcomes plus "preempted", plus "aborted"
/// when it has no abort state; a parent must map all of them.  In structure() and in the log a
/// terminal outcome as a target reads "<machine path>:<outcome>" (":<outcome>" for the root).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace cotton_rover {
namespace task {

/// Outcome names the library itself produces.
inline constexpr const char* kOutcomeTimeout = "timeout";
inline constexpr const char* kOutcomePreempted = "preempted";
inline constexpr const char* kOutcomeAborted = "aborted";

/// What a state finished with: a declared outcome name and a human-readable reason.
struct Outcome {
  std::string name;
  std::string reason;
  Outcome() = default;
  Outcome(const char* n) : name(n) {}  // NOLINT: implicit on purpose (`return "done";`)
  Outcome(std::string n, std::string r = {}) : name(std::move(n)), reason(std::move(r)) {}
};

/// One logged transition; paths are full leaf paths.
struct TransitionRecord {
  double stamp = 0.0;
  std::string from;     ///< leaf that finished ("" for the start)
  std::string outcome;  ///< outcome that caused the transition
  std::string to;       ///< leaf entered, or "<machine>:<outcome>" when a machine ended
  std::string reason;
};

/// One edge of the transition table.
struct TransitionEdge {
  std::string from, outcome, to;
};

/// Introspection of a (nested) machine: fills cotton_rover/StateMachineStructure.
struct MachineStructure {
  std::string name;
  std::vector<std::string> states;        ///< full paths, containers included
  std::vector<TransitionEdge> transitions;
  std::string active;                     ///< full path of the active leaf ("" when stopped)
};

template <class Ctx>
class StateMachine;
template <class Ctx>
class StateMachineBuilder;

/// A non-blocking state working on the typed shared data `Ctx`.
template <class Ctx>
class State {
 public:
  /// `outcomes` are the outcomes tick() may return; `timeout` > 0 [s] adds "timeout".
  State(std::string name, std::vector<std::string> outcomes, double timeout = 0.0)
      : name_(std::move(name)), outcomes_(std::move(outcomes)),
        timeout_(std::isfinite(timeout) && timeout > 0.0 ? timeout : 0.0) {}
  virtual ~State() = default;
  State(const State&) = delete;
  State& operator=(const State&) = delete;

  const std::string& name() const { return name_; }
  /// Declared outcomes, "timeout" included when the state has a timeout.
  std::vector<std::string> outcomes() const {
    std::vector<std::string> out = outcomes_;
    if (timeout_ > 0.0 && std::find(out.begin(), out.end(), kOutcomeTimeout) == out.end())
      out.push_back(kOutcomeTimeout);
    return out;
  }
  bool declares(const std::string& outcome) const {
    for (const auto& o : outcomes_)
      if (o == outcome) return true;
    return timeout_ > 0.0 && outcome == kOutcomeTimeout;
  }
  /// Time allowed in this state [s]; 0 = none.
  double timeout() const { return timeout_; }

  virtual void onEnter(Ctx& /*ctx*/, double /*now*/) {}
  /// One non-blocking step: empty = still running.
  virtual std::optional<Outcome> tick(Ctx& ctx, double now) = 0;
  virtual void onExit(Ctx& /*ctx*/, double /*now*/) {}
  /// The machine was paused: make outputs safe.  Not ticked until onResume.
  virtual void onPause(Ctx& /*ctx*/, double /*now*/) {}
  /// The machine resumed: re-issue whatever the pause interrupted.
  virtual void onResume(Ctx& /*ctx*/, double /*now*/) {}
  /// true: when preempted the state keeps being ticked until it finishes (e.g. a retract);
  /// false: it is left at once.
  virtual bool finishOnPreempt() const { return false; }

  /// Ask the state (and, for a machine, its active states) to finish early.
  virtual void requestPreempt() { preempt_requested_ = true; }
  bool preemptRequested() const { return preempt_requested_; }

  /// Full path: ancestors' names joined by '/', the root's name left out ("" for the root).
  std::string path() const {
    if (!parent_) return "";
    const std::string p = parent_->path();
    return p.empty() ? name_ : p + "/" + name_;
  }
  /// Path of the active leaf (the state itself for a leaf).
  virtual std::string activeLeafPath() const { return path(); }
  const StateMachine<Ctx>* parent() const { return parent_; }

 protected:
  /// Called by the machine when the state is entered.
  virtual void resetPreempt() { preempt_requested_ = false; }
  /// Adds this state (and its children) to `out`.
  virtual void describe(MachineStructure& out) const { out.states.push_back(path()); }
  /// Problems of a nested machine's own table.
  virtual std::vector<std::string> tableErrors() const { return {}; }

 private:
  friend class StateMachine<Ctx>;
  friend class StateMachineBuilder<Ctx>;
  std::string name_;
  std::vector<std::string> outcomes_;
  double timeout_;
  bool preempt_requested_ = false;
  StateMachine<Ctx>* parent_ = nullptr;
};

/// A leaf made of callables (tests and small glue states).
template <class Ctx>
class LambdaState : public State<Ctx> {
 public:
  using TickFn = std::function<std::optional<Outcome>(Ctx&, double)>;
  using HookFn = std::function<void(Ctx&, double)>;
  LambdaState(std::string name, std::vector<std::string> outcomes, TickFn tick,
              HookFn enter = nullptr, HookFn exit = nullptr, double timeout = 0.0,
              bool finish_on_preempt = false)
      : State<Ctx>(std::move(name), std::move(outcomes), timeout), tick_(std::move(tick)),
        enter_(std::move(enter)), exit_(std::move(exit)), finish_(finish_on_preempt) {}
  void onEnter(Ctx& c, double now) override {
    if (enter_) enter_(c, now);
  }
  std::optional<Outcome> tick(Ctx& c, double now) override {
    return tick_ ? tick_(c, now) : std::nullopt;
  }
  void onExit(Ctx& c, double now) override {
    if (exit_) exit_(c, now);
  }
  bool finishOnPreempt() const override { return finish_; }

 private:
  TickFn tick_;
  HookFn enter_, exit_;
  bool finish_;
};

/// A (nested) state machine; make one with StateMachineBuilder.
template <class Ctx>
class StateMachine : public State<Ctx> {
 public:
  /// Table problems found by build(); a machine with any refuses to start.
  const std::vector<std::string>& errors() const { return errors_; }
  bool valid() const { return errors_.empty(); }

  /// Start a root machine at its initial state.  False when invalid or already running.
  bool start(Ctx& ctx, double now) {
    if (!valid() || running_ || !std::isfinite(now)) return false;
    last_now_ = now;
    enterInitial(ctx, now);
    record({now, "", "start", activeLeafPath(), "started"});
    return true;
  }
  bool running() const { return running_; }
  bool paused() const { return paused_; }
  /// Outcome the machine last ended with (empty while running or never ended).
  const std::optional<Outcome>& result() const { return result_; }

  /// One step: ticks the active state, follows its outcome (several transitions per call, up
  /// to the builder's limit).  Returns the machine's outcome when it ends.  Non-finite or
  /// decreasing times are ignored.
  std::optional<Outcome> tick(Ctx& ctx, double now) override {
    if (ended_pending_) {  // ended by abort() between ticks: report it once (nested use)
      ended_pending_ = false;
      return result_;
    }
    if (!running_ || paused_ || !std::isfinite(now) || now < last_now_) return std::nullopt;
    last_now_ = now;
    for (int i = 0; i < max_chain_ && running_; ++i) {
      Entry& e = states_[active_];
      if (preempting_ && !e.state->finishOnPreempt()) {
        const std::string from = e.state->activeLeafPath();
        e.state->onExit(ctx, now);
        return end(from, Outcome(kOutcomePreempted, "preempt requested"), now);
      }
      std::optional<Outcome> out;
      if (e.state->timeout() > 0.0 && now - entered_ >= e.state->timeout()) {
        out = Outcome(kOutcomeTimeout, e.state->name() + " timed out after " +
                                           number(e.state->timeout()) + " s");
      } else {
        out = e.state->tick(ctx, now);
      }
      if (!out) return std::nullopt;
      const std::string from = e.state->activeLeafPath();
      e.state->onExit(ctx, now);
      if (preempting_) return end(from, Outcome(kOutcomePreempted, "preempt requested"), now);
      const auto it = e.transitions.find(out->name);
      if (!e.state->declares(out->name) || it == e.transitions.end()) {
        const std::string why = e.state->name() + " returned undeclared outcome '" + out->name + "'";
        if (!abort_state_.empty()) {
          enter(ctx, index_.at(abort_state_), now);
          record({now, from, kOutcomeAborted, activeLeafPath(), why});
          continue;
        }
        return end(from, Outcome(kOutcomeAborted, why), now);
      }
      const auto target = index_.find(it->second);
      if (target == index_.end()) return end(from, Outcome(it->second, out->reason), now);
      enter(ctx, target->second, now);
      record({now, from, out->name, activeLeafPath(), out->reason});
    }
    return std::nullopt;
  }

  /// Nested use: entering the machine starts it at its initial state.
  void onEnter(Ctx& ctx, double now) override {
    last_now_ = now;
    enterInitial(ctx, now);
  }
  /// Leaving the machine (parent transition, timeout, abort) leaves its active state.
  void onExit(Ctx& ctx, double now) override {
    if (running_) {
      states_[active_].state->onExit(ctx, now);
      last_leaf_ = states_[active_].state->activeLeafPath();
      running_ = false;
    }
    paused_ = false;
    preempting_ = false;
    ended_pending_ = false;
  }
  void onPause(Ctx& ctx, double now) override {
    if (!running_) return;
    paused_at_ = now;
    states_[active_].state->onPause(ctx, now);
  }
  void onResume(Ctx& ctx, double now) override {
    if (!running_) return;
    if (std::isfinite(paused_at_) && now > paused_at_) entered_ += now - paused_at_;
    paused_at_ = std::numeric_limits<double>::quiet_NaN();
    states_[active_].state->onResume(ctx, now);
  }
  bool finishOnPreempt() const override { return true; }

  /// Root use: stop ticking the states (their timeouts stand still).  False if not running.
  bool pause(Ctx& ctx, double now) {
    if (!running_ || paused_) return false;
    paused_ = true;
    onPause(ctx, now);
    return true;
  }
  /// Root use: continue after pause().
  bool resume(Ctx& ctx, double now) {
    if (!running_ || !paused_) return false;
    paused_ = false;
    onResume(ctx, now);
    return true;
  }

  /// Active states get a chance to finish, then the machine ends with "preempted".
  void requestPreempt() override {
    State<Ctx>::requestPreempt();
    if (!running_) return;
    preempting_ = true;
    states_[active_].state->requestPreempt();
  }

  /// Leave the active states now and enter the abort state (or end with "aborted").
  /// False when not running or already in the abort state.
  bool abort(Ctx& ctx, double now, const std::string& reason) {
    if (!running_) return false;
    if (!abort_state_.empty() && states_[active_].state->name() == abort_state_) return false;
    const std::string from = states_[active_].state->activeLeafPath();
    states_[active_].state->onExit(ctx, now);
    paused_ = false;
    preempting_ = false;
    if (!abort_state_.empty()) {
      enter(ctx, index_.at(abort_state_), now);
      record({now, from, kOutcomeAborted, activeLeafPath(), reason});
    } else {
      end(from, Outcome(kOutcomeAborted, reason), now);
      ended_pending_ = this->parent() != nullptr;
    }
    return true;
  }

  /// Child state by name (nullptr if none).
  State<Ctx>* child(const std::string& name) const {
    const auto it = index_.find(name);
    return it == index_.end() ? nullptr : states_[it->second].state.get();
  }
  /// Direct child that is active (nullptr when not running).
  const State<Ctx>* active() const { return running_ ? states_[active_].state.get() : nullptr; }
  /// Time the active child was entered [s] (shifted by pauses).
  double activeSince() const { return entered_; }

  std::string activeLeafPath() const override {
    return running_ ? states_[active_].state->activeLeafPath() : last_leaf_;
  }

  /// Every state, every transition, the active leaf.
  MachineStructure structure() const {
    MachineStructure s;
    s.name = this->name();
    describeChildren(s);
    s.active = running_ ? activeLeafPath() : "";
    return s;
  }

  /// The transition log of the whole tree, oldest first (bounded ring at the root).
  std::vector<TransitionRecord> transitionLog() const {
    const StateMachine* r = root();
    return std::vector<TransitionRecord>(r->log_.begin(), r->log_.end());
  }
  /// The newest logged transition, if any.
  std::optional<TransitionRecord> lastTransition() const {
    const StateMachine* r = root();
    if (r->log_.empty()) return std::nullopt;
    return r->log_.back();
  }
  /// Called for every transition anywhere in the tree (set it on the root).
  void setTransitionObserver(std::function<void(const TransitionRecord&)> fn) {
    observer_ = std::move(fn);
  }

 protected:
  void describe(MachineStructure& out) const override {
    if (this->parent()) out.states.push_back(this->path());
    describeChildren(out);
  }
  std::vector<std::string> tableErrors() const override { return errors_; }
  void resetPreempt() override {
    State<Ctx>::resetPreempt();
    preempting_ = false;
  }

 private:
  friend class StateMachineBuilder<Ctx>;
  struct Entry {
    std::unique_ptr<State<Ctx>> state;
    std::map<std::string, std::string> transitions;
  };

  StateMachine(std::string name, std::vector<std::string> outcomes, double timeout)
      : State<Ctx>(std::move(name), std::move(outcomes), timeout) {}

  static std::string number(double v) {
    std::string s = std::to_string(v);
    while (s.size() > 1 && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
  }
  const StateMachine* root() const {
    const StateMachine* m = this;
    while (m->parent()) m = m->parent();
    return m;
  }
  StateMachine* root() {
    StateMachine* m = this;
    while (m->State<Ctx>::parent_) m = m->State<Ctx>::parent_;
    return m;
  }
  void record(TransitionRecord rec) {
    StateMachine* r = root();
    r->log_.push_back(rec);
    while (r->log_.size() > r->log_capacity_) r->log_.pop_front();
    if (r->observer_) r->observer_(r->log_.back());
  }
  std::string terminalPath(const std::string& outcome) const { return this->path() + ":" + outcome; }

  void enterInitial(Ctx& ctx, double now) {
    running_ = true;
    paused_ = false;
    preempting_ = false;
    ended_pending_ = false;
    result_.reset();
    this->resetPreempt();
    enter(ctx, index_.at(initial_), now);
  }
  void enter(Ctx& ctx, size_t idx, double now) {
    active_ = idx;
    entered_ = now;
    states_[idx].state->resetPreempt();
    states_[idx].state->onEnter(ctx, now);
  }
  /// End the machine: log (the parent logs a nested machine's exit), return the outcome.
  std::optional<Outcome> end(const std::string& from, Outcome out, double now) {
    last_leaf_ = from;
    running_ = false;
    preempting_ = false;
    result_ = out;
    if (!this->parent()) record({now, from, out.name, terminalPath(out.name), out.reason});
    return out;
  }
  void describeChildren(MachineStructure& out) const {
    for (const auto& e : states_) e.state->describe(out);
    for (const auto& e : states_) {
      for (const auto& [outcome, target] : e.transitions) {
        const auto t = index_.find(target);
        out.transitions.push_back({e.state->path(), outcome,
                                   t == index_.end() ? terminalPath(target)
                                                     : states_[t->second].state->path()});
      }
    }
    if (!abort_state_.empty()) {
      const std::string any = this->path().empty() ? "*" : this->path() + "/*";
      out.transitions.push_back({any, kOutcomeAborted, states_[index_.at(abort_state_)].state->path()});
    }
  }

  std::vector<Entry> states_;
  std::map<std::string, size_t> index_;
  std::string initial_;
  std::string abort_state_;
  std::vector<std::string> errors_;
  int max_chain_ = 16;
  size_t log_capacity_ = 256;

  bool running_ = false;
  bool paused_ = false;
  bool preempting_ = false;
  bool ended_pending_ = false;
  size_t active_ = 0;
  double entered_ = 0.0;
  double last_now_ = -std::numeric_limits<double>::infinity();
  double paused_at_ = std::numeric_limits<double>::quiet_NaN();
  std::string last_leaf_;
  std::optional<Outcome> result_;
  std::deque<TransitionRecord> log_;
  std::function<void(const TransitionRecord&)> observer_;
};

/// Builds and checks a StateMachine.
template <class Ctx>
class StateMachineBuilder {
 public:
  explicit StateMachineBuilder(std::string name) : name_(std::move(name)) {}

  /// Add a state with its transitions {outcome -> state name or terminal outcome}.
  StateMachineBuilder& addState(std::unique_ptr<State<Ctx>> state,
                                std::map<std::string, std::string> transitions) {
    entries_.push_back({std::move(state), std::move(transitions)});
    return *this;
  }
  /// The state the machine starts in.
  StateMachineBuilder& initial(std::string name) {
    initial_ = std::move(name);
    return *this;
  }
  /// Terminal outcomes of the machine ("preempted", and "aborted" without an abort state,
  /// are added automatically).
  StateMachineBuilder& outcomes(std::vector<std::string> terminal) {
    terminal_ = std::move(terminal);
    return *this;
  }
  /// State that abort() goes to (from anywhere).
  StateMachineBuilder& abortState(std::string name) {
    abort_state_ = std::move(name);
    return *this;
  }
  /// Time allowed in the whole machine when nested [s]; 0 = none (adds outcome "timeout").
  StateMachineBuilder& timeout(double seconds) {
    timeout_ = seconds;
    return *this;
  }
  /// Transition log ring size (root only).
  StateMachineBuilder& logCapacity(size_t n) {
    log_capacity_ = n < 1 ? 1 : n;
    return *this;
  }
  /// Most transitions followed within one tick (a guard against outcome loops).
  StateMachineBuilder& maxTransitionsPerTick(int n) {
    max_chain_ = n < 1 ? 1 : n;
    return *this;
  }

  /// The machine with every table problem in errors(); it refuses to start if there is any.
  std::unique_ptr<StateMachine<Ctx>> build() {
    std::vector<std::string> errors;
    std::set<std::string> terminal(terminal_.begin(), terminal_.end());
    terminal.insert(kOutcomePreempted);
    if (abort_state_.empty()) terminal.insert(kOutcomeAborted);
    auto check_name = [&](const std::string& n, const std::string& what) {
      if (n.empty()) errors.push_back(name_ + ": " + what + " has an empty name");
      if (n.find_first_of("/:*") != std::string::npos)
        errors.push_back(name_ + ": " + what + " '" + n + "' contains '/', ':' or '*'");
    };
    check_name(name_, "machine");
    std::vector<std::string> outs(terminal.begin(), terminal.end());
    std::unique_ptr<StateMachine<Ctx>> m(new StateMachine<Ctx>(name_, outs, timeout_));
    m->max_chain_ = max_chain_;
    m->log_capacity_ = log_capacity_;
    if (entries_.empty()) errors.push_back(name_ + ": no states");
    for (auto& e : entries_) {
      if (!e.state) {
        errors.push_back(name_ + ": a null state was added");
        continue;
      }
      const std::string& n = e.state->name();
      check_name(n, "state");
      if (m->index_.count(n)) {
        errors.push_back(name_ + ": duplicate state name '" + n + "'");
        continue;
      }
      if (terminal.count(n))
        errors.push_back(name_ + ": state '" + n + "' has the name of a terminal outcome");
      for (const auto& inner : e.state->tableErrors()) errors.push_back(name_ + "/" + inner);
      m->index_[n] = m->states_.size();
      e.state->parent_ = m.get();
      m->states_.push_back({std::move(e.state), std::move(e.transitions)});
    }
    entries_.clear();
    for (const auto& e : m->states_) {
      const std::string& n = e.state->name();
      for (const auto& o : e.state->outcomes())
        if (!e.transitions.count(o))
          errors.push_back(name_ + ": state '" + n + "' outcome '" + o + "' is not mapped");
      for (const auto& [o, target] : e.transitions) {
        if (!e.state->declares(o))
          errors.push_back(name_ + ": state '" + n + "' maps undeclared outcome '" + o + "'");
        if (!m->index_.count(target) && !terminal.count(target))
          errors.push_back(name_ + ": state '" + n + "' outcome '" + o + "' goes to unknown target '" +
                           target + "'");
      }
    }
    if (initial_.empty()) errors.push_back(name_ + ": no initial state");
    else if (!m->index_.count(initial_))
      errors.push_back(name_ + ": initial state '" + initial_ + "' does not exist");
    if (!abort_state_.empty() && !m->index_.count(abort_state_))
      errors.push_back(name_ + ": abort state '" + abort_state_ + "' does not exist");
    // Reachability from the initial and the abort state.
    std::set<std::string> seen;
    std::vector<std::string> todo;
    if (m->index_.count(initial_)) todo.push_back(initial_);
    if (m->index_.count(abort_state_)) todo.push_back(abort_state_);
    while (!todo.empty()) {
      const std::string s = todo.back();
      todo.pop_back();
      if (!seen.insert(s).second) continue;
      for (const auto& [o, target] : m->states_[m->index_.at(s)].transitions)
        if (m->index_.count(target) && !seen.count(target)) todo.push_back(target);
    }
    if (m->index_.count(initial_))
      for (const auto& e : m->states_)
        if (!seen.count(e.state->name()))
          errors.push_back(name_ + ": state '" + e.state->name() + "' is unreachable");
    m->initial_ = initial_;
    m->abort_state_ = m->index_.count(abort_state_) ? abort_state_ : std::string();
    m->errors_ = errors;
    return m;
  }

 private:
  struct Pending {
    std::unique_ptr<State<Ctx>> state;
    std::map<std::string, std::string> transitions;
  };
  std::string name_;
  std::vector<Pending> entries_;
  std::string initial_;
  std::string abort_state_;
  std::vector<std::string> terminal_;
  double timeout_ = 0.0;
  size_t log_capacity_ = 256;
  int max_chain_ = 16;
};

}  // namespace task
}  // namespace cotton_rover
