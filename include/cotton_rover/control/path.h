#pragma once
/// @file path.h
/// Teach-and-repeat paths: the point list the rover follows, its human-readable file format
/// (docs/steering.md), validation against the rover's turning ability, and the recorder core
/// that decimates a hand-driven pose stream by distance.
///
/// Coordinates: map frame (REP-105) x, y [m]; optional WGS-84 lat, lon [deg] and alt [m] as given
/// by the caller (the geodetic <-> map converter belongs to localisation, not to this library).

#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cotton_rover/common/articulated_kinematics.h"
#include "cotton_rover/common/params.h"

namespace cotton_rover {
namespace control {

/// Kind of path segment; values match cotton_rover/NavigationStatus SEGMENT_*.
enum class SegmentType : uint8_t { kRow = 0, kHeadland = 1 };

/// "row" or "headland".
const char* segmentTypeName(SegmentType type);
/// Parse "row" / "headland"; false for anything else.
bool parseSegmentType(const std::string& text, SegmentType& type);

/// One path point.
struct PathPoint {
  double x = 0.0;  ///< map [m]
  double y = 0.0;  ///< map [m]
  double lat = std::numeric_limits<double>::quiet_NaN();  ///< [deg], NaN = unknown
  double lon = std::numeric_limits<double>::quiet_NaN();  ///< [deg], NaN = unknown
  double alt = std::numeric_limits<double>::quiet_NaN();  ///< [m], NaN = unknown
  SegmentType segment_type = SegmentType::kRow;
  int segment_index = 0;  ///< index of the segment in path order, from 0, non-decreasing
  int line = 0;           ///< source line in the file it was read from (0 = not from a file)

  bool hasGeodetic() const { return lat == lat && lon == lon; }
};

/// Error reading, writing or validating a path; the message names the file, line and point.
class PathError : public std::runtime_error {
 public:
  explicit PathError(const std::string& what) : std::runtime_error(what) {}
};

/// Validation limits (group "path" of config/navigation.yaml).
struct PathCheckParams {
  double curvature_window = 1.0;     ///< half-chord for local curvature [m]
  double curvature_tolerance = 1.05; ///< allowed factor on 1/r_min
  double min_point_spacing = 0.01;   ///< closer consecutive points are duplicates [m]
  double max_point_spacing = 5.0;    ///< larger gaps are errors [m]

  template <class V>
  void visit(V& v) {
    v.number("curvature_window", curvature_window, 0.05, 10.0, "m",
             "half-chord over which the local curvature of a point is measured");
    v.number("curvature_tolerance", curvature_tolerance, 1.0, 2.0, "1",
             "a point is too sharp when its curvature exceeds this times 1/r_min");
    v.number("min_point_spacing", min_point_spacing, 1e-4, 1.0, "m",
             "consecutive points closer than this are duplicates");
    v.number("max_point_spacing", max_point_spacing, 0.1, 100.0, "m",
             "consecutive points farther apart than this are a gap");
  }
  std::vector<std::string> validate() const { return common::validateParams(*this); }
};

/// Smallest turning radius of the front axle centre at the articulation limit [m]
/// (Lf cot(45 deg / 2) = 2.197 m for the paper's rover).
double minTurningRadius(const common::ArticulatedGeometry& g);

/// A polyline path with cumulative arc length and local curvature.
class Path {
 public:
  Path() = default;
  /// Build from points (not validated; see validatePath()).  `curvature_window` [m] is the
  /// half-chord of the local curvature estimate.
  explicit Path(std::vector<PathPoint> points, double curvature_window = 1.0);

  const std::vector<PathPoint>& points() const { return points_; }
  const PathPoint& point(size_t i) const { return points_[i]; }
  size_t size() const { return points_.size(); }
  bool empty() const { return points_.empty(); }
  /// Total length [m].
  double length() const { return s_.empty() ? 0.0 : s_.back(); }
  /// Arc length at point i [m].
  double arcLength(size_t i) const { return s_[i]; }
  Eigen::Vector2d position(size_t i) const { return {points_[i].x, points_[i].y}; }
  /// Point at arc length s, interpolated; beyond either end it extends the end segment straight.
  Eigen::Vector2d positionAt(double s) const;
  /// Heading of the segment containing s [rad].
  double headingAt(double s) const;
  /// Index i of the segment [i, i+1] that contains s (clamped).
  size_t segmentAt(double s) const;
  /// Signed local curvature at point i [1/m], + = turning left.
  double curvature(size_t i) const { return curvature_[i]; }
  /// Curvature at arc length s (of the nearer point of its segment) [1/m].
  double curvatureAt(double s) const;
  double curvatureWindow() const { return window_; }

  /// Free-form "# key: value" header lines, kept on load and save (e.g. datum, source).
  std::map<std::string, std::string> metadata;

 private:
  std::vector<PathPoint> points_;
  std::vector<double> s_;
  std::vector<double> curvature_;
  double window_ = 1.0;
};

/// Every problem of `path` for a rover of geometry `g`, one message per problem naming the point
/// (and its file line when known): NaN/inf, duplicates, gaps, corners sharper than the
/// articulation limit allows, segment indices that go backwards, fewer than two points.
std::vector<std::string> validatePath(const Path& path, const common::ArticulatedGeometry& g,
                                      const PathCheckParams& params);

/// Parse the path file text (format in docs/steering.md).  `source` names it in errors.
/// Throws PathError on a syntax error (not on validation problems).
Path parsePath(const std::string& text, const std::string& source = "<path>",
               double curvature_window = 1.0);
/// The file text of `path` (round-trips through parsePath()).
std::string formatPath(const Path& path);

/// Read, parse and validate a path file; throws PathError listing every problem.
Path loadPath(const std::string& file, const common::ArticulatedGeometry& g,
              const PathCheckParams& params);
/// Write a path file; throws PathError when the file cannot be written.
void savePath(const std::string& file, const Path& path);

/// Retag segments from curvature: stretches where |curvature| > `threshold` [1/m] for at least
/// `min_length` [m] become headland, the rest rows; indices renumbered from 0.
Path tagSegmentsByCurvature(const Path& path, double threshold, double min_length);

/// Path recorder settings (config of the path_recorder node).
struct PathRecorderParams {
  double min_spacing = 0.25;  ///< keep one pose per this distance [m]
  double max_jump = 5.0;      ///< a pose farther than this from the last kept one is rejected [m]
  double curvature_window = 1.0;  ///< for the recorded Path [m]

  template <class V>
  void visit(V& v) {
    v.number("min_spacing", min_spacing, 0.02, 5.0, "m", "keep one pose per this distance");
    v.number("max_jump", max_jump, 0.1, 100.0, "m",
             "reject a pose this far from the last kept one (localisation jump)");
    v.number("curvature_window", curvature_window, 0.05, 10.0, "m",
             "half-chord of the local curvature estimate");
  }
  std::vector<std::string> validate() const { return common::validateParams(*this); }
};

/// Everything in config/path_recorder.yaml (the path_recorder node's private parameters).
struct PathRecorderConfig {
  PathRecorderParams recorder;               ///< flattened into the top level
  std::string output_file = "recorded.path"; ///< relative to the node's working directory
  std::string pose_topic = "ground_truth/odom";  ///< nav_msgs/Odometry of base_link in map
  std::string fix_topic = "/gps/fix";        ///< sensor_msgs/NavSatFix for lat/lon/alt
  double fix_timeout = 0.5;                  ///< a fix older than this is not attached [s]
  std::string frame_id = "map";              ///< frame written into the file and checked

  template <class V>
  void visit(V& v) {
    recorder.visit(v);
    v.text("output_file", output_file, {},
           "path file written on ~save and at shutdown; relative paths are under the node's "
           "working directory (~/.ros under roslaunch)");
    v.text("pose_topic", pose_topic, {}, "nav_msgs/Odometry pose of base_link in map");
    v.text("fix_topic", fix_topic, {}, "sensor_msgs/NavSatFix attached as lat/lon/alt");
    v.number("fix_timeout", fix_timeout, 0.01, 10.0, "s",
             "a fix older than this when a pose is kept is not attached");
    v.text("frame_id", frame_id, {}, "map frame of the poses (written as # frame:)");
  }
  std::vector<std::string> validate() const { return common::validateParams(*this); }
};

/// Decimates a stream of poses (time-stamped, map x/y plus optional lat/lon/alt) into a path.
class PathRecorder {
 public:
  /// Why addPose() did or did not keep a pose.
  enum class Result { kKept, kTooClose, kNotFinite, kTimeNotIncreasing, kJump };

  explicit PathRecorder(const PathRecorderParams& params);

  /// Offer a pose at time `time` [s].  The first finite pose is always kept.
  Result addPose(double time, double x, double y,
                 double lat = std::numeric_limits<double>::quiet_NaN(),
                 double lon = std::numeric_limits<double>::quiet_NaN(),
                 double alt = std::numeric_limits<double>::quiet_NaN());
  /// Tag the following points with `type`; starts a new segment index when the type changes.
  void setSegment(SegmentType type);
  /// Force the last offered pose in as the final point (if finite and not a duplicate).
  void finish();
  void clear();

  const std::vector<PathPoint>& points() const { return points_; }
  /// Length recorded so far [m].
  double length() const { return length_; }
  /// The recorded path (not validated).
  Path path() const { return Path(points_, params_.curvature_window); }

 private:
  PathRecorderParams params_;
  std::vector<PathPoint> points_;
  PathPoint pending_;
  bool has_pending_ = false;
  double last_time_ = -std::numeric_limits<double>::infinity();
  double length_ = 0.0;
  SegmentType type_ = SegmentType::kRow;
  int index_ = 0;
};

}  // namespace control
}  // namespace cotton_rover
