#pragma once
/// @file navigation_summary.h
/// Figures over navigation runs (navigation_run.h) that `evaluate navigation` prints: both rows'
/// errors together, the error while the GPS is out, articulation reversals on the rows, and the
/// mean and worst over several seeds per segment.

#include <map>
#include <string>
#include <vector>

#include "cotton_rover/control/path.h"
#include "cotton_rover/eval/error_stats.h"
#include "cotton_rover/eval/navigation_run.h"

namespace cotton_rover {
namespace eval {

/// All row samples together (every row segment).
ErrorStats rowStats(const RunResult& r);

/// Path error over the counted steps while no GPS fix can come (TraceRow::gps_outage); count 0
/// when the run never met an outage.  Needs the trace.
ErrorStats outageStats(const RunResult& r);
/// |yaw error| of the steering pose (the global filter's) over the counted steps in the outage
/// [rad] (empty when no outage).
ErrorStats outageYawStats(const RunResult& r);
/// What the fisheye row heading did (empty string when it was off): frames, estimates, fused,
/// the estimator's error against the truth, its CPU time, the learned IMU yaw offsets.
std::string formatFisheye(const RunResult& r);
/// Outage max, outage |yaw error| and row / overall figures over the seeds, without and with the
/// fisheye row heading (the same seeds in the same order).
std::string formatFisheyeComparison(const std::vector<RunResult>& without, const std::vector<RunResult>& with);

/// Articulation direction reversals per 10 m on the rows (oscillation; 0.02 rad hysteresis).
double rowReversalsPer10m(const RunResult& r, const control::Path& path);

/// Per segment label: the mean over the seeds of each figure, and the worst (largest) of each.
/// "rows" (rowStats) and, when any run met a GPS outage, "outage" (outageStats) are added.
struct SeedSummary {
  std::vector<std::string> labels;  ///< in the first seed's table order, then "rows", "outage"
  std::map<std::string, ErrorStats> mean, worst;
};
SeedSummary summarise(const std::vector<RunResult>& runs);

}  // namespace eval
}  // namespace cotton_rover
