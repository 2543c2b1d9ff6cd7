// Path-error statistics in the layout of the paper's Table 2 (see error_stats.h).
#include "cotton_rover/eval/error_stats.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace cotton_rover {
namespace eval {

ErrorStats computeStats(const std::vector<double>& values) {
  ErrorStats s;
  if (values.empty()) return s;
  std::vector<double> v;
  v.reserve(values.size());
  for (double x : values) v.push_back(std::fabs(x));
  std::sort(v.begin(), v.end());
  s.count = v.size();
  s.min = v.front();
  s.max = v.back();
  const size_t n = v.size();
  s.median = (n % 2 == 1) ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(n);
  double var = 0.0;
  for (double x : v) var += (x - s.mean) * (x - s.mean);
  s.std = std::sqrt(var / static_cast<double>(n));
  return s;
}

namespace {

/// Segment index -> label, numbering rows and turns separately in path order.
std::map<int, std::string> segmentLabels(const control::Path& path) {
  std::map<int, std::string> labels;
  int rows = 0, turns = 0;
  for (const auto& p : path.points()) {
    if (labels.count(p.segment_index)) continue;
    labels[p.segment_index] = p.segment_type == control::SegmentType::kRow
                                  ? "row_" + std::to_string(++rows)
                                  : "turn_" + std::to_string(++turns);
  }
  return labels;
}

}  // namespace

std::string segmentLabel(const control::Path& path, int segment_index) {
  const auto labels = segmentLabels(path);
  const auto it = labels.find(segment_index);
  return it == labels.end() ? std::string() : it->second;
}

std::vector<SegmentStats> segmentTable(const std::vector<ErrorSample>& samples,
                                       const control::Path& path) {
  const auto labels = segmentLabels(path);
  std::vector<double> all;
  std::map<int, std::vector<double>> by_segment;
  for (const auto& s : samples) {
    all.push_back(s.error);
    by_segment[s.segment_index].push_back(s.error);
  }
  std::vector<SegmentStats> table;
  table.push_back({"overall", computeStats(all)});
  for (const auto& [index, label] : labels) {
    const auto it = by_segment.find(index);
    table.push_back({label, computeStats(it == by_segment.end() ? std::vector<double>()
                                                                : it->second)});
  }
  return table;
}

double distanceToPath(const control::Path& path, const Eigen::Vector2d& p) {
  if (path.empty()) return std::numeric_limits<double>::infinity();
  if (path.size() == 1) return (path.position(0) - p).norm();
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::Vector2d a = path.position(i), b = path.position(i + 1);
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (a + t * ab - p).norm());
  }
  return best;
}

}  // namespace eval
}  // namespace cotton_rover
