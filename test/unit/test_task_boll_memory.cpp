// BollMemory: bolls kept in row coordinates while stereo loses them, new tracks of a lost boll
// continuing its record, and pick verification seeing a boll again.
#include <gtest/gtest.h>

#include <vector>

#include "cotton_rover/task/boll_memory.h"
#include "test_task_fakes.h"

using cotton_rover::task::BollMemory;
using cotton_rover::task::BollRecord;
using cotton_rover::task::HarvestParams;
using task_fakes::at;
using task_fakes::memoryParams;

TEST(TaskBollMemory, ABollUnseenForAWhileStaysACandidateAtItsRowPosition) {
  BollMemory m(memoryParams());
  m.addProgress(0.0, 1.0);
  m.addFrame({at(7, 1.30, 1.0, 0.3, 0.6)}, 0.1);
  m.addFrame({at(7, 1.30, 1.0, 0.3, 0.6)}, 0.2);
  ASSERT_EQ(m.candidates().size(), 1u);
  // The rover creeps 0.25 m; stereo loses the boll under the camera for 5 s.
  m.addProgress(3.0, 1.25);
  for (int k = 0; k < 50; ++k) m.addFrame({}, 0.3 + 0.1 * k);
  const auto c = m.candidates();
  ASSERT_EQ(c.size(), 1u) << "still a candidate after 5 s unseen";
  EXPECT_NEAR(m.relativeX(*c.front()), 0.05, 1e-9);
  // Unseen for longer than candidate_max_age: no longer a candidate.
  m.addFrame({}, 25.0);
  EXPECT_TRUE(m.candidates().empty());
}

TEST(TaskBollMemory, ANewTrackAtALostBollsPlaceContinuesItsRecord) {
  BollMemory m(memoryParams());
  m.addProgress(0.0, 0.0);
  m.addFrame({at(3, 0.50, 0.0, 0.2, 0.7), at(4, 0.60, 0.0, 0.2, 0.7)}, 0.1);
  m.countAttempt(3);
  // Track 3 is lost; the tracker re-finds the boll as track 9, 2 cm off.
  m.addFrame({at(4, 0.60, 0.0, 0.2, 0.7)}, 0.2);
  m.addFrame({at(9, 0.52, 0.0, 0.2, 0.7), at(4, 0.60, 0.0, 0.2, 0.7)}, 0.3);
  EXPECT_EQ(m.records().size(), 2u) << "no duplicate record for the re-found boll";
  const BollRecord* r = m.find(9);
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->attempts, 1) << "the attempts follow the boll";
  EXPECT_EQ(m.find(3), nullptr);
  EXPECT_NEAR(r->along, 0.52, 1e-9) << "a candidate takes the newest position";
  // A new track at a boll that is in the same frame under its own id is another boll.
  m.addFrame({at(9, 0.52, 0.0, 0.2, 0.7), at(4, 0.60, 0.0, 0.2, 0.7), at(11, 0.53, 0.0, 0.2, 0.7)}, 0.4);
  EXPECT_EQ(m.records().size(), 3u);
}

TEST(TaskBollMemory, APickedBollSeenAgainUnderANewTrackIsRetried) {
  HarvestParams p = memoryParams();
  p.hose_sensor = false;  // camera only: absence alone counts as picked
  BollMemory m(p);
  m.addProgress(0.0, 0.0);
  m.addFrame({at(5, 0.0, 0.0, 0.3, 0.6)}, 0.1);
  m.countAttempt(5);
  m.startVerification(5, 0.15);
  // Stereo loses it for two frames: the verification takes it for picked.
  m.addFrame({}, 0.2);
  const auto u = m.addFrame({}, 0.3);
  ASSERT_EQ(u.confirmed.size(), 1u);
  ASSERT_EQ(m.find(5)->status, BollRecord::Status::kPicked);
  EXPECT_TRUE(m.candidates().empty());
  // It shows up again at its place under a new track: it was not picked.
  m.addFrame({at(12, 0.01, 0.0, 0.3, 0.6)}, 0.4);
  const BollRecord* r = m.find(12);
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->status, BollRecord::Status::kCandidate);
  EXPECT_EQ(m.candidates().size(), 1u);
  // After max_attempts dwells the same sighting gives it up instead.
  m.countAttempt(12);
  m.startVerification(12, 0.45);
  m.addFrame({}, 0.5);
  m.addFrame({}, 0.6);
  ASSERT_EQ(m.find(12)->status, BollRecord::Status::kPicked);
  m.addFrame({at(13, 0.0, 0.0, 0.3, 0.6)}, 0.7);
  ASSERT_NE(m.find(13), nullptr);
  EXPECT_EQ(m.find(13)->status, BollRecord::Status::kGivenUp);
  EXPECT_TRUE(m.candidates().empty());
}
