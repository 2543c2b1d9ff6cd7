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

namespace {
cotton_rover::task::ManipulatorPose poseAt(double x, double y, double yaw) {
  cotton_rover::task::ManipulatorPose p;
  p.valid = true;
  p.odom_from_manipulator = Eigen::Translation3d(x, y, 0.0) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
  return p;
}
}  // namespace

TEST(TaskBollMemory, MotionCompensationMovesTheTargetsWithTheRoverAcrossTheRow) {
  BollMemory m(memoryParams());
  m.addProgress(0.0, 0.0);
  // Seen 0.4 m ahead, 0.30 m deep, 0.6 m high, from a manipulator at the odom origin.
  m.addFrame({at(7, 0.40, 0.0, 0.30, 0.6)}, 0.1, poseAt(0.0, 0.0, 0.0));
  m.addFrame({at(7, 0.40, 0.0, 0.30, 0.6)}, 0.2, poseAt(0.0, 0.0, 0.0));
  const BollRecord* r = m.find(7);
  ASSERT_NE(r, nullptr);
  ASSERT_TRUE(r->has_odom);
  // The rover drives 0.4 m and drifts 2 cm to the left (towards the boll's side is -y): the
  // nozzle must reach 2 cm further; along stays the row coordinate.
  m.addProgress(8.0, 0.4);
  m.addFrame({}, 8.0, poseAt(0.4, 0.02, 0.0));  // stereo lost it under the camera
  m.compensate(poseAt(0.4, 0.02, 0.0));
  EXPECT_NEAR(r->horizontal, 0.32, 1e-9);
  EXPECT_NEAR(r->vertical, 0.6, 1e-9);
  EXPECT_NEAR(m.relativeX(*r), 0.0, 1e-9);
  // Turned 2 degrees to the right at the same place: h is the boll's place seen from the turned
  // manipulator.
  m.compensate(poseAt(0.4, 0.0, -0.035));
  const Eigen::Vector3d expect =
      (Eigen::Translation3d(0.4, 0.0, 0.0) * Eigen::AngleAxisd(-0.035, Eigen::Vector3d::UnitZ())).inverse() *
      Eigen::Vector3d(0.4, -0.30, 0.6);
  EXPECT_NEAR(r->horizontal, -expect.y(), 1e-9);
  // No pose (a TF lookup failed): the targets stay as they were; a frame without a pose drops the
  // odom place, so its own place is used until a frame with a pose.
  const double h = r->horizontal;
  m.compensate({});
  EXPECT_EQ(r->horizontal, h);
  m.addFrame({at(7, 0.40, 0.4, 0.25, 0.6)}, 8.1);
  EXPECT_FALSE(r->has_odom);
  m.compensate(poseAt(0.4, 0.05, 0.0));
  EXPECT_NEAR(r->horizontal, 0.25, 1e-9);
  // A boll being verified keeps the place it was picked at.
  m.addFrame({at(7, 0.40, 0.4, 0.25, 0.6)}, 8.2, poseAt(0.4, 0.0, 0.0));
  m.countAttempt(7);
  m.startVerification(7, 8.25);
  m.compensate(poseAt(0.4, 0.05, 0.0));
  EXPECT_NE(r->status, BollRecord::Status::kCandidate);
  EXPECT_NEAR(r->horizontal, 0.25, 1e-9);
}
