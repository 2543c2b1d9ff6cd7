// Path file format, validation errors naming the point, recorder decimation and the field
// path generator (feasible curvature everywhere).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>

#include "cotton_rover/control/field_path.h"
#include "cotton_rover/control/path.h"

namespace cc = cotton_rover::control;
namespace cm = cotton_rover::common;

namespace {

std::vector<cc::PathPoint> line(int n, double step) {
  std::vector<cc::PathPoint> pts;
  for (int i = 0; i < n; ++i) {
    cc::PathPoint p;
    p.x = i * step;
    pts.push_back(p);
  }
  return pts;
}

bool anyContains(const std::vector<std::string>& errors, const std::string& what) {
  for (const auto& e : errors)
    if (e.find(what) != std::string::npos) return true;
  return false;
}

std::string allOf(const std::vector<std::string>& errors) {
  std::string s;
  for (const auto& e : errors) s += e + "\n";
  return s;
}

const cm::ArticulatedGeometry kGeometry;
const cc::PathCheckParams kCheck;

}  // namespace

TEST(PathFile, RoundTripKeepsEverything) {
  auto pts = line(30, 0.25);
  for (size_t i = 0; i < pts.size(); ++i) {
    pts[i].y = 0.01 * i;
    if (i % 3 == 0) {
      pts[i].lat = 31.472985 + 1e-7 * i;
      pts[i].lon = -83.531228 - 1e-7 * i;
      pts[i].alt = 101.5;
    }
    if (i >= 20) {
      pts[i].segment_type = cc::SegmentType::kHeadland;
      pts[i].segment_index = 1;
    }
  }
  cc::Path path(pts);
  path.metadata["datum"] = "31.472985 -83.531228";
  path.metadata["source"] = "unit test";
  const std::string file = testing::TempDir() + "/round_trip.path";
  cc::savePath(file, path);
  const cc::Path back = cc::loadPath(file, kGeometry, kCheck);
  ASSERT_EQ(back.size(), path.size());
  EXPECT_EQ(back.metadata, path.metadata);
  for (size_t i = 0; i < path.size(); ++i) {
    const auto& a = path.point(i);
    const auto& b = back.point(i);
    EXPECT_NEAR(a.x, b.x, 1e-4);
    EXPECT_NEAR(a.y, b.y, 1e-4);
    EXPECT_EQ(a.hasGeodetic(), b.hasGeodetic()) << i;
    if (a.hasGeodetic()) {
      EXPECT_NEAR(a.lat, b.lat, 1e-9);
      EXPECT_NEAR(a.lon, b.lon, 1e-9);
      EXPECT_NEAR(a.alt, b.alt, 1e-3);
    }
    EXPECT_EQ(a.segment_type, b.segment_type);
    EXPECT_EQ(a.segment_index, b.segment_index);
    EXPECT_GT(b.line, 0);
  }
  EXPECT_NEAR(back.length(), path.length(), 1e-3);
  // The text is stable through a second round trip.
  EXPECT_EQ(cc::formatPath(back), cc::formatPath(cc::parsePath(cc::formatPath(back))));
  std::remove(file.c_str());
}

TEST(PathFile, SyntaxErrorsNameFileLineAndPoint) {
  const std::string header = "# cotton_rover path v1\nindex,x,y,lat,lon,alt,segment,segment_index\n";
  auto expectError = [](const std::string& text, const std::string& what) {
    try {
      cc::parsePath(text, "bad.path");
      ADD_FAILURE() << "no error for: " << what;
    } catch (const cc::PathError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expectError("0,0,0,,,,row,0\n", "bad.path:1: expected the column header");
  expectError("# only a comment\n", "no column header");
  expectError(header + "0,0,0,,,,row,0\n1,abc,0,,,,row,0\n", "bad.path:4: point 1: x = 'abc'");
  expectError(header + "0,0,0,,,,row,0\n1,1,0,,,,corner,0\n", "point 1: segment 'corner'");
  expectError(header + "0,0,0,,,,row,0\n5,1,0,,,,row,0\n", "point 1: index 5 out of sequence");
  expectError(header + "0,0,0,,,,row,0\n1,1,0,,,row,0\n", "point 1: 7 fields, expected 8");
  expectError(header + "0,0,0,nan,-83,,row,0\n", "point 0: lat = nan is not finite");
  expectError(header + "0,0,0,,,,row,-1\n", "point 0: segment_index '-1'");
}

TEST(PathValidation, NanIsReportedWithThePoint) {
  const std::string text =
      "# cotton_rover path v1\nindex,x,y,lat,lon,alt,segment,segment_index\n"
      "0,0,0,,,,row,0\n1,0.5,0,,,,row,0\n2,nan,0,,,,row,0\n3,1.5,0,,,,row,0\n";
  const cc::Path path = cc::parsePath(text, "nan.path");
  const auto errors = cc::validatePath(path, kGeometry, kCheck);
  ASSERT_FALSE(errors.empty());
  EXPECT_TRUE(anyContains(errors, "point 2 (line 5): x = nan is not finite")) << allOf(errors);
}

TEST(PathValidation, DuplicatePointIsNamed) {
  auto pts = line(10, 0.5);
  pts[6].x = pts[5].x + 0.001;
  const auto errors = cc::validatePath(cc::Path(pts), kGeometry, kCheck);
  ASSERT_EQ(errors.size(), 1u) << allOf(errors);
  EXPECT_NE(errors[0].find("point 6 duplicates point 5"), std::string::npos) << errors[0];
}

TEST(PathValidation, TooSharpCornerIsNamedWithTheLimit) {
  // 10 m east, then a right-angle corner at point 20, 10 m north.
  std::vector<cc::PathPoint> pts;
  for (int i = 0; i <= 20; ++i) {
    cc::PathPoint p;
    p.x = 0.5 * i;
    pts.push_back(p);
  }
  for (int i = 1; i <= 20; ++i) {
    cc::PathPoint p;
    p.x = 10.0;
    p.y = 0.5 * i;
    pts.push_back(p);
  }
  const auto errors = cc::validatePath(cc::Path(pts), kGeometry, kCheck);
  ASSERT_EQ(errors.size(), 1u) << allOf(errors);
  EXPECT_NE(errors[0].find("point 20 at (10.00, 0.00): corner too sharp"), std::string::npos)
      << errors[0];
  EXPECT_NE(errors[0].find("r_min 2.197 m at the 45.0 deg articulation limit"),
            std::string::npos)
      << errors[0];
}

TEST(PathValidation, ArcsAtAndBelowTheMinimumRadius) {
  const double r_min = cc::minTurningRadius(kGeometry);
  for (double radius : {r_min * 1.02, r_min * 0.8}) {
    std::vector<cc::PathPoint> pts;
    for (int i = 0; i <= 100; ++i) {
      const double a = M_PI * i / 100.0;  // half circle
      cc::PathPoint p;
      p.x = radius * std::sin(a);
      p.y = radius * (1.0 - std::cos(a));
      pts.push_back(p);
    }
    const auto errors = cc::validatePath(cc::Path(pts), kGeometry, kCheck);
    if (radius > r_min) EXPECT_TRUE(errors.empty()) << allOf(errors);
    else EXPECT_TRUE(anyContains(errors, "corner too sharp")) << radius;
  }
}

TEST(PathValidation, SegmentsGapsAndSize) {
  auto pts = line(10, 0.5);
  pts[4].segment_index = 1;
  pts[4].segment_type = cc::SegmentType::kHeadland;
  pts[5].segment_index = 0;  // goes back
  auto errors = cc::validatePath(cc::Path(pts), kGeometry, kCheck);
  EXPECT_TRUE(anyContains(errors, "point 5: segment_index 0 goes back from 1")) << allOf(errors);
  pts = line(10, 0.5);
  pts[3].segment_type = cc::SegmentType::kHeadland;  // same index, other type
  errors = cc::validatePath(cc::Path(pts), kGeometry, kCheck);
  EXPECT_TRUE(anyContains(errors, "point 3: segment 0 changes type")) << allOf(errors);
  pts = line(4, 6.0);
  errors = cc::validatePath(cc::Path(pts), kGeometry, kCheck);
  EXPECT_TRUE(anyContains(errors, "(gap; maximum")) << allOf(errors);
  errors = cc::validatePath(cc::Path(line(1, 1.0)), kGeometry, kCheck);
  EXPECT_TRUE(anyContains(errors, "needs at least 2"));
}

TEST(PathValidation, LoadPathListsProblemsWithFileName) {
  const std::string file = testing::TempDir() + "/bad_corner.path";
  {
    std::ofstream out(file);
    out << "# cotton_rover path v1\nindex,x,y,lat,lon,alt,segment,segment_index\n";
    int k = 0;
    for (int i = 0; i <= 10; ++i) out << k++ << "," << 0.5 * i << ",0,,,,row,0\n";
    for (int i = 1; i <= 10; ++i) out << k++ << ",5," << 0.5 * i << ",,,,row,0\n";
  }
  try {
    cc::loadPath(file, kGeometry, kCheck);
    ADD_FAILURE() << "sharp corner accepted";
  } catch (const cc::PathError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file + ": invalid path"), std::string::npos) << what;
    EXPECT_NE(what.find("point 10 (line 13)"), std::string::npos) << what;
  }
  std::remove(file.c_str());
  EXPECT_THROW(cc::loadPath(file, kGeometry, kCheck), cc::PathError);  // missing file
}

TEST(PathGeometry, InterpolationAndExtension) {
  cc::Path path(line(5, 1.0));
  EXPECT_DOUBLE_EQ(path.length(), 4.0);
  EXPECT_NEAR(path.positionAt(2.5).x(), 2.5, 1e-12);
  EXPECT_NEAR(path.positionAt(6.0).x(), 6.0, 1e-12);   // extends past the end
  EXPECT_NEAR(path.positionAt(-1.0).x(), -1.0, 1e-12); // and before the start
  EXPECT_NEAR(path.headingAt(2.0), 0.0, 1e-12);
  EXPECT_EQ(path.segmentAt(3.5), 3u);
  EXPECT_EQ(path.segmentAt(10.0), 3u);
}

TEST(PathRecorder, KeepsOnePosePerSpacing) {
  cc::PathRecorderParams params;
  params.min_spacing = 0.25;
  cc::PathRecorder rec(params);
  int kept = 0;
  // 10 m at 0.5 m/s sampled at 50 Hz, with a NaN, a repeated time and a jump in the middle.
  for (int i = 0; i <= 1000; ++i) {
    const double t = i * 0.02, x = 0.01 * i;
    if (i == 300) {
      EXPECT_EQ(rec.addPose(t, NAN, 0.0), cc::PathRecorder::Result::kNotFinite);
    }
    if (i == 400) {
      EXPECT_EQ(rec.addPose(t - 1.0, x, 0.0), cc::PathRecorder::Result::kTimeNotIncreasing);
    }
    if (i == 500) {
      EXPECT_EQ(rec.addPose(t + 0.001, x, 50.0), cc::PathRecorder::Result::kJump);
    }
    if (i == 600) rec.setSegment(cc::SegmentType::kHeadland);
    if (rec.addPose(t, x, 0.0, 31.47, -83.53, 100.0) == cc::PathRecorder::Result::kKept) ++kept;
  }
  rec.finish();
  EXPECT_EQ(kept, 41);  // 0, 0.25, ..., 10.0
  const cc::Path path = rec.path();
  EXPECT_EQ(path.size(), 41u);
  EXPECT_NEAR(path.length(), 10.0, 1e-9);
  EXPECT_NEAR(rec.length(), 10.0, 1e-9);
  for (size_t i = 1; i < path.size(); ++i)
    EXPECT_NEAR(path.arcLength(i) - path.arcLength(i - 1), 0.25, 0.011);
  EXPECT_TRUE(path.point(0).hasGeodetic());
  EXPECT_EQ(path.points().back().segment_type, cc::SegmentType::kHeadland);
  EXPECT_EQ(path.points().back().segment_index, 1);
  EXPECT_TRUE(cc::validatePath(path, kGeometry, kCheck).empty());
}

TEST(PathRecorder, TagsSegmentsByCurvature) {
  cc::FieldDescription f;
  cc::Path gen = cc::generateFieldPath(f, kGeometry);
  std::vector<cc::PathPoint> pts = gen.points();
  for (auto& p : pts) {
    p.segment_type = cc::SegmentType::kRow;
    p.segment_index = 0;
  }
  const cc::Path tagged = cc::tagSegmentsByCurvature(cc::Path(pts), 0.1, 1.0);
  EXPECT_EQ(tagged.points().front().segment_index, 0);
  EXPECT_EQ(tagged.points().back().segment_index, 2);
  EXPECT_EQ(tagged.points().back().segment_type, cc::SegmentType::kRow);
}

TEST(FieldPath, PaperFieldIsFeasibleEverywhere) {
  cc::FieldDescription f;  // 2 x 18.5 m rows on 0.91 m centres: a bulb turn
  for (double radius : {cc::minTurningRadius(kGeometry) + 1e-3, 2.6, 4.0}) {
    for (const char* side : {"left", "right"}) {
      f.turn_radius = radius;
      f.first_turn = side;
      f.row_count = 3;
      const cc::Path path = cc::generateFieldPath(f, kGeometry);
      const auto errors = cc::validatePath(path, kGeometry, kCheck);
      EXPECT_TRUE(errors.empty()) << radius << " " << side << "\n" << allOf(errors);
      double k_max = 0.0;
      for (size_t i = 0; i < path.size(); ++i) k_max = std::max(k_max, std::fabs(path.curvature(i)));
      EXPECT_LE(k_max, 1.0 / radius * 1.005) << radius;  // chord sag of the sampling
      EXPECT_GT(k_max, 0.9 / radius) << radius;
      // Row k ends k * spacing to the side, heading alternately.
      const double s = std::string(side) == "left" ? 1.0 : -1.0;
      EXPECT_NEAR(path.points().back().y, s * 2.0 * f.row_spacing, 1e-6);
      EXPECT_NEAR(path.points().back().x, f.row_length, 1e-6);
      EXPECT_EQ(path.points().back().segment_index, 4);
      EXPECT_EQ(path.point(0).segment_type, cc::SegmentType::kRow);
    }
  }
}

TEST(FieldPath, UTurnForWideRowsAndSegmentsInOrder) {
  cc::FieldDescription f;
  f.row_spacing = 6.0;  // >= 2R: plain U-turn
  f.row_count = 2;
  EXPECT_EQ(cc::bulbTurnAngle(6.0, f.turn_radius), 0.0);
  EXPECT_NEAR(cc::bulbTurnAngle(0.91, 2.6), std::acos(0.5 * (0.91 / 5.2 + 1.0)), 1e-12);
  const cc::Path path = cc::generateFieldPath(f, kGeometry);
  EXPECT_TRUE(cc::validatePath(path, kGeometry, kCheck).empty());
  EXPECT_NEAR(path.points().back().y, 6.0, 1e-6);
  EXPECT_NEAR(path.headingAt(path.length() - 0.5), M_PI, 1e-6);
  int seen_headland = 0;
  for (const auto& p : path.points())
    if (p.segment_type == cc::SegmentType::kHeadland) {
      EXPECT_EQ(p.segment_index, 1);
      ++seen_headland;
    }
  EXPECT_GT(seen_headland, 10);
}

TEST(FieldPath, RadiusBelowTheArticulationLimitIsRefused) {
  cc::FieldDescription f;
  f.turn_radius = 2.0;  // < 2.197 m
  try {
    cc::generateFieldPath(f, kGeometry);
    ADD_FAILURE();
  } catch (const cc::PathError& e) {
    EXPECT_NE(std::string(e.what()).find("minimum turning radius"), std::string::npos);
  }
  f.turn_radius = 3.0;
  f.first_turn = "up";
  EXPECT_THROW(cc::generateFieldPath(f, kGeometry), cc::PathError);
}

#ifdef COTTON_ROVER_SOURCE_DIR
TEST(PathFile, ShippedExamplePathsLoad) {
  const std::string file = std::string(COTTON_ROVER_SOURCE_DIR) + "/config/paths/paper_field.path";
  const cc::Path path = cc::loadPath(file, kGeometry, kCheck);
  const cc::Path gen = cc::generateFieldPath(cc::FieldDescription(), kGeometry);
  ASSERT_EQ(path.size(), gen.size());
  EXPECT_NEAR(path.length(), gen.length(), 1e-3);
}
#endif
