// The pre-flight checks' logic with synthetic inputs (no roscore).
#include <gtest/gtest.h>

#include <cstdlib>

#include "cotton_rover/common/params.h"
#include "cotton_rover/preflight/preflight.h"

namespace cp = cotton_rover::preflight;

namespace {
cp::TopicStats stream(double rate, double seconds, const std::string& frame) {
  cp::TopicStats s;
  for (double t = 0.0; t < seconds; t += 1.0 / rate) s.add(100.0 + t, frame);
  return s;
}
bool mentions(const cp::CheckResult& r, const std::string& text) {
  return (r.name + r.value + r.detail).find(text) != std::string::npos;
}
}  // namespace

TEST(Preflight, DefaultsAreValid) {
  cp::PreflightParams p;
  EXPECT_TRUE(p.validate().empty()) << cotton_rover::common::joinErrors(p.validate());
  EXPECT_EQ(p.tfFrames().size(), 6u);
  p.imu1.max_rate = 10.0;  // below min_rate
  EXPECT_EQ(p.validate().size(), 1u);
}

TEST(Preflight, TopicRateAndFrame) {
  cp::PreflightParams p;
  auto r = cp::checkTopic("imu1", p.imu1, stream(100.0, 5.0, "imu1_link"), 5.0);
  EXPECT_EQ(r.level, cp::Level::kOk) << r.value << r.detail;
  EXPECT_TRUE(mentions(r, "100.0 Hz"));

  r = cp::checkTopic("imu1", p.imu1, cp::TopicStats(), 5.0);
  EXPECT_EQ(r.level, cp::Level::kFail);
  EXPECT_TRUE(mentions(r, "/imu_link1/data"));  // the missing part is named

  r = cp::checkTopic("imu1", p.imu1, stream(20.0, 5.0, "imu1_link"), 5.0);
  EXPECT_EQ(r.level, cp::Level::kFail);
  EXPECT_TRUE(mentions(r, "slower"));

  r = cp::checkTopic("imu1", p.imu1, stream(100.0, 5.0, "imu_link"), 5.0);
  EXPECT_EQ(r.level, cp::Level::kFail);
  EXPECT_TRUE(mentions(r, "expected 'imu1_link'"));

  r = cp::checkTopic("gps", p.gps, stream(100.0, 2.0, "gps_link"), 5.0);
  EXPECT_EQ(r.level, cp::Level::kWarn);  // faster than 50 Hz

  r = cp::checkTopic("drive", p.drive_status, stream(50.0, 5.0, ""), 5.0);
  EXPECT_EQ(r.level, cp::Level::kOk);  // frame 'any'

  cp::TopicStats one;
  one.add(1.0, "gps_link");
  r = cp::checkTopic("gps", p.gps, one, 5.0);  // one message in 5 s: 0.2 Hz
  EXPECT_EQ(r.level, cp::Level::kFail);
}

TEST(Preflight, GpsMustBeRtkFixed) {
  EXPECT_EQ(cp::checkGpsFix(2, true).level, cp::Level::kOk);
  EXPECT_EQ(cp::checkGpsFix(1, true).level, cp::Level::kFail);
  EXPECT_EQ(cp::checkGpsFix(1, false).level, cp::Level::kWarn);
  EXPECT_EQ(cp::checkGpsFix(-1, true).level, cp::Level::kFail);
  EXPECT_EQ(cp::checkGpsFix(std::nullopt, true).level, cp::Level::kFail);
  EXPECT_EQ(cp::checkGpsFix(77, true).level, cp::Level::kOk);  // clamped, never out of the table
}

TEST(Preflight, LinksUpWithMatchingProtocol) {
  cp::LinkSnapshot l;
  EXPECT_EQ(cp::checkLink("drive", l, 2).level, cp::Level::kFail);
  l.received = true;
  l.state = 0;
  auto r = cp::checkLink("drive", l, 2);
  EXPECT_EQ(r.level, cp::Level::kFail);
  EXPECT_TRUE(mentions(r, "down"));
  l.state = 2;
  l.protocol_version = 1;
  r = cp::checkLink("drive", l, 2);
  EXPECT_EQ(r.level, cp::Level::kFail);
  EXPECT_TRUE(mentions(r, "reflash"));
  l.protocol_version = 2;
  EXPECT_EQ(cp::checkLink("drive", l, 2).level, cp::Level::kOk);
  l.faults = 1;
  EXPECT_EQ(cp::checkLink("drive", l, 2).level, cp::Level::kWarn);
  l.state = 9;
  EXPECT_EQ(cp::checkLink("drive", l, 2).level, cp::Level::kFail);
}

TEST(Preflight, TransformPathAndStart) {
  EXPECT_EQ(cp::checkTransform("base_link", "gps_link", "").level, cp::Level::kOk);
  EXPECT_TRUE(mentions(cp::checkTransform("base_link", "gps_link", "frame does not exist"), "gps_link"));
  EXPECT_EQ(cp::checkPath("paths/a.path", "").level, cp::Level::kOk);
  EXPECT_EQ(cp::checkPath("paths/a.path", "line 4: NaN").level, cp::Level::kFail);
  EXPECT_EQ(cp::checkStartDistance(1.0, 3.0, "pose", "").level, cp::Level::kOk);
  EXPECT_EQ(cp::checkStartDistance(4.0, 3.0, "pose", "").level, cp::Level::kFail);
  EXPECT_EQ(cp::checkStartDistance(std::nan(""), 3.0, "pose", "").level, cp::Level::kFail);
  EXPECT_EQ(cp::checkStartDistance(std::nullopt, 3.0, "", "no pose").level, cp::Level::kFail);
  // 1e-5 deg of latitude is ~1.11 m.
  EXPECT_NEAR(cp::groundDistance(33.0, -101.0, 33.00001, -101.0), 1.112, 0.005);
}

TEST(Preflight, DiskSpace) {
  setenv("HOME", "/tmp", 1);
  EXPECT_EQ(cp::expandHome("~/runs"), "/tmp/runs");
  // A directory that does not exist yet is judged by its nearest parent.
  EXPECT_NE(cp::checkDiskSpace("~/no/such/dir/yet", 0.0).level, cp::Level::kFail);
  const auto r = cp::checkDiskSpace("/tmp", 1e6);  // a petabyte: never there
  EXPECT_EQ(r.level, cp::Level::kFail);
  EXPECT_TRUE(mentions(r, "GB free"));
}

TEST(Preflight, Clock) {
  const double y2026 = 1797508801.0;
  EXPECT_EQ(cp::checkClock(10.0, std::nullopt, 2024, 2.0).level, cp::Level::kFail);  // 1970
  EXPECT_EQ(cp::checkClock(y2026, std::nullopt, 2024, 2.0).level, cp::Level::kWarn);
  EXPECT_EQ(cp::checkClock(y2026, 0.3, 2024, 2.0).level, cp::Level::kOk);
  const auto r = cp::checkClock(y2026, -30.0, 2024, 2.0);
  EXPECT_EQ(r.level, cp::Level::kFail);
  EXPECT_TRUE(mentions(r, "GPS -30.000 s"));
  EXPECT_EQ(cp::checkClock(y2026, std::nan(""), 2024, 2.0).level, cp::Level::kFail);
}

TEST(Preflight, TableAndReason) {
  std::vector<cp::CheckResult> rows{
      {"imu1 /imu_link1/data", cp::Level::kOk, "100.0 Hz", ""},
      {"gps fix quality", cp::Level::kFail, "no fix message", "no NavSatFix arrived"},
      {"system clock", cp::Level::kWarn, "2026-12-17", "not compared"},
  };
  EXPECT_EQ(cp::overall(rows), cp::Level::kFail);
  EXPECT_EQ(cp::failReason(rows), "gps fix quality: no NavSatFix arrived");
  const std::string t = cp::formatTable(rows);
  EXPECT_NE(t.find("FAIL"), std::string::npos);
  EXPECT_NE(t.find("1 OK, 1 WARN, 1 FAIL"), std::string::npos) << t;
  EXPECT_NE(t.find("the harvest will not start"), std::string::npos);
  rows.erase(rows.begin() + 1);
  EXPECT_EQ(cp::overall(rows), cp::Level::kWarn);
  EXPECT_EQ(cp::failReason(rows), "");
  EXPECT_NE(cp::formatTable(rows).find("PASSED"), std::string::npos);
  EXPECT_EQ(cp::overall({}), cp::Level::kOk);
}
