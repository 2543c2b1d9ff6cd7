#pragma once
/// @file boll_perception.h
/// The boll_detector node's core: detect bolls in the left image, locate each in 3-D from the
/// stereo pair, express it in the target (manipulator_link) and odom frames, and track it in
/// odom.  Time and transforms are passed in; nothing here reads a clock or does I/O after the
/// model is loaded.  The node times inference itself.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "cotton_rover/common/params.h"
#include "cotton_rover/perception/detector.h"
#include "cotton_rover/perception/motion_triangulator.h"
#include "cotton_rover/perception/stereo.h"
#include "cotton_rover/perception/tracker.h"

namespace cotton_rover {
namespace perception {

/// The core's settings: groups detector/, stereo/, tracker/ of config/boll_detector.yaml (the
/// node adds its own keys: topics, frames, TF timeout).
struct BollPerceptionParams {
  DetectorParams detector;
  StereoParams stereo;
  MotionTriangulationParams motion;
  TrackerParams tracker;

  template <class V>
  void visit(V& v) {
    v.group("detector", detector);
    v.group("stereo", stereo);
    v.group("motion", motion);
    v.group("tracker", tracker);
  }
  std::vector<std::string> validate() const;
};

/// One detected boll of a frame.
struct BollResult {
  cv::Rect2d box;            ///< left image [px]
  float confidence = 0.0f;
  int class_id = 0;
  bool stereo_valid = false;
  double disparity = 0.0;    ///< [px]
  double stereo_score = 0.0;  ///< ZNCC at the match
  std::string stereo_reason;  ///< why stereo failed ("" when valid)
  /// The position is from the left camera's motion (MotionTriangulator: stereo_valid is then true,
  /// stereo_reason keeps the pair's failure), not from the stereo pair.
  bool triangulated = false;
  Eigen::Vector3d position_optical = Eigen::Vector3d::Zero();  ///< left optical frame [m]
  Eigen::Vector3d position_target = Eigen::Vector3d::Zero();   ///< target frame [m]
  Eigen::Vector3d position_odom = Eigen::Vector3d::Zero();     ///< odom [m]
  Eigen::Matrix3d covariance_target = Eigen::Matrix3d::Zero();  ///< target frame [m^2]
  uint32_t track_id = 0;     ///< 0 = tentative or not tracked
  uint32_t times_seen = 0;   ///< frames the track has been seen in (0 = not tracked)
};

/// Result of one frame.
struct FrameResult {
  double stamp = 0.0;
  bool ok = false;       ///< false: the frame was rejected (see error); bolls is empty
  std::string error;
  cv::Size image_size;
  std::vector<BollResult> bolls;  ///< detector order (best confidence first)
};

/// Detector + stereo + tracker.
class BollPerception {
 public:
  /// Loads the detector from params.detector (paths as given: resolve them first with
  /// resolveModelPaths()); throws std::runtime_error when the model or the params are bad.
  explicit BollPerception(const BollPerceptionParams& params);
  /// With a given detector (may be null: then only processDetections() works).
  BollPerception(const BollPerceptionParams& params, std::shared_ptr<Detector> detector);

  /// Detect in `left`, then processDetections().
  FrameResult process(double stamp, const cv::Mat& left, const cv::Mat& right,
                      const StereoCamera& cam, const Eigen::Isometry3d& odom_from_left_optical,
                      const Eigen::Isometry3d& target_from_left_optical);

  /// Everything after detection, for given boxes (tests, evaluation with ground-truth boxes).
  /// Rejects (ok = false): stamps older than the previous frame's, empty or mismatched images,
  /// an invalid camera, non-finite transforms.
  FrameResult processDetections(double stamp, const std::vector<Detection>& detections,
                                const cv::Mat& left, const cv::Mat& right, const StereoCamera& cam,
                                const Eigen::Isometry3d& odom_from_left_optical,
                                const Eigen::Isometry3d& target_from_left_optical);

  BollTracker& tracker() { return tracker_; }
  const BollTracker& tracker() const { return tracker_; }
  Detector* detector() { return detector_.get(); }
  const StereoLocator& stereo() const { return stereo_; }
  const BollPerceptionParams& params() const { return params_; }

 private:
  BollPerceptionParams params_;
  std::shared_ptr<Detector> detector_;
  StereoLocator stereo_;
  MotionTriangulator motion_;
  BollTracker tracker_;
  double last_stamp_ = -1e300;
};

/// Debug image: every box (pink), its track id and depth; `highlight_index` (the boll to pick,
/// -1 = none) in blue and thicker, as in the seed paper's Fig. 6.  Empty when `left` is empty.
cv::Mat drawDetections(const cv::Mat& left, const FrameResult& result, int highlight_index);

/// Index of the stereo-valid boll nearest to `point_in_target` (target frame), -1 when none.
int nearestIndex(const FrameResult& result, const Eigen::Vector3d& point_in_target);

}  // namespace perception
}  // namespace cotton_rover
