// A small recursive-descent JSON reader (RFC 8259 subset: \u escapes outside ASCII become '?').
#include "cotton_rover/gps/json.h"

#include <cmath>
#include <cstdlib>

namespace cotton_rover {
namespace gps {

const JsonValue* JsonValue::find(const std::string& key) const {
  if (type != Type::kObject) return nullptr;
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &it->second;
}

std::optional<double> JsonValue::numberAt(const std::string& key) const {
  const JsonValue* v = find(key);
  if (!v || v->type != Type::kNumber || !std::isfinite(v->number)) return std::nullopt;
  return v->number;
}

std::optional<std::string> JsonValue::textAt(const std::string& key) const {
  const JsonValue* v = find(key);
  if (!v || v->type != Type::kString) return std::nullopt;
  return v->text;
}

namespace {

class Reader {
 public:
  Reader(const std::string& s, int max_depth) : s_(s), max_depth_(max_depth) {}

  bool document(JsonValue& out) {
    if (!value(out, 0)) return false;
    skipSpace();
    return pos_ == s_.size();
  }

 private:
  void skipSpace() {
    while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t' || s_[pos_] == '\r' || s_[pos_] == '\n'))
      ++pos_;
  }
  bool literal(const char* word) {
    size_t i = 0;
    for (; word[i]; ++i)
      if (pos_ + i >= s_.size() || s_[pos_ + i] != word[i]) return false;
    pos_ += i;
    return true;
  }
  bool value(JsonValue& out, int depth) {
    if (depth > max_depth_) return false;
    skipSpace();
    if (pos_ >= s_.size()) return false;
    const char c = s_[pos_];
    if (c == '{') return objectValue(out, depth);
    if (c == '[') return arrayValue(out, depth);
    if (c == '"') {
      out.type = JsonValue::Type::kString;
      return stringValue(out.text);
    }
    if (literal("true")) { out.type = JsonValue::Type::kBool; out.boolean = true; return true; }
    if (literal("false")) { out.type = JsonValue::Type::kBool; out.boolean = false; return true; }
    if (literal("null")) { out.type = JsonValue::Type::kNull; return true; }
    return numberValue(out);
  }
  bool numberValue(JsonValue& out) {
    // JSON grammar: -?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][+-]?[0-9]+)?
    const size_t start = pos_;
    if (pos_ < s_.size() && s_[pos_] == '-') ++pos_;
    const size_t int_start = pos_;
    while (pos_ < s_.size() && isdigit(static_cast<unsigned char>(s_[pos_]))) ++pos_;
    if (pos_ == int_start) return false;
    if (s_[int_start] == '0' && pos_ - int_start > 1) return false;
    if (pos_ < s_.size() && s_[pos_] == '.') {
      const size_t f = ++pos_;
      while (pos_ < s_.size() && isdigit(static_cast<unsigned char>(s_[pos_]))) ++pos_;
      if (pos_ == f) return false;
    }
    if (pos_ < s_.size() && (s_[pos_] == 'e' || s_[pos_] == 'E')) {
      ++pos_;
      if (pos_ < s_.size() && (s_[pos_] == '+' || s_[pos_] == '-')) ++pos_;
      const size_t e = pos_;
      while (pos_ < s_.size() && isdigit(static_cast<unsigned char>(s_[pos_]))) ++pos_;
      if (pos_ == e) return false;
    }
    out.type = JsonValue::Type::kNumber;
    out.number = std::strtod(s_.substr(start, pos_ - start).c_str(), nullptr);
    return true;
  }
  bool stringValue(std::string& out) {
    ++pos_;  // opening quote
    out.clear();
    while (pos_ < s_.size()) {
      const char c = s_[pos_++];
      if (c == '"') return true;
      if (static_cast<unsigned char>(c) < 0x20) return false;
      if (c != '\\') {
        out += c;
        continue;
      }
      if (pos_ >= s_.size()) return false;
      const char e = s_[pos_++];
      switch (e) {
        case '"': out += '"'; break;
        case '\\': out += '\\'; break;
        case '/': out += '/'; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case 'u': {
          if (pos_ + 4 > s_.size()) return false;
          unsigned code = 0;
          for (int i = 0; i < 4; ++i) {
            const char h = s_[pos_++];
            code <<= 4;
            if (h >= '0' && h <= '9') code |= static_cast<unsigned>(h - '0');
            else if (h >= 'a' && h <= 'f') code |= static_cast<unsigned>(h - 'a' + 10);
            else if (h >= 'A' && h <= 'F') code |= static_cast<unsigned>(h - 'A' + 10);
            else return false;
          }
          out += code < 0x80 ? static_cast<char>(code) : '?';
          break;
        }
        default: return false;
      }
    }
    return false;  // unterminated
  }
  bool arrayValue(JsonValue& out, int depth) {
    ++pos_;
    out.type = JsonValue::Type::kArray;
    skipSpace();
    if (pos_ < s_.size() && s_[pos_] == ']') { ++pos_; return true; }
    while (true) {
      JsonValue item;
      if (!value(item, depth + 1)) return false;
      out.array.push_back(std::move(item));
      skipSpace();
      if (pos_ >= s_.size()) return false;
      if (s_[pos_] == ',') { ++pos_; continue; }
      if (s_[pos_] == ']') { ++pos_; return true; }
      return false;
    }
  }
  bool objectValue(JsonValue& out, int depth) {
    ++pos_;
    out.type = JsonValue::Type::kObject;
    skipSpace();
    if (pos_ < s_.size() && s_[pos_] == '}') { ++pos_; return true; }
    while (true) {
      skipSpace();
      if (pos_ >= s_.size() || s_[pos_] != '"') return false;
      std::string key;
      if (!stringValue(key)) return false;
      skipSpace();
      if (pos_ >= s_.size() || s_[pos_] != ':') return false;
      ++pos_;
      JsonValue item;
      if (!value(item, depth + 1)) return false;
      out.object[key] = std::move(item);
      skipSpace();
      if (pos_ >= s_.size()) return false;
      if (s_[pos_] == ',') { ++pos_; continue; }
      if (s_[pos_] == '}') { ++pos_; return true; }
      return false;
    }
  }

  const std::string& s_;
  int max_depth_;
  size_t pos_ = 0;
};

}  // namespace

std::optional<JsonValue> parseJson(const std::string& text, int max_depth) {
  JsonValue v;
  Reader r(text, max_depth);
  if (!r.document(v)) return std::nullopt;
  return v;
}

}  // namespace gps
}  // namespace cotton_rover
