#pragma once
/// @file override_reader.h
/// A ParamReader that overlays `key=value` overrides (the evaluation tools' `--set`) on another
/// reader, so a config file and a few changed keys load through the same common::loadParams().
/// Keys are the YAML paths, '/'-separated ("pursuit/path_error_gain", "ground_zones/1/ground/
/// slip_lateral").  Values are parsed for the type the loader asks for: numbers, integers,
/// true/false, text, and lists as "[a, b, c]" or "a,b,c".  It remembers which overrides were read
/// so a caller can report the ones no struct declares (typos).

#include <map>
#include <set>
#include <string>
#include <vector>

#include "cotton_rover/common/params.h"

namespace cotton_rover {
namespace eval {

/// Parse "key=value" into the map; false (and `error`) for a malformed item.
bool parseOverride(const std::string& item, std::map<std::string, std::string>& overrides,
                   std::string& error);

class OverrideReader : public common::ParamReader {
 public:
  /// `base` must outlive the reader.
  OverrideReader(const common::ParamReader& base, std::map<std::string, std::string> overrides);

  bool getNumber(const std::string& key, double& value) const override;
  bool getInteger(const std::string& key, int& value) const override;
  bool getBool(const std::string& key, bool& value) const override;
  bool getString(const std::string& key, std::string& value) const override;
  bool getNumberList(const std::string& key, std::vector<double>& value) const override;

  /// Overrides read by some getter so far.
  const std::set<std::string>& used() const { return used_; }
  /// Overrides whose value did not parse as the type asked for ("key=value: not a number").
  const std::vector<std::string>& errors() const { return errors_; }
  const std::map<std::string, std::string>& overrides() const { return overrides_; }

 private:
  const std::string* find(const std::string& key) const;
  void bad(const std::string& key, const std::string& what) const;

  const common::ParamReader& base_;
  std::map<std::string, std::string> overrides_;
  mutable std::set<std::string> used_;
  mutable std::vector<std::string> errors_;
};

}  // namespace eval
}  // namespace cotton_rover
