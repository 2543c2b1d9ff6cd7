// Closed loop: the harvest machine against the kinematic fake world picks dense rows of bolls
// (~18 bolls/m) and the simulated time per boll is measured.
//
// Rows are laid out like the simulator's field (config/scenarios/paper_picking.yaml): plants
// 0.25 m apart with 4-5 bolls each (~18 bolls/m), bolls 0.05 m (std) along the row around their
// plant, at 0.3-1.2 m height, 0.30 +- 0.08 m deep; a fixed-seed generator, no randomness.
// Time per boll = (last pick - first pick) / (n - 1) from the fake's own pick times: the cycle
// of a long dense row, without the approach to its first boll (reported separately).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "test_task_fakes.h"

using namespace task_fakes;

namespace {

/// Deterministic plant-clustered row of `n` bolls starting near s = 1 m.
std::vector<FakeBoll> plantRow(int n, uint32_t seed) {
  uint32_t x = seed;
  auto uniform = [&] {
    x = x * 1664525u + 1013904223u;
    return (x >> 8) / static_cast<double>(1u << 24);
  };
  auto normal = [&] {  // Irwin-Hall approximation of N(0, 1)
    double a = 0.0;
    for (int i = 0; i < 4; ++i) a += uniform();
    return (a - 2.0) * 1.732;
  };
  std::vector<FakeBoll> row;
  for (int plant = 0; static_cast<int>(row.size()) < n; ++plant) {
    const int k = uniform() < 0.5 ? 4 : 5;
    for (int j = 0; j < k && static_cast<int>(row.size()) < n; ++j) {
      FakeBoll b;
      b.id = 100 + static_cast<uint32_t>(row.size());
      b.s = 1.0 + 0.25 * plant + 0.05 * normal();
      b.v = 0.3 + 0.9 * uniform();
      b.h = std::clamp(0.30 + 0.08 * normal(), 0.12, 0.55);
      row.push_back(b);
    }
  }
  return row;
}

/// `n` bolls evenly 1/18 m apart: the worst case for stops.
std::vector<FakeBoll> evenRow(int n) {
  std::vector<FakeBoll> row;
  for (int i = 0; i < n; ++i) {
    FakeBoll b;
    b.id = 100 + static_cast<uint32_t>(i);
    b.s = 1.0 + i / 18.0 + 0.012 * std::sin(1.7 * i);
    b.h = 0.30 + 0.10 * std::sin(2.3 * i + 0.4);
    b.v = 0.55 + 0.25 * std::sin(1.1 * i);
    row.push_back(b);
  }
  return row;
}

struct RowResult {
  bool all_picked = false;
  double cycle = 0.0;    ///< (last pick - first pick) / (n - 1) [s]
  double overall = 0.0;  ///< (last pick - rover's first stop for the row) / n [s]
  uint32_t confirmed = 0, attempted = 0, failed = 0, detected = 0;
  int creeps = 0;
};

RowResult runRow(const HarvestParams& hp, const FakeWorldParams& wp, std::vector<FakeBoll> row) {
  const int n = static_cast<int>(row.size());
  Loop loop(hp, wp);
  loop.world.bolls = std::move(row);
  loop.startHarvest();
  loop.runUntil([&] { return loop.world.allPicked(); }, 40.0 + 5.0 * n);
  loop.runUntil([] { return false; }, 1.0);  // the last verification
  RowResult r;
  r.all_picked = loop.world.allPicked();
  double first_stop = -1.0;
  for (const auto& rec : loop.machine.transitionLog())
    if (first_stop < 0.0 && rec.from == "HARVEST/FOLLOW" && rec.outcome == "candidate") first_stop = rec.stamp;
  double first = 1e9, last = 0.0;
  for (const auto& p : loop.world.picks) {
    first = std::min(first, p.second);
    last = std::max(last, p.second);
  }
  r.cycle = n > 1 ? (last - first) / (n - 1) : 0.0;
  r.overall = (last - first_stop) / n;
  r.confirmed = loop.last.status.bolls_picked;
  r.attempted = loop.last.status.bolls_attempted;
  r.failed = loop.last.status.bolls_failed;
  r.detected = loop.last.status.bolls_detected;
  for (const auto& c : loop.world.nav_log) r.creeps += c.command == NavigationRequest::kCreep;
  return r;
}

void print(const std::string& name, const RowResult& r, size_t n) {
  std::printf("[ figure ] %s: %zu bolls, all picked %s (confirmed %u, attempted %u, failed %u, detected %u), "
              "%d creeps, %.2f s/boll cycle, %.2f s/boll with the approach\n",
              name.c_str(), n, r.all_picked ? "yes" : "NO", r.confirmed, r.attempted, r.failed, r.detected,
              r.creeps, r.cycle, r.overall);
}

}  // namespace

TEST(TaskHarvestLoop, DenseRowsOfTenArePickedAtTwoSecondsPerBollOrLess) {
  double sum = 0.0;
  for (uint32_t seed = 1; seed <= 3; ++seed) {
    const auto row = plantRow(10, seed);
    const RowResult r = runRow(HarvestParams(), FakeWorldParams(), row);
    print("plant row seed " + std::to_string(seed), r, row.size());
    EXPECT_TRUE(r.all_picked) << seed;
    EXPECT_EQ(r.failed, 0u);
    EXPECT_EQ(r.detected, 10u);
    EXPECT_LE(r.attempted, 10u);
    EXPECT_GE(r.confirmed + 1, r.attempted) << "every attempt confirmed (a neighbour may come off by itself)";
    EXPECT_LE(r.cycle, 2.2) << seed;
    EXPECT_GT(r.cycle, 0.8) << "implausibly fast: check the measurement";
    sum += r.cycle;
  }
  std::printf("[ figure ] mean cycle over the three rows: %.2f s/boll\n", sum / 3.0);
  EXPECT_LE(sum / 3.0, 2.0);
}

TEST(TaskHarvestLoop, LongDenseRowsStayNearTwoSecondsPerBoll) {
  double sum = 0.0;
  for (uint32_t seed = 1; seed <= 4; ++seed) {
    const auto row = plantRow(40, seed);
    const RowResult r = runRow(HarvestParams(), FakeWorldParams(), row);
    print("40-boll plant row seed " + std::to_string(seed), r, row.size());
    EXPECT_TRUE(r.all_picked) << seed;
    sum += r.cycle;
  }
  std::printf("[ figure ] mean cycle over the four 40-boll rows: %.2f s/boll\n", sum / 4.0);
  EXPECT_LE(sum / 4.0, 2.1) << "regression guard";
}

TEST(TaskHarvestLoop, EvenlySpacedRowAndSlowNavigationArePickedToo) {
  const RowResult even = runRow(HarvestParams(), FakeWorldParams(), evenRow(10));
  print("evenly spaced 18/m", even, 10);
  EXPECT_TRUE(even.all_picked);
  EXPECT_LE(even.cycle, 2.6) << "regression guard";
  FakeWorldParams slow;
  slow.creep_settle = 0.4;  // the navigator's settle_time
  slow.frame_latency = 0.1;
  const RowResult s = runRow(HarvestParams(), slow, plantRow(10, 1));
  print("plant row seed 1, creep settle 0.4 s, frame latency 0.1 s", s, 10);
  EXPECT_TRUE(s.all_picked);
}

TEST(TaskHarvestLoop, PaperLikeSettingsArePickedButSlower) {
  HarvestParams paper;
  paper.retract_policy = "home";
  paper.keep_vacuum_on = false;
  paper.move_during_creep = false;
  paper.verify_in_background = false;
  paper.cluster_window = 0.0;
  const auto row = plantRow(10, 1);
  const RowResult fast = runRow(HarvestParams(), FakeWorldParams(), row);
  const RowResult slow = runRow(paper, FakeWorldParams(), row);
  print("paper-like (full retract, suction off between picks, no arm motion while creeping, "
        "verified before moving on)", slow, row.size());
  EXPECT_TRUE(slow.all_picked);
  EXPECT_GT(slow.cycle, fast.cycle + 0.3);
}

// Harvest mode crawl: the rover keeps moving along the row while the arm takes the bolls as they
// pass the nozzle; it stops only where bolls level with each other need the arm in turn.
TEST(TaskHarvestLoop, CrawlPicksDenseRowsWithoutCreepingToEveryBoll) {
  HarvestParams crawl;
  crawl.mode = "crawl";
  for (uint32_t seed = 1; seed <= 3; ++seed) {
    const auto row = plantRow(20, seed);
    const RowResult stop = runRow(HarvestParams(), FakeWorldParams(), row);
    const RowResult r = runRow(crawl, FakeWorldParams(), row);
    print("crawl, 20-boll plant row seed " + std::to_string(seed), r, row.size());
    print("stop and creep, same row", stop, row.size());
    EXPECT_TRUE(r.all_picked) << seed;
    EXPECT_EQ(r.failed, 0u);
    EXPECT_EQ(r.confirmed, 20u) << "every boll counted from the hose";
    EXPECT_LE(r.creeps, 2) << "creeps are the fallback, not the rule (stop and creep: " << stop.creeps << ")";
    // The fake's creeps are ideal (no dead band, 0.2 s settle), so here stop and creep is the
    // quicker (~1.9 s); the simulator's creeps take 3-4 s (docs/harvest.md).  A regression guard:
    EXPECT_LE(r.cycle, 2.6) << seed;
  }
}

// A boll that will not come off: the crawl tries it again at once, standing, and then gives it
// up; it never creeps back for it.
TEST(TaskHarvestLoop, CrawlRetriesInPlaceThenGivesUpWithoutCreepingBack) {
  HarvestParams crawl;
  crawl.mode = "crawl";
  auto row = plantRow(6, 2);
  row[2].sticky = true;
  Loop loop(crawl, FakeWorldParams());
  loop.world.bolls = row;
  loop.startHarvest();
  ASSERT_TRUE(loop.runUntil([&] { return loop.last.status.bolls_picked + loop.last.status.bolls_failed >= 6; }, 120.0));
  EXPECT_GT(loop.world.t, 10.0);
  EXPECT_EQ(loop.last.status.bolls_picked, 5u);
  EXPECT_EQ(loop.last.status.bolls_failed, 1u);
  int creeps = 0, retries = 0;
  for (const auto& c : loop.world.nav_log) creeps += c.command == NavigationRequest::kCreep;
  for (const auto& e : loop.events)
    retries += e.type == cotton_rover::task::HarvestEvent::kPickFailed && e.text.find("trying again in place") != std::string::npos;
  EXPECT_EQ(creeps, 0);
  EXPECT_EQ(retries, 1) << "max_attempts 2: one retry";
}

// A fault right after a RESUME, while the navigation status still says PAUSED (the crawl sends
// RESUME often): the FAULT still sends PAUSE, and the rover ends standing.
TEST(TaskHarvestLoop, AFaultWithAResumeInFlightStillPausesTheRover) {
  HarvestParams crawl;
  crawl.mode = "crawl";
  auto row = plantRow(6, 2);
  row[2].sticky = true;  // the retry in place stops the rover, then resumes it
  FakeWorldParams wp;
  Loop loop(crawl, wp);
  loop.world.nav_latency = 0.2;
  loop.world.bolls = row;
  loop.startHarvest();
  bool resumed_while_paused = false;
  loop.runUntil([&] {
    resumed_while_paused = loop.last.nav && loop.last.nav->command == NavigationRequest::kResume &&
                           loop.world.nav == NavState::kPaused;
    return resumed_while_paused;
  }, 120.0);
  ASSERT_TRUE(resumed_while_paused);
  loop.machine.setEstop(true);
  loop.step();
  ASSERT_TRUE(loop.last.nav.has_value());
  EXPECT_EQ(loop.last.nav->command, NavigationRequest::kPause);
  loop.runUntil([] { return false; }, 2.0);
  EXPECT_EQ(loop.world.nav, NavState::kPaused);
  EXPECT_NEAR(loop.world.speed, 0.0, 1e-6);
}

// The rover drifts across the row (an estimate the path follower chases) after stereo last
// placed a boll (its gap under the camera): with motion_compensation the crawl's extension aims
// at where the boll is from the nozzle now and picks it at once; without, it aims at the place
// of the last frame, 10 cm off, and the nozzle never engages.
TEST(TaskHarvestLoop, CrawlAimsAtTheBollsPlaceNowWhileTheRoverDriftsAcrossTheRow) {
  FakeWorldParams wp;
  wp.blind = 0.5;             // last placed 0.5 m before the nozzle
  wp.drift_per_metre = 0.2;   // 10 cm across the row over those 0.5 m
  for (const bool compensate : {true, false}) {
    HarvestParams hp;
    hp.mode = "crawl";
    hp.motion_compensation = compensate;
    Loop loop(hp, wp);
    loop.world.bolls = {boll(1, 1.2, 0.30, 0.60)};
    loop.startHarvest();
    bool started = false;
    double aimed = 0.0, needed = 0.0;
    ASSERT_TRUE(loop.runUntil(
        [&] {
          for (const auto& e : loop.last.events)
            if (e.type == cotton_rover::task::HarvestEvent::kPickStarted && !started) {
              started = true;
              aimed = loop.last.manip.horizontal;
              needed = 0.30 + loop.world.lateral(1.2);  // where the nozzle meets it as it passes
            }
          return started;
        },
        30.0));
    if (compensate) {
      EXPECT_NEAR(aimed, needed, 0.01);
      ASSERT_TRUE(loop.runUntil([&] { return loop.last.status.bolls_picked >= 1; }, 10.0));
      EXPECT_EQ(loop.last.status.bolls_picked, 1u);
      EXPECT_EQ(loop.world.picks.size(), 1u);
    } else {
      EXPECT_GT(needed - aimed, 0.08) << "aimed at the last frame's place";
      loop.runUntil([&] { return false; }, 3.0);
      EXPECT_TRUE(loop.world.picks.empty()) << "the nozzle stayed out of reach of the boll";
    }
  }
}

// The front half swings 10 cm away from the row just as the extension starts (the articulation
// chasing the estimate's jitter): with retarget_distance (motion_compensation off) the arm follows
// the boll's place in odom through the pose now and picks it on that attempt, standing (stop) or crawling; without, the
// nozzle goes to where the boll was and stays out of its capture.
TEST(TaskHarvestLoop, RetargetFollowsTheBollWhileTheFrontHalfSwingsDuringThePick) {
  for (const std::string mode : {"crawl", "stop"}) {
    for (const bool follow : {true, false}) {
      SCOPED_TRACE(mode + (follow ? ", retarget" : ", no retarget"));
      HarvestParams hp;
      hp.mode = mode;
      hp.motion_compensation = false;  // the re-aim stands alone (as shipped)
      hp.retarget_distance = follow ? 0.006 : 0.0;
      Loop loop(hp, FakeWorldParams());
      loop.world.bolls = {boll(1, 1.2, 0.30, 0.60)};
      loop.startHarvest();
      double started = -1.0;
      size_t commands = 0;
      ASSERT_TRUE(loop.runUntil(
          [&] {
            for (const auto& e : loop.last.events)
              if (e.type == cotton_rover::task::HarvestEvent::kPickStarted && started < 0.0) {
                started = loop.world.t;
                commands = loop.world.manip_log.size();
                loop.world.sway = 0.10;
              }
            return started >= 0.0;
          },
          30.0));
      loop.runUntil([&] { return !loop.world.picks.empty(); }, 1.5);
      bool followed = false;  // a MOVE_TO onto the boll's place after the swing, before the retract
      for (size_t k = commands; k < loop.world.manip_log.size(); ++k) {
        const auto& m = loop.world.manip_log[k];
        if (m.action != ManipulatorRequest::kMoveTo) continue;
        if (m.horizontal < 0.29) break;  // backing off: a later attempt may aim anew
        if (std::fabs(m.horizontal - (0.30 + 0.10)) < 0.01) followed = true;
      }
      if (follow) {
        EXPECT_TRUE(followed);
        ASSERT_EQ(loop.world.picks.size(), 1u) << "picked on the attempt the swing began in";
        EXPECT_LT(loop.world.picks[0].second - started, 1.5);
      } else {
        EXPECT_FALSE(followed);
        EXPECT_TRUE(loop.world.picks.empty()) << "the nozzle stayed where the boll had been";
      }
    }
  }
}

// As on the rover: the controller hears a move 60 ms after it is sent, the status meanwhile
// still shows the arm standing, and moves are relative (ManipulatorCommander).  The re-aim after
// the swing must wait for a status that shows the extension running, or the commander counts it
// from the old position and the controller's target ends up off by the whole extension.
TEST(TaskHarvestLoop, RetargetComposesWithTheMoveInFlightThroughTheCommander) {
  for (const std::string mode : {"crawl", "stop"}) {
    SCOPED_TRACE(mode);
    HarvestParams hp;
    hp.mode = mode;
    hp.motion_compensation = false;  // the re-aim stands alone (as shipped)
    hp.retarget_distance = 0.006;
    FakeWorldParams wp;
    wp.arm_latency = 0.06;
    Loop loop(hp, wp);
    loop.world.bolls = {boll(1, 1.2, 0.30, 0.60)};
    loop.startHarvest();
    double started = -1.0;
    ASSERT_TRUE(loop.runUntil(
        [&] {
          for (const auto& e : loop.last.events)
            if (e.type == cotton_rover::task::HarvestEvent::kPickStarted && started < 0.0) {
              started = loop.world.t;
              loop.world.sway = 0.10;
            }
          return started >= 0.0;
        },
        30.0));
    double deepest_goal = 0.0;  // the controller's target while the nozzle is out
    ASSERT_TRUE(loop.runUntil(
        [&] {
          deepest_goal = std::max(deepest_goal, loop.world.th);
          return !loop.world.picks.empty();
        },
        1.5));
    EXPECT_NEAR(deepest_goal, 0.30 + 0.10, 0.01) << "the controller's target is where the task aimed";
  }
}
