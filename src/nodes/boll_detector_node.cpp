// boll_detector: YOLOv3-family detection on the left image, 3-D boll positions from the stereo
// pair, tracking in the odom frame (one id per real boll), published in the manipulator's frame.
// Core: cotton_rover::perception::BollPerception (ROS-free); this node only moves messages.
//
// Subscribes: camera/left/image_raw, camera/left/camera_info, camera/right/image_raw,
//   camera/right/camera_info (synchronised on exact stamps).
// Publishes: bolls/detections (BollDetectionArray, header.frame_id = target_frame),
//   bolls/debug_image (boxes, ids, depth; the nearest boll to the nozzle highlighted), /diagnostics.
// TF: target_frame <- left optical and odom_frame <- left optical at the image stamp.
// Parameters: config/boll_detector.yaml (struct cotton_rover::perception::BollDetectorConfig).
#include <cv_bridge/cv_bridge.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/publisher.h>
#include <image_transport/image_transport.h>
#include <image_transport/subscriber_filter.h>
#include <message_filters/subscriber.h>
#include <message_filters/time_synchronizer.h>
#include <ros/package.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <chrono>
#include <memory>
#include <string>

#include "cotton_rover/perception/detector_config.h"
#include "perception_conversions.h"
#include "ros_params.h"

namespace cp = cotton_rover::perception;
using sensor_msgs::CameraInfo;
using sensor_msgs::Image;

namespace {

class BollDetectorNode {
 public:
  BollDetectorNode(ros::NodeHandle& nh, const cp::BollDetectorConfig& cfg,
                   std::unique_ptr<cp::BollPerception> perception)
      : cfg_(cfg),
        perception_(std::move(perception)),
        it_(nh),
        left_sub_(it_, "camera/left/image_raw", 2),
        right_sub_(it_, "camera/right/image_raw", 2),
        left_info_sub_(nh, "camera/left/camera_info", 2),
        right_info_sub_(nh, "camera/right/camera_info", 2),
        sync_(left_sub_, left_info_sub_, right_sub_, right_info_sub_, 5),
        tf_listener_(tf_buffer_) {
    detections_pub_ = nh.advertise<cotton_rover::BollDetectionArray>("bolls/detections", 5);
    if (cfg_.publish_debug_image) debug_pub_ = it_.advertise("bolls/debug_image", 1);
    sync_.registerCallback(&BollDetectorNode::onFrame, this);
    updater_.setHardwareID("stereo camera");
    updater_.add("boll detector", this, &BollDetectorNode::diagnose);
    rate_status_ = std::make_unique<diagnostic_updater::FrequencyStatus>(
        diagnostic_updater::FrequencyStatusParam(&min_rate_, &max_rate_, 0.2, 10));
    updater_.add(*rate_status_);
    diag_timer_ = nh.createTimer(ros::Duration(1.0), [this](const ros::TimerEvent&) { updater_.update(); });
  }

 private:
  void onFrame(const Image::ConstPtr& left, const CameraInfo::ConstPtr& left_info,
               const Image::ConstPtr& right, const CameraInfo::ConstPtr& right_info) {
    const double stamp = left->header.stamp.toSec();
    if (stamp <= last_stamp_) {
      reject("frame stamp " + std::to_string(stamp) + " not after the previous one");
      return;
    }
    cp::StereoCamera cam;
    std::string why;
    if (!cotton_rover::nodes::stereoCameraFromInfo(*left_info, *right_info, cam, why)) {
      reject("camera_info: " + why);
      return;
    }
    cv_bridge::CvImageConstPtr l, r;
    try {
      l = cv_bridge::toCvShare(left, "bgr8");
      r = cv_bridge::toCvShare(right, "bgr8");
    } catch (const cv_bridge::Exception& e) {
      reject(std::string("image conversion: ") + e.what());
      return;
    }
    if (l->image.empty() || r->image.size() != l->image.size() ||
        l->image.cols != cam.width || l->image.rows != cam.height) {
      reject("left/right image sizes differ from each other or from camera_info");
      return;
    }
    Eigen::Isometry3d target_from_cam, odom_from_cam;
    try {
      const ros::Duration timeout(cfg_.tf_timeout);
      target_from_cam = cotton_rover::nodes::toIsometry(tf_buffer_.lookupTransform(
          cfg_.target_frame, left->header.frame_id, left->header.stamp, timeout));
      odom_from_cam = cotton_rover::nodes::toIsometry(tf_buffer_.lookupTransform(
          cfg_.odom_frame, left->header.frame_id, left->header.stamp, timeout));
    } catch (const tf2::TransformException& e) {
      reject(std::string("TF: ") + e.what());
      return;
    }
    last_stamp_ = stamp;
    const auto t0 = std::chrono::steady_clock::now();
    cp::FrameResult result;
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
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cotton_rover::BollDetectionArray msg;
    if (!cotton_rover::nodes::toMsg(result, *left, cfg_.target_frame, seconds, msg)) {
      reject("non-finite detection output dropped");
      return;
    }
    detections_pub_.publish(msg);
    rate_status_->tick();
    ++frames_;
    last_count_ = msg.detections.size();
    last_seconds_ = seconds;
    problem_.clear();
    if (cfg_.publish_debug_image && debug_pub_.getNumSubscribers() > 0) {
      const int nearest = cp::nearestIndex(result, Eigen::Vector3d::Zero());
      cv_bridge::CvImage out(left->header, "bgr8", cp::drawDetections(l->image, result, nearest));
      debug_pub_.publish(out.toImageMsg());
    }
  }

  void reject(const std::string& why) {
    ++rejected_;
    problem_ = why;
    ROS_WARN_THROTTLE(5.0, "boll_detector: frame rejected: %s", why.c_str());
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& s) {
    if (!problem_.empty())
      s.summary(diagnostic_msgs::DiagnosticStatus::WARN, problem_);
    else if (frames_ == 0)
      s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no stereo frame processed yet");
    else
      s.summary(diagnostic_msgs::DiagnosticStatus::OK, "detecting");
    s.add("frames processed", frames_);
    s.add("frames rejected", rejected_);
    s.add("detections in the last frame", last_count_);
    s.add("processing time of the last frame [s]", last_seconds_);
    s.add("OpenCV DNN backend/target", perception_->detector()->backendDescription());
  }

  cp::BollDetectorConfig cfg_;
  std::unique_ptr<cp::BollPerception> perception_;
  image_transport::ImageTransport it_;
  image_transport::SubscriberFilter left_sub_, right_sub_;
  message_filters::Subscriber<CameraInfo> left_info_sub_, right_info_sub_;
  message_filters::TimeSynchronizer<Image, CameraInfo, Image, CameraInfo> sync_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  ros::Publisher detections_pub_;
  image_transport::Publisher debug_pub_;
  diagnostic_updater::Updater updater_;
  double min_rate_ = 2.0, max_rate_ = 100.0;
  std::unique_ptr<diagnostic_updater::FrequencyStatus> rate_status_;
  ros::Timer diag_timer_;
  double last_stamp_ = -1.0;
  size_t frames_ = 0, rejected_ = 0, last_count_ = 0;
  double last_seconds_ = 0.0;
  std::string problem_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "boll_detector");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  cp::BollDetectorConfig cfg;
  if (!cotton_rover::nodes::loadParamsOrComplain(pnh, cfg)) return 1;
  cfg.resolvePaths(ros::package::getPath("cotton_rover"));
  std::unique_ptr<cp::BollPerception> perception;
  try {
    perception = std::make_unique<cp::BollPerception>(cfg.perception);
  } catch (const std::exception& e) {
    ROS_FATAL("boll_detector: cannot load the model: %s", e.what());
    return 1;
  }
  const std::string backend = perception->detector()->backendDescription();
  ROS_INFO("boll_detector: model %s (%s), confidence %g, OpenCV DNN %s, positions in %s, tracking in %s",
           cfg.perception.detector.model_cfg.c_str(), cfg.perception.detector.model_weights.c_str(),
           cfg.perception.detector.confidence_threshold, backend.c_str(), cfg.target_frame.c_str(),
           cfg.odom_frame.c_str());
  const bool cpu_fallback = backend.find("not available") != std::string::npos;  // CUDA asked, not built
  if (cpu_fallback) ROS_WARN("boll_detector: %s", backend.c_str());
  // The field config's fused passes are meant for a GPU: on a CPU they take seconds a frame.
  const size_t passes = perception->detector()->passes().size();
  if (passes > 1 && (cfg.perception.detector.target == "cpu" || cpu_fallback))
    ROS_WARN("boll_detector: %zu passes a frame (%s) on the CPU: expect seconds per frame with the field model "
             "(2.8 s on one core of a 2-core x86 machine); without CUDA run config/boll_detector.yaml (the fast "
             "model) or set detector/flip_pass false and detector/extra_input_widths [] "
             "(docs/detection_training.md)",
             passes, perception->detector()->passesDescription().c_str());
  BollDetectorNode node(nh, cfg, std::move(perception));
  ros::spin();
  return 0;
}
