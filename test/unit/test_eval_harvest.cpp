// The lock-step harvest's ground-truth detections (evaluate_harvest --truth-detections): which
// renderer labels become detector boxes; the causes of the bolls never reached; a short run with
// the EKF in the loop.
#include <gtest/gtest.h>

#include <memory>

#include "cotton_rover/common/yaml_param_reader.h"
#include "cotton_rover/eval/harvest_run.h"
#include "cotton_rover/perception/detector_config.h"
#include "cotton_rover/sim/scenario_file.h"
#include "cotton_rover/task/harvest_config.h"

namespace cm = cotton_rover::common;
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
  tracks[field.bolls()[inside[4]].id] = {41, 42};  // skipped under its second track, behind
  tracks[field.bolls()[inside[5]].id] = {51};  // tracked only
  const auto c = ev::reachCauses(field, start, reach, tracks, {31, 99}, {{42, "boll 42 skipped: 0.551 m behind"}}, 0.05);
  EXPECT_EQ(c.never_reached, 5);
  EXPECT_EQ(c.outside_workspace, 1);
  EXPECT_EQ(c.never_detected, 1);
  EXPECT_EQ(c.attempted_missed, 1);
  EXPECT_EQ(c.skipped_behind, 1);
  EXPECT_EQ(c.skipped_out_of_reach, 0);
  EXPECT_EQ(c.detected_not_attempted, 1);
  EXPECT_NE(ev::formatReachCauses(c, 7).find("5 of 7"), std::string::npos);
  // One record per unreached boll, with its cause and where it is for the arm.
  ASSERT_EQ(c.bolls.size(), 5u);
  std::map<uint32_t, std::string> cause;
  for (const auto& u : c.bolls) cause[u.id] = u.cause;
  EXPECT_EQ(cause[field.bolls()[outside[0]].id], "outside the workspace");
  EXPECT_EQ(cause[field.bolls()[inside[2]].id], "never tracked");
  EXPECT_EQ(cause[field.bolls()[inside[4]].id], "skipped behind");
  // The same boll skipped as out of reach, or at the path's end, falls in those classes.
  for (const auto& [text, expected] : std::vector<std::pair<std::string, std::string>>{
           {"boll 42 out of reach (h 0.61, v 0.3 m)", "judged out of reach"},
           {"boll 42 skipped: 0.2 m beyond the path's end", "skipped at the path's end"}}) {
    const auto c2 = ev::reachCauses(field, start, reach, tracks, {31, 99}, {{42, text}}, 0.05);
    for (const auto& u : c2.bolls)
      if (u.id == field.bolls()[inside[4]].id) {
        EXPECT_EQ(u.cause, expected) << text;
        EXPECT_EQ(u.skip_reason, text);
      }
  }
  for (const auto& u : c.bolls) {
    const bool arm_inside = u.arm.y() >= 0.0 && u.arm.y() <= reach.horizontal_reach && u.arm.z() >= 0.0 &&
                            u.arm.z() <= reach.vertical_travel;
    EXPECT_EQ(arm_inside, u.cause != "outside the workspace") << u.id;
  }
  EXPECT_NE(ev::formatUnreachedBolls(c).find("never tracked"), std::string::npos);
}

TEST(EvalHarvest, SightingsTellNeverInViewFromMissedByStereoOrTracking) {
  const std::map<uint32_t, Eigen::Vector3d> truth = {
      {1, {1.0, 0.0, 0.5}}, {2, {2.0, 0.0, 0.5}}, {3, {3.0, 0.0, 0.5}}, {4, {4.0, 0.0, 0.5}}};
  cotton_rover::perception::FrameResult fr;
  fr.ok = true;
  auto box = [&](double x, bool valid, const std::string& reason, const Eigen::Vector3d& at, uint32_t track) {
    cotton_rover::perception::BollResult b;
    b.box = cv::Rect2d(x, 100.0, 40.0, 40.0);
    b.stereo_valid = valid;
    b.stereo_reason = reason;
    b.position_odom = at;
    b.track_id = track;
    fr.bolls.push_back(b);
  };
  box(10.0, true, "", {1.0, 0.0, 0.52}, 7);                        // boll 1: located 20 mm off, tracked
  box(66.0, false, "no consistent disparity", Eigen::Vector3d::Zero(), 0);  // boll 2: IoU 0.43, not its box
  box(112.0, false, "no consistent disparity", Eigen::Vector3d::Zero(), 0);  // boll 3: boxed, stereo failed
  const std::vector<cs::BollLabel> labels = {
      label(1, cs::BollState::kOpen, 0.9, 10.0), label(2, cs::BollState::kOpen, 0.8, 50.0),
      label(3, cs::BollState::kOpen, 0.6, 110.0), label(4, cs::BollState::kOpen, 0.2, 160.0),
      label(5, cs::BollState::kOpen, 1.0, 210.0),  // not in the truth map: skipped
      label(1, cs::BollState::kPicked, 1.0, 10.0)};  // not open: skipped
  std::map<uint32_t, ev::BollSightings> s;
  ev::tallySightings(labels, fr, truth, s);
  ev::tallySightings(labels, fr, truth, s);
  EXPECT_EQ(s.count(5), 0u);
  EXPECT_EQ(s[1].in_view, 2);
  EXPECT_EQ(s[1].detected, 2);
  EXPECT_EQ(s[1].located, 2);
  EXPECT_EQ(s[1].tracked, 2);
  EXPECT_NEAR(s[1].medianError(), 0.02, 1e-9);
  EXPECT_EQ(s[1].mainFailure(), "");
  EXPECT_EQ(s[2].in_view, 2);
  EXPECT_EQ(s[2].detected, 0) << "a box overlapping by IoU 0.43 is not its box";
  EXPECT_EQ(s[3].detected, 2);
  EXPECT_EQ(s[3].located, 0);
  EXPECT_EQ(s[3].mainFailure(), "no consistent disparity");
  EXPECT_TRUE(std::isinf(s[3].medianError()));
  EXPECT_EQ(s[4].in_view, 0) << "visible 0.2: not in view";
  EXPECT_DOUBLE_EQ(s[4].max_visible, 0.2);
}

// The lock-step harvest with the dual EKF in the loop (evaluate harvest --pose filter): the rover
// waits for the first fused fix, steers on the global filter's estimate (not the truth: the error is
// not zero), the tracker works in the local filter's odom frame, and the bolls are still tracked
// where they are (matched to the truth through the filters' map->odom) and picked, with the
// machine's count the true one.
TEST(EvalHarvest, TheEkfInTheLoopTracksAndPicksTheBollsWhereTheyAre) {
  const std::string dir = std::string(COTTON_ROVER_SOURCE_DIR) + "/config/";
  cs::WorldParams world;
  ASSERT_TRUE(cs::loadScenarioFile(dir + "scenarios/paper_picking.yaml", world).empty());
  world.field.row_length = 0.8;
  world.start_pose = {-1.0, 0.06, 0.02};
  // Half the ZED's resolution: the same geometry at a quarter of the rendering.
  world.camera.width = 640;
  world.camera.height = 360;
  world.camera.fx = world.camera.fy = 350.0;
  world.camera.cx = 320.0;
  world.camera.cy = 180.0;
  cotton_rover::control::NavigationConfig nav;
  ASSERT_TRUE(cm::loadParams(cm::YamlParamReader::fromFile(dir + "navigation.yaml"), nav).empty());
  cotton_rover::perception::BollDetectorConfig det;
  ASSERT_TRUE(cm::loadParams(cm::YamlParamReader::fromFile(dir + "boll_detector.yaml"), det).empty());
  cotton_rover::task::HarvestNodeConfig harvest;
  ASSERT_TRUE(cm::loadParams(cm::YamlParamReader::fromFile(dir + "harvest.yaml"), harvest).empty());
  cotton_rover::localization::LocalizationParams loc;
  ASSERT_TRUE(cm::loadParams(cm::YamlParamReader::fromFile(dir + "localization.yaml"), loc).empty());
  ev::HarvestRunOptions opt;
  ASSERT_TRUE(cm::loadParams(cm::YamlParamReader::fromFile(dir + "wheel_odometry.yaml"), opt.wheel_odometry).empty());
  opt.truth_detections = true;
  opt.timeout = 200.0;
  opt.keep_log = false;
  opt.localization = &loc;
  const auto path = std::make_shared<cotton_rover::control::Path>(ev::harvestPathForScenario(world, nav, 1.2));
  const ev::ReachEnvelope reach = ev::reachEnvelopeFor(world, harvest.harvest);
  const ev::HarvestRunResult r = ev::runHarvest(world, nav, path, det.perception, harvest.harvest, reach, opt);
  ASSERT_TRUE(r.finished) << r.message;
  EXPECT_TRUE(r.localization);
  EXPECT_EQ(r.frames_without_pose, 0);
  ASSERT_GT(r.steering_pose_error.count, 1000u);
  EXPECT_LT(r.steering_pose_error.mean, 0.05) << "RTK-fixed global filter";
  EXPECT_GT(r.steering_pose_error.mean, 0.0) << "steered on the estimate, not on the truth";
  ASSERT_GE(r.picking.reachable, 8);
  // Tracked where they are: the tracks are matched to the true bolls through the filters' map->odom.
  EXPECT_LE(r.reach_causes.never_detected, r.picking.reachable / 3);
  EXPECT_GE(r.picking.picked, r.picking.reachable / 3);
  EXPECT_EQ(static_cast<int>(r.status.bolls_picked), r.picking.picked) << "the machine's count is the true one";
  std::printf("EKF in the loop, 0.8 m row: %d of %d reachable picked, %d never tracked; steering pose error mean "
              "%.3f m, max %.3f m\n", r.picking.picked, r.picking.reachable, r.reach_causes.never_detected,
              r.steering_pose_error.mean, r.steering_pose_error.max);
}
