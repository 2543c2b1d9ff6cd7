// preflight: watches every sensor, the serial links, TF, the path, the disk and the clock for
// `window` seconds, then prints one table (OK / WARN / FAIL per check with the measured value)
// and publishes it.  The checks are cotton_rover::preflight (ROS-free); this node gathers inputs.
//
// Subscribes: the topics of config/preflight.yaml (IMUs, /gps/fix, the stereo pair and its
//   camera_info, drive/status, manipulator/status), gps/time_reference, <pose_topic>, TF.
// Publishes (latched): preflight/report (diagnostic_msgs/DiagnosticArray: a "preflight" summary
//   whose message is the reason of any FAIL, then one status per check), preflight/ok
//   (std_msgs/Bool: no check FAILed).  The harvest node with wait_for_preflight refuses to start
//   until preflight/ok is true.
// Parameters: config/preflight.yaml (struct cotton_rover::preflight::PreflightParams); the path
//   is the navigation node's (its parameters under navigation_ns).
#include <cotton_rover/DriveStatus.h>
#include <cotton_rover/ManipulatorStatus.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <nav_msgs/Odometry.h>
#include <ros/package.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <sensor_msgs/TimeReference.h>
#include <std_msgs/Bool.h>
#include <tf2_ros/transform_listener.h>

#include <cmath>
#include <map>
#include <memory>

#include "cotton_rover/control/navigator.h"
#include "cotton_rover/preflight/preflight.h"
#include "cotton_rover/protocol/frame.h"
#include "ros_params.h"

namespace cp = cotton_rover::preflight;
namespace cc = cotton_rover::control;

namespace {

class PreflightNode {
 public:
  PreflightNode(ros::NodeHandle& nh, const cp::PreflightParams& p) : params_(p), listener_(tf_) {
    report_pub_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("preflight/report", 1, true);
    ok_pub_ = nh.advertise<std_msgs::Bool>("preflight/ok", 1, true);
    watch<sensor_msgs::Imu>(nh, "imu1", p.imu1);
    watch<sensor_msgs::Imu>(nh, "imu2", p.imu2);
    watch<sensor_msgs::NavSatFix>(nh, "gps", p.gps, [this](const sensor_msgs::NavSatFix& m) {
      gps_status_ = m.status.status;
      if (m.status.status >= 0 && std::isfinite(m.latitude) && std::isfinite(m.longitude)) {
        gps_lat_ = m.latitude;
        gps_lon_ = m.longitude;
        gps_fix_time_ = ros::WallTime::now().toSec();
      }
    });
    watch<sensor_msgs::Image>(nh, "left image", p.left_image);
    watch<sensor_msgs::Image>(nh, "right image", p.right_image);
    watch<sensor_msgs::CameraInfo>(nh, "left camera_info", p.left_info);
    watch<sensor_msgs::CameraInfo>(nh, "right camera_info", p.right_info);
    watch<cotton_rover::DriveStatus>(nh, "drive", p.drive_status, [this](const cotton_rover::DriveStatus& m) {
      drive_link_ = snapshot(m.link, m.faults);
    });
    watch<cotton_rover::ManipulatorStatus>(nh, "manipulator", p.manipulator_status,
                                           [this](const cotton_rover::ManipulatorStatus& m) {
                                             // Not homed (8) is the normal power-up state: the harvest homes first.
                                             manip_link_ = snapshot(m.link, m.faults & ~8u);
                                           });
    subs_.push_back(nh.subscribe<sensor_msgs::TimeReference>(
        "gps/time_reference", 5, [this](const sensor_msgs::TimeReference::ConstPtr& m) {
          const double offset = m->time_ref.toSec() - m->header.stamp.toSec();
          if (std::isfinite(offset)) gps_offset_ = offset;
        }));
    subs_.push_back(nh.subscribe<nav_msgs::Odometry>(p.pose_topic, 5, [this](const nav_msgs::Odometry::ConstPtr& m) {
      const auto& q = m->pose.pose.position;
      if (std::isfinite(q.x) && std::isfinite(q.y)) {
        pose_x_ = q.x;
        pose_y_ = q.y;
        have_pose_ = true;
      }
    }));
    start_ = ros::WallTime::now().toSec();
    timer_ = nh.createWallTimer(ros::WallDuration(p.window), &PreflightNode::evaluate, this);
    ROS_INFO("preflight: watching the rover for %.1f s", p.window);
  }

 private:
  struct Watched {
    std::string name;
    cp::TopicCheckParams params;
    cp::TopicStats stats;
  };

  static cp::LinkSnapshot snapshot(const cotton_rover::LinkStatus& l, uint32_t faults) {
    cp::LinkSnapshot s;
    s.received = true;
    s.state = l.state;
    s.protocol_version = l.protocol_version;
    // The bridge's own FAULT_LINK (32) is the link row's business, not a controller fault.
    s.faults = faults & ~32u;
    return s;
  }

  template <class M>
  void watch(ros::NodeHandle& nh, const std::string& name, const cp::TopicCheckParams& p,
             std::function<void(const M&)> extra = {}) {
    if (!p.enabled) return;
    auto w = std::make_shared<Watched>();
    w->name = name;
    w->params = p;
    watched_.push_back(w);
    subs_.push_back(nh.subscribe<M>(p.topic, 20, [w, extra](const typename M::ConstPtr& m) {
      w->stats.add(ros::WallTime::now().toSec(), m->header.frame_id);
      if (extra) extra(*m);
    }));
  }

  std::vector<cp::CheckResult> runChecks(double window) {
    std::vector<cp::CheckResult> rows;
    for (auto& w : watched_) {
      rows.push_back(cp::checkTopic(w->name, w->params, w->stats, window));
      w->stats = cp::TopicStats();
    }
    if (params_.gps.enabled) rows.push_back(cp::checkGpsFix(gps_status_, params_.require_rtk_fixed));
    gps_status_.reset();
    if (params_.drive_status.enabled) rows.push_back(cp::checkLink("drive", drive_link_, cotton_rover::protocol::kProtocolVersion));
    if (params_.manipulator_status.enabled)
      rows.push_back(cp::checkLink("manipulator", manip_link_, cotton_rover::protocol::kProtocolVersion));
    drive_link_ = manip_link_ = cp::LinkSnapshot();
    for (const auto& frame : params_.tfFrames()) {
      std::string error;
      if (!tf_.canTransform(params_.base_frame, frame, ros::Time(0), &error) && error.empty()) error = "no transform";
      if (error.size() > 100) error = error.substr(0, 97) + "...";
      rows.push_back(cp::checkTransform(params_.base_frame, frame, error));
    }
    pathChecks(rows);
    rows.push_back(cp::checkDiskSpace(params_.recording_dir, params_.min_free_space));
    rows.push_back(cp::checkClock(ros::WallTime::now().toSec(), gps_offset_, params_.min_year, params_.max_clock_offset));
    gps_offset_.reset();
    return rows;
  }

  void pathChecks(std::vector<cp::CheckResult>& rows) {
    cc::NavigationConfig nav;
    cotton_rover::nodes::RosParamReader reader{ros::NodeHandle(params_.navigation_ns)};
    const auto errors = cotton_rover::common::loadParams(reader, nav);
    if (!errors.empty()) {
      rows.push_back({"path", cp::Level::kWarn, "not checked",
                      "no navigation parameters in " + params_.navigation_ns + " (harvest:=false?)"});
      return;
    }
    std::shared_ptr<const cc::Path> path;
    std::string description, error;
    try {
      path = cc::configuredPath(nav, ros::package::getPath("cotton_rover") + "/config", &description);
      if (!path || path->size() < 2) error = "fewer than two points";
    } catch (const std::exception& e) {
      error = e.what();
      if (error.size() > 200) error = error.substr(0, 197) + "...";
    }
    if (description.empty()) description = nav.path_file;
    rows.push_back(cp::checkPath(description, error));
    if (!error.empty()) return;
    const auto& p0 = path->points().front();
    const double now = ros::WallTime::now().toSec();
    if (p0.hasGeodetic() && now - gps_fix_time_ < 5.0) {
      rows.push_back(cp::checkStartDistance(cp::groundDistance(gps_lat_, gps_lon_, p0.lat, p0.lon),
                                            params_.max_start_distance, "GPS to the path's first lat/lon", ""));
    } else if (have_pose_ && (!params_.gps.enabled || now - gps_fix_time_ < 5.0)) {
      rows.push_back(cp::checkStartDistance(std::hypot(pose_x_ - p0.x, pose_y_ - p0.y), params_.max_start_distance,
                                            params_.pose_topic + " to the first point", ""));
    } else {
      // Without a GPS fix the map pose is the filter's starting guess, not the rover's position.
      rows.push_back(cp::checkStartDistance(std::nullopt, params_.max_start_distance, "",
                                            have_pose_ ? "no GPS fix: the rover's position in map is unknown"
                                                       : "no pose on " + params_.pose_topic));
    }
  }

  void evaluate(const ros::WallTimerEvent&) {
    const double now = ros::WallTime::now().toSec();
    const std::vector<cp::CheckResult> rows = runChecks(now - start_);
    start_ = now;
    const cp::Level level = cp::overall(rows);
    const std::string reason = cp::failReason(rows);
    std::string signature;
    for (const auto& r : rows) signature += r.name + cp::levelName(r.level) + ";";
    if (signature != last_signature_) {
      const std::string table = cp::formatTable(rows);
      if (level == cp::Level::kFail)
        ROS_ERROR("preflight:\n%s", table.c_str());
      else if (level == cp::Level::kWarn)
        ROS_WARN("preflight:\n%s", table.c_str());
      else
        ROS_INFO("preflight:\n%s", table.c_str());
      last_signature_ = signature;
    }
    publish(rows, level, reason);
    if (!params_.repeat) timer_.stop();
  }

  void publish(const std::vector<cp::CheckResult>& rows, cp::Level level, const std::string& reason) {
    diagnostic_msgs::DiagnosticArray a;
    a.header.stamp = ros::Time::now();
    diagnostic_msgs::DiagnosticStatus summary;
    summary.name = "preflight";
    summary.hardware_id = "rover";
    summary.level = static_cast<unsigned char>(level);
    summary.message = level == cp::Level::kFail ? reason : "passed";
    a.status.push_back(summary);
    for (const auto& r : rows) {
      diagnostic_msgs::DiagnosticStatus s;
      s.name = "preflight: " + r.name;
      s.hardware_id = "rover";
      s.level = static_cast<unsigned char>(r.level);
      s.message = r.detail.empty() ? r.value : r.detail;
      diagnostic_msgs::KeyValue kv;
      kv.key = "measured";
      kv.value = r.value;
      s.values.push_back(kv);
      a.status.push_back(s);
    }
    report_pub_.publish(a);
    std_msgs::Bool ok;
    ok.data = level != cp::Level::kFail;
    ok_pub_.publish(ok);
  }

  cp::PreflightParams params_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener listener_;
  std::vector<std::shared_ptr<Watched>> watched_;
  std::vector<ros::Subscriber> subs_;
  ros::Publisher report_pub_, ok_pub_;
  ros::WallTimer timer_;
  double start_ = 0.0;
  std::optional<int> gps_status_;
  double gps_lat_ = NAN, gps_lon_ = NAN, gps_fix_time_ = -1e300;
  std::optional<double> gps_offset_;
  double pose_x_ = 0.0, pose_y_ = 0.0;
  bool have_pose_ = false;
  cp::LinkSnapshot drive_link_, manip_link_;
  std::string last_signature_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "preflight");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  cp::PreflightParams params;
  if (!cotton_rover::nodes::loadParamsOrComplain(pnh, params)) return 1;
  std::unique_ptr<PreflightNode> node;
  try {
    node = std::make_unique<PreflightNode>(nh, params);
  } catch (const std::exception& e) {
    ROS_FATAL("preflight: %s", e.what());
    return 1;
  }
  ros::spin();
  return 0;
}
