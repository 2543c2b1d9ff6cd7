#pragma once
/// @file detector_config.h
/// Everything in config/boll_detector.yaml: the perception core's parameters (detector/,
/// stereo/, tracker/) and the boll_detector node's own keys (frames, TF, debug image).
#include <algorithm>
#include <string>
#include <vector>

#include "cotton_rover/common/params.h"
#include "cotton_rover/perception/boll_perception.h"

namespace cotton_rover {
namespace perception {

struct BollDetectorConfig {
  BollPerceptionParams perception;
  std::string target_frame = "manipulator_link";  ///< frame of the published positions
  std::string odom_frame = "odom";                ///< frame the tracker associates in
  double tf_timeout = 0.1;                        ///< [s] wait for the frame's transforms
  bool publish_debug_image = true;                ///< bolls/debug_image (drawn when subscribed)

  template <class V>
  void visit(V& v) {
    perception.visit(v);
    v.text("target_frame", target_frame, {}, "frame of the published boll positions (the manipulator's)");
    v.text("odom_frame", odom_frame, {}, "continuous frame the tracker associates bolls in (REP-105 odom)");
    v.number("tf_timeout", tf_timeout, 0.0, 5.0, "s", "wait this long for the transforms at the frame's stamp");
    v.flag("publish_debug_image", publish_debug_image, "publish bolls/debug_image (drawn only when subscribed)");
  }
  std::vector<std::string> validate() const {
    std::vector<std::string> e = common::validateParams(*this);
    for (const auto& m : perception.validate())
      if (std::find(e.begin(), e.end(), m) == e.end()) e.push_back(m);
    return e;
  }
  /// Model paths relative to `package_dir` (absolute paths are kept).
  void resolvePaths(const std::string& package_dir) {
    perception.detector = resolveModelPaths(perception.detector, package_dir);
  }
};

}  // namespace perception
}  // namespace cotton_rover
