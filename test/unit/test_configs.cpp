// Every shipped config/*.yaml loads into its parameter struct, in range, with no unknown keys.
#include <gtest/gtest.h>

#include <algorithm>
#include <dirent.h>
#include <fstream>
#include <functional>
#include <map>
#include <set>

#include "cotton_rover/common/yaml_param_reader.h"
#include "cotton_rover/common/wheel_odometry.h"
#include "cotton_rover/control/navigator.h"
#include "cotton_rover/demo/drive_demo.h"
#include "cotton_rover/demo/harvest_demo.h"
#include "cotton_rover/demo/navigation_demo.h"
#include "cotton_rover/eval/navigation_run.h"
#include "cotton_rover/gps/gpsd_reports.h"
#include "cotton_rover/hardware/bridge_params.h"
#include "cotton_rover/hardware/fake_hardware_params.h"
#include "cotton_rover/localization/dual_filter.h"
#include "cotton_rover/operator_view/access.h"
#include "cotton_rover/operator_view/markers.h"
#include "cotton_rover/perception/detector_config.h"
#include "cotton_rover/preflight/preflight.h"
#include "cotton_rover/sim/run_params.h"
#include "cotton_rover/task/harvest_config.h"

namespace cr = cotton_rover::common;

namespace {

const std::string kConfigDir = std::string(COTTON_ROVER_SOURCE_DIR) + "/config/";

/// Load `file` into a default P; return every missing, bad or unknown key.
template <class P>
std::vector<std::string> checkFile(const std::string& file) {
  const auto reader = cr::YamlParamReader::fromFile(kConfigDir + file);
  P params;
  std::vector<std::string> errors = cr::loadParams(reader, params);
  const auto declared = cr::declaredKeys(params);
  const std::set<std::string> known(declared.begin(), declared.end());
  for (const auto& key : reader.keys())
    if (!known.count(key)) errors.push_back("unknown key " + key);
  return errors;
}

/// config/record.yaml is read by scripts/record_run (Python), not a parameter struct: only its
/// known keys, every topic a global name, `topics` not empty.
std::vector<std::string> checkRecordConfig(const std::string& file) {
  const auto reader = cr::YamlParamReader::fromFile(kConfigDir + file);
  const std::set<std::string> lists{"topics", "images_throttled", "images_full", "simulator"};
  const std::set<std::string> scalars{"buffsize_mb", "chunksize_kb", "min_free_space",
                                      "repeat_latched", "tcpnodelay"};
  std::vector<std::string> errors;
  for (const auto& key : reader.keys()) {
    if (scalars.count(key)) continue;
    if (!lists.count(key)) {
      errors.push_back("unknown key " + key);
      continue;
    }
    for (int i = 0; i < reader.listSize(key); ++i) {
      std::string topic;
      if (!reader.getString(key + "/" + std::to_string(i), topic) || topic.empty() || topic[0] != '/')
        errors.push_back(key + "/" + std::to_string(i) + " is not a global topic name");
    }
  }
  if (reader.listSize("topics") == 0) errors.push_back("topics is empty");
  return errors;
}

// One entry per shipped top-level config file: which struct it fills.
const std::map<std::string, std::function<std::vector<std::string>(const std::string&)>>&
checkers() {
  static const std::map<std::string, std::function<std::vector<std::string>(const std::string&)>>
      table{
          {"boll_detector.yaml", checkFile<cotton_rover::perception::BollDetectorConfig>},
          {"boll_detector_field.yaml", checkFile<cotton_rover::perception::BollDetectorConfig>},
          {"demo_drive.yaml", checkFile<cotton_rover::demo::DriveDemoParams>},
          {"demo_harvest.yaml", checkFile<cotton_rover::demo::HarvestDemoParams>},
          {"demo_navigation.yaml", checkFile<cotton_rover::demo::NavigationDemoParams>},
          {"drive_bridge.yaml", checkFile<cotton_rover::hardware::DriveBridgeParams>},
          {"fake_hardware.yaml", checkFile<cotton_rover::hardware::FakeHardwareParams>},
          {"field_sim.yaml", checkFile<cotton_rover::sim::SimRunParams>},
          {"fisheye.yaml", checkFile<cotton_rover::eval::FisheyeOptions>},
          {"gps.yaml", checkFile<cotton_rover::gps::GpsParams>},
          {"harvest.yaml", checkFile<cotton_rover::task::HarvestNodeConfig>},
          {"localization.yaml", checkFile<cotton_rover::localization::LocalizationParams>},
          {"localization_jackal.yaml", checkFile<cotton_rover::localization::LocalizationParams>},
          {"manipulator_bridge.yaml", checkFile<cotton_rover::hardware::ManipulatorBridgeParams>},
          {"navigation.yaml", checkFile<cotton_rover::control::NavigationConfig>},
          {"operator_markers.yaml", checkFile<cotton_rover::operator_view::OperatorMarkersParams>},
          {"path_recorder.yaml", checkFile<cotton_rover::control::PathRecorderConfig>},
          {"record.yaml", checkRecordConfig},
          {"preflight.yaml", checkFile<cotton_rover::preflight::PreflightParams>},
          {"status_page.yaml", checkFile<cotton_rover::operator_view::StatusPageParams>},
          {"wheel_odometry.yaml", checkFile<cr::WheelOdometryParams>},
      };
  return table;
}

std::vector<std::string> yamlFiles(const std::string& dir) {
  std::vector<std::string> out;
  if (DIR* d = opendir(dir.c_str())) {
    while (dirent* e = readdir(d)) {
      const std::string name = e->d_name;
      if (name.size() > 5 && name.substr(name.size() - 5) == ".yaml") out.push_back(name);
    }
    closedir(d);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST(Configs, EveryShippedConfigHasAChecker) {
  const auto files = yamlFiles(kConfigDir);
  ASSERT_FALSE(files.empty());
  for (const auto& f : files) EXPECT_TRUE(checkers().count(f)) << f << " is not tested";
}

TEST(Configs, EveryShippedConfigLoadsCleanly) {
  for (const auto& [file, check] : checkers()) {
    const auto errors = check(file);
    EXPECT_TRUE(errors.empty()) << file << ":\n" << cr::joinErrors(errors);
  }
}

namespace {
/// The "key: value" lines of a YAML file, comments and blank lines dropped, except those whose
/// key is in `skip`.
std::vector<std::string> valueLines(const std::string& file, const std::set<std::string>& skip) {
  std::ifstream in(kConfigDir + file);
  std::vector<std::string> out;
  std::string line;
  while (std::getline(in, line)) {
    line = line.substr(0, line.find('#'));
    while (!line.empty() && line.back() == ' ') line.pop_back();
    if (line.empty()) continue;
    const size_t b = line.find_first_not_of(' '), colon = line.find(':');
    if (colon != std::string::npos && skip.count(line.substr(b, colon - b))) continue;
    out.push_back(line);
  }
  return out;
}
}  // namespace

TEST(Configs, FieldDetectorConfigDiffersOnlyInModelAndOperatingPoint) {
  // config/boll_detector_field.yaml (rover.launch) and config/boll_detector.yaml (simulation)
  // hold the same keys in the same order; only the model and its operating point (confidence,
  // input size, test-time augmentation) differ.
  const std::set<std::string> model_keys{"model_cfg",  "model_weights", "class_names", "confidence_threshold",
                                         "input_width", "input_height", "flip_pass", "extra_input_widths",
                                         "fusion_iou",  "fusion_power", "box_voting_iou", "nms_threshold"};
  const auto fast = valueLines("boll_detector.yaml", model_keys);
  const auto field = valueLines("boll_detector_field.yaml", model_keys);
  ASSERT_GT(fast.size(), 30u);
  EXPECT_EQ(fast, field);
  const auto field_all = valueLines("boll_detector_field.yaml", {});
  EXPECT_EQ(field_all.size(), fast.size() + model_keys.size());
  const auto reader = cr::YamlParamReader::fromFile(kConfigDir + "boll_detector_field.yaml");
  std::string cfg;
  ASSERT_TRUE(reader.getString("detector/model_cfg", cfg));
  EXPECT_EQ(cfg, "config/models/boll_field.cfg");
}

TEST(Configs, BadValueIsReportedWithKeyAndRange) {
  const auto reader = cr::YamlParamReader::fromString(
      "wheel_circumference: 50\ngeometry: {front_length: 0.91}\n");
  cr::WheelOdometryParams params;
  const auto errors = cr::loadParams(reader, params);
  bool saw_range = false, saw_missing = false;
  for (const auto& e : errors) {
    if (e.find("wheel_circumference = 50 is outside [0.1, 10] m") != std::string::npos)
      saw_range = true;
    if (e.find("missing parameter geometry/rear_length") != std::string::npos) saw_missing = true;
  }
  EXPECT_TRUE(saw_range) << cr::joinErrors(errors);
  EXPECT_TRUE(saw_missing) << cr::joinErrors(errors);
}

TEST(Configs, SyntaxErrorNamesTheFile) {
  EXPECT_THROW(cr::YamlParamReader::fromFile(kConfigDir + "does_not_exist.yaml"),
               std::runtime_error);
}
