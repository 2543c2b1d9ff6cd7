// `--set key=value` overrides over a ParamReader (see override_reader.h).
#include "cotton_rover/eval/override_reader.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace cotton_rover {
namespace eval {

namespace {

std::string trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const size_t e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

bool toDouble(const std::string& text, double& out) {
  const std::string t = trim(text);
  if (t.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(t.c_str(), &end);
  if (errno != 0 || end != t.c_str() + t.size()) return false;
  out = v;
  return true;
}

}  // namespace

bool parseOverride(const std::string& item, std::map<std::string, std::string>& overrides,
                   std::string& error) {
  const size_t eq = item.find('=');
  if (eq == std::string::npos || eq == 0) {
    error = "--set '" + item + "': expected key=value";
    return false;
  }
  std::string key = trim(item.substr(0, eq));
  while (!key.empty() && key.front() == '/') key.erase(0, 1);
  if (key.empty()) {
    error = "--set '" + item + "': empty key";
    return false;
  }
  overrides[key] = trim(item.substr(eq + 1));
  return true;
}

OverrideReader::OverrideReader(const common::ParamReader& base,
                               std::map<std::string, std::string> overrides)
    : base_(base), overrides_(std::move(overrides)) {}

const std::string* OverrideReader::find(const std::string& key) const {
  const auto it = overrides_.find(key);
  if (it == overrides_.end()) return nullptr;
  used_.insert(key);
  return &it->second;
}

void OverrideReader::bad(const std::string& key, const std::string& what) const {
  errors_.push_back("--set " + key + "=" + overrides_.at(key) + ": " + what);
}

bool OverrideReader::getNumber(const std::string& key, double& value) const {
  const std::string* v = find(key);
  if (!v) return base_.getNumber(key, value);
  if (!toDouble(*v, value)) {
    bad(key, "not a number");
    return false;
  }
  return true;
}

bool OverrideReader::getInteger(const std::string& key, int& value) const {
  const std::string* v = find(key);
  if (!v) return base_.getInteger(key, value);
  double d = 0.0;
  if (!toDouble(*v, d) || d != std::floor(d) || std::fabs(d) > 2147483647.0) {
    bad(key, "not an integer");
    return false;
  }
  value = static_cast<int>(d);
  return true;
}

bool OverrideReader::getBool(const std::string& key, bool& value) const {
  const std::string* v = find(key);
  if (!v) return base_.getBool(key, value);
  if (*v == "true" || *v == "1") {
    value = true;
    return true;
  }
  if (*v == "false" || *v == "0") {
    value = false;
    return true;
  }
  bad(key, "not true or false");
  return false;
}

bool OverrideReader::getString(const std::string& key, std::string& value) const {
  const std::string* v = find(key);
  if (!v) return base_.getString(key, value);
  std::string s = *v;
  if (s.size() >= 2 && (s.front() == '"' || s.front() == '\'') && s.back() == s.front())
    s = s.substr(1, s.size() - 2);
  value = s;
  return true;
}

bool OverrideReader::getNumberList(const std::string& key, std::vector<double>& value) const {
  const std::string* v = find(key);
  if (!v) return base_.getNumberList(key, value);
  std::string s = trim(*v);
  if (!s.empty() && s.front() == '[') s.erase(0, 1);
  if (!s.empty() && s.back() == ']') s.pop_back();
  std::vector<double> out;
  if (!trim(s).empty()) {
    size_t start = 0;
    while (true) {
      const size_t comma = s.find(',', start);
      double d = 0.0;
      if (!toDouble(s.substr(start, comma == std::string::npos ? std::string::npos
                                                                : comma - start),
                    d)) {
        bad(key, "not a list of numbers");
        return false;
      }
      out.push_back(d);
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
  value = out;
  return true;
}

}  // namespace eval
}  // namespace cotton_rover
