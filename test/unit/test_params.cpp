// The parameter convention: validation names the key and range; loading reports missing keys.
#include <gtest/gtest.h>

#include <limits>
#include <map>

#include "cotton_rover/common/params.h"

namespace cr = cotton_rover::common;

namespace {

struct Inner {
  double gain = 1.0;
  template <class V>
  void visit(V& v) {
    v.number("gain", gain, 0.0, 4.0, "", "path-error gain");
  }
};

struct Sample {
  double rate = 3.0;
  int window = 5;
  bool enabled = true;
  std::string mode = "fast";
  std::vector<double> offsets{0.0, 0.0, 0.0};
  Inner inner;
  template <class V>
  void visit(V& v) {
    v.number("rate", rate, 0.5, 20.0, "Hz", "control rate");
    v.integer("window", window, 1, 10, "samples", "window");
    v.flag("enabled", enabled, "switch");
    v.text("mode", mode, {"fast", "slow"}, "mode");
    v.numbers("offsets", offsets, 3, -1.0, 1.0, "m", "offsets");
    v.group("inner", inner);
  }
};

// In-memory reader standing in for the parameter server.
class MapReader : public cr::ParamReader {
 public:
  std::map<std::string, double> numbers;
  std::map<std::string, std::string> strings;
  std::map<std::string, std::vector<double>> lists;
  bool getNumber(const std::string& k, double& v) const override {
    auto it = numbers.find(k);
    if (it == numbers.end()) return false;
    v = it->second;
    return true;
  }
  bool getInteger(const std::string& k, int& v) const override {
    double d;
    if (!getNumber(k, d)) return false;
    v = static_cast<int>(d);
    return true;
  }
  bool getBool(const std::string& k, bool& v) const override {
    double d;
    if (!getNumber(k, d)) return false;
    v = d != 0.0;
    return true;
  }
  bool getString(const std::string& k, std::string& v) const override {
    auto it = strings.find(k);
    if (it == strings.end()) return false;
    v = it->second;
    return true;
  }
  bool getNumberList(const std::string& k, std::vector<double>& v) const override {
    auto it = lists.find(k);
    if (it == lists.end()) return false;
    v = it->second;
    return true;
  }
};

}  // namespace

TEST(Params, DefaultsAreValid) { EXPECT_TRUE(cr::validateParams(Sample()).empty()); }

TEST(Params, OutOfRangeNamesKeyAndRange) {
  Sample s;
  s.rate = 50.0;
  const auto errors = cr::validateParams(s);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("rate"), std::string::npos);
  EXPECT_NE(errors[0].find("[0.5, 20] Hz"), std::string::npos) << errors[0];
}

TEST(Params, NanIsRejected) {
  Sample s;
  s.inner.gain = std::numeric_limits<double>::quiet_NaN();
  const auto errors = cr::validateParams(s);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("inner/gain"), std::string::npos) << errors[0];
}

TEST(Params, TextAndListChecks) {
  Sample s;
  s.mode = "medium";
  s.offsets = {0.0, 2.0};
  const auto errors = cr::validateParams(s);
  ASSERT_EQ(errors.size(), 3u);  // mode, list size, offsets[1] range
  EXPECT_NE(errors[0].find("not one of {fast, slow}"), std::string::npos) << errors[0];
}

TEST(Params, LoadReportsEveryMissingKey) {
  MapReader reader;
  reader.numbers["rate"] = 2.0;
  Sample s;
  const auto errors = cr::loadParams(reader, s);
  EXPECT_EQ(s.rate, 2.0);
  // window, enabled, mode, offsets, inner/gain are missing.
  ASSERT_EQ(errors.size(), 5u);
  EXPECT_NE(errors.back().find("missing parameter inner/gain"), std::string::npos)
      << errors.back();
}

TEST(Params, LoadCompleteAndInRange) {
  MapReader reader;
  reader.numbers = {{"rate", 1.0}, {"window", 3}, {"enabled", 0}, {"inner/gain", 1.5}};
  reader.strings["mode"] = "slow";
  reader.lists["offsets"] = {0.1, 0.2, 0.3};
  Sample s;
  EXPECT_TRUE(cr::loadParams(reader, s).empty());
  EXPECT_EQ(s.window, 3);
  EXPECT_FALSE(s.enabled);
  EXPECT_EQ(s.mode, "slow");
  EXPECT_DOUBLE_EQ(s.inner.gain, 1.5);
}

TEST(Params, LoadedValueOutOfRangeIsReported) {
  MapReader reader;
  reader.numbers = {{"rate", 100.0}, {"window", 3}, {"enabled", 1}, {"inner/gain", 1.5}};
  reader.strings["mode"] = "slow";
  reader.lists["offsets"] = {0.1, 0.2, 0.3};
  Sample s;
  const auto errors = cr::loadParams(reader, s);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("rate = 100"), std::string::npos) << errors[0];
}

TEST(Params, DeclaredKeys) {
  const auto keys = cr::declaredKeys(Sample());
  const std::vector<std::string> expected{"rate", "window", "enabled", "mode", "offsets",
                                          "inner/gain"};
  EXPECT_EQ(keys, expected);
}
