// Every shipped scenario file loads, validates and runs; the paper scenarios match the paper.
#include <gtest/gtest.h>

#include <dirent.h>

#include <algorithm>
#include <string>
#include <vector>

#include "cotton_rover/common/params.h"
#include "cotton_rover/sim/world.h"
#include "cotton_rover/common/yaml_param_reader.h"
#include "cotton_rover/sim/scenario_file.h"

#ifndef COTTON_ROVER_SCENARIO_DIR
#error "define COTTON_ROVER_SCENARIO_DIR as the path of config/scenarios"
#endif

using namespace cotton_rover;
using namespace cotton_rover::sim;
using cotton_rover::common::YamlParamReader;

namespace {
std::vector<std::string> scenarioFiles() {
  std::vector<std::string> out;
  if (DIR* d = opendir(COTTON_ROVER_SCENARIO_DIR)) {
    while (dirent* e = readdir(d)) {
      const std::string n = e->d_name;
      if (n.size() > 5 && n.substr(n.size() - 5) == ".yaml") out.push_back(std::string(COTTON_ROVER_SCENARIO_DIR) + "/" + n);
    }
    closedir(d);
  }
  std::sort(out.begin(), out.end());
  return out;
}
WorldParams load(const std::string& name) {
  WorldParams p;
  const auto errors = loadScenarioFile(std::string(COTTON_ROVER_SCENARIO_DIR) + "/" + name, p);
  EXPECT_TRUE(errors.empty()) << common::joinErrors(errors);
  return p;
}
}  // namespace

TEST(Scenarios, EveryShippedFileLoadsAndRuns) {
  const auto files = scenarioFiles();
  ASSERT_GE(files.size(), 2u);
  for (const auto& f : files) {
    WorldParams p;
    const auto errors = loadScenarioFile(f, p);
    EXPECT_TRUE(errors.empty()) << f << ":\n" << common::joinErrors(errors);
    p.camera.enabled = false;
    World w(p);
    w.advance(1.0);
    EXPECT_FALSE(w.drainImu().empty()) << f;
  }
}

TEST(Scenarios, PaperFieldHasTwoRowsAndAWetHeadland) {
  const WorldParams p = load("paper_field.yaml");
  EXPECT_EQ(p.field.row_count, 2);
  EXPECT_DOUBLE_EQ(p.field.row_length, 18.5);
  EXPECT_DOUBLE_EQ(p.field.row_spacing, 0.91);
  EXPECT_NEAR(p.field.latitude, 31.472985, 1e-9);
  EXPECT_NEAR(p.field.longitude, -83.531228, 1e-9);
  World w(p);
  const Field& f = w.field();
  const Eigen::Vector2d end = f.rowEnd(0) + f.rowDirection() * 2.0;  // in the headland
  EXPECT_GT(f.groundAt(end.x(), end.y()).slip_longitudinal, f.params().ground.slip_longitudinal);
  EXPECT_GT(f.groundAt(end.x(), end.y()).slip_lateral, 0.0);
  const Eigen::Vector2d mid = f.rowStart(0) + f.rowDirection() * 9.0;
  EXPECT_EQ(f.groundZoneName(mid.x(), mid.y()), "");
}

TEST(Scenarios, PaperPickingHasTheBollsOfThePaperTests) {
  const WorldParams p = load("paper_picking.yaml");
  EXPECT_NEAR(p.field.row_length, 5.3, 1e-9);
  World w(p);
  const BollCounts c = w.field().counts();
  EXPECT_GE(c.present, 80);
  EXPECT_LE(c.present, 115);
  // Some bolls are out of the manipulator's lateral reach (the paper reached 95 %).
  int out_of_reach = 0;
  for (const auto& b : w.field().bolls()) {
    const double lateral = (b.position.head<2>() - w.field().rowStart(0)).dot(w.field().rowLeft());
    if (b.present && std::fabs(lateral) > 0.30) ++out_of_reach;
  }
  EXPECT_GT(out_of_reach, 0);
  EXPECT_LT(out_of_reach, c.present / 5);
}

TEST(Scenarios, MissingUnknownAndBadKeysAreReported) {
  const std::string path = std::string(COTTON_ROVER_SCENARIO_DIR) + "/paper_field.yaml";
  WorldParams p;
  ASSERT_TRUE(loadScenarioFile(path, p).empty());
  auto reader = YamlParamReader::fromString("seed: 3\nfield:\n  row_count: -1\n");
  WorldParams q;
  const auto errors = loadWorldParams(reader, q);
  bool missing = false, range = false;
  for (const auto& e : errors) {
    if (e.find("missing parameter step") != std::string::npos) missing = true;
    if (e.find("field/row_count = -1") != std::string::npos) range = true;
  }
  EXPECT_TRUE(missing);
  EXPECT_TRUE(range);
  EXPECT_THROW(YamlParamReader::fromString("a: [1, 2"), std::runtime_error);
  // Lists of maps by index.
  auto lists = YamlParamReader::fromString("z:\n  - name: a\n    v: [1, 2]\n  - name: b\n");
  std::string n;
  std::vector<double> v;
  EXPECT_TRUE(lists.getString("z/1/name", n));
  EXPECT_EQ(n, "b");
  EXPECT_TRUE(lists.getNumberList("z/0/v", v));
  EXPECT_EQ(lists.listSize("z"), 2);
  EXPECT_FALSE(lists.getString("z/2/name", n));
}

TEST(Scenarios, LongFieldHasSixLongRowsOnASlopeThatPushBack) {
  const WorldParams p = load("long_field.yaml");
  EXPECT_EQ(p.field.row_count, 6);
  EXPECT_DOUBLE_EQ(p.field.row_length, 100.0);
  EXPECT_GT(p.field.slope.cross_slope, 0.0);
  EXPECT_GT(p.field.slope.drift_gain, 0.0);
  EXPECT_GT(p.field.ruts.rate, 0.0);
  EXPECT_GT(p.field.row_slip_std, 0.0);
  ASSERT_FALSE(p.gps_zones.empty());
  EXPECT_GT(p.gps_zones.front().multipath_std, 0.0);
}

TEST(Scenarios, GpsOutageIsTenSecondsOfRowOneAtCruiseSpeed) {
  const WorldParams p = load("gps_outage.yaml");
  const WorldParams paper = load("paper_field.yaml");
  EXPECT_EQ(p.field.row_count, paper.field.row_count);
  ASSERT_EQ(p.gps_zones.size(), 1u);
  const GpsZone& z = p.gps_zones.front();
  EXPECT_EQ(z.fix, "none");
  ASSERT_EQ(z.polygon.size(), 4u);
  EXPECT_NEAR((z.polygon[2] - z.polygon[0]) / 0.4, 10.0, 1e-9) << "10 s at the 0.40 m/s cruise speed";
  EXPECT_NEAR(0.5 * (z.polygon[0] + z.polygon[2]), 0.5 * paper.field.row_length, 0.01) << "mid row";
  World w(p);
  const Eigen::Vector2d mid = w.field().rowStart(0) + w.field().rowDirection() * 9.25;
  w.setPose(common::Pose2D{mid.x(), mid.y(), 0.0}, 0.0);
  EXPECT_TRUE(w.truth().gps_outage);
  const Eigen::Vector2d row2 = w.field().rowStart(1) + w.field().rowDirection() * 9.25;
  w.setPose(common::Pose2D{row2.x(), row2.y(), M_PI}, 0.0);
  EXPECT_FALSE(w.truth().gps_outage) << "row 2 keeps its fixes";
}
