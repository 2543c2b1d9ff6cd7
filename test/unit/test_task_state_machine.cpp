// The generic task state machine library: table checks, ticking, timeouts, nesting and paths,
// preemption, pause, abort, the transition log and introspection.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "cotton_rover/task/state_machine.h"

namespace tk = cotton_rover::task;

namespace {

/// Shared data of the test machines: scripted outcomes and a trace of calls.
struct Ctx {
  std::map<std::string, std::string> next;  // state -> outcome to return (consumed)
  std::vector<std::string> trace;
  int ticks = 0;
};

using Sm = tk::StateMachine<Ctx>;
using Builder = tk::StateMachineBuilder<Ctx>;

/// A leaf that returns ctx.next[name] once, if set.
class Scripted : public tk::State<Ctx> {
 public:
  Scripted(std::string name, std::vector<std::string> outcomes, double timeout = 0.0, bool finish = false)
      : tk::State<Ctx>(std::move(name), std::move(outcomes), timeout), finish_(finish) {}
  void onEnter(Ctx& c, double) override { c.trace.push_back("enter " + name()); }
  void onExit(Ctx& c, double) override { c.trace.push_back("exit " + name()); }
  void onPause(Ctx& c, double) override { c.trace.push_back("pause " + name()); }
  void onResume(Ctx& c, double) override { c.trace.push_back("resume " + name()); }
  std::optional<tk::Outcome> tick(Ctx& c, double) override {
    ++c.ticks;
    const auto it = c.next.find(name());
    if (it == c.next.end()) return std::nullopt;
    tk::Outcome o(it->second, name() + " says " + it->second);
    c.next.erase(it);
    return o;
  }
  bool finishOnPreempt() const override { return finish_; }

 private:
  bool finish_;
};

std::unique_ptr<Scripted> leaf(const std::string& n, std::vector<std::string> o, double timeout = 0.0,
                               bool finish = false) {
  return std::make_unique<Scripted>(n, std::move(o), timeout, finish);
}

bool hasError(const Sm& m, const std::string& text) {
  for (const auto& e : m.errors())
    if (e.find(text) != std::string::npos) return true;
  return false;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += x + "\n";
  return s;
}

/// A -go-> B -go-> done, B -back-> A.
std::unique_ptr<Sm> simple() {
  Builder b("simple");
  b.addState(leaf("A", {"go"}), {{"go", "B"}})
      .addState(leaf("B", {"go", "back"}), {{"go", "done"}, {"back", "A"}})
      .initial("A")
      .outcomes({"done"});
  return b.build();
}

}  // namespace

TEST(TaskStateMachine, ValidTableHasNoErrors) {
  auto m = simple();
  EXPECT_TRUE(m->valid()) << joined(m->errors());
}

TEST(TaskStateMachine, BuilderRejectsUnmappedOutcome) {
  Builder b("m");
  b.addState(leaf("A", {"go", "fail"}), {{"go", "done"}}).initial("A").outcomes({"done"});
  auto m = b.build();
  EXPECT_FALSE(m->valid());
  EXPECT_TRUE(hasError(*m, "outcome 'fail' is not mapped")) << joined(m->errors());
  Ctx c;
  EXPECT_FALSE(m->start(c, 0.0)) << "an invalid machine must refuse to start";
  EXPECT_FALSE(m->running());
}

TEST(TaskStateMachine, BuilderRejectsTimeoutOutcomeNotMapped) {
  Builder b("m");
  b.addState(leaf("A", {"go"}, 2.0), {{"go", "done"}}).initial("A").outcomes({"done"});
  auto m = b.build();
  EXPECT_TRUE(hasError(*m, "outcome 'timeout' is not mapped")) << joined(m->errors());
}

TEST(TaskStateMachine, BuilderRejectsUnknownTargetAndUndeclaredOutcome) {
  Builder b("m");
  b.addState(leaf("A", {"go"}), {{"go", "NOWHERE"}, {"extra", "done"}}).initial("A").outcomes({"done"});
  auto m = b.build();
  EXPECT_TRUE(hasError(*m, "goes to unknown target 'NOWHERE'")) << joined(m->errors());
  EXPECT_TRUE(hasError(*m, "maps undeclared outcome 'extra'")) << joined(m->errors());
}

TEST(TaskStateMachine, BuilderRejectsUnreachableState) {
  Builder b("m");
  b.addState(leaf("A", {"go"}), {{"go", "done"}})
      .addState(leaf("ISLAND", {"go"}), {{"go", "A"}})
      .initial("A")
      .outcomes({"done"});
  auto m = b.build();
  EXPECT_TRUE(hasError(*m, "state 'ISLAND' is unreachable")) << joined(m->errors());
}

TEST(TaskStateMachine, BuilderRejectsDuplicatesAndMissingInitial) {
  Builder b("m");
  b.addState(leaf("A", {"go"}), {{"go", "done"}}).addState(leaf("A", {"go"}), {{"go", "done"}}).outcomes({"done"});
  auto m = b.build();
  EXPECT_TRUE(hasError(*m, "duplicate state name 'A'")) << joined(m->errors());
  EXPECT_TRUE(hasError(*m, "no initial state")) << joined(m->errors());

  Builder b2("m2");
  b2.addState(leaf("A", {"go"}), {{"go", "done"}}).initial("Z").abortState("Q").outcomes({"done"});
  auto m2 = b2.build();
  EXPECT_TRUE(hasError(*m2, "initial state 'Z' does not exist")) << joined(m2->errors());
  EXPECT_TRUE(hasError(*m2, "abort state 'Q' does not exist")) << joined(m2->errors());
}

TEST(TaskStateMachine, BuilderReportsEveryErrorAtOnceAndNestedErrors) {
  Builder inner("INNER");
  inner.addState(leaf("X", {"go", "lost"}), {{"go", "ok"}}).initial("X").outcomes({"ok"});
  Builder b("outer");
  b.addState(inner.build(), {{"ok", "done"}})  // 'preempted' and 'aborted' not mapped
      .addState(leaf("bad/name", {"go"}), {{"go", "done"}})
      .initial("INNER")
      .outcomes({"done"});
  auto m = b.build();
  EXPECT_TRUE(hasError(*m, "outer/INNER: state 'X' outcome 'lost' is not mapped")) << joined(m->errors());
  EXPECT_TRUE(hasError(*m, "state 'INNER' outcome 'preempted' is not mapped")) << joined(m->errors());
  EXPECT_TRUE(hasError(*m, "state 'INNER' outcome 'aborted' is not mapped")) << joined(m->errors());
  EXPECT_TRUE(hasError(*m, "'bad/name' contains")) << joined(m->errors());
  EXPECT_TRUE(hasError(*m, "state 'bad/name' is unreachable")) << joined(m->errors());
  EXPECT_GE(m->errors().size(), 5u);
}

TEST(TaskStateMachine, TicksFollowTheTableAndLogEveryTransition) {
  auto m = simple();
  Ctx c;
  std::vector<tk::TransitionRecord> seen;
  m->setTransitionObserver([&](const tk::TransitionRecord& r) { seen.push_back(r); });
  ASSERT_TRUE(m->start(c, 1.0));
  EXPECT_EQ(m->activeLeafPath(), "A");
  EXPECT_FALSE(m->tick(c, 1.1));  // no outcome yet
  c.next["A"] = "go";
  EXPECT_FALSE(m->tick(c, 1.2));
  EXPECT_EQ(m->activeLeafPath(), "B");
  c.next["B"] = "back";
  m->tick(c, 1.3);
  EXPECT_EQ(m->activeLeafPath(), "A");
  c.next["A"] = "go";
  c.next["B"] = "go";  // A -> B -> done within one tick
  const auto out = m->tick(c, 1.4);
  ASSERT_TRUE(out);
  EXPECT_EQ(out->name, "done");
  EXPECT_FALSE(m->running());
  ASSERT_TRUE(m->result());
  EXPECT_EQ(m->result()->name, "done");

  const auto log = m->transitionLog();
  ASSERT_EQ(log.size(), 5u);
  EXPECT_EQ(log[0].outcome, "start");
  EXPECT_EQ(log[1].from, "A");
  EXPECT_EQ(log[1].outcome, "go");
  EXPECT_EQ(log[1].to, "B");
  EXPECT_DOUBLE_EQ(log[1].stamp, 1.2);
  EXPECT_EQ(log[1].reason, "A says go");
  EXPECT_EQ(log[2].to, "A");
  EXPECT_EQ(log[4].from, "B");
  EXPECT_EQ(log[4].to, ":done");
  EXPECT_EQ(seen.size(), log.size()) << "the observer sees every transition";
  // Enter/exit order.
  const std::vector<std::string> expect{"enter A", "exit A", "enter B", "exit B", "enter A",
                                        "exit A", "enter B", "exit B"};
  EXPECT_EQ(c.trace, expect);
}

TEST(TaskStateMachine, LogIsABoundedRing) {
  Builder b("ring");
  b.addState(leaf("A", {"go"}), {{"go", "B"}}).addState(leaf("B", {"go"}), {{"go", "A"}}).initial("A").logCapacity(4);
  auto m = b.build();
  ASSERT_TRUE(m->valid()) << joined(m->errors());
  Ctx c;
  m->start(c, 0.0);
  for (int i = 1; i <= 10; ++i) {
    c.next[i % 2 ? "A" : "B"] = "go";
    m->tick(c, i);
  }
  const auto log = m->transitionLog();
  ASSERT_EQ(log.size(), 4u);
  EXPECT_DOUBLE_EQ(log.back().stamp, 10.0);
  EXPECT_DOUBLE_EQ(log.front().stamp, 7.0);
}

TEST(TaskStateMachine, TimeoutProducesTheTimeoutOutcome) {
  Builder b("m");
  b.addState(leaf("WAIT", {"go"}, 2.0), {{"go", "done"}, {"timeout", "SAFE"}})
      .addState(leaf("SAFE", {"go"}), {{"go", "done"}})
      .initial("WAIT")
      .outcomes({"done"});
  auto m = b.build();
  ASSERT_TRUE(m->valid()) << joined(m->errors());
  Ctx c;
  m->start(c, 10.0);
  m->tick(c, 11.9);
  EXPECT_EQ(m->activeLeafPath(), "WAIT");
  m->tick(c, 12.0);
  EXPECT_EQ(m->activeLeafPath(), "SAFE");
  const auto log = m->transitionLog();
  EXPECT_EQ(log.back().outcome, "timeout");
  EXPECT_NE(log.back().reason.find("WAIT timed out after 2 s"), std::string::npos) << log.back().reason;
}

TEST(TaskStateMachine, BadTimesAreIgnored) {
  auto m = simple();
  Ctx c;
  m->start(c, 5.0);
  c.next["A"] = "go";
  m->tick(c, std::numeric_limits<double>::quiet_NaN());
  m->tick(c, 4.0);  // backwards
  EXPECT_EQ(m->activeLeafPath(), "A");
  EXPECT_EQ(c.ticks, 0);
  m->tick(c, 5.1);
  EXPECT_EQ(m->activeLeafPath(), "B");
}

TEST(TaskStateMachine, UndeclaredOutcomeAborts) {
  Builder b("m");
  b.addState(leaf("A", {"go"}), {{"go", "done"}}).initial("A").outcomes({"done"});
  auto m = b.build();
  Ctx c;
  m->start(c, 0.0);
  c.next["A"] = "surprise";
  const auto out = m->tick(c, 1.0);
  ASSERT_TRUE(out);
  EXPECT_EQ(out->name, "aborted");
  EXPECT_NE(out->reason.find("undeclared outcome 'surprise'"), std::string::npos);
}

namespace {

/// root: IDLE -go-> WORK(nested: STEP1 -go-> STEP2(nested: LEAF) ...) ; FAULT is the abort state.
std::unique_ptr<Sm> nested(bool leaf_finishes_on_preempt = false) {
  Builder inner("STEP2");
  inner.addState(leaf("LEAF", {"go"}, 0.0, leaf_finishes_on_preempt), {{"go", "ok"}}).initial("LEAF").outcomes({"ok"});
  Builder work("WORK");
  work.addState(leaf("STEP1", {"go"}), {{"go", "STEP2"}})
      .addState(inner.build(), {{"ok", "finished"}, {"preempted", "preempted"}, {"aborted", "finished"}})
      .initial("STEP1")
      .outcomes({"finished"});
  Builder root("root");
  root.addState(leaf("IDLE", {"go"}), {{"go", "WORK"}})
      .addState(work.build(), {{"finished", "IDLE"}, {"preempted", "IDLE"}, {"aborted", "FAULT"}})
      .addState(leaf("FAULT", {"reset"}), {{"reset", "IDLE"}})
      .initial("IDLE")
      .abortState("FAULT");
  return root.build();
}

}  // namespace

TEST(TaskStateMachine, NestedMachinesGiveFullPaths) {
  auto m = nested();
  ASSERT_TRUE(m->valid()) << joined(m->errors());
  Ctx c;
  m->start(c, 0.0);
  c.next["IDLE"] = "go";
  m->tick(c, 1.0);
  EXPECT_EQ(m->activeLeafPath(), "WORK/STEP1");
  c.next["STEP1"] = "go";
  m->tick(c, 2.0);
  EXPECT_EQ(m->activeLeafPath(), "WORK/STEP2/LEAF");
  c.next["LEAF"] = "go";
  m->tick(c, 3.0);  // LEAF -go-> STEP2:ok -> WORK:finished -> IDLE in one tick
  EXPECT_EQ(m->activeLeafPath(), "IDLE");
  const auto log = m->transitionLog();
  EXPECT_EQ(log.back().from, "WORK/STEP2/LEAF");
  EXPECT_EQ(log.back().outcome, "finished");
  EXPECT_EQ(log.back().to, "IDLE");
  bool saw = false;
  for (const auto& r : log) saw |= r.from == "WORK/STEP1" && r.to == "WORK/STEP2/LEAF";
  EXPECT_TRUE(saw);
}

TEST(TaskStateMachine, StructureListsStatesTransitionsAndActiveLeaf) {
  auto m = nested();
  Ctx c;
  m->start(c, 0.0);
  c.next["IDLE"] = "go";
  c.next["STEP1"] = "go";
  m->tick(c, 1.0);
  const tk::MachineStructure s = m->structure();
  EXPECT_EQ(s.name, "root");
  const std::vector<std::string> states{"IDLE", "WORK", "WORK/STEP1", "WORK/STEP2", "WORK/STEP2/LEAF", "FAULT"};
  EXPECT_EQ(s.states, states);
  EXPECT_EQ(s.active, "WORK/STEP2/LEAF");
  auto has = [&](const std::string& f, const std::string& o, const std::string& t) {
    return std::any_of(s.transitions.begin(), s.transitions.end(), [&](const tk::TransitionEdge& e) {
      return e.from == f && e.outcome == o && e.to == t;
    });
  };
  EXPECT_TRUE(has("IDLE", "go", "WORK"));
  EXPECT_TRUE(has("WORK/STEP1", "go", "WORK/STEP2"));
  EXPECT_TRUE(has("WORK/STEP2/LEAF", "go", "WORK/STEP2:ok"));
  EXPECT_TRUE(has("WORK/STEP2", "ok", "WORK:finished"));
  EXPECT_TRUE(has("*", "aborted", "FAULT"));
}

TEST(TaskStateMachine, PreemptLeavesAnInterruptibleStateAtOnce) {
  auto m = nested(false);
  Ctx c;
  m->start(c, 0.0);
  c.next["IDLE"] = "go";
  c.next["STEP1"] = "go";
  m->tick(c, 1.0);
  ASSERT_EQ(m->activeLeafPath(), "WORK/STEP2/LEAF");
  auto* work = dynamic_cast<Sm*>(m->child("WORK"));
  ASSERT_NE(work, nullptr);
  work->requestPreempt();
  m->tick(c, 2.0);
  EXPECT_EQ(m->activeLeafPath(), "IDLE") << "WORK preempted -> IDLE";
  EXPECT_EQ(m->transitionLog().back().outcome, "preempted");
  EXPECT_TRUE(m->running());
}

TEST(TaskStateMachine, PreemptLetsAFinishingStateFinish) {
  auto m = nested(true);
  Ctx c;
  m->start(c, 0.0);
  c.next["IDLE"] = "go";
  c.next["STEP1"] = "go";
  m->tick(c, 1.0);
  m->requestPreempt();  // the whole root
  m->tick(c, 2.0);
  EXPECT_EQ(m->activeLeafPath(), "WORK/STEP2/LEAF") << "LEAF finishes first";
  EXPECT_TRUE(m->running());
  c.next["LEAF"] = "go";
  const auto out = m->tick(c, 3.0);
  ASSERT_TRUE(out);
  EXPECT_EQ(out->name, "preempted");
  EXPECT_FALSE(m->running());
  EXPECT_EQ(m->transitionLog().back().to, ":preempted");
  EXPECT_EQ(m->transitionLog().back().from, "WORK/STEP2/LEAF");
}

TEST(TaskStateMachine, PauseStopsTicksAndTimeouts) {
  Builder b("m");
  b.addState(leaf("WAIT", {"go"}, 2.0), {{"go", "done"}, {"timeout", "done"}}).initial("WAIT").outcomes({"done"});
  auto m = b.build();
  Ctx c;
  m->start(c, 0.0);
  m->tick(c, 1.0);
  const int ticks = c.ticks;
  ASSERT_TRUE(m->pause(c, 1.0));
  EXPECT_TRUE(m->paused());
  c.next["WAIT"] = "go";
  for (double t = 1.1; t < 10.0; t += 0.5) m->tick(c, t);
  EXPECT_EQ(c.ticks, ticks) << "no ticks reach a paused state";
  EXPECT_TRUE(m->running());
  c.next.clear();
  ASSERT_TRUE(m->resume(c, 10.0));
  m->tick(c, 10.5);  // 1.5 s of active time: not timed out
  EXPECT_TRUE(m->running());
  m->tick(c, 11.0);  // 2.0 s of active time
  EXPECT_FALSE(m->running());
  EXPECT_EQ(m->result()->name, "done");
  EXPECT_NE(std::find(c.trace.begin(), c.trace.end(), "pause WAIT"), c.trace.end());
  EXPECT_NE(std::find(c.trace.begin(), c.trace.end(), "resume WAIT"), c.trace.end());
}

TEST(TaskStateMachine, AbortGoesToTheAbortStateFromAnyDepth) {
  auto m = nested();
  Ctx c;
  m->start(c, 0.0);
  c.next["IDLE"] = "go";
  c.next["STEP1"] = "go";
  m->tick(c, 1.0);
  m->pause(c, 1.5);
  ASSERT_TRUE(m->abort(c, 2.0, "e-stop"));
  EXPECT_EQ(m->activeLeafPath(), "FAULT");
  EXPECT_FALSE(m->paused()) << "an abort ends a pause";
  const auto last = m->transitionLog().back();
  EXPECT_EQ(last.from, "WORK/STEP2/LEAF");
  EXPECT_EQ(last.outcome, "aborted");
  EXPECT_EQ(last.reason, "e-stop");
  EXPECT_NE(std::find(c.trace.begin(), c.trace.end(), "exit LEAF"), c.trace.end());
  EXPECT_FALSE(m->abort(c, 2.1, "again")) << "already in the abort state";
  c.next["FAULT"] = "reset";
  m->tick(c, 3.0);
  EXPECT_EQ(m->activeLeafPath(), "IDLE");
}

TEST(TaskStateMachine, AbortWithoutAbortStateEndsTheMachine) {
  auto m = simple();
  Ctx c;
  m->start(c, 0.0);
  ASSERT_TRUE(m->abort(c, 1.0, "fault"));
  EXPECT_FALSE(m->running());
  EXPECT_EQ(m->result()->name, "aborted");
  EXPECT_EQ(m->transitionLog().back().to, ":aborted");
  EXPECT_TRUE(m->start(c, 2.0)) << "a stopped machine can start again";
}

TEST(TaskStateMachine, TransitionLoopIsBoundedPerTick) {
  Builder b("loop");
  b.addState(std::make_unique<tk::LambdaState<Ctx>>(
                 "A", std::vector<std::string>{"go"},
                 [](Ctx& c, double) -> std::optional<tk::Outcome> {
                   ++c.ticks;
                   return tk::Outcome("go");
                 }),
             {{"go", "A"}})
      .initial("A")
      .maxTransitionsPerTick(5);
  auto m = b.build();
  ASSERT_TRUE(m->valid()) << joined(m->errors());
  Ctx c;
  m->start(c, 0.0);
  m->tick(c, 1.0);
  EXPECT_EQ(c.ticks, 5);
}
