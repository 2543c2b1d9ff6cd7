// Pick model: probability shape, boll fates, ASR / MRR counting.
#include <gtest/gtest.h>

#include <cmath>

#include "cotton_rover/sim/picking.h"

using namespace cotton_rover::sim;

namespace {
Field oneBoll(double diameter = 0.06, double adhesion = 0.3) {
  FieldParams fp;
  fp.row_count = 0;
  fp.terrain.amplitude = 0.0;
  Field f(fp, {}, {}, 1);
  Plant p;
  p.boll_begin = 0;
  p.boll_end = 1;
  Boll b;
  b.id = 7;
  b.position = Eigen::Vector3d(1.0, 0.0, 0.8);
  b.diameter = diameter;
  b.adhesion = adhesion;
  b.present = true;
  f.setScene({p}, {}, {b});
  return f;
}
}  // namespace

TEST(PickProbability, FallsWithErrorSizeAdhesionAndRetries) {
  PickParams p;
  const double p0 = pickProbability(p, 0.0, 0.05, 0.0, 0, true, 1.0);
  EXPECT_NEAR(p0, p.max_success, 1e-12);
  double prev = p0;
  for (double e = 0.01; e < 0.2; e += 0.01) {
    const double q = pickProbability(p, e, 0.05, 0.0, 0, true, 1.0);
    EXPECT_LT(q, prev);
    prev = q;
  }
  EXPECT_LT(pickProbability(p, 0.0, 0.09, 0.0, 0, true, 1.0), p0);  // larger than the hose
  EXPECT_LT(pickProbability(p, 0.0, 0.05, 1.0, 0, true, 1.0), p0);  // firmly held
  EXPECT_LT(pickProbability(p, 0.0, 0.05, 0.0, 1, true, 1.0), p0);  // a retry
  EXPECT_NEAR(pickProbability(p, 0.0, 0.05, 0.0, 0, false, 1.0), p0 * p.brush_off_factor, 1e-12);
  EXPECT_EQ(pickProbability(p, 0.0, 0.05, 0.0, 0, true, 0.0), 0.0);  // no suction
  EXPECT_EQ(pickProbability(p, std::nan(""), 0.05, 0.0, 0, true, 1.0), 0.0);
}

TEST(PickModel, ReachWithoutSuctionLeavesTheBollReached) {
  Field f = oneBoll();
  PickModel m(PickParams(), 1);
  for (int i = 0; i < 400; ++i) m.step(i, 0.005, Eigen::Vector3d(1.0, 0.0, 0.82), 0.0, true, f);
  EXPECT_EQ(f.bolls()[0].state, BollState::kReached);
  EXPECT_TRUE(f.bolls()[0].reached);
  EXPECT_EQ(f.bolls()[0].attempts, 0);
  const BollCounts c = f.counts();
  EXPECT_EQ(c.present, 1);
  EXPECT_EQ(c.picked, 0);
  EXPECT_DOUBLE_EQ(c.mrr(), 1.0);
  EXPECT_DOUBLE_EQ(c.asr(), 0.0);
}

TEST(PickModel, NozzleFarAwayNeverTouches) {
  Field f = oneBoll();
  PickModel m(PickParams(), 1);
  for (int i = 0; i < 400; ++i) m.step(i, 0.005, Eigen::Vector3d(1.0, 0.3, 0.8), 1.0, true, f);
  EXPECT_EQ(f.bolls()[0].state, BollState::kOpen);
  EXPECT_FALSE(f.bolls()[0].reached);
}

TEST(PickModel, SuccessRateMatchesTheProbability) {
  PickParams p;
  const double err = 0.03;
  const double expected = pickProbability(p, err, 0.06, 0.3, 0, true, 1.0);
  int picked = 0, dropped = 0;
  const int trials = 2000;
  for (int k = 0; k < trials; ++k) {
    Field f = oneBoll();
    PickModel m(p, 1000 + k);
    for (int i = 0; i < 200; ++i) m.step(i, 0.005, Eigen::Vector3d(1.0, err, 0.8), 1.0, true, f);
    const auto ev = m.drainEvents();
    ASSERT_EQ(ev.size(), 1u) << "one attempt while the nozzle stays";
    EXPECT_NEAR(ev[0].alignment_error, err, 1e-12);
    if (f.bolls()[0].state == BollState::kPicked) ++picked;
    if (f.bolls()[0].state == BollState::kDropped) ++dropped;
  }
  EXPECT_NEAR(picked / double(trials), expected, 0.035);
  EXPECT_NEAR(dropped / double(trials), (1 - expected) * p.drop_probability, 0.02);
}

TEST(PickModel, RetryNeedsTheNozzleToLeave) {
  PickParams p;
  p.max_success = 0.0;  // always fails
  p.drop_probability = 0.0;
  Field f = oneBoll();
  PickModel m(p, 3);
  const Eigen::Vector3d at(1.0, 0.0, 0.8), away(1.0, 0.5, 0.8);
  for (int i = 0; i < 400; ++i) m.step(i, 0.005, at, 1.0, true, f);
  EXPECT_EQ(f.bolls()[0].attempts, 1);
  m.step(0, 0.005, away, 1.0, true, f);
  for (int i = 0; i < 400; ++i) m.step(i, 0.005, at, 1.0, true, f);
  EXPECT_EQ(f.bolls()[0].attempts, 2);
  EXPECT_EQ(f.bolls()[0].state, BollState::kReached);
}
