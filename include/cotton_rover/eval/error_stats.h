#pragma once
/// @file error_stats.h
/// Path-error statistics in the layout of the seed paper's Table 2 (Fue et al.): mean, median,
/// standard deviation, minimum and maximum of the absolute path error, overall and per segment
/// (1st row, turning, 2nd row, ...).  The path error is the paper's: the closest distance of the
/// rover (base_link, the front axle centre) to the prescribed path.

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cotton_rover/common/articulated_kinematics.h"
#include "cotton_rover/control/path.h"

namespace cotton_rover {
namespace eval {

/// Statistics of a set of absolute errors [m].
struct ErrorStats {
  size_t count = 0;
  double mean = 0.0;
  double median = 0.0;
  double std = 0.0;     ///< population standard deviation (divides by n)
  double min = 0.0;
  double max = 0.0;
};

/// Statistics of |values| (0 for every figure when empty).  The median of an even count is the
/// mean of the two middle values.
ErrorStats computeStats(const std::vector<double>& values);

/// One error sample of a run.
struct ErrorSample {
  double time = 0.0;         ///< [s]
  double x = 0.0, y = 0.0;   ///< true base_link, map [m]
  double error = 0.0;        ///< closest distance to the path near the rover's progress [m]
  double global_error = 0.0; ///< closest distance to any part of the path [m] (<= error)
  double along = 0.0;        ///< arc length of the tracked closest point [m]
  control::SegmentType segment_type = control::SegmentType::kRow;
  int segment_index = 0;     ///< path segment index (path order)
};

/// One row of the table: a label ("overall", "row_1", "turn_1", "row_2", ...) and its figures.
struct SegmentStats {
  std::string label;
  ErrorStats stats;
};

/// Split samples by path segment: "overall" first, then one entry per segment in path order,
/// rows numbered row_1, row_2, ... and headland turns turn_1, turn_2, ... (the paper's
/// "1st row", "turning", "2nd row" are row_1, turn_1, row_2 on a two-row field).
std::vector<SegmentStats> segmentTable(const std::vector<ErrorSample>& samples,
                                       const control::Path& path);

/// Label of path segment `segment_index` of `path` ("row_k" / "turn_k"), "" when absent.
std::string segmentLabel(const control::Path& path, int segment_index);

/// Closest distance from `p` to the polyline of `path` (the whole path, no window; end segments
/// are not extended) [m].  This is the paper's path error as long as the rover stays within
/// half a row spacing of the part of the path it follows; beyond that it measures the distance
/// to the neighbouring row instead (the evaluation therefore reports the tracked distance).
double distanceToPath(const control::Path& path, const Eigen::Vector2d& p);

/// Follows the rover's closest point along `path` (searched near the last one once acquired,
/// so it never jumps to the neighbouring row) and turns true poses into error samples.
class PathErrorTracker {
 public:
  enum class Where { kNotFound, kBeforeStart, kOnPath, kAfterEnd };

  /// @param acquire_heading  heading tolerance for the first closest point [rad]
  PathErrorTracker(std::shared_ptr<const control::Path> path, double acquire_heading);

  /// The error sample of a true base_link pose at `time`; `out` is filled unless kNotFound, and
  /// only kOnPath samples belong in the table.
  Where add(double time, const common::Pose2D& pose, ErrorSample& out);

 private:
  std::shared_ptr<const control::Path> path_;
  double acquire_heading_;
  bool acquired_ = false;
  double s_last_ = 0.0;
};

/// The paper's Table 2, "Overall Performance" (three runs over two 18.5 m rows): overall, row_1,
/// turn_1, row_2 [m].
const std::vector<SegmentStats>& paperTable2();

/// Column title of a table label ("overall" -> "Overall", "row_1" -> "1st Row", ...).
std::string columnTitle(const std::string& label);

/// The table in the paper's layout (Mean, Median, Std Dev, Minimum, Maximum rows; a column per
/// entry), with the paper's figures beside it, and a Samples row.
std::string formatTable2(const std::vector<SegmentStats>& table);

}  // namespace eval
}  // namespace cotton_rover
