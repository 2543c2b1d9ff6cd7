// config/harvest.yaml loads into the harvest node's configuration (HarvestParams at the root,
// the axis scaling and the node's keys): every key present, in range, none unknown, and every
// key documented in the repository's format.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <string>

#include "cotton_rover/common/yaml_param_reader.h"
#include "cotton_rover/task/harvest_config.h"

namespace cr = cotton_rover::common;
namespace tk = cotton_rover::task;

namespace {
const std::string kFile = std::string(COTTON_ROVER_SOURCE_DIR) + "/config/harvest.yaml";
}

TEST(TaskConfig, HarvestYamlLoadsCleanly) {
  const auto reader = cr::YamlParamReader::fromFile(kFile);
  tk::HarvestNodeConfig cfg;
  auto errors = cr::loadParams(reader, cfg);
  const auto cross = cfg.harvest.validate();
  errors.insert(errors.end(), cross.begin(), cross.end());
  const auto declared = cr::declaredKeys(cfg);
  const std::set<std::string> known(declared.begin(), declared.end());
  for (const auto& key : reader.keys()) {
    const std::string list = key.substr(0, key.rfind('/'));  // pick_offset/0 -> pick_offset
    if (!known.count(key) && !known.count(list)) errors.push_back("unknown key " + key);
  }
  EXPECT_TRUE(errors.empty()) << cr::joinErrors(errors);
  EXPECT_NO_THROW(tk::HarvestMachine m(cfg.harvest));
}

TEST(TaskConfig, HarvestYamlDocumentsEveryKey) {
  std::ifstream in(kFile);
  ASSERT_TRUE(in.good()) << kFile;
  std::string line;
  int keys = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.back() == ':') continue;  // comments, group names
    ++keys;
    const auto hash = line.find("  # ");
    ASSERT_NE(hash, std::string::npos) << "no trailing comment: " << line;
    const std::string comment = line.substr(hash);
    EXPECT_NE(comment.find(" default "), std::string::npos) << line;
    const bool listed = comment.find(", one of ") != std::string::npos;  // flags and texts
    const bool ranged = comment.find(", range [") != std::string::npos;  // numbers
    EXPECT_TRUE(listed || ranged) << line;
  }
  EXPECT_EQ(keys, static_cast<int>(cr::declaredKeys(tk::HarvestNodeConfig()).size()));
}
