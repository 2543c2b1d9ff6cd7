#pragma once
/// @file json.h
/// A small, strict JSON reader for gpsd's reports (one object per line).  Never throws: a line
/// that is not valid JSON gives an empty optional, so garbage from the socket is simply dropped.
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace cotton_rover {
namespace gps {

/// One JSON value (null, bool, number, string, array or object).
struct JsonValue {
  enum class Type { kNull, kBool, kNumber, kString, kArray, kObject };
  Type type = Type::kNull;
  bool boolean = false;
  double number = 0.0;
  std::string text;
  std::vector<JsonValue> array;
  std::map<std::string, JsonValue> object;

  /// Member `key` of an object, nullptr when absent or this is not an object.
  const JsonValue* find(const std::string& key) const;
  /// Member `key` as a finite number, else nullopt (absent, null, string, NaN).
  std::optional<double> numberAt(const std::string& key) const;
  /// Member `key` as a string, else nullopt.
  std::optional<std::string> textAt(const std::string& key) const;
};

/// Parse one JSON document (surrounding whitespace allowed).  Nesting deeper than `max_depth`
/// or trailing characters are errors.
std::optional<JsonValue> parseJson(const std::string& text, int max_depth = 16);

}  // namespace gps
}  // namespace cotton_rover
