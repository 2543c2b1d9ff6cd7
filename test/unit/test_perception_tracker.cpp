// Boll tracker in odom: one boll over a moving rover's frames is one id; close bolls stay apart;
// ids are never reused; stamps must not go backwards; stale tracks go.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include <Eigen/Geometry>

#include "cotton_rover/perception/tracker.h"

using namespace cotton_rover::perception;

namespace {
Observation obs(const Eigen::Vector3d& p, double std = 0.005) {
  Observation o;
  o.position = p;
  o.covariance = Eigen::Matrix3d::Identity() * std * std;
  o.confidence = 0.9f;
  return o;
}

/// The boll as the camera sees it from a rover at x along the row, expressed back in odom with
/// stereo noise in the optical frame (what BollPerception hands the tracker).
Observation seenFrom(const Eigen::Vector3d& boll_odom, double rover_x, std::mt19937& rng) {
  Eigen::Isometry3d odom_from_optical = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d r;
  r << 0, -1, 0, -1, 0, 0, 0, 0, -1;  // looking down, image top = forward
  odom_from_optical.linear() = r;
  odom_from_optical.translation() = Eigen::Vector3d(rover_x + 0.54, 0.06, 1.83);
  std::normal_distribution<double> lateral(0.0, 0.003), depth(0.0, 0.008);
  Eigen::Vector3d in_optical = odom_from_optical.inverse() * boll_odom;
  in_optical += Eigen::Vector3d(lateral(rng), lateral(rng), depth(rng));
  Observation o = obs(odom_from_optical * in_optical);
  o.covariance = r * Eigen::Vector3d(9e-6, 9e-6, 6.4e-5).asDiagonal() * r.transpose();
  return o;
}
}  // namespace

TEST(Tracker, BollSeenInFiveFramesWhileTheRoverMovesIsOneTrack) {
  BollTracker tracker;  // defaults: gate 5 cm, confirmed at 3 hits
  std::mt19937 rng(3);
  const Eigen::Vector3d boll(1.2, 0.15, 0.9), other(1.35, -0.2, 0.7);
  std::vector<uint32_t> ids_seen;
  for (int k = 0; k < 5; ++k) {
    const double rover_x = 0.3 + 0.08 * k;  // 8 cm per frame along the row
    const auto ids = tracker.update(0.1 * k, {seenFrom(boll, rover_x, rng), seenFrom(other, rover_x, rng)});
    ASSERT_EQ(ids.size(), 2u);
    if (k < 2) {
      EXPECT_EQ(ids[0], 0u) << "tentative until min_hits";
    } else {
      ids_seen.push_back(ids[0]);
      EXPECT_NE(ids[0], ids[1]);
    }
    EXPECT_EQ(tracker.lastTimesSeen()[0], static_cast<uint32_t>(k + 1));
  }
  EXPECT_EQ(std::set<uint32_t>(ids_seen.begin(), ids_seen.end()).size(), 1u);
  EXPECT_NE(ids_seen[0], 0u);
  ASSERT_EQ(tracker.tracks().size(), 2u);
  const Track* t = tracker.find(ids_seen[0]);
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->times_seen, 5u);
  EXPECT_TRUE(t->confirmed);
  EXPECT_LT((t->position - boll).norm(), 0.01) << "fused position";
  EXPECT_DOUBLE_EQ(t->first_seen, 0.0);
  EXPECT_DOUBLE_EQ(t->last_seen, 0.4);
}

TEST(Tracker, TwoBollsTenCentimetresApartStayTwoTracks) {
  TrackerParams p;
  p.min_hits = 1;
  BollTracker tracker(p);
  std::mt19937 rng(5);
  const Eigen::Vector3d a(1.0, 0.0, 0.8), b(1.1, 0.0, 0.8);
  std::set<uint32_t> ids_a, ids_b;
  for (int k = 0; k < 8; ++k) {
    // Order swapped every other frame: association must not depend on it.
    std::vector<Observation> o = {seenFrom(a, 0.1 * k, rng), seenFrom(b, 0.1 * k, rng)};
    if (k % 2) std::swap(o[0], o[1]);
    const auto ids = tracker.update(0.1 * k, o);
    ids_a.insert(ids[k % 2 ? 1 : 0]);
    ids_b.insert(ids[k % 2 ? 0 : 1]);
  }
  EXPECT_EQ(ids_a.size(), 1u);
  EXPECT_EQ(ids_b.size(), 1u);
  EXPECT_NE(*ids_a.begin(), *ids_b.begin());
  EXPECT_EQ(tracker.tracks().size(), 2u);
}

TEST(Tracker, GlobalNearestBeatsFirstCome) {
  // Tracks A at 0 and B at 4 cm.  Observation 0 at 2.2 cm is nearer B (1.8 cm) than A, but
  // observation 1 at 3.9 cm is B's (0.1 cm): globally nearest gives 1 -> B and 0 -> A, where
  // taking observations in order would give 0 -> B.
  TrackerParams p;
  p.min_hits = 1;
  BollTracker tracker(p);
  const auto first = tracker.update(0.0, {obs({0, 0, 1}), obs({0.04, 0, 1})});
  const auto second = tracker.update(0.1, {obs({0.022, 0, 1}), obs({0.039, 0, 1})});
  EXPECT_EQ(second[0], first[0]);
  EXPECT_EQ(second[1], first[1]);
}

TEST(Tracker, RemovedIdIsNeverReused) {
  TrackerParams p;
  p.min_hits = 1;
  BollTracker tracker(p);
  const auto a = tracker.update(0.0, {obs({0, 0, 1})});
  ASSERT_EQ(a.size(), 1u);
  tracker.remove(a[0]);
  EXPECT_EQ(tracker.find(a[0]), nullptr);
  EXPECT_TRUE(tracker.tracks().empty());
  const auto b = tracker.update(0.1, {obs({0, 0, 1})});  // the same place again
  EXPECT_NE(b[0], a[0]);
  EXPECT_GT(b[0], a[0]);
  tracker.clear();
  const auto c = tracker.update(0.2, {obs({0, 0, 1})});
  EXPECT_GT(c[0], b[0]);
}

TEST(Tracker, OutOfOrderStampsAreRejected) {
  BollTracker tracker;
  tracker.update(1.0, {obs({0, 0, 1})});
  EXPECT_FALSE(tracker.rejected());
  const auto before = tracker.tracks().front().times_seen;
  EXPECT_TRUE(tracker.update(0.5, {obs({0, 0, 1})}).empty());
  EXPECT_TRUE(tracker.rejected());
  EXPECT_EQ(tracker.tracks().front().times_seen, before) << "nothing changed";
  EXPECT_TRUE(tracker.update(NAN, {obs({0, 0, 1})}).empty());
  EXPECT_TRUE(tracker.rejected());
  EXPECT_EQ(tracker.update(1.0, {obs({0, 0, 1})}).size(), 1u) << "an equal stamp is accepted";
  EXPECT_FALSE(tracker.rejected());
}

TEST(Tracker, StaleTracksAreDroppedAndBadObservationsIgnored) {
  TrackerParams p;
  p.max_age = 1.0;
  BollTracker tracker(p);
  tracker.update(0.0, {obs({0, 0, 1})});
  tracker.update(0.5, {});
  EXPECT_EQ(tracker.tracks().size(), 1u);
  tracker.update(1.6, {});
  EXPECT_TRUE(tracker.tracks().empty());
  Observation bad = obs({NAN, 0, 1});
  Observation odd_cov = obs({0, 0, 1});
  odd_cov.covariance(0, 0) = NAN;
  const auto ids = tracker.update(2.0, {bad, odd_cov});
  ASSERT_EQ(ids.size(), 2u);
  EXPECT_EQ(tracker.lastTimesSeen()[0], 0u) << "NaN position ignored";
  EXPECT_EQ(tracker.lastTimesSeen()[1], 1u) << "bad covariance replaced, observation kept";
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_TRUE(tracker.tracks()[0].covariance.allFinite());
}

// Two boxes on one boll in the same frame (a part of it beside the whole): one boll, one track.
TEST(Tracker, ASecondBoxOnATrackedBollStartsNoTrack) {
  TrackerParams p;
  p.min_hits = 1;
  BollTracker tracker(p);
  const Eigen::Vector3d a(1.0, 0.0, 0.8);
  ASSERT_EQ(tracker.update(0.0, {obs(a)}).size(), 1u);
  const auto ids = tracker.update(0.1, {obs(a), obs(a + Eigen::Vector3d(0.02, 0.01, 0.0))});
  ASSERT_EQ(ids.size(), 2u);
  EXPECT_NE(ids[0], 0u);
  EXPECT_EQ(ids[1], 0u) << "the duplicate gets no id";
  EXPECT_EQ(tracker.tracks().size(), 1u);
  // The same for a boll first seen in this frame.
  const Eigen::Vector3d b(2.0, 0.0, 0.8);
  const auto ids2 = tracker.update(0.2, {obs(a), obs(b), obs(b + Eigen::Vector3d(0.0, 0.02, 0.0))});
  EXPECT_EQ(ids2[2], 0u);
  EXPECT_EQ(tracker.tracks().size(), 2u);
  // merge_duplicates false: every unmatched observation starts a track.
  p.merge_duplicates = false;
  BollTracker plain(p);
  plain.update(0.0, {obs(a)});
  plain.update(0.1, {obs(a), obs(a + Eigen::Vector3d(0.02, 0.01, 0.0))});
  EXPECT_EQ(plain.tracks().size(), 2u);
}
