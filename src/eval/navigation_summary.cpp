// Figures over navigation runs (see navigation_summary.h).
#include "cotton_rover/eval/navigation_summary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace cotton_rover {
namespace eval {

ErrorStats rowStats(const RunResult& r) {
  std::vector<double> v;
  for (const auto& s : r.samples)
    if (s.segment_type == control::SegmentType::kRow) v.push_back(s.error);
  return computeStats(v);
}

ErrorStats outageStats(const RunResult& r) {
  std::vector<double> v;
  for (const auto& t : r.trace)
    if (t.sampled && t.gps_outage) v.push_back(t.error);
  return computeStats(v);
}

ErrorStats outageYawStats(const RunResult& r) {
  std::vector<double> v;
  for (const auto& t : r.trace)
    if (t.sampled && t.gps_outage) v.push_back(std::fabs(t.yaw_error));
  return computeStats(v);
}

std::string formatFisheye(const RunResult& r) {
  if (!r.fisheye) return "";
  const FisheyeStats& f = r.fisheye_stats;
  char b[512];
  std::snprintf(b, sizeof b,
                "fisheye row heading: %ld frames, %ld row directions on row segments (error vs truth rms %.1f mrad, "
                "max %.1f mrad), %ld fused, %ld rejected; learned IMU yaw offsets %.1f / %.1f mrad; %.2f s CPU\n",
                f.frames, f.estimates, f.error_rms * 1e3, f.error_max * 1e3, f.fused, f.rejected,
                f.imu_yaw_offset[0] * 1e3, f.imu_yaw_offset[1] * 1e3, f.cpu_seconds);
  return b;
}

std::string formatFisheyeComparison(const std::vector<RunResult>& without, const std::vector<RunResult>& with) {
  std::string text;
  char b[256];
  auto figures = [&](const std::vector<RunResult>& runs, const char* label) {
    double out_max = 0.0, out_sum = 0.0, yaw_max = 0.0, yaw_sum = 0.0, rows_sum = 0.0, worst_overall = 0.0;
    for (const auto& r : runs) {
      const ErrorStats o = outageStats(r), y = outageYawStats(r);
      out_max = std::max(out_max, o.max);
      out_sum += o.max;
      yaw_max = std::max(yaw_max, y.max);
      yaw_sum += y.mean;
      rows_sum += rowStats(r).mean;
      worst_overall = std::max(worst_overall, tableEntry(r.table, "overall").max);
    }
    const double n = static_cast<double>(std::max<size_t>(1, runs.size()));
    std::snprintf(b, sizeof b, "  %-10s %10.3f %8.3f   %10.1f %8.1f   %10.3f %8.3f\n", label, out_sum / n, out_max,
                  yaw_sum / n * 1e3, yaw_max * 1e3, rows_sum / n, worst_overall);
    text += b;
  };
  std::snprintf(b, sizeof b,
                "\nfisheye row heading over %zu seeds (\"mean\" = mean of the seeds' figures, \"worst\" = worst seed)\n"
                "  %-10s %19s   %19s   %19s\n  %-10s %10s %8s   %10s %8s   %10s %8s\n",
                without.size(), "", "outage max [m]", "outage |yaw| [mrad]", "rows mean / max [m]", "", "mean",
                "worst", "mean of", "max", "mean", "overall");
  text += b;
  figures(without, "without");
  figures(with, "with");
  return text;
}

double rowReversalsPer10m(const RunResult& r, const control::Path& path) {
  int reversals = 0;
  double dist = 0.0;
  int dir = 0;
  double extreme = 0.0;
  bool have = false;
  double last_x = 0.0, last_y = 0.0;
  for (const auto& t : r.trace) {
    const bool on_row = t.sampled &&
                        path.point(path.segmentAt(t.along)).segment_type == control::SegmentType::kRow;
    if (!on_row) {
      have = false;
      dir = 0;
      continue;
    }
    if (have) dist += std::hypot(t.x - last_x, t.y - last_y);
    last_x = t.x;
    last_y = t.y;
    if (!have) {
      extreme = t.articulation;
      have = true;
      continue;
    }
    const double a = t.articulation;
    if (dir == 0) {
      if (a > extreme + 0.02) dir = 1, extreme = a;
      else if (a < extreme - 0.02) dir = -1, extreme = a;
    } else if (dir > 0) {
      if (a > extreme) extreme = a;
      else if (a < extreme - 0.02) ++reversals, dir = -1, extreme = a;
    } else {
      if (a < extreme) extreme = a;
      else if (a > extreme + 0.02) ++reversals, dir = 1, extreme = a;
    }
  }
  return dist > 1.0 ? 10.0 * reversals / dist : 0.0;
}

SeedSummary summarise(const std::vector<RunResult>& runs) {
  SeedSummary out;
  std::map<std::string, int> n;
  auto add = [&](const std::string& label, const ErrorStats& st) {
    if (!n.count(label)) out.labels.push_back(label);
    ErrorStats& m = out.mean[label];
    ErrorStats& w = out.worst[label];
    const int k = ++n[label];
    m.mean += (st.mean - m.mean) / k;
    m.median += (st.median - m.median) / k;
    m.std += (st.std - m.std) / k;
    m.min += (st.min - m.min) / k;
    m.max += (st.max - m.max) / k;
    m.count += st.count;
    w.mean = std::max(w.mean, st.mean);
    w.median = std::max(w.median, st.median);
    w.std = std::max(w.std, st.std);
    w.min = std::max(w.min, st.min);
    w.max = std::max(w.max, st.max);
    w.count += st.count;
  };
  bool outage = false;
  for (const auto& r : runs) outage = outage || outageStats(r).count > 0;
  for (const auto& r : runs) {
    for (const auto& e : r.table) add(e.label, e.stats);
    add("rows", rowStats(r));
    if (outage) add("outage", outageStats(r));
  }
  return out;
}

}  // namespace eval
}  // namespace cotton_rover
