// The navigation evaluation library: Table 2 statistics, the segment split, --set overrides,
// path/scenario consistency and a short lock-step run of the navigator on the simulator.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "cotton_rover/common/yaml_param_reader.h"
#include "cotton_rover/control/field_path.h"
#include "cotton_rover/eval/error_stats.h"
#include "cotton_rover/eval/navigation_run.h"
#include "cotton_rover/eval/navigation_summary.h"
#include "cotton_rover/eval/override_reader.h"
#include "cotton_rover/sim/scenario_file.h"

namespace cc = cotton_rover::control;
namespace cm = cotton_rover::common;
namespace ev = cotton_rover::eval;
namespace cs = cotton_rover::sim;

namespace {

cc::Path straightPath(double length, double y = 0.0) {
  std::vector<cc::PathPoint> pts;
  for (int i = 0; i * 0.1 <= length + 1e-9; ++i) {
    cc::PathPoint p;
    p.x = i * 0.1;
    p.y = y;
    pts.push_back(p);
  }
  return cc::Path(pts);
}

}  // namespace

TEST(EvalStats, KnownData) {
  const ev::ErrorStats s = ev::computeStats({0.4, -0.1, 0.3, 0.2});  // |.| = 0.1 .. 0.4
  EXPECT_EQ(s.count, 4u);
  EXPECT_NEAR(s.mean, 0.25, 1e-12);
  EXPECT_NEAR(s.median, 0.25, 1e-12);  // mean of the two middle values
  EXPECT_NEAR(s.std, std::sqrt(0.0125), 1e-12);  // population std
  EXPECT_NEAR(s.min, 0.1, 1e-12);
  EXPECT_NEAR(s.max, 0.4, 1e-12);
  const ev::ErrorStats odd = ev::computeStats({5.0, 1.0, 3.0});
  EXPECT_NEAR(odd.median, 3.0, 1e-12);
  EXPECT_NEAR(odd.mean, 3.0, 1e-12);
  const ev::ErrorStats none = ev::computeStats({});
  EXPECT_EQ(none.count, 0u);
  EXPECT_EQ(none.max, 0.0);
}

TEST(EvalStats, DistanceToPathIsTheClosestDistanceWithoutExtension) {
  const cc::Path p = straightPath(10.0);
  EXPECT_NEAR(ev::distanceToPath(p, {5.05, 0.3}), 0.3, 1e-12);
  EXPECT_NEAR(ev::distanceToPath(p, {5.05, -0.2}), 0.2, 1e-12);
  EXPECT_NEAR(ev::distanceToPath(p, {-3.0, 4.0}), 5.0, 1e-12);  // from the first point
  EXPECT_NEAR(ev::distanceToPath(p, {13.0, 0.0}), 3.0, 1e-12);
}

TEST(EvalStats, SegmentSplitFollowsThePathTags) {
  cm::ArticulatedGeometry g;
  const cc::Path path = cc::generateFieldPath(cc::FieldDescription(), g);
  EXPECT_EQ(ev::segmentLabel(path, 0), "row_1");
  EXPECT_EQ(ev::segmentLabel(path, 1), "turn_1");
  EXPECT_EQ(ev::segmentLabel(path, 2), "row_2");
  EXPECT_EQ(ev::segmentLabel(path, 7), "");
  std::vector<ev::ErrorSample> samples;
  auto add = [&](int seg, double e) {
    ev::ErrorSample s;
    s.segment_index = seg;
    s.error = e;
    samples.push_back(s);
  };
  add(0, 0.01);
  add(0, 0.03);
  add(1, 0.2);
  add(2, 0.05);
  const auto table = ev::segmentTable(samples, path);
  ASSERT_EQ(table.size(), 4u);
  EXPECT_EQ(table[0].label, "overall");
  EXPECT_EQ(table[1].label, "row_1");
  EXPECT_EQ(table[2].label, "turn_1");
  EXPECT_EQ(table[3].label, "row_2");
  EXPECT_EQ(table[0].stats.count, 4u);
  EXPECT_NEAR(table[1].stats.mean, 0.02, 1e-12);
  EXPECT_NEAR(table[2].stats.max, 0.2, 1e-12);
  EXPECT_NEAR(ev::tableEntry(table, "row_2").mean, 0.05, 1e-12);
  EXPECT_NEAR(ev::tableEntry(table, "overall").max, 0.2, 1e-12);
}

TEST(EvalOverrides, OverlayAndReportUnusedAndBadValues) {
  const auto base = cm::YamlParamReader::fromString(
      "a: 1.5\nb: {c: 2, d: true, e: text, f: [1, 2]}\nzones: [{name: z, k: 0.3}]\n");
  std::map<std::string, std::string> over;
  std::string error;
  ASSERT_TRUE(ev::parseOverride("a=2.5", over, error));
  ASSERT_TRUE(ev::parseOverride("b/d=false", over, error));
  ASSERT_TRUE(ev::parseOverride("b/f=[3, 4,5]", over, error));
  ASSERT_TRUE(ev::parseOverride("zones/0/k=0", over, error));
  ASSERT_TRUE(ev::parseOverride("b/c=x", over, error));
  ASSERT_TRUE(ev::parseOverride("nobody=1", over, error));
  EXPECT_FALSE(ev::parseOverride("novalue", over, error));
  ev::OverrideReader r(base, over);
  double a = 0;
  EXPECT_TRUE(r.getNumber("a", a));
  EXPECT_EQ(a, 2.5);
  bool d = true;
  EXPECT_TRUE(r.getBool("b/d", d));
  EXPECT_FALSE(d);
  std::vector<double> f;
  EXPECT_TRUE(r.getNumberList("b/f", f));
  EXPECT_EQ(f, (std::vector<double>{3, 4, 5}));
  double k = 1;
  EXPECT_TRUE(r.getNumber("zones/0/k", k));
  EXPECT_EQ(k, 0.0);
  std::string e;
  EXPECT_TRUE(r.getString("b/e", e));  // not overridden: from the base
  EXPECT_EQ(e, "text");
  int c = 0;
  EXPECT_FALSE(r.getInteger("b/c", c));
  ASSERT_EQ(r.errors().size(), 1u);
  EXPECT_NE(r.errors()[0].find("b/c=x"), std::string::npos);
  EXPECT_EQ(r.used().count("nobody"), 0u);
  EXPECT_EQ(r.used().count("a"), 1u);
}

#ifdef COTTON_ROVER_SOURCE_DIR
TEST(EvalScenario, ShippedPathMatchesThePaperFieldScenario) {
  const std::string dir = std::string(COTTON_ROVER_SOURCE_DIR) + "/config/";
  cs::WorldParams world;
  ASSERT_TRUE(cs::loadScenarioFile(dir + "scenarios/paper_field.yaml", world).empty());
  cc::NavigationConfig nav;
  const auto reader = cm::YamlParamReader::fromFile(dir + "navigation.yaml");
  ASSERT_TRUE(cm::loadParams(reader, nav).empty());
  ASSERT_EQ(nav.path_source, "file");
  const cc::Path shipped =
      cc::loadPath(dir + nav.path_file, nav.navigator.geometry, nav.navigator.path);
  EXPECT_TRUE(ev::checkPathAgainstScenario(shipped, world, nav).empty())
      << cm::joinErrors(ev::checkPathAgainstScenario(shipped, world, nav));
  // The paper's 2.6 m geometry lies on the simulated rows too.
  const cc::Path paper =
      cc::loadPath(dir + "paths/paper_field.path", nav.navigator.geometry, nav.navigator.path);
  EXPECT_TRUE(ev::checkPathAgainstScenario(paper, world, nav).empty())
      << cm::joinErrors(ev::checkPathAgainstScenario(paper, world, nav));
  const cc::Path generated = ev::pathForScenario(world, nav);
  EXPECT_TRUE(ev::checkPathAgainstScenario(generated, world, nav).empty());
  EXPECT_EQ(generated.size(), shipped.size());
  // A path turning to the other side lies on no simulated row 2.
  cc::FieldDescription left = ev::fieldFromScenario(world, nav);
  left.first_turn = "left";
  const auto problems = ev::checkPathAgainstScenario(
      cc::generateFieldPath(left, nav.navigator.geometry), world, nav);
  ASSERT_FALSE(problems.empty());
  EXPECT_NE(problems[0].find("off simulated row 1"), std::string::npos) << problems[0];
}
#endif

TEST(EvalRun, StraightPathLockStepFinishesWithSmallError) {
  cs::WorldParams world;
  world.noise = false;
  world.camera.enabled = false;
  world.start_pose = {-1.0, 0.05, 0.0};  // 5 cm off the line
  cc::NavigationConfig nav;
  const auto path = std::make_shared<cc::Path>(straightPath(12.0));
  ev::RunOptions opt;
  opt.timeout = 120.0;
  const ev::RunResult r = ev::runNavigation(world, nav, path, opt);
  EXPECT_TRUE(r.finished) << r.final_state << ": " << r.message;
  EXPECT_GT(r.before_start, 0u);  // the approach to the path start is not counted
  const ev::ErrorStats all = ev::tableEntry(r.table, "overall");
  EXPECT_GT(all.count, 100u);
  EXPECT_LT(all.mean, 0.03);
  EXPECT_LT(all.max, 0.08);
  EXPECT_NEAR(r.distance, 13.0, 0.5);
  EXPECT_NEAR(r.encoder_distance, r.distance, 0.5);
  EXPECT_LT(r.duration, 60.0);
  ASSERT_FALSE(r.trace.empty());
  std::printf("straight 12 m: %.1f s, error mean %.4f m, max %.4f m, %.2f s CPU\n", r.duration,
              all.mean, all.max, r.wall_seconds);
}

#ifdef COTTON_ROVER_SOURCE_DIR
TEST(EvalRun, FisheyeRowHeadingBridgesAGpsOutage) {
  // Along row 0 of the default field (2 rows of 18.5 m), no fix for x = 5..9 m: the compasses'
  // 30 mrad calibration error makes the dead reckoning drift; the fisheye row heading removes it.
  cs::WorldParams world;
  world.camera.enabled = false;
  world.start_pose = {-1.0, 0.0, 0.0};
  cs::GpsZone outage;
  outage.name = "outage";
  outage.polygon = {5.0, -0.45, 9.0, 0.45};
  outage.fix = "none";
  outage.dropout_probability = 1.0;
  world.gps_zones.push_back(outage);
  cc::NavigationConfig nav;
  cotton_rover::localization::LocalizationParams loc;
  const std::string dir = std::string(COTTON_ROVER_SOURCE_DIR) + "/config/";
  ASSERT_TRUE(cm::loadParams(cm::YamlParamReader::fromFile(dir + "localization.yaml"), loc).empty());
  ev::FisheyeOptions fisheye;
  ASSERT_TRUE(cm::loadParams(cm::YamlParamReader::fromFile(dir + "fisheye.yaml"), fisheye).empty());
  ASSERT_TRUE(fisheye.validate().empty());
  const auto path = std::make_shared<cc::Path>(straightPath(15.0));
  ev::RunOptions opt;
  opt.timeout = 120.0;
  opt.localization = &loc;
  const ev::RunResult without = ev::runNavigation(world, nav, path, opt);
  EXPECT_THROW(  // heading0 must be on
      {
        ev::RunOptions bad = opt;
        bad.fisheye = &fisheye;
        ev::runNavigation(world, nav, path, bad);
      },
      std::invalid_argument);
  auto loc_on = loc;
  loc_on.heading0.enabled = true;
  opt.localization = &loc_on;
  opt.fisheye = &fisheye;
  const ev::RunResult with = ev::runNavigation(world, nav, path, opt);
  ASSERT_TRUE(without.finished && with.finished);
  EXPECT_FALSE(without.fisheye);
  ASSERT_TRUE(with.fisheye);
  const ev::FisheyeStats& f = with.fisheye_stats;
  EXPECT_GT(f.fused, 100);
  EXPECT_LT(f.error_rms, 0.03);
  EXPECT_NEAR(f.imu_yaw_offset[0], 0.03, 0.01);  // the simulated compass bias
  const ev::ErrorStats a = ev::outageStats(without), b = ev::outageStats(with);
  const ev::ErrorStats ya = ev::outageYawStats(without), yb = ev::outageYawStats(with);
  ASSERT_GT(a.count, 100u);
  EXPECT_GT(ya.mean, 0.02);
  EXPECT_LT(yb.mean, 0.01);
  EXPECT_LT(b.max, 0.5 * a.max);
  EXPECT_NE(ev::formatFisheye(with).find("fused"), std::string::npos);
  EXPECT_TRUE(ev::formatFisheye(without).empty());
  std::printf("outage max without %.3f m, with the fisheye %.3f m; yaw error %.1f / %.1f mrad; %ld fused\n", a.max,
              b.max, ya.mean * 1e3, yb.mean * 1e3, f.fused);
}
#endif

TEST(EvalRun, RefusesAnInvalidPath) {
  cs::WorldParams world;
  world.camera.enabled = false;
  cc::NavigationConfig nav;
  std::vector<cc::PathPoint> pts(2);  // duplicate points
  EXPECT_THROW(ev::runNavigation(world, nav, std::make_shared<cc::Path>(pts), ev::RunOptions()),
               std::invalid_argument);
}

TEST(NavigationSummary, OutageFiguresOnlyWhenARunMetAnOutage) {
  ev::RunResult clear, out;
  for (int i = 0; i < 10; ++i) {
    ev::TraceRow t;
    t.sampled = true;
    t.error = 0.01 * i;
    t.gps_outage = i >= 5 && i < 8;  // errors 0.05, 0.06, 0.07 while the GPS is out
    out.trace.push_back(t);
    t.gps_outage = false;
    clear.trace.push_back(t);
  }
  ev::TraceRow unsampled;
  unsampled.gps_outage = true;
  unsampled.error = 9.0;  // before the path start: not counted
  out.trace.push_back(unsampled);
  const ev::ErrorStats s = ev::outageStats(out);
  EXPECT_EQ(s.count, 3u);
  EXPECT_NEAR(s.max, 0.07, 1e-12);
  EXPECT_NEAR(s.mean, 0.06, 1e-12);
  EXPECT_EQ(ev::outageStats(clear).count, 0u);
  EXPECT_EQ(ev::summarise({clear}).mean.count("outage"), 0u);
  const ev::SeedSummary both = ev::summarise({clear, out});
  ASSERT_EQ(both.worst.count("outage"), 1u);
  EXPECT_NEAR(both.worst.at("outage").max, 0.07, 1e-12);
  EXPECT_NEAR(both.mean.at("outage").max, 0.035, 1e-12);
}
