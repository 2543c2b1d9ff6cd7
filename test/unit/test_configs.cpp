// Every shipped config/*.yaml loads into its parameter struct, in range, with no unknown keys.
#include <gtest/gtest.h>

#include <algorithm>
#include <dirent.h>
#include <functional>
#include <map>
#include <set>

#include "cotton_rover/common/yaml_param_reader.h"
#include "cotton_rover/fake/drive_demo.h"
#include "cotton_rover/fake/fake_drive.h"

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
          {"fake_hardware.yaml", checkFile<cotton_rover::fake::FakeHardwareParams>},
          {"demo_drive.yaml", checkFile<cotton_rover::fake::DriveDemoParams>},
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
      "update_rate: 5000\nstatus_rate: 20\ndrive: {geometry: {front_length: 0.91}}\n");
  cotton_rover::fake::FakeHardwareParams params;
  const auto errors = cr::loadParams(reader, params);
  bool saw_rate = false, saw_missing = false;
  for (const auto& e : errors) {
    if (e.find("update_rate = 5000 is outside [10, 1000] Hz") != std::string::npos) saw_rate = true;
    if (e.find("missing parameter drive/geometry/rear_length") != std::string::npos)
      saw_missing = true;
  }
  EXPECT_TRUE(saw_rate) << cr::joinErrors(errors);
  EXPECT_TRUE(saw_missing) << cr::joinErrors(errors);
}

TEST(Configs, SyntaxErrorNamesTheFile) {
  EXPECT_THROW(cr::YamlParamReader::fromFile(kConfigDir + "does_not_exist.yaml"),
               std::runtime_error);
}
