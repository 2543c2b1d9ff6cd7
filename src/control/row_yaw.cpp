// Yaw from a measured row direction and the taught path (see row_yaw.h).
#include "cotton_rover/control/row_yaw.h"

#include <cmath>
#include <limits>

#include "cotton_rover/control/pure_pursuit.h"

namespace cotton_rover {
namespace control {

RowYaw rowYaw(const Path& path, const common::Pose2D& estimate, double relative_yaw, double max_distance,
              double end_margin) {
  RowYaw out;
  if (path.size() < 2 || !std::isfinite(relative_yaw) || !std::isfinite(estimate.x) || !std::isfinite(estimate.y)) {
    out.reason = "no path or no finite input";
    return out;
  }
  // Rows are straight: any direction of travel along them is allowed (mod pi below).
  const ClosestPoint c = closestPoint(path, Eigen::Vector2d(estimate.x, estimate.y), -1e12, 1e12);
  if (!c.found || c.distance > max_distance) {
    out.reason = "off the path";
    return out;
  }
  const PathPoint& here = path.point(c.segment);
  if (here.segment_type != SegmentType::kRow || path.point(c.segment + 1).segment_type != SegmentType::kRow) {
    out.reason = "not on a row segment";
    return out;
  }
  size_t first = c.segment, last = c.segment + 1;
  while (first > 0 && path.point(first - 1).segment_type == SegmentType::kRow &&
         path.point(first - 1).segment_index == here.segment_index)
    --first;
  while (last + 1 < path.size() && path.point(last + 1).segment_type == SegmentType::kRow &&
         path.point(last + 1).segment_index == here.segment_index)
    ++last;
  if (c.s - path.arcLength(first) < end_margin || path.arcLength(last) - c.s < end_margin) {
    out.reason = "within end_margin of the row's end";
    return out;
  }
  const Eigen::Vector2d d = path.position(last) - path.position(first);
  out.row_heading = std::atan2(d.y(), d.x());
  out.yaw = std::remainder(out.row_heading - relative_yaw, 2.0 * M_PI);
  out.segment_index = here.segment_index;
  out.valid = std::isfinite(out.yaw);
  if (!out.valid) out.reason = "not finite";
  return out;
}

}  // namespace control
}  // namespace cotton_rover
