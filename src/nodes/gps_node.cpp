// gps_node: the RTK receiver through gpsd (core: cotton_rover::gps::GpsdClient and
// GpsdReportConverter, ROS-free).  Publishes gps/fix (sensor_msgs/NavSatFix, status from the fix
// quality: RTK fixed = GBAS_FIX, RTK float and DGPS = SBAS_FIX, single = FIX, none = NO_FIX with
// NaN position), gps/time_reference (sensor_msgs/TimeReference: the receiver's UTC time of the
// fix) and /diagnostics ("gps": OK in RTK fixed, WARN with a lesser fix, ERROR without a fix, when
// stale or when gpsd is unreachable).  Garbage from gpsd is dropped with a throttled warning.
// Parameters: config/gps.yaml (struct cotton_rover::gps::GpsParams).
#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>
#include <sensor_msgs/NavSatFix.h>
#include <sensor_msgs/TimeReference.h>

#include <cmath>
#include <memory>

#include "cotton_rover/gps/gpsd_client.h"
#include "cotton_rover/gps/gpsd_reports.h"
#include "ros_params.h"

namespace cg = cotton_rover::gps;

namespace {

sensor_msgs::NavSatFix toMsg(const cg::GpsFix& f, const std::string& frame_id, const ros::Time& stamp) {
  sensor_msgs::NavSatFix m;
  m.header.stamp = stamp;
  m.header.frame_id = frame_id;
  m.status.status = cg::navSatStatus(f.quality);
  m.status.service = sensor_msgs::NavSatStatus::SERVICE_GPS;
  m.latitude = f.latitude;
  m.longitude = f.longitude;
  m.altitude = f.altitude;
  for (size_t i = 0; i < 9; ++i) m.position_covariance[i] = f.covariance[i];
  m.position_covariance_type = f.covariance_type;
  return m;
}

class GpsNode {
 public:
  GpsNode(ros::NodeHandle& nh, ros::NodeHandle& pnh, const cg::GpsParams& p)
      : params_(p), client_(p.host, p.port, p.watchedDevice(), p.baud), converter_(p), updater_(nh, pnh) {
    fix_pub_ = nh.advertise<sensor_msgs::NavSatFix>("gps/fix", 10);
    time_pub_ = nh.advertise<sensor_msgs::TimeReference>("gps/time_reference", 10);
    updater_.setHardwareID("gpsd " + p.host + ":" + std::to_string(p.port) +
                           (p.watchedDevice().empty() ? "" : " " + p.device));
    updater_.add("gps", this, &GpsNode::diagnose);
    timer_ = nh.createWallTimer(ros::WallDuration(0.02), &GpsNode::tick, this);
    diag_timer_ = nh.createWallTimer(ros::WallDuration(p.diagnostic_period), [this](const ros::WallTimerEvent&) {
      updater_.force_update();
    });
  }

 private:
  void tick(const ros::WallTimerEvent&) {
    const double now = ros::WallTime::now().toSec();
    if (!client_.connected()) {
      if (now - last_attempt_ < params_.reconnect_interval) return;
      last_attempt_ = now;
      std::string error;
      if (!client_.connect(0.5, &error)) {
        converter_.setConnected(false, error);
        ROS_WARN_THROTTLE(params_.warn_period, "gps_node: cannot reach gpsd at %s:%d (%s); retrying every %.1f s",
                          params_.host.c_str(), params_.port, error.c_str(), params_.reconnect_interval);
        return;
      }
      converter_.setConnected(true);
      ROS_INFO("gps_node: connected to gpsd at %s:%d (%s)", params_.host.c_str(), params_.port,
               params_.watchedDevice().empty() ? "every device" : params_.device.c_str());
    }
    std::vector<std::string> lines;
    std::string error;
    const bool ok = client_.poll(lines, &error);
    for (const auto& line : lines) handle(line, now);
    if (!ok) {
      converter_.setConnected(false, error);
      ROS_WARN("gps_node: lost gpsd (%s); reconnecting", error.c_str());
    }
  }

  void handle(const std::string& line, double now) {
    const cg::FeedResult r = converter_.feed(line, now);
    if (r.kind == cg::FeedResult::Kind::kRejected) {
      ROS_WARN_THROTTLE(params_.warn_period, "gps_node: ignored a report from gpsd: %s (%llu so far)",
                        r.reason.c_str(), static_cast<unsigned long long>(converter_.rejected()));
      return;
    }
    if (r.kind != cg::FeedResult::Kind::kFix || !r.fix) return;
    const cg::GpsFix& f = *r.fix;
    const ros::Time stamp = ros::Time::now();
    if (last_quality_ != f.quality) {
      if (f.quality < last_quality_)
        ROS_WARN("gps_node: fix quality %s -> %s", cg::qualityName(last_quality_), cg::qualityName(f.quality));
      else
        ROS_INFO("gps_node: fix quality %s -> %s", cg::qualityName(last_quality_), cg::qualityName(f.quality));
      last_quality_ = f.quality;
    }
    fix_pub_.publish(toMsg(f, params_.frame_id, stamp));
    if (std::isfinite(f.gps_time) && f.gps_time > 0.0) {
      sensor_msgs::TimeReference t;
      t.header.stamp = stamp;
      t.header.frame_id = params_.frame_id;
      t.time_ref.fromSec(f.gps_time);
      t.source = "gps";
      time_pub_.publish(t);
    }
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    const cg::GpsHealth h = converter_.health(ros::WallTime::now().toSec());
    stat.summary(static_cast<unsigned char>(h.level), h.message);
    for (const auto& [k, v] : h.values) stat.add(k, v);
  }

  cg::GpsParams params_;
  cg::GpsdClient client_;
  cg::GpsdReportConverter converter_;
  diagnostic_updater::Updater updater_;
  ros::Publisher fix_pub_, time_pub_;
  ros::WallTimer timer_, diag_timer_;
  double last_attempt_ = -1e300;
  cg::GpsQuality last_quality_ = cg::GpsQuality::kNone;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "gps_node");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  cg::GpsParams params;
  if (!cotton_rover::nodes::loadParamsOrComplain(pnh, params)) return 1;
  std::unique_ptr<GpsNode> node;
  try {
    node = std::make_unique<GpsNode>(nh, pnh, params);
  } catch (const std::exception& e) {
    ROS_FATAL("gps_node: %s", e.what());
    return 1;
  }
  ROS_INFO("gps_node: reading gpsd at %s:%d, publishing gps/fix in %s", params.host.c_str(), params.port,
           params.frame_id.c_str());
  ros::spin();
  return 0;
}
