// The lock-step harvest's ground-truth detections (evaluate_harvest --truth-detections): which
// renderer labels become detector boxes; the causes of the bolls never reached.
#include <gtest/gtest.h>

#include "cotton_rover/eval/harvest_run.h"

namespace ev = cotton_rover::eval;
namespace cs = cotton_rover::sim;

namespace {

cs::BollLabel label(uint32_t id, cs::BollState state, double visible, double x) {
  cs::BollLabel l;
  l.boll_id = id;
  l.state = state;
  l.visible_fraction = visible;
  l.box = cv::Rect2d(x, 100.0, 40.0, 40.0);
  l.visible_box = cv::Rect(static_cast<int>(x), 110, 30, 30);
  return l;
}

}  // namespace

TEST(EvalHarvest, TruthDetectionsAreTheVisibleOpenBollsBestFirst) {
  cs::StereoFrame f;
  f.left_labels = {label(1, cs::BollState::kOpen, 0.5, 10.0), label(2, cs::BollState::kClosed, 1.0, 60.0),
                   label(3, cs::BollState::kOpen, 0.2, 110.0), label(4, cs::BollState::kOpen, 0.9, 160.0),
                   label(5, cs::BollState::kOpen, std::nan(""), 210.0)};
  f.right_labels = {label(9, cs::BollState::kOpen, 1.0, 500.0)};  // the right image's: not used
  const auto d = ev::truthDetections(f, 0.3);
  ASSERT_EQ(d.size(), 2u) << "open, visible >= 0.3, finite";
  EXPECT_DOUBLE_EQ(d[0].box.x, 160.0) << "best (most visible) first";
  EXPECT_FLOAT_EQ(d[0].confidence, 0.9f);
  EXPECT_DOUBLE_EQ(d[1].box.x, 10.0);
  EXPECT_DOUBLE_EQ(d[1].box.width, 40.0) << "the full projected circle, as the detector was trained on";
  EXPECT_EQ(d[1].class_id, 0);
  EXPECT_TRUE(ev::truthDetections(cs::StereoFrame(), 0.3).empty());
  EXPECT_EQ(ev::truthDetections(f, 0.0).size(), 3u);
}

// Why bolls were never reached: each unreached present boll in the first class that applies.
TEST(EvalHarvest, ReachCausesClassifyEveryUnreachedBoll) {
  cs::WorldParams wp;
  cs::Field field(wp.field, {}, {}, 7);
  const ev::ReachEnvelope reach = ev::reachEnvelopeFor(wp, cotton_rover::task::HarvestParams());
  std::vector<size_t> inside, outside;
  for (size_t i = 0; i < field.bolls().size(); ++i) {
    const auto& b = field.bolls()[i];
    if (field.plants()[static_cast<size_t>(b.plant)].row != 0) continue;
    (ev::insideEnvelope(field, 0, b.position, reach) ? inside : outside).push_back(i);
  }
  ASSERT_GE(inside.size(), 6u);
  ASSERT_GE(outside.size(), 1u);
  std::vector<cs::BollState> start(field.bolls().size(), cs::BollState::kClosed);
  for (size_t k = 0; k < 6; ++k) start[inside[k]] = cs::BollState::kOpen;
  start[outside[0]] = cs::BollState::kOpen;
  for (size_t i = 0; i < field.bolls().size(); ++i) field.bolls()[i].state = start[i];
  std::map<uint32_t, std::set<uint32_t>> tracks;  // boll id -> track ids
  field.bolls()[inside[0]].state = cs::BollState::kPicked;   // reached: not counted
  field.bolls()[inside[1]].state = cs::BollState::kReached;  // reached: not counted
  // inside[2]: never tracked
  tracks[field.bolls()[inside[3]].id] = {31};  // picked at
  tracks[field.bolls()[inside[4]].id] = {41, 42};  // skipped under its second track
  tracks[field.bolls()[inside[5]].id] = {51};  // tracked only
  const auto c = ev::reachCauses(field, start, reach, tracks, {31, 99}, {42}, 0.05);
  EXPECT_EQ(c.never_reached, 5);
  EXPECT_EQ(c.outside_workspace, 1);
  EXPECT_EQ(c.never_detected, 1);
  EXPECT_EQ(c.attempted_missed, 1);
  EXPECT_EQ(c.skipped_out_of_reach, 1);
  EXPECT_EQ(c.detected_not_attempted, 1);
  EXPECT_NE(ev::formatReachCauses(c, 7).find("5 of 7"), std::string::npos);
}
