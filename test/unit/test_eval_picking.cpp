// The picking table: ASR / MRR counting, the workspace envelope and the end-effector ceiling.
#include <gtest/gtest.h>

#include <cmath>

#include "cotton_rover/eval/picking_table.h"

namespace ev = cotton_rover::eval;
namespace cs = cotton_rover::sim;

namespace {

cs::Field flatRow() {
  cs::FieldParams p;
  p.row_count = 1;
  p.row_length = 2.0;
  p.terrain.amplitude = 0.0;
  return cs::Field(p, {}, {}, 1);
}

}  // namespace

TEST(PickingTable, EnvelopeFollowsTheManipulatorGeometry) {
  const cs::Field field = flatRow();
  ev::ReachEnvelope env;  // nozzle from y = +0.30 (h = 0) to y = -0.28 (h = 0.58), z 0.27..2.17
  EXPECT_TRUE(ev::insideEnvelope(field, 0, {1.0, 0.0, 0.8}, env));
  EXPECT_TRUE(ev::insideEnvelope(field, 0, {1.0, 0.29, 0.3}, env));
  EXPECT_FALSE(ev::insideEnvelope(field, 0, {1.0, 0.35, 0.8}, env));   // left of the home position
  EXPECT_FALSE(ev::insideEnvelope(field, 0, {1.0, -0.30, 0.8}, env));  // beyond the reach
  EXPECT_FALSE(ev::insideEnvelope(field, 0, {1.0, 0.0, 0.2}, env));    // below the axis
  env.horizontal_reach = 0.37;  // the paper's reach
  EXPECT_FALSE(ev::insideEnvelope(field, 0, {1.0, -0.10, 0.8}, env));
}

TEST(PickingTable, CountsFollowThePapersDefinitions) {
  std::vector<ev::BollFate> fates(6);
  const cs::BollState ends[6] = {cs::BollState::kPicked, cs::BollState::kPicked, cs::BollState::kReached,
                                 cs::BollState::kDropped, cs::BollState::kOpen, cs::BollState::kClosed};
  for (int i = 0; i < 6; ++i) {
    fates[i].id = i + 1;
    fates[i].end = ends[i];
    fates[i].reachable = i != 4;
    fates[i].adhesion = 0.0;
  }
  fates[5].start = cs::BollState::kClosed;  // not harvestable: not present
  cs::PickParams pick;
  const ev::PickingTable t = ev::pickingTable(fates, pick, 2, 10.0, 5.3);
  EXPECT_EQ(t.present, 5);
  EXPECT_EQ(t.picked, 2);
  EXPECT_EQ(t.reached, 4);  // picked, reached-not-picked and dropped
  EXPECT_EQ(t.dropped, 1);
  EXPECT_EQ(t.left, 3);
  EXPECT_EQ(t.reachable, 4);
  EXPECT_DOUBLE_EQ(t.asr, 2.0 / 5.0);
  EXPECT_DOUBLE_EQ(t.mrr, 4.0 / 5.0);
  EXPECT_DOUBLE_EQ(t.mrr_reachable, 1.0);
  EXPECT_DOUBLE_EQ(t.seconds_per_boll, 5.0);
  EXPECT_NEAR(t.asr_ceiling, 4.0 * ev::pickCeiling(pick, 0.065, 0.0, 2) / 5.0, 1e-12);
}

TEST(PickingTable, CeilingGrowsWithAttemptsAndMatchesTheModel) {
  cs::PickParams pick;
  const double one = ev::pickCeiling(pick, 0.065, 0.5, 1);
  EXPECT_DOUBLE_EQ(one, cs::pickProbability(pick, 0.0, 0.065, 0.5, 0, true, 1.0));
  const double two = ev::pickCeiling(pick, 0.065, 0.5, 2);
  const double second = cs::pickProbability(pick, 0.0, 0.065, 0.5, 1, true, 1.0);
  EXPECT_NEAR(two, one + (1.0 - one) * (1.0 - pick.drop_probability) * second, 1e-12);
  EXPECT_GT(ev::pickCeiling(pick, 0.065, 0.5, 3), two);
  EXPECT_LT(ev::pickCeiling(pick, 0.065, 0.5, 10), 1.0);
}
