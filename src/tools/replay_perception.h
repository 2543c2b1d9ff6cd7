#pragma once
// replay_bag --stack perception: the boll_detector node's core (perception::BollPerception) over
// a bag's stereo pairs, with the camera transforms from the bag's /tf and /tf_static.
#include <rosbag/message_instance.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <tf2/buffer_core.h>

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "cotton_rover/BollDetectionArray.h"
#include "cotton_rover/perception/detector_config.h"
#include "replay_output.h"

namespace cotton_rover {
namespace replay {

/// Image topics of the stereo pair.
struct StereoTopics {
  std::string left, right, left_info = "/camera/left/camera_info",
                           right_info = "/camera/right/camera_info";
};

/// The raw pair when the bag has it, else the throttled pair; `left`/`right` (non-empty)
/// override.  False with a reason when the bag has neither.
bool chooseStereoTopics(const std::set<std::string>& bag_topics, const std::string& left,
                        const std::string& right, StereoTopics& out, std::string& why);

/// The boll_detector node without ROS.  Feed the transforms and camera_info first (addTf,
/// addInfo: the whole bag, so that every frame finds its transforms as the node would after
/// waiting tf_timeout), then the images in bag order: a pair (equal header stamps) goes to the
/// core as soon as both halves are in; /bolls/detections as the node converts it, except
/// inference_time = 0 (a wall-clock figure would make the output differ from run to run).
class PerceptionStack {
 public:
  /// Loads the model (paths resolved against the package); throws std::runtime_error.
  PerceptionStack(const perception::BollDetectorConfig& config, const StereoTopics& topics,
                  OutputBag& out);

  const StereoTopics& topics() const { return topics_; }
  /// One /tf or /tf_static message (bag message); false when it is neither.
  bool addTf(const rosbag::MessageInstance& m);
  /// A transform from elsewhere (the replayed localization's odom->base_link).
  void addTransform(const geometry_msgs::TransformStamped& t) { tf_.setTransform(t, "replay"); }
  /// One camera_info message; false when on neither info topic.
  bool addInfo(const rosbag::MessageInstance& m);
  /// One image; false when on neither image topic.
  bool addImage(const rosbag::MessageInstance& m);

  long frames() const { return frames_; }        ///< pairs processed
  long rejected() const { return rejected_; }    ///< pairs rejected (reason in lastProblem())
  long unpaired() const { return unpaired_; }    ///< images whose other half never came
  long detections() const { return detections_; }
  const std::string& lastProblem() const { return problem_; }

  /// Set: the bag's own odom_frame -> base_link transforms are ignored (addTransform() gives
  /// the replayed ones).
  bool replace_odom_base = false;
  /// Optional: each /bolls/detections written.
  std::function<void(const cotton_rover::BollDetectionArray&)> on_detections;

 private:
  void process(const sensor_msgs::Image& left, const sensor_msgs::Image& right);
  void reject(const std::string& why);
  /// camera_info of `stamp_ns`: the one with the same stamp, else the latest before it.
  const sensor_msgs::CameraInfo* infoAt(const std::map<uint64_t, sensor_msgs::CameraInfo>& infos,
                                        uint64_t stamp_ns) const;

  perception::BollDetectorConfig config_;
  std::unique_ptr<perception::BollPerception> perception_;
  StereoTopics topics_;
  OutputBag& out_;
  tf2::BufferCore tf_;
  std::map<uint64_t, sensor_msgs::CameraInfo> left_info_, right_info_;
  std::map<uint64_t, std::pair<sensor_msgs::Image::ConstPtr, sensor_msgs::Image::ConstPtr>> pending_;
  double last_stamp_ = -1.0;
  long frames_ = 0, rejected_ = 0, unpaired_ = 0, detections_ = 0;
  std::string problem_;
};

}  // namespace replay
}  // namespace cotton_rover
