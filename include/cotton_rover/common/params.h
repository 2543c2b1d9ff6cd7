#pragma once
/// @file params.h
/// Parameter declaration, validation and loading shared by every core.
///
/// Each core parameter struct declares its fields once, in a template `visit()`:
///
/// @code
///   struct FooParams {
///     double rate = 10.0;          // [Hz]
///     int window = 5;              // [samples]
///     template <class V> void visit(V& v) {
///       v.number("rate", rate, 0.1, 100.0, "Hz", "control loop rate");
///       v.integer("window", window, 1, 100, "samples", "filter window");
///     }
///     std::vector<std::string> validate() const { return validateParams(*this); }
///   };
/// @endcode
///
/// `validateParams()` checks every range and returns one message per bad key that names the key,
/// its value and the allowed range.  `loadParams()` reads every key from a ParamReader (ROS
/// parameter server in nodes, YAML in tests and offline tools) and reports missing keys the same
/// way; a node exits at start when either list is not empty.

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace cotton_rover {
namespace common {

/// Source of parameter values by key (ROS parameter server, YAML file, ...).
class ParamReader {
 public:
  virtual ~ParamReader() = default;
  /// Each getter returns false when the key is absent or has the wrong type.
  virtual bool getNumber(const std::string& key, double& value) const = 0;
  virtual bool getInteger(const std::string& key, int& value) const = 0;
  virtual bool getBool(const std::string& key, bool& value) const = 0;
  virtual bool getString(const std::string& key, std::string& value) const = 0;
  virtual bool getNumberList(const std::string& key, std::vector<double>& value) const = 0;
};

namespace detail {

inline std::string rangeText(double lo, double hi, const char* unit) {
  std::ostringstream s;
  s << "[" << lo << ", " << hi << "]";
  if (unit && *unit) s << " " << unit;
  return s.str();
}

/// Visitor that checks ranges of an already filled struct.
class RangeChecker {
 public:
  explicit RangeChecker(std::string prefix) : prefix_(std::move(prefix)) {}

  void number(const char* key, const double& value, double lo, double hi, const char* unit,
              const char* /*doc*/) {
    if (!std::isfinite(value) || value < lo || value > hi) {
      std::ostringstream s;
      s << prefix_ << key << " = " << value << " is outside " << rangeText(lo, hi, unit);
      errors.push_back(s.str());
    }
  }
  void integer(const char* key, const int& value, int lo, int hi, const char* unit,
               const char* /*doc*/) {
    if (value < lo || value > hi) {
      std::ostringstream s;
      s << prefix_ << key << " = " << value << " is outside " << rangeText(lo, hi, unit);
      errors.push_back(s.str());
    }
  }
  void flag(const char* /*key*/, const bool& /*value*/, const char* /*doc*/) {}
  void text(const char* key, const std::string& value, const std::vector<std::string>& allowed,
            const char* /*doc*/) {
    if (allowed.empty()) {
      if (value.empty()) errors.push_back(prefix_ + key + " must not be empty");
      return;
    }
    for (const auto& a : allowed)
      if (a == value) return;
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    errors.push_back(prefix_ + key + " = '" + value + "' is not one of {" + list + "}");
  }
  void numbers(const char* key, const std::vector<double>& value, size_t size, double lo,
               double hi, const char* unit, const char* /*doc*/) {
    if (size != 0 && value.size() != size) {
      std::ostringstream s;
      s << prefix_ << key << " has " << value.size() << " values, expected " << size;
      errors.push_back(s.str());
    }
    for (size_t i = 0; i < value.size(); ++i) {
      if (!std::isfinite(value[i]) || value[i] < lo || value[i] > hi) {
        std::ostringstream s;
        s << prefix_ << key << "[" << i << "] = " << value[i] << " is outside "
          << rangeText(lo, hi, unit);
        errors.push_back(s.str());
      }
    }
  }
  /// Nested parameter struct under "key/".
  template <class P>
  void group(const char* key, const P& params) {
    RangeChecker inner(prefix_ + key + "/");
    const_cast<P&>(params).visit(inner);
    errors.insert(errors.end(), inner.errors.begin(), inner.errors.end());
  }

  std::vector<std::string> errors;

 private:
  std::string prefix_;
};

/// Visitor that fills a struct from a ParamReader; a missing key is an error.
class Loader {
 public:
  Loader(const ParamReader& reader, std::string prefix)
      : reader_(reader), prefix_(std::move(prefix)) {}

  void number(const char* key, double& value, double lo, double hi, const char* unit,
              const char* /*doc*/) {
    if (!reader_.getNumber(prefix_ + key, value)) missing(key, rangeText(lo, hi, unit));
  }
  void integer(const char* key, int& value, int lo, int hi, const char* unit,
               const char* /*doc*/) {
    if (!reader_.getInteger(prefix_ + key, value)) missing(key, rangeText(lo, hi, unit));
  }
  void flag(const char* key, bool& value, const char* /*doc*/) {
    if (!reader_.getBool(prefix_ + key, value)) missing(key, "true or false");
  }
  void text(const char* key, std::string& value, const std::vector<std::string>& allowed,
            const char* /*doc*/) {
    if (!reader_.getString(prefix_ + key, value)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      missing(key, allowed.empty() ? std::string("a non-empty string") : "one of {" + list + "}");
    }
  }
  void numbers(const char* key, std::vector<double>& value, size_t size, double lo, double hi,
               const char* unit, const char* /*doc*/) {
    if (!reader_.getNumberList(prefix_ + key, value)) {
      std::ostringstream s;
      s << (size ? std::to_string(size) : std::string("a list of")) << " numbers in "
        << rangeText(lo, hi, unit);
      missing(key, s.str());
    }
  }
  template <class P>
  void group(const char* key, P& params) {
    Loader inner(reader_, prefix_ + key + "/");
    params.visit(inner);
    errors.insert(errors.end(), inner.errors.begin(), inner.errors.end());
  }

  std::vector<std::string> errors;

 private:
  void missing(const char* key, const std::string& allowed) {
    errors.push_back("missing parameter " + prefix_ + key + " (expected " + allowed + ")");
  }
  const ParamReader& reader_;
  std::string prefix_;
};

/// Visitor that lists every declared key ("group/key"), to detect unknown keys in a file.
class KeyLister {
 public:
  explicit KeyLister(std::string prefix) : prefix_(std::move(prefix)) {}
  void number(const char* key, double&, double, double, const char*, const char*) { add(key); }
  void integer(const char* key, int&, int, int, const char*, const char*) { add(key); }
  void flag(const char* key, bool&, const char*) { add(key); }
  void text(const char* key, std::string&, const std::vector<std::string>&, const char*) {
    add(key);
  }
  void numbers(const char* key, std::vector<double>&, size_t, double, double, const char*,
               const char*) {
    add(key);
  }
  template <class P>
  void group(const char* key, P& params) {
    KeyLister inner(prefix_ + key + "/");
    params.visit(inner);
    keys.insert(keys.end(), inner.keys.begin(), inner.keys.end());
  }
  std::vector<std::string> keys;

 private:
  void add(const char* key) { keys.push_back(prefix_ + key); }
  std::string prefix_;
};

}  // namespace detail

/// Range-check every declared field of `params`; returns one message per bad key.
template <class P>
std::vector<std::string> validateParams(const P& params, const std::string& prefix = "") {
  detail::RangeChecker checker(prefix);
  const_cast<P&>(params).visit(checker);
  return checker.errors;
}

/// Fill `params` from `reader` (keys are `prefix + key`), then range-check it.
/// Returns every missing or bad key; `params` keeps its defaults for missing ones.
template <class P>
std::vector<std::string> loadParams(const ParamReader& reader, P& params,
                                    const std::string& prefix = "") {
  detail::Loader loader(reader, prefix);
  params.visit(loader);
  std::vector<std::string> errors = loader.errors;
  const auto range = validateParams(params, prefix);
  errors.insert(errors.end(), range.begin(), range.end());
  return errors;
}

/// Every key `params` declares, '/'-separated for groups.
template <class P>
std::vector<std::string> declaredKeys(const P& params, const std::string& prefix = "") {
  detail::KeyLister lister(prefix);
  const_cast<P&>(params).visit(lister);
  return lister.keys;
}

/// Join error messages into one line-per-error text.
std::string joinErrors(const std::vector<std::string>& errors);

}  // namespace common
}  // namespace cotton_rover
