#pragma once
/// @file scenario_file.h
/// Load a simulator scenario (config/scenarios/*.yaml) with the common YAML reader.

#include <string>
#include <vector>

namespace cotton_rover {
namespace sim {

struct WorldParams;

/// Load a scenario file into `params` (defaults are replaced key by key; every key is required).
/// Returns every missing, bad or unknown key; throws std::runtime_error on a syntax error.
std::vector<std::string> loadScenarioFile(const std::string& path, WorldParams& params);

}  // namespace sim
}  // namespace cotton_rover
