// replay_bag --stack perception: stereo pairs from a bag through BollPerception.
#include "replay_perception.h"

#include <cv_bridge/cv_bridge.h>
#include <tf2/exceptions.h>
#include <tf2_msgs/TFMessage.h>

#include "../nodes/perception_conversions.h"

namespace cotton_rover {
namespace replay {

namespace {
constexpr size_t kMaxPending = 20;  // half pairs kept waiting for their other image
constexpr double kTfCache = 1e6;    // [s]: the whole bag's transforms stay in the buffer
}  // namespace

bool chooseStereoTopics(const std::set<std::string>& bag_topics, const std::string& left,
                        const std::string& right, StereoTopics& out, std::string& why) {
  const bool raw = bag_topics.count("/camera/left/image_raw") && bag_topics.count("/camera/right/image_raw");
  const bool throttled = bag_topics.count("/camera/left/image_throttled") &&
                         bag_topics.count("/camera/right/image_throttled");
  const std::string kind = raw ? "image_raw" : "image_throttled";
  out.left = !left.empty() ? left : "/camera/left/" + kind;
  out.right = !right.empty() ? right : "/camera/right/" + kind;
  for (const std::string* t : {&out.left, &out.right, &out.left_info, &out.right_info}) {
    if (!bag_topics.count(*t)) {
      why = "no " + *t + " in the bag" +
            (left.empty() && !raw && !throttled
                 ? " (neither /camera/*/image_raw nor /camera/*/image_throttled: recorded with "
                   "images:=none?)"
                 : "");
      return false;
    }
  }
  return true;
}

PerceptionStack::PerceptionStack(const perception::BollDetectorConfig& config,
                                 const StereoTopics& topics, OutputBag& out)
    : config_(config),
      perception_(std::make_unique<perception::BollPerception>(config.perception)),
      topics_(topics),
      out_(out),
      tf_(ros::Duration(kTfCache)) {}

bool PerceptionStack::addTf(const rosbag::MessageInstance& m) {
  const bool is_static = m.getTopic() == "/tf_static";
  if (!is_static && m.getTopic() != "/tf") return false;
  auto msg = m.instantiate<tf2_msgs::TFMessage>();
  if (!msg) return false;
  for (const auto& t : msg->transforms) {
    if (replace_odom_base && t.header.frame_id == config_.odom_frame && t.child_frame_id == "base_link")
      continue;
    tf_.setTransform(t, "bag", is_static);
  }
  return true;
}

bool PerceptionStack::addInfo(const rosbag::MessageInstance& m) {
  const bool left = m.getTopic() == topics_.left_info;
  if (!left && m.getTopic() != topics_.right_info) return false;
  auto msg = m.instantiate<sensor_msgs::CameraInfo>();
  if (!msg) return false;
  (left ? left_info_ : right_info_)[msg->header.stamp.toNSec()] = *msg;
  return true;
}

bool PerceptionStack::addImage(const rosbag::MessageInstance& m) {
  const bool left = m.getTopic() == topics_.left;
  if (!left && m.getTopic() != topics_.right) return false;
  sensor_msgs::Image::ConstPtr msg = m.instantiate<sensor_msgs::Image>();
  if (!msg) return false;
  auto& pair = pending_[msg->header.stamp.toNSec()];
  (left ? pair.first : pair.second) = msg;
  if (pair.first && pair.second) {
    const auto l = pair.first, r = pair.second;
    pending_.erase(msg->header.stamp.toNSec());
    process(*l, *r);
  }
  while (pending_.size() > kMaxPending) {  // the oldest half pair will not be completed
    pending_.erase(pending_.begin());
    ++unpaired_;
  }
  return true;
}

const sensor_msgs::CameraInfo* PerceptionStack::infoAt(
    const std::map<uint64_t, sensor_msgs::CameraInfo>& infos, uint64_t stamp_ns) const {
  auto it = infos.upper_bound(stamp_ns);
  if (it == infos.begin()) return nullptr;
  return &std::prev(it)->second;
}

void PerceptionStack::reject(const std::string& why) {
  ++rejected_;
  problem_ = why;
}

// The node's onFrame(), with TF lookups in the preloaded buffer.
void PerceptionStack::process(const sensor_msgs::Image& left, const sensor_msgs::Image& right) {
  const double stamp = left.header.stamp.toSec();
  if (stamp <= last_stamp_) {
    reject("frame stamp " + std::to_string(stamp) + " not after the previous one");
    return;
  }
  const uint64_t ns = left.header.stamp.toNSec();
  const sensor_msgs::CameraInfo* li = infoAt(left_info_, ns);
  const sensor_msgs::CameraInfo* ri = infoAt(right_info_, ns);
  if (!li || !ri) {
    reject("no camera_info at or before the frame");
    return;
  }
  perception::StereoCamera cam;
  std::string why;
  if (!nodes::stereoCameraFromInfo(*li, *ri, cam, why)) {
    reject("camera_info: " + why);
    return;
  }
  cv_bridge::CvImageConstPtr l, r;
  try {
    l = cv_bridge::toCvCopy(left, "bgr8");
    r = cv_bridge::toCvCopy(right, "bgr8");
  } catch (const std::exception& e) {
    reject(std::string("image conversion: ") + e.what());
    return;
  }
  if (l->image.empty() || r->image.size() != l->image.size() || l->image.cols != cam.width ||
      l->image.rows != cam.height) {
    reject("left/right image sizes differ from each other or from camera_info");
    return;
  }
  Eigen::Isometry3d target_from_cam, odom_from_cam;
  try {
    target_from_cam = nodes::toIsometry(
        tf_.lookupTransform(config_.target_frame, left.header.frame_id, left.header.stamp));
    odom_from_cam = nodes::toIsometry(
        tf_.lookupTransform(config_.odom_frame, left.header.frame_id, left.header.stamp));
  } catch (const tf2::TransformException& e) {
    reject(std::string("TF: ") + e.what());
    return;
  }
  last_stamp_ = stamp;
  perception::FrameResult result;
  try {
    result = perception_->process(stamp, l->image, r->image, cam, odom_from_cam, target_from_cam);
  } catch (const std::exception& e) {
    reject(std::string("perception: ") + e.what());
    return;
  }
  if (!result.ok) {
    reject("perception: " + result.error);
    return;
  }
  cotton_rover::BollDetectionArray msg;
  if (!nodes::toMsg(result, left, config_.target_frame, 0.0, msg)) {
    reject("non-finite detection output dropped");
    return;
  }
  out_.write("/bolls/detections", msg.header.stamp, msg);
  if (on_detections) on_detections(msg);
  ++frames_;
  detections_ += static_cast<long>(msg.detections.size());
}

}  // namespace replay
}  // namespace cotton_rover
