// path_recorder: records the rover's pose while it is driven by hand (teach), decimated by
// distance, with lat/lon/alt from the GPS fix when one is fresh, and saves a path file
// (docs/steering.md) on the ~save service and at shutdown.  Core: control::PathRecorder.
//
// Subscribes: <pose_topic> (nav_msgs/Odometry, base_link in map), <fix_topic>
//   (sensor_msgs/NavSatFix, optional).
// Services: ~save (std_srvs/Trigger): write the file now (recording continues);
//   ~headland (std_srvs/SetBool): true = the following points are a headland turn, false = a row.
// Parameters: config/path_recorder.yaml (struct cotton_rover::control::PathRecorderConfig).
#include <ros/ros.h>
#include <sensor_msgs/NavSatFix.h>
#include <std_srvs/SetBool.h>
#include <std_srvs/Trigger.h>

#include <atomic>
#include <csignal>
#include <cmath>

#include "cotton_rover/common/articulated_kinematics.h"
#include "cotton_rover/control/path.h"
#include "navigation_conversions.h"
#include "ros_params.h"

namespace cc = cotton_rover::control;

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }

const char* resultName(cc::PathRecorder::Result r) {
  switch (r) {
    case cc::PathRecorder::Result::kKept: return "kept";
    case cc::PathRecorder::Result::kTooClose: return "too close";
    case cc::PathRecorder::Result::kNotFinite: return "not finite";
    case cc::PathRecorder::Result::kTimeNotIncreasing: return "time not increasing";
    case cc::PathRecorder::Result::kJump: return "jump larger than max_jump";
  }
  return "?";
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "path_recorder", ros::init_options::NoSigintHandler);
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  cc::PathRecorderConfig cfg;
  if (!cotton_rover::nodes::loadParamsOrComplain(pnh, cfg)) return 1;

  cc::PathRecorder recorder(cfg.recorder);
  sensor_msgs::NavSatFix fix;
  bool have_fix = false;
  unsigned long rejected = 0;

  auto save = [&](std::string& message) {
    cc::PathRecorder copy = recorder;
    copy.finish();
    cc::Path path = copy.path();
    if (path.size() < 2) {
      message = "nothing to save: " + std::to_string(path.size()) + " point(s) recorded";
      return false;
    }
    path.metadata["frame"] = cfg.frame_id;
    path.metadata["source"] = "recorded by path_recorder from " + cfg.pose_topic;
    const auto problems = cc::validatePath(path, cotton_rover::common::ArticulatedGeometry(),
                                           cc::PathCheckParams());
    try {
      cc::savePath(cfg.output_file, path);
    } catch (const std::exception& e) {
      message = e.what();
      return false;
    }
    message = "saved " + std::to_string(path.size()) + " points (" +
              std::to_string(path.length()) + " m) to " + cfg.output_file;
    if (!problems.empty())
      message += "; it does not validate yet (" + std::to_string(problems.size()) +
                 " problem(s), first: " + problems.front() + ")";
    return true;
  };

  ros::Subscriber fix_sub = nh.subscribe<sensor_msgs::NavSatFix>(
      cfg.fix_topic, 10, [&](const sensor_msgs::NavSatFix::ConstPtr& m) {
        fix = *m;
        have_fix = m->status.status >= sensor_msgs::NavSatStatus::STATUS_FIX;
      });
  ros::Subscriber pose_sub = nh.subscribe<nav_msgs::Odometry>(
      cfg.pose_topic, 50, [&](const nav_msgs::Odometry::ConstPtr& m) {
        if (!m->header.frame_id.empty() && m->header.frame_id != cfg.frame_id) {
          ROS_WARN_THROTTLE(5.0, "path_recorder: pose in frame '%s', expected '%s': ignored",
                            m->header.frame_id.c_str(), cfg.frame_id.c_str());
          return;
        }
        cotton_rover::common::Pose2D pose;
        cotton_rover::nodes::poseFromOdometry(*m, pose);
        const double t = m->header.stamp.isZero() ? ros::Time::now().toSec() : m->header.stamp.toSec();
        double lat = NAN, lon = NAN, alt = NAN;
        if (have_fix && std::fabs(fix.header.stamp.toSec() - t) <= cfg.fix_timeout) {
          lat = fix.latitude;
          lon = fix.longitude;
          alt = fix.altitude;
        }
        const auto r = recorder.addPose(t, pose.x, pose.y, lat, lon, alt);
        if (r == cc::PathRecorder::Result::kNotFinite || r == cc::PathRecorder::Result::kJump ||
            r == cc::PathRecorder::Result::kTimeNotIncreasing) {
          ++rejected;
          ROS_WARN_THROTTLE(2.0, "path_recorder: pose rejected (%s); %lu rejected so far",
                            resultName(r), rejected);
        }
      });
  ros::ServiceServer save_srv = pnh.advertiseService<std_srvs::Trigger::Request,
                                                     std_srvs::Trigger::Response>(
      "save", [&](std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
        res.success = save(res.message);
        if (res.success)
          ROS_INFO("path_recorder: %s", res.message.c_str());
        else
          ROS_WARN("path_recorder: %s", res.message.c_str());
        return true;
      });
  ros::ServiceServer segment_srv = pnh.advertiseService<std_srvs::SetBool::Request,
                                                        std_srvs::SetBool::Response>(
      "headland", [&](std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
        recorder.setSegment(req.data ? cc::SegmentType::kHeadland : cc::SegmentType::kRow);
        res.success = true;
        res.message = req.data ? "recording a headland turn" : "recording a row";
        ROS_INFO("path_recorder: %s", res.message.c_str());
        return true;
      });
  ROS_INFO("path_recorder: recording %s (fixes from %s) every %.2f m into %s",
           cfg.pose_topic.c_str(), cfg.fix_topic.c_str(), cfg.recorder.min_spacing,
           cfg.output_file.c_str());

  ros::AsyncSpinner spinner(1);
  spinner.start();
  while (!g_stop && ros::ok()) ros::WallDuration(0.05).sleep();
  spinner.stop();
  std::string message;
  if (save(message))
    ROS_INFO("path_recorder: at shutdown: %s", message.c_str());
  else
    ROS_WARN("path_recorder: at shutdown: %s", message.c_str());
  ros::shutdown();
  return 0;
}
