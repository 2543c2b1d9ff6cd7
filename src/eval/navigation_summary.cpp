// Figures over navigation runs (see navigation_summary.h).
#include "cotton_rover/eval/navigation_summary.h"

#include <algorithm>
#include <cmath>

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
