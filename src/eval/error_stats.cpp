// Path-error statistics in the layout of the paper's Table 2 (see error_stats.h).
#include "cotton_rover/eval/error_stats.h"

#include "cotton_rover/control/pure_pursuit.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdio>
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

PathErrorTracker::PathErrorTracker(std::shared_ptr<const control::Path> path,
                                   double acquire_heading)
    : path_(std::move(path)), acquire_heading_(acquire_heading) {}

PathErrorTracker::Where PathErrorTracker::add(double time, const common::Pose2D& pose,
                                              ErrorSample& out) {
  const Eigen::Vector2d p(pose.x, pose.y);
  const control::ClosestPoint c =
      acquired_ ? control::closestPoint(*path_, p, s_last_ - 1.0, s_last_ + 3.0)
                : control::closestPoint(*path_, p, -1e12, 1e12, pose.yaw, acquire_heading_);
  if (!c.found) return Where::kNotFound;
  acquired_ = true;
  s_last_ = c.s;
  out.time = time;
  out.x = pose.x;
  out.y = pose.y;
  out.along = c.s;
  out.global_error = distanceToPath(*path_, p);
  out.error = std::max(out.global_error, std::fabs(c.cross_track));
  const auto& point = path_->point(path_->segmentAt(std::clamp(c.s, 0.0, path_->length())));
  out.segment_index = point.segment_index;
  out.segment_type = point.segment_type;
  if (c.s < 0.0) return Where::kBeforeStart;
  if (c.s > path_->length()) return Where::kAfterEnd;
  return Where::kOnPath;
}

const std::vector<SegmentStats>& paperTable2() {
  auto entry = [](const char* label, double mean, double median, double std, double min,
                  double max) {
    SegmentStats s;
    s.label = label;
    s.stats.mean = mean;
    s.stats.median = median;
    s.stats.std = std;
    s.stats.min = min;
    s.stats.max = max;
    return s;
  };
  static const std::vector<SegmentStats> table{
      entry("overall", 0.189, 0.172, 0.137, 0.001, 0.986),
      entry("row_1", 0.141, 0.138, 0.082, 0.001, 0.419),
      entry("turn_1", 0.233, 0.180, 0.215, 0.002, 0.986),
      entry("row_2", 0.194, 0.193, 0.075, 0.002, 0.450),
  };
  return table;
}

std::string columnTitle(const std::string& label) {
  if (label == "overall") return "Overall";
  if (label == "row_1") return "1st Row";
  if (label == "row_2") return "2nd Row";
  if (label == "turn_1") return "Turning";
  return label;
}

std::string formatTable2(const std::vector<SegmentStats>& table) {
  std::string out;
  char buf[64];
  auto add = [&out, &buf](const char* fmt, auto... args) {
    std::snprintf(buf, sizeof(buf), fmt, args...);
    out += buf;
  };
  add("%-9s", "(metres)");
  for (const auto& e : table) add(" %9s", columnTitle(e.label).c_str());
  out += "   | paper:";
  for (const auto& e : paperTable2()) add(" %9s", columnTitle(e.label).c_str());
  out += "\n";
  const char* names[] = {"Mean", "Median", "Std Dev", "Minimum", "Maximum"};
  for (int k = 0; k < 5; ++k) {
    add("%-9s", names[k]);
    const auto figure = [k](const ErrorStats& s) {
      const double v[] = {s.mean, s.median, s.std, s.min, s.max};
      return v[k];
    };
    for (const auto& e : table) add(" %9.3f", figure(e.stats));
    out += "   |       ";
    for (const auto& e : paperTable2()) add(" %9.3f", figure(e.stats));
    out += "\n";
  }
  add("%-9s", "Samples");
  for (const auto& e : table) add(" %9zu", e.stats.count);
  out += "\n";
  return out;
}

}  // namespace eval
}  // namespace cotton_rover
