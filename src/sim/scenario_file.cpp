// Scenario files: every key of WorldParams and its zone lists, unknown keys reported.
#include "cotton_rover/sim/scenario_file.h"

#include <set>

#include "cotton_rover/common/yaml_param_reader.h"
#include "cotton_rover/sim/world.h"

namespace cotton_rover {
namespace sim {

std::vector<std::string> loadScenarioFile(const std::string& path, WorldParams& params) {
  const auto reader = common::YamlParamReader::fromFile(path);
  std::vector<std::string> errors = loadWorldParams(reader, params);
  // Unknown keys are typos: report them too.
  std::set<std::string> known;
  const auto add = [&known](const std::vector<std::string>& keys) {
    known.insert(keys.begin(), keys.end());
  };
  add(common::declaredKeys(params));
  known.insert("ground_zones");
  known.insert("gps_zones");
  for (size_t i = 0; i < params.ground_zones.size(); ++i)
    add(common::declaredKeys(params.ground_zones[i], "ground_zones/" + std::to_string(i) + "/"));
  for (size_t i = 0; i < params.gps_zones.size(); ++i)
    add(common::declaredKeys(params.gps_zones[i], "gps_zones/" + std::to_string(i) + "/"));
  for (const auto& k : reader.keys())
    if (!k.empty() && !known.count(k)) errors.push_back(path + ": unknown key " + k);
  return errors;
}

}  // namespace sim
}  // namespace cotton_rover
