#pragma once
/// @file yaml_param_reader.h
/// ParamReader over a YAML file (yaml-cpp), for tests and offline tools that load the same
/// config/*.yaml files the nodes get from the parameter server.  Keys use '/' between nesting
/// levels, as on the parameter server ("geometry/front_length"); a numeric level indexes a
/// sequence, so lists of maps read as "ground_zones/0/name".

#include <memory>
#include <string>
#include <vector>

#include "cotton_rover/common/params.h"

namespace YAML {
class Node;
}

namespace cotton_rover {
namespace common {

class YamlParamReader : public ParamReader {
 public:
  /// Parse a file; throws std::runtime_error naming the file on a syntax error.
  static YamlParamReader fromFile(const std::string& path);
  /// Parse YAML text.
  static YamlParamReader fromString(const std::string& text);

  /// Reader rooted at `ns` (e.g. "fake_hardware"); keys are then relative to it.
  YamlParamReader scoped(const std::string& ns) const;

  bool getNumber(const std::string& key, double& value) const override;
  bool getInteger(const std::string& key, int& value) const override;
  bool getBool(const std::string& key, bool& value) const override;
  bool getString(const std::string& key, std::string& value) const override;
  bool getNumberList(const std::string& key, std::vector<double>& value) const override;

  /// Number of elements of the sequence at `key` (0 when absent or not a sequence).
  int listSize(const std::string& key) const;
  /// Every leaf key under the root, '/'-separated with sequence indices (to detect unknown keys).
  std::vector<std::string> keys() const;

 private:
  explicit YamlParamReader(std::shared_ptr<const YAML::Node> root);
  bool find(const std::string& key, YAML::Node& out) const;
  std::shared_ptr<const YAML::Node> root_;
};

}  // namespace common
}  // namespace cotton_rover
