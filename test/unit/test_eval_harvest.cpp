// The lock-step harvest's ground-truth detections (evaluate_harvest --truth-detections): which
// renderer labels become detector boxes.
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
