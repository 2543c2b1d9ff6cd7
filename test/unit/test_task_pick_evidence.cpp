// Positive pick evidence: a boll counts as picked only when it passes the hose's beam-break
// sensor; gone from the frames without it is uncertain (no evidence of a fall: stereo loses
// bolls), as is a pick no frame can settle; frames that do
// not show a boll's place say nothing; camera-only mode for rovers without the sensor.
#include <gtest/gtest.h>

#include <vector>

#include "cotton_rover/task/boll_memory.h"
#include "test_task_fakes.h"

using namespace task_fakes;
using cotton_rover::task::BollMemory;
using cotton_rover::task::BollRecord;
using cotton_rover::task::HarvestEvent;

namespace {

HarvestParams evidenceParams() {
  HarvestParams p = memoryParams();
  p.verify_view_half_length = 0.3;
  p.verify_timeout = 2.0;
  return p;
}

/// A boll seen at along 0 with the rover at 0, then one attempt on it verified after 0.15 s.
BollMemory attempted(const HarvestParams& p, bool hose) {
  BollMemory m(p);
  m.addProgress(0.0, 0.0);
  m.addFrame({at(5, 0.0, 0.0, 0.3, 0.6)}, 0.1);
  m.beginAttempt(5);
  m.countAttempt(5);
  if (hose) m.hoseEvidence(5);
  m.startVerification(5, 0.15);
  return m;
}

/// A 3 m row, so a run reaches FINISHED.
Loop shortRow(HarvestParams p = HarvestParams()) {
  FakeWorldParams wp;
  wp.path_length = 3.0;
  return Loop(p, wp);
}

}  // namespace

TEST(TaskPickEvidence, GoneWithHoseEvidenceIsPicked) {
  BollMemory m = attempted(evidenceParams(), true);
  m.addFrame({}, 0.2);
  const auto u = m.addFrame({}, 0.3);
  ASSERT_EQ(u.confirmed.size(), 1u);
  EXPECT_TRUE(u.unseen.empty());
  EXPECT_EQ(m.find(5)->status, BollRecord::Status::kPicked);
}

TEST(TaskPickEvidence, GoneWithoutHoseEvidenceIsUncertainAndRetriedIfSeenAgain) {
  HarvestParams p = evidenceParams();
  p.retry_unseen = false;
  BollMemory m = attempted(p, false);
  m.addFrame({}, 0.2);
  const auto u = m.addFrame({}, 0.3);
  EXPECT_TRUE(u.confirmed.empty()) << "absence alone is no pick";
  ASSERT_EQ(u.unseen.size(), 1u);
  EXPECT_TRUE(u.uncertain.empty()) << "unseen is its own list (the hose check counts it)";
  EXPECT_EQ(m.find(5)->status, BollRecord::Status::kUncertain) << "absence is no evidence of a fall either";
  EXPECT_TRUE(m.candidates().empty());
  // Stereo had only lost it: it shows up at its place under a new track.
  const auto again = m.addFrame({at(9, 0.01, 0.0, 0.3, 0.6)}, 0.4);
  ASSERT_EQ(again.reappeared.size(), 1u);
  EXPECT_EQ(again.reappeared[0].second, BollRecord::Status::kUncertain);
  EXPECT_EQ(m.find(9)->status, BollRecord::Status::kCandidate);
}

TEST(TaskPickEvidence, UnseenWithoutHoseEvidenceIsTriedAgainThenUncertain) {
  BollMemory m = attempted(evidenceParams(), false);
  m.addFrame({}, 0.2);
  auto u = m.addFrame({}, 0.3);
  ASSERT_EQ(u.retry.size(), 1u) << "stereo may only have lost it: one more attempt";
  EXPECT_TRUE(u.unseen.empty());
  EXPECT_EQ(m.find(5)->status, BollRecord::Status::kCandidate);
  m.beginAttempt(5);
  m.countAttempt(5);  // max_attempts (2) reached
  m.startVerification(5, 0.35);
  m.addFrame({}, 0.4);
  u = m.addFrame({}, 0.5);
  EXPECT_EQ(u.unseen.size(), 1u);
  EXPECT_EQ(m.find(5)->status, BollRecord::Status::kUncertain);
}

TEST(TaskPickEvidence, StillThereWithHoseEvidenceIsRetried) {
  // The hose took a neighbour: the target is still on the plant.
  BollMemory m = attempted(evidenceParams(), true);
  const auto u = m.addFrame({at(5, 0.0, 0.0, 0.3, 0.6)}, 0.2);
  ASSERT_EQ(u.retry.size(), 1u);
  EXPECT_TRUE(u.confirmed.empty());
  EXPECT_EQ(m.find(5)->status, BollRecord::Status::kCandidate);
}

TEST(TaskPickEvidence, FramesThatDoNotShowThePlaceSayNothing) {
  for (bool hose : {false, true}) {
    BollMemory m = attempted(evidenceParams(), hose);
    // The rover has moved on 0.5 m: the boll's place is out of the camera's view.
    m.addProgress(0.15, 0.5);
    m.addFrame({}, 0.2);
    m.addFrame({}, 0.3);
    m.addFrame({}, 1.0);
    EXPECT_EQ(m.find(5)->status, BollRecord::Status::kPending) << "hose " << hose;
    // verify_timeout (2 s) after the retract: the hose alone decides.
    const auto u = m.addFrame({}, 2.3);
    if (hose) {
      EXPECT_EQ(u.confirmed.size(), 1u);
      EXPECT_EQ(m.find(5)->status, BollRecord::Status::kPicked);
    } else {
      EXPECT_EQ(u.uncertain.size(), 1u);
      EXPECT_EQ(m.find(5)->status, BollRecord::Status::kUncertain);
    }
  }
}

TEST(TaskPickEvidence, ANewAttemptForgetsTheLastAttemptsEvidence) {
  BollMemory m = attempted(evidenceParams(), true);
  m.addFrame({at(5, 0.0, 0.0, 0.3, 0.6)}, 0.2);  // still there: a candidate again
  m.beginAttempt(5);
  m.countAttempt(5);
  m.startVerification(5, 0.25);
  m.addFrame({}, 0.3);
  const auto u = m.addFrame({}, 0.4);
  EXPECT_EQ(u.unseen.size(), 1u) << "the second attempt had no hose count";
}

TEST(TaskPickEvidence, CameraOnlyCountsAbsenceAsPicked) {
  HarvestParams p = evidenceParams();
  p.hose_sensor = false;
  BollMemory m = attempted(p, false);
  m.addFrame({}, 0.2);
  const auto u = m.addFrame({}, 0.3);
  EXPECT_EQ(u.confirmed.size(), 1u);
  EXPECT_EQ(m.find(5)->status, BollRecord::Status::kPicked);
}

// ---- the harvest machine against the fake world

TEST(TaskPickEvidence, HarvestCountsTheHoseNotTheFrames) {
  Loop l = shortRow();
  homedAt(l.world, 0.6);
  l.world.bolls = {boll(1, 0.0, 0.30, 0.55), boll(2, 0.08, 0.35, 0.70), boll(3, 0.6, 0.30, 0.60)};
  l.startHarvest();
  ASSERT_TRUE(l.runUntilState("FINISHED", 60.0));
  EXPECT_EQ(l.world.picks.size(), 3u);
  EXPECT_EQ(l.last.status.bolls_picked, l.world.picks.size()) << "the machine's count is the truth";
  EXPECT_EQ(l.last.status.bolls_dropped, 0u);
  EXPECT_EQ(l.last.status.bolls_uncertain, 0u);
  EXPECT_EQ(l.count(HarvestEvent::kWarning), 0);
}

TEST(TaskPickEvidence, KnockedOffBollsAreUncertainNotPicked) {
  Loop l = shortRow();
  homedAt(l.world, 0.6);
  l.world.knock_off = true;
  l.world.bolls = {boll(4, 0.0, 0.35, 0.60)};
  l.startHarvest();
  ASSERT_TRUE(l.runUntilState("FINISHED", 40.0));
  ASSERT_EQ(l.world.picks.size(), 1u) << "the boll left the plant";
  EXPECT_EQ(l.last.status.bolls_picked, 0u) << "but it never passed the hose";
  EXPECT_EQ(l.last.status.bolls_uncertain, 1u) << "the frames cannot tell a fall from a hidden boll";
  EXPECT_EQ(l.last.status.bolls_dropped, 0u) << "no sensor saw it fall";
}

TEST(TaskPickEvidence, AnUnpluggedHoseSensorUndercountsItNeverInventsPicks) {
  HarvestParams p;
  p.hose_check_attempts = 2;  // both bolls end uncertain
  Loop l = shortRow(p);
  homedAt(l.world, 0.6);
  l.world.hose_sensor_on = false;
  l.world.bolls = {boll(4, 0.0, 0.35, 0.60), boll(6, 0.4, 0.30, 0.50)};
  l.startHarvest();
  ASSERT_TRUE(l.runUntilState("FINISHED", 40.0));
  EXPECT_EQ(l.world.picks.size(), 2u);
  EXPECT_EQ(l.last.status.bolls_picked, 0u);
  EXPECT_EQ(l.last.status.bolls_uncertain, 2u);
  EXPECT_EQ(l.count(HarvestEvent::kWarning), 1) << "the operator is told to check the sensor, once";
}

TEST(TaskPickEvidence, AHoseCountOutsideAPickIsStillABollPicked) {
  Loop l = shortRow();
  homedAt(l.world, 0.6);
  l.startHarvest();
  ASSERT_TRUE(l.runUntilState("HARVEST/FOLLOW", 5.0));
  l.world.hose_extra = 1;  // e.g. sucked in while the arm moved with the vacuum on
  l.runUntil([] { return false; }, 0.5);
  EXPECT_EQ(l.last.status.bolls_picked, 1u);
}

TEST(TaskPickEvidence, CameraOnlyHarvestStillPicks) {
  HarvestParams p;
  p.hose_sensor = false;
  Loop l = shortRow(p);
  homedAt(l.world, 0.6);
  l.world.hose_sensor_on = false;
  l.world.bolls = {boll(7, 0.0, 0.35, 0.60)};
  l.startHarvest();
  ASSERT_TRUE(l.runUntilState("FINISHED", 40.0));
  EXPECT_EQ(l.last.status.bolls_picked, 1u);
  EXPECT_EQ(l.last.status.bolls_dropped, 0u);
}

TEST(TaskPickEvidence, ANewRunStartsItsCountsAtZero) {
  Loop l = shortRow();
  homedAt(l.world, 0.6);
  l.world.hose_extra = 7;  // bolls counted before this run (or before the bridge came up)
  l.world.bolls = {boll(1, 0.0, 0.30, 0.55)};
  l.startHarvest();
  ASSERT_TRUE(l.runUntilState("FINISHED", 40.0));
  EXPECT_EQ(l.last.status.bolls_picked, 1u);
}

TEST(TaskPickEvidence, ANeighbourSuckedInWithTheTargetIsPickedAndNeverChased) {
  Loop l = shortRow();
  homedAt(l.world, 0.6);
  // 5 cm apart: the nozzle on either engages both.
  l.world.bolls = {boll(1, 0.0, 0.30, 0.60), boll(2, 0.0, 0.30, 0.65)};
  l.startHarvest();
  ASSERT_TRUE(l.runUntilState("FINISHED", 40.0));
  ASSERT_EQ(l.world.picks.size(), 2u);
  EXPECT_EQ(l.count(HarvestEvent::kPickStarted), 1) << "the neighbour went in with the first: no second attempt";
  EXPECT_EQ(l.last.status.bolls_picked, 2u);
  EXPECT_EQ(l.last.status.bolls_dropped, 0u);
}

TEST(TaskPickEvidence, ASecondCountClaimsTheNearestCandidateOnly) {
  HarvestParams p = evidenceParams();
  BollMemory m(p);
  m.addProgress(0.0, 0.0);
  m.addFrame({at(5, 0.0, 0.0, 0.3, 0.6), at(6, 0.05, 0.0, 0.3, 0.6), at(7, 0.0, 0.0, 0.3, 0.64)}, 0.1);
  m.addFrame({at(5, 0.0, 0.0, 0.3, 0.6), at(6, 0.05, 0.0, 0.3, 0.6), at(7, 0.0, 0.0, 0.3, 0.64)}, 0.2);
  EXPECT_EQ(m.claimNeighbour(5, 0.1), 7u) << "the nearest";
  EXPECT_EQ(m.find(7)->status, BollRecord::Status::kPicked);
  EXPECT_EQ(m.claimNeighbour(5, 0.1), 6u);
  EXPECT_EQ(m.claimNeighbour(5, 0.1), 0u) << "none left within the radius";
}

TEST(TaskPickEvidence, AnImplausibleHoseJumpIsNotCounted) {
  Loop l = shortRow();
  homedAt(l.world, 0.6);
  l.startHarvest();
  ASSERT_TRUE(l.runUntilState("HARVEST/FOLLOW", 5.0));
  l.world.hose_extra = 500;  // e.g. a restarted bridge reporting a controller's count since boot
  l.runUntil([] { return false; }, 0.2);
  EXPECT_EQ(l.last.status.bolls_picked, 0u);
  EXPECT_EQ(l.count(HarvestEvent::kWarning), 1);
  l.world.hose_extra = 501;  // counting goes on from there
  l.runUntil([] { return false; }, 0.2);
  EXPECT_EQ(l.last.status.bolls_picked, 1u);
}

TEST(TaskPickEvidence, ABollThatReachesTheHoseDuringAFaultIsCountedOnce) {
  Loop l = shortRow();
  homedAt(l.world, 0.6);
  l.startHarvest();
  ASSERT_TRUE(l.runUntilState("HARVEST/FOLLOW", 5.0));
  l.world.hose_extra = 3;  // three bolls in the hose
  l.runUntil([] { return false; }, 0.3);
  ASSERT_EQ(l.last.status.bolls_picked, 3u);
  // The manipulator bridge dies and restarts: its statuses say the link is down and, until the
  // controller's first status, carry a count of 0; a boll still in transit passes the sensor.
  l.world.link_ok = false;
  l.world.hose_extra = 0;
  ASSERT_TRUE(l.runUntilState("FAULT", 2.0));
  l.runUntil([] { return false; }, 0.3);
  EXPECT_EQ(l.count(HarvestEvent::kWarning), 0) << "a count from a dead link is no count going back";
  l.world.link_ok = true;  // the controller's status again: its count went on to 4
  l.world.hose_extra = 4;
  l.runUntil([] { return false; }, 0.3);
  ASSERT_TRUE(l.last.status.state.rfind("FAULT", 0) == 0) << l.last.status.state;
  EXPECT_EQ(l.last.status.bolls_picked, 4u) << "a boll in the hose is in the basket, fault or not; once";
  // A stale status (no status at all) hides the next count until a status comes again.
  l.world.manip_status_on = false;
  l.world.hose_extra = 5;
  l.runUntil([] { return false; }, 1.0);
  l.world.manip_status_on = true;
  l.runUntil([] { return false; }, 0.3);
  EXPECT_EQ(l.last.status.bolls_picked, 5u);
  // A restart from FAULT continues the run's counts.
  l.machine.start();
  ASSERT_TRUE(l.runUntilState("HARVEST", 10.0));
  EXPECT_EQ(l.last.status.bolls_picked, 5u);
}

TEST(TaskPickEvidence, AHoseCountBeforeAnyRunIsNotCounted) {
  Loop l = shortRow();
  homedAt(l.world, 0.6);
  l.runUntil([] { return false; }, 0.3);
  l.world.hose_extra = 1;  // the sensor tested by hand before the harvest starts
  l.runUntil([] { return false; }, 0.3);
  EXPECT_EQ(l.last.status.bolls_picked, 0u);
}
