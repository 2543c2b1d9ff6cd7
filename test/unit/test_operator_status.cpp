// The status model's JSON, problems and the rviz view's track and texts (no roscore).
#include <gtest/gtest.h>

#include <cmath>

#include "cotton_rover/gps/json.h"
#include "cotton_rover/operator_view/markers.h"
#include "cotton_rover/operator_view/status.h"

namespace ov = cotton_rover::operator_view;
namespace cg = cotton_rover::gps;

namespace {

ov::RoverStatus sample(double now) {
  ov::RoverStatus s;
  s.harvest.state = "HARVEST/PICK/EXTEND";
  s.harvest.running = true;
  s.harvest.bolls_picked = 12;
  s.harvest.bolls_attempted = 15;
  s.harvest.bolls_failed = 2;
  s.harvest.bolls_dropped = 1;
  s.harvest.bolls_detected = 20;
  s.harvest.distance_travelled = 8.26;
  s.harvest.elapsed = 120.4;
  s.harvest_received = now - 0.1;
  s.navigation.received = now - 0.2;
  s.navigation.state = "FOLLOWING";
  s.navigation.progress = 8.2;
  s.navigation.path_length = 40.0;
  s.gps.received = now - 0.5;
  s.gps.status = 2;
  s.gps.latitude = 31.4729851;
  s.gps.longitude = -83.5312281;
  s.gps.sigma_h = 0.014;
  s.speed = 0.31;
  s.speed_received = now - 0.1;
  s.preflight_ok = 1;
  return s;
}

}  // namespace

TEST(OperatorStatus, JsonCarriesTheFigures) {
  const auto s = sample(50.0);
  const auto doc = cg::parseJson(ov::statusJson(s, 50.0, 3.0, true));
  ASSERT_TRUE(doc);
  const auto* h = doc->find("harvest");
  ASSERT_TRUE(h);
  EXPECT_EQ(h->textAt("state").value_or(""), "HARVEST/PICK/EXTEND");
  EXPECT_EQ(h->numberAt("picked").value_or(-1), 12);
  EXPECT_EQ(h->numberAt("attempted").value_or(-1), 15);
  EXPECT_EQ(h->numberAt("failed").value_or(-1), 2);
  EXPECT_DOUBLE_EQ(h->numberAt("distance").value_or(-1), 8.3);  // one decimal
  EXPECT_DOUBLE_EQ(doc->numberAt("speed").value_or(-1), 0.31);
  const auto* g = doc->find("gps");
  ASSERT_TRUE(g);
  EXPECT_EQ(g->textAt("fix").value_or(""), "RTK fixed");
  EXPECT_DOUBLE_EQ(g->numberAt("latitude").value_or(0), 31.4729851);
  EXPECT_EQ(doc->find("problems")->array.size(), 0u);
  EXPECT_TRUE(doc->find("control")->boolean);
  EXPECT_TRUE(doc->find("preflight")->find("ok")->boolean);
}

TEST(OperatorStatus, StaleInputsAndFaultsAreProblems) {
  auto s = sample(50.0);
  s.harvest.fault = "manipulator link lost";
  s.harvest.estop = true;
  s.navigation.state = "FAULT";
  s.navigation.message = "localisation stale";
  ov::updateDiagnostic(s.diagnostics, "gps", 1, "RTK float");
  ov::updateDiagnostic(s.diagnostics, "imu1", 2, "no data");
  ov::updateDiagnostic(s.diagnostics, "imu1", 0, "ok");  // recovered: gone
  const double later = 60.0;                           // every input 10 s old
  const auto problems = ov::currentProblems(s, later, 3.0);
  std::vector<std::string> sources;
  for (const auto& p : problems) sources.push_back(p.source + ":" + p.level);
  const std::vector<std::string> expected{"harvest:ERROR", "harvest:ERROR", "navigation:ERROR", "gps:WARN",
                                          "harvest/state:WARN", "navigation/status:WARN", "gps/fix:WARN",
                                          "pose:WARN"};
  EXPECT_EQ(sources, expected);
  const auto doc = cg::parseJson(ov::statusJson(s, later, 3.0, false));
  ASSERT_TRUE(doc);
  EXPECT_EQ(doc->find("gps")->textAt("fix").value_or(""), "no data");
  EXPECT_EQ(doc->find("speed")->type, cg::JsonValue::Type::kNull);  // stale speed not shown
  EXPECT_FALSE(doc->find("control")->boolean);
}

TEST(OperatorStatus, NothingReceivedYet) {
  ov::RoverStatus s;
  const auto doc = cg::parseJson(ov::statusJson(s, 5.0, 3.0, true));
  ASSERT_TRUE(doc);
  EXPECT_EQ(doc->find("harvest")->find("age")->type, cg::JsonValue::Type::kNull);
  EXPECT_EQ(doc->find("gps")->find("latitude")->type, cg::JsonValue::Type::kNull);
  EXPECT_EQ(doc->find("preflight")->find("ok")->type, cg::JsonValue::Type::kNull);
  EXPECT_EQ(doc->find("problems")->array.size(), 4u);  // four inputs never heard from
}

TEST(OperatorStatus, JsonStringsAreEscaped) {
  EXPECT_EQ(ov::jsonString("a\"b\\c\n</script>\x01"), "\"a\\\"b\\\\c\\n\\u003c/script>\\u0001\"");
  ov::RoverStatus s;
  s.harvest.fault = "bad \"quote\"\n";
  ov::addEvent(s.events, "one", 2);
  ov::addEvent(s.events, "two", 2);
  ov::addEvent(s.events, "three", 2);
  const auto doc = cg::parseJson(ov::statusJson(s, 0.0, 3.0, true));
  ASSERT_TRUE(doc);
  EXPECT_EQ(doc->find("harvest")->textAt("fault").value_or(""), "bad \"quote\"\n");
  const auto& events = doc->find("events")->array;
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].text, "two");
  EXPECT_EQ(events[1].text, "three");
}

TEST(OperatorStatus, DiagnosticsListIsBounded) {
  std::vector<ov::Problem> list;
  for (int i = 0; i < 50; ++i) ov::updateDiagnostic(list, "d" + std::to_string(i), 2, "x", 10);
  EXPECT_EQ(list.size(), 10u);
  EXPECT_EQ(list.front().source, "d40");
}

TEST(OperatorMarkers, TrackSpacingJumpAndCap) {
  ov::OperatorMarkersParams p;
  p.track_spacing = 0.1;
  p.max_jump = 5.0;
  p.max_track_points = 5;
  EXPECT_TRUE(p.validate().empty());
  ov::TrackRecorder track(p);
  EXPECT_TRUE(track.add({0.0, 0.0, 0.0}));
  EXPECT_FALSE(track.add({0.05, 0.0, 0.0}));  // closer than the spacing
  EXPECT_FALSE(track.add({std::nan(""), 0.0, 0.0}));
  for (int i = 1; i <= 6; ++i) EXPECT_TRUE(track.add({0.2 * i, 0.0, 0.0}));
  ASSERT_EQ(track.points().size(), 5u);  // capped: the oldest dropped
  EXPECT_DOUBLE_EQ(track.points().front().x, 0.4);
  EXPECT_NEAR(track.length(), 0.8, 1e-9);
  EXPECT_TRUE(track.add({100.0, 0.0, 0.0}));  // a jump restarts it
  EXPECT_EQ(track.points().size(), 1u);
  EXPECT_DOUBLE_EQ(track.length(), 0.0);
}

TEST(OperatorMarkers, NozzleAndStateText) {
  const auto n = ov::nozzlePosition(0.25, 1.1);
  EXPECT_DOUBLE_EQ(n.x, 0.0);
  EXPECT_DOUBLE_EQ(n.y, -0.25);
  EXPECT_DOUBLE_EQ(n.z, 1.1);
  EXPECT_DOUBLE_EQ(ov::nozzlePosition(std::nan(""), 0.0).y, 0.0);
  auto s = sample(0.0).harvest;
  EXPECT_EQ(ov::stateText(s), "HARVEST/PICK/EXTEND\nrunning  picked 12 of 15 attempted (2 failed, 1 dropped, 0 uncertain)");
  s.fault = "link lost";
  s.estop = true;
  EXPECT_EQ(ov::stateText(s).substr(ov::stateText(s).find('\n') + 1, 6), "E-STOP");
  EXPECT_NE(ov::stateText(s).find("\nFAULT: link lost"), std::string::npos);
}

TEST(OperatorStatus, EventsListed) {
  EXPECT_FALSE(ov::listedEvent(0));  // TRANSITION
  EXPECT_FALSE(ov::listedEvent(1));  // BOLL_DETECTED
  for (int t = 2; t <= 8; ++t) EXPECT_TRUE(ov::listedEvent(t)) << t;  // picks ... WARNING
  EXPECT_EQ(ov::eventLine("pick started", "pick started: boll 23"), "pick started: boll 23");
  EXPECT_EQ(ov::eventLine("pick confirmed", "boll 23 picked"), "pick confirmed: boll 23 picked");
}
