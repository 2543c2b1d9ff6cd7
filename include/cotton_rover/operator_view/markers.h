#pragma once
/// @file markers.h
/// What the operator's rviz view draws beside the path (ROS-free): the driven track, the arm's
/// nozzle, the harvest state as text.  The operator_markers node turns these into markers.
#include <string>
#include <vector>

#include "cotton_rover/common/params.h"
#include "cotton_rover/operator_view/status.h"

namespace cotton_rover {
namespace operator_view {

/// config/operator_markers.yaml.
struct OperatorMarkersParams {
  std::string pose_topic = "/odometry/global";  ///< nav_msgs/Odometry of base_link in map
  double track_spacing = 0.10;   ///< [m] a track point at most every this far
  int max_track_points = 20000;  ///< the oldest points dropped beyond (2 km at 0.1 m)
  double max_jump = 5.0;         ///< [m] a pose farther than this from the last point restarts the track
  double rate = 2.0;             ///< [Hz] markers published
  double text_height = 0.35;     ///< [m] height of the state text's letters
  double boll_diameter = 0.08;   ///< [m] sphere drawn per detected boll

  template <class V>
  void visit(V& v) {
    v.text("pose_topic", pose_topic, {}, "pose of the driven track");
    v.number("track_spacing", track_spacing, 0.01, 10.0, "m", "track point spacing");
    v.integer("max_track_points", max_track_points, 2, 1000000, "", "track points kept");
    v.number("max_jump", max_jump, 0.1, 1000.0, "m", "jump that restarts the track");
    v.number("rate", rate, 0.1, 50.0, "Hz", "marker rate");
    v.number("text_height", text_height, 0.01, 5.0, "m", "state text height");
    v.number("boll_diameter", boll_diameter, 0.01, 1.0, "m", "boll sphere diameter");
  }
  std::vector<std::string> validate() const { return common::validateParams(*this); }
};

struct Point3 {
  double x = 0.0, y = 0.0, z = 0.0;
};

/// The driven track: a point whenever the rover moved track_spacing from the last one.
class TrackRecorder {
 public:
  explicit TrackRecorder(const OperatorMarkersParams& params) : params_(params) {}
  /// Add the pose position `p` (map frame); a non-finite one is ignored.  Returns true when
  /// the track changed.
  bool add(const Point3& p);
  const std::vector<Point3>& points() const { return points_; }
  /// Driven length of the kept points [m].
  double length() const { return length_; }

 private:
  OperatorMarkersParams params_;
  std::vector<Point3> points_;
  double length_ = 0.0;
};

/// The nozzle in manipulator_link for the axes' positions from home [m] (urdf/cotton_rover.urdf:
/// the horizontal axis moves it to -y, the vertical one up).
Point3 nozzlePosition(double horizontal, double vertical);

/// The harvest state as a few lines of text for rviz (state, task, counts, fault).
std::string stateText(const task::HarvestStatus& h);

}  // namespace operator_view
}  // namespace cotton_rover
