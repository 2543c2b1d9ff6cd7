#pragma once
/// @file navigation_demo.h
/// The demo's navigation part: while the navigation node follows the paper-field path, collect
/// the true pose's path error and print the paper's Table 2 with ours beside it.

#include <memory>
#include <string>
#include <vector>

#include "cotton_rover/common/articulated_kinematics.h"
#include "cotton_rover/common/params.h"
#include "cotton_rover/control/path.h"
#include "cotton_rover/eval/error_stats.h"

namespace cotton_rover {
namespace demo {

struct NavigationDemoParams {
  double timeout = 900.0;         ///< give up after this much sim time [s]
  double row_mean_target = 0.05;  ///< issue 6: mean absolute error on the rows [m]
  double max_target = 0.25;       ///< issue 6: overall maximum absolute error [m]
  double acquire_heading = 1.0;   ///< heading tolerance for the first closest point [rad]
  double settle_time = 3.0;       ///< pose flowing this long before FOLLOW (filters settle) [s]

  template <class V>
  void visit(V& v) {
    v.number("timeout", timeout, 10.0, 36000.0, "s", "demo time limit (sim time)");
    v.number("row_mean_target", row_mean_target, 0.001, 5.0, "m", "row mean target");
    v.number("max_target", max_target, 0.001, 10.0, "m", "overall max target");
    v.number("acquire_heading", acquire_heading, 0.1, 3.2, "rad", "first closest point");
    v.number("settle_time", settle_time, 0.0, 60.0, "s", "pose flowing before FOLLOW");
  }
  std::vector<std::string> validate() const { return common::validateParams(*this); }
};

class NavigationDemo {
 public:
  NavigationDemo(std::shared_ptr<const control::Path> path, const NavigationDemoParams& params);

  /// A true base_link pose (ground truth) at `time` [s].
  void addPose(double time, const common::Pose2D& truth);

  /// Table 2 of what was collected, overall and per segment.
  std::vector<eval::SegmentStats> table() const;
  /// Mean over every row sample [m].
  double rowMean() const;
  /// Both targets met (needs samples on the path).
  bool targetsMet() const;
  /// Printable summary: the table beside the paper's, the targets, `outcome`.
  std::string summary(const std::string& outcome) const;
  size_t samples() const { return samples_.size(); }

 private:
  std::shared_ptr<const control::Path> path_;
  NavigationDemoParams params_;
  eval::PathErrorTracker tracker_;
  std::vector<eval::ErrorSample> samples_;
};

}  // namespace demo
}  // namespace cotton_rover
