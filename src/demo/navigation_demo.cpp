// The demo's navigation table (see navigation_demo.h).
#include "cotton_rover/demo/navigation_demo.h"

#include <cstdio>

namespace cotton_rover {
namespace demo {

NavigationDemo::NavigationDemo(std::shared_ptr<const control::Path> path,
                               const NavigationDemoParams& params)
    : path_(path), params_(params), tracker_(path, params.acquire_heading) {}

void NavigationDemo::addPose(double time, const common::Pose2D& truth) {
  eval::ErrorSample e;
  if (tracker_.add(time, truth, e) == eval::PathErrorTracker::Where::kOnPath)
    samples_.push_back(e);
}

std::vector<eval::SegmentStats> NavigationDemo::table() const {
  return eval::segmentTable(samples_, *path_);
}

double NavigationDemo::rowMean() const {
  std::vector<double> rows;
  for (const auto& s : samples_)
    if (s.segment_type == control::SegmentType::kRow) rows.push_back(s.error);
  return eval::computeStats(rows).mean;
}

bool NavigationDemo::targetsMet() const {
  if (samples_.empty()) return false;
  const auto t = table();
  return rowMean() <= params_.row_mean_target && !t.empty() && t.front().stats.max <= params_.max_target;
}

std::string NavigationDemo::summary(const std::string& outcome) const {
  const auto t = table();
  char buf[512];
  std::string out = "=== cotton_rover demo: navigation over the paper's field ===\n";
  out += "absolute path error [m] of the true base_link (simulator ground truth), the rover\n"
         "steered on the localisation estimate through the serial bridges:\n\n";
  out += eval::formatTable2(t);
  std::snprintf(buf, sizeof(buf),
                "\ntargets: row mean %.3f m (<= %.3f), overall max %.3f m (<= %.3f): %s\n"
                "result: %s\n",
                rowMean(), params_.row_mean_target, t.empty() ? 0.0 : t.front().stats.max,
                params_.max_target, targetsMet() ? "met" : "NOT met", outcome.c_str());
  return out + buf;
}

}  // namespace demo
}  // namespace cotton_rover
