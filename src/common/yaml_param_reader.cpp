// ParamReader over yaml-cpp (see yaml_param_reader.h).
#include "cotton_rover/common/yaml_param_reader.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <functional>
#include <sstream>
#include <stdexcept>

namespace cotton_rover {
namespace common {

YamlParamReader::YamlParamReader(std::shared_ptr<const YAML::Node> root) : root_(std::move(root)) {}

YamlParamReader YamlParamReader::fromFile(const std::string& path) {
  try {
    return YamlParamReader(std::make_shared<const YAML::Node>(YAML::LoadFile(path)));
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

YamlParamReader YamlParamReader::fromString(const std::string& text) {
  try {
    return YamlParamReader(std::make_shared<const YAML::Node>(YAML::Load(text)));
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(std::string("YAML: ") + e.what());
  }
}

bool YamlParamReader::find(const std::string& key, YAML::Node& out) const {
  const YAML::Node& root = *root_;
  YAML::Node node;
  node.reset(root);
  std::stringstream parts(key);
  std::string part;
  while (std::getline(parts, part, '/')) {
    if (part.empty()) continue;
    const YAML::Node cur = node;
    bool index = !part.empty() && std::all_of(part.begin(), part.end(), ::isdigit);
    if (!cur.IsMap() && !(cur.IsSequence() && index)) return false;
    if (cur.IsSequence() && std::stoul(part) >= cur.size()) return false;
    // Copy-construct (never assign or reset from a missing key: yaml-cpp throws on that).
    const YAML::Node child = cur.IsMap() ? cur[part] : cur[std::stoul(part)];
    if (!child.IsDefined() || child.IsNull()) return false;
    node.reset(child);
  }
  out.reset(node);
  return true;
}

YamlParamReader YamlParamReader::scoped(const std::string& ns) const {
  YAML::Node node;
  if (!find(ns, node)) node = YAML::Node(YAML::NodeType::Map);
  return YamlParamReader(std::make_shared<const YAML::Node>(node));
}

bool YamlParamReader::getNumber(const std::string& key, double& value) const {
  YAML::Node n;
  if (!find(key, n) || !n.IsScalar()) return false;
  try {
    value = n.as<double>();
    return true;
  } catch (const YAML::Exception&) {
    return false;
  }
}

bool YamlParamReader::getInteger(const std::string& key, int& value) const {
  YAML::Node n;
  if (!find(key, n) || !n.IsScalar()) return false;
  try {
    value = n.as<int>();
    return true;
  } catch (const YAML::Exception&) {
    return false;
  }
}

bool YamlParamReader::getBool(const std::string& key, bool& value) const {
  YAML::Node n;
  if (!find(key, n) || !n.IsScalar()) return false;
  try {
    value = n.as<bool>();
    return true;
  } catch (const YAML::Exception&) {
    return false;
  }
}

bool YamlParamReader::getString(const std::string& key, std::string& value) const {
  YAML::Node n;
  if (!find(key, n) || !n.IsScalar()) return false;
  value = n.as<std::string>();
  return true;
}

bool YamlParamReader::getNumberList(const std::string& key, std::vector<double>& value) const {
  YAML::Node n;
  if (!find(key, n) || !n.IsSequence()) return false;
  std::vector<double> out;
  try {
    for (const auto& item : n) out.push_back(item.as<double>());
  } catch (const YAML::Exception&) {
    return false;
  }
  value = out;
  return true;
}

int YamlParamReader::listSize(const std::string& key) const {
  YAML::Node n;
  if (!find(key, n) || !n.IsSequence()) return 0;
  return static_cast<int>(n.size());
}

std::vector<std::string> YamlParamReader::keys() const {
  std::vector<std::string> out;
  std::function<void(const YAML::Node&, const std::string&)> walk = [&](const YAML::Node& node,
                                                                        const std::string& prefix) {
    if (node.IsMap()) {
      for (const auto& kv : node) {
        const std::string name = kv.first.as<std::string>();
        walk(kv.second, prefix.empty() ? name : prefix + "/" + name);
      }
    } else if (node.IsSequence() && node.size() > 0 && !node[0].IsScalar()) {
      for (size_t i = 0; i < node.size(); ++i) walk(node[i], prefix + "/" + std::to_string(i));
    } else {
      out.push_back(prefix);
    }
  };
  walk(*root_, "");
  return out;
}

}  // namespace common
}  // namespace cotton_rover
