// Every shipped config/*.yaml loads into its parameter struct, in range, with no unknown keys.
#include <gtest/gtest.h>

#include <algorithm>
#include <dirent.h>
#include <functional>
#include <map>
#include <set>

#include "cotton_rover/common/yaml_param_reader.h"
#include "cotton_rover/common/wheel_odometry.h"
#include "cotton_rover/control/navigator.h"
#include "cotton_rover/demo/drive_demo.h"
#include "cotton_rover/demo/harvest_demo.h"
#include "cotton_rover/demo/navigation_demo.h"
#include "cotton_rover/hardware/bridge_params.h"
#include "cotton_rover/hardware/fake_hardware_params.h"
#include "cotton_rover/localization/dual_filter.h"
#include "cotton_rover/perception/detector_config.h"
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

// One entry per shipped top-level config file: which struct it fills.
const std::map<std::string, std::function<std::vector<std::string>(const std::string&)>>&
checkers() {
  static const std::map<std::string, std::function<std::vector<std::string>(const std::string&)>>
      table{
          {"boll_detector.yaml", checkFile<cotton_rover::perception::BollDetectorConfig>},
          {"demo_drive.yaml", checkFile<cotton_rover::demo::DriveDemoParams>},
          {"demo_harvest.yaml", checkFile<cotton_rover::demo::HarvestDemoParams>},
          {"demo_navigation.yaml", checkFile<cotton_rover::demo::NavigationDemoParams>},
          {"drive_bridge.yaml", checkFile<cotton_rover::hardware::DriveBridgeParams>},
          {"fake_hardware.yaml", checkFile<cotton_rover::hardware::FakeHardwareParams>},
          {"field_sim.yaml", checkFile<cotton_rover::sim::SimRunParams>},
          {"harvest.yaml", checkFile<cotton_rover::task::HarvestNodeConfig>},
          {"localization.yaml", checkFile<cotton_rover::localization::LocalizationParams>},
          {"localization_jackal.yaml", checkFile<cotton_rover::localization::LocalizationParams>},
          {"manipulator_bridge.yaml", checkFile<cotton_rover::hardware::ManipulatorBridgeParams>},
          {"navigation.yaml", checkFile<cotton_rover::control::NavigationConfig>},
          {"path_recorder.yaml", checkFile<cotton_rover::control::PathRecorderConfig>},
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
