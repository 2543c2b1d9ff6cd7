#pragma once
/// @file row_yaw.h
/// The rover's yaw in map from a measured crop-row direction (the fisheye row heading, issue
/// 16): the taught path's row heading (its row segment nearest the pose estimate) minus the
/// row's direction relative to the rover.  Only on row segments: in a headland turn there is no
/// row to compare with.  The result is a line's direction (defined mod pi); the localisation
/// filter resolves it towards its own yaw (localization::HeadingSample::axial).

#include <string>

#include "cotton_rover/common/articulated_kinematics.h"
#include "cotton_rover/control/path.h"

namespace cotton_rover {
namespace control {

/// Outcome of rowYaw().
struct RowYaw {
  bool valid = false;
  double yaw = 0.0;            ///< row heading - relative direction [rad], mod pi
  double row_heading = 0.0;    ///< heading of the row segment (first to last point) [rad]
  int segment_index = -1;
  std::string reason;          ///< why not valid
};

/// Yaw from `relative_yaw` (row direction in base_link, CCW from x) at the pose `estimate`:
/// the nearest path point within `max_distance` [m] must lie on a row segment and at least
/// `end_margin` [m] from that segment's ends.
RowYaw rowYaw(const Path& path, const common::Pose2D& estimate, double relative_yaw, double max_distance,
              double end_margin);

}  // namespace control
}  // namespace cotton_rover
