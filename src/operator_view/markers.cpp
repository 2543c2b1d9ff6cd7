// The operator's rviz view: driven track, nozzle, state text (see markers.h).
#include "cotton_rover/operator_view/markers.h"

#include <cmath>
#include <sstream>

namespace cotton_rover {
namespace operator_view {

bool TrackRecorder::add(const Point3& p) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return false;
  if (!points_.empty()) {
    const Point3& last = points_.back();
    const double d = std::hypot(p.x - last.x, p.y - last.y);
    if (d < params_.track_spacing) return false;
    if (d > params_.max_jump) {  // the map frame moved (a new datum, a localisation reset)
      points_.clear();
      length_ = 0.0;
    } else {
      length_ += d;
    }
  }
  points_.push_back(p);
  if (points_.size() > static_cast<size_t>(params_.max_track_points)) {
    length_ -= std::hypot(points_[1].x - points_[0].x, points_[1].y - points_[0].y);
    points_.erase(points_.begin());
  }
  return true;
}

Point3 nozzlePosition(double horizontal, double vertical) {
  Point3 p;
  p.y = std::isfinite(horizontal) ? -horizontal : 0.0;
  p.z = std::isfinite(vertical) ? vertical : 0.0;
  return p;
}

std::string stateText(const task::HarvestStatus& h) {
  std::ostringstream t;
  t << (h.state.empty() ? "no harvest state" : h.state) << "\n";
  t << (h.estop ? "E-STOP" : h.paused ? "paused" : h.running ? "running" : "not running");
  t << "  picked " << h.bolls_picked << " of " << h.bolls_attempted << " attempted";
  if (h.bolls_failed || h.bolls_dropped || h.bolls_uncertain)
    t << " (" << h.bolls_failed << " failed, " << h.bolls_dropped << " dropped, " << h.bolls_uncertain
      << " uncertain)";
  if (!h.fault.empty()) t << "\nFAULT: " << h.fault;
  return t.str();
}

}  // namespace operator_view
}  // namespace cotton_rover
