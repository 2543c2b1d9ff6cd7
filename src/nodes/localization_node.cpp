// localization: the paper's dual EKF (Fue et al., Figure 2) over ROS.  Core:
// cotton_rover::localization::DualFilter (local filter in odom: IMUs + encoders; global filter in
// map: + RTK-GPS through the navsat transform; Wan-Nelson parameter filter).  This node only
// converts messages (ros_conversions.h), sorts them by stamp over `reorder_window`, looks the
// sensor mounts up in TF and publishes:
//   /odometry/local (odom), /odometry/global (map), /odometry/gps (map, the fix as a base_link
//   position before fusion), /gps/filtered (NavSatFix of the fused position),
//   localization/model_parameters (ModelParameters), TF odom->base_link and map->odom,
//   /diagnostics (one status per sensor).  Optional heading0 input (/row_heading/yaw,
//   PoseWithCovarianceStamped: the fisheye row heading), off by default.
#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <string>

#include "cotton_rover/ModelParameters.h"
#include "cotton_rover/localization/dual_filter.h"
#include "cotton_rover/localization/ros_conversions.h"
#include "ros_params.h"

namespace loc = cotton_rover::localization;
namespace conv = cotton_rover::localization::ros_conversions;

namespace {

constexpr double kMountWait = 5.0;       // TF lookups of a mount are retried this long [s]
constexpr double kWarnInterval = 5.0;    // throttle of the per-sensor warnings [s]

class LocalizationNode {
 public:
  LocalizationNode(ros::NodeHandle& nh, const loc::LocalizationParams& params)
      : params_(params), filter_(params), tf_listener_(tf_buffer_) {
    for (int i = 0; i < loc::kSensorCount; ++i) {
      const auto id = static_cast<loc::SensorId>(i);
      const loc::SensorParams& sp = filter_.sensorParams(id);
      mount_done_[i] = !sp.enabled || sp.frame_id == params_.base_link_frame;
    }
    if (params_.imu0.enabled)
      subs_.push_back(nh.subscribe<sensor_msgs::Imu>(
          params_.imu0.topic, 200,
          [this](const sensor_msgs::Imu::ConstPtr& m) { push(0, conv::fromMsg(*m)); },
          ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay()));
    if (params_.imu1.enabled)
      subs_.push_back(nh.subscribe<sensor_msgs::Imu>(
          params_.imu1.topic, 200,
          [this](const sensor_msgs::Imu::ConstPtr& m) { push(1, conv::fromMsg(*m)); },
          ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay()));
    if (params_.odom0.enabled)
      subscribeQueued<nav_msgs::Odometry>(nh, params_.odom0.topic, 100, 2, &Item::odom);
    if (params_.gps0.enabled)
      subscribeQueued<sensor_msgs::NavSatFix>(nh, params_.gps0.topic, 20, 3, &Item::fix);
    if (params_.heading0.enabled)  // the fisheye row heading (off by default)
      subscribeQueued<geometry_msgs::PoseWithCovarianceStamped>(nh, params_.heading0.topic, 20, 4, &Item::heading);

    local_pub_ = nh.advertise<nav_msgs::Odometry>("/odometry/local", 20);
    global_pub_ = nh.advertise<nav_msgs::Odometry>("/odometry/global", 20);
    gps_odom_pub_ = nh.advertise<nav_msgs::Odometry>("/odometry/gps", 10);
    filtered_pub_ = nh.advertise<sensor_msgs::NavSatFix>("/gps/filtered", 10);
    params_pub_ = nh.advertise<cotton_rover::ModelParameters>("localization/model_parameters", 5);

    diagnostics_.setHardwareID("IMUs, wheel encoders, RTK-GPS");
    for (int i = 0; i < loc::kSensorCount; ++i) {
      const auto id = static_cast<loc::SensorId>(i);
      if (!filter_.sensorParams(id).enabled) continue;
      diagnostics_.add("localization " + filter_.monitor(id).name(),
                       [this, id](diagnostic_updater::DiagnosticStatusWrapper& s) {
                         diagnose(id, s);
                       });
    }
    output_timer_ = nh.createTimer(ros::Duration(1.0 / params_.frequency),
                                   [this](const ros::TimerEvent& e) { output(e); });
    slow_timer_ = nh.createTimer(ros::Duration(1.0), [this](const ros::TimerEvent&) {
      diagnostics_.update();
      publishParameters();
      checkTimeouts();
    });
  }

 private:
  struct Item {
    int kind = 0;  // 0, 1 IMU index; 2 odometry; 3 fix; 4 heading
    loc::ImuSample imu;
    loc::OdomSample odom;
    loc::FixSample fix;
    loc::HeadingSample heading;
  };

  // One queued input: its message converted into the Item's `field`, ordered by its stamp.
  template <class Msg, class Sample>
  void subscribeQueued(ros::NodeHandle& nh, const std::string& topic, uint32_t queue, int kind,
                       Sample Item::*field) {
    subs_.push_back(nh.subscribe<Msg>(
        topic, queue,
        [this, kind, field](const typename Msg::ConstPtr& m) {
          Item it;
          it.kind = kind;
          it.*field = conv::fromMsg(*m);
          enqueue((it.*field).stamp, it);
        },
        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay()));
  }

  void push(int imu_index, const loc::ImuSample& s) {
    Item it;
    it.kind = imu_index;
    it.imu = s;
    enqueue(s.stamp, it);
  }

  // Messages wait `reorder_window` behind the newest stamp, then go to the filter in stamp
  // order.  Non-finite stamps go straight through (the core rejects them and counts it).
  void enqueue(double stamp, const Item& item) {
    if (!std::isfinite(stamp)) {
      process(item);
      return;
    }
    queue_.emplace(stamp, item);
    newest_ = std::max(newest_, stamp);
    processUpTo(newest_ - params_.reorder_window);
  }

  void processUpTo(double stamp) {
    while (!queue_.empty() && queue_.begin()->first <= stamp) {
      const Item item = queue_.begin()->second;
      queue_.erase(queue_.begin());
      process(item);
    }
  }

  void process(const Item& item) {
    loc::SensorId id = loc::SensorId::kImu0;
    loc::FilterOutcome out;
    switch (item.kind) {
      case 0:
      case 1:
        id = item.kind == 0 ? loc::SensorId::kImu0 : loc::SensorId::kImu1;
        resolveMount(id);
        out = filter_.addImu(item.kind, item.imu);
        break;
      case 2:
        id = loc::SensorId::kOdom0;
        resolveMount(id);
        out = filter_.addOdometry(item.odom);
        break;
      case 4:
        id = loc::SensorId::kHeading0;
        out = filter_.addHeading(item.heading);
        break;
      default:
        id = loc::SensorId::kGps0;
        resolveMount(id);
        out = filter_.addFix(item.fix);
        if (out.global == loc::RejectReason::kAccepted) publishGpsOdometry(item.fix);
        break;
    }
    started_ = started_ || filter_.local().initialized();
    const loc::RejectReason r = out.overall();
    const loc::SensorMonitor& mon = filter_.monitor(id);
    const int i = static_cast<int>(id);
    if (r != loc::RejectReason::kAccepted && r != loc::RejectReason::kDisabled) {
      const double now = ros::Time::now().toSec();
      // Throttled per sensor: at once when the reason is new, else every kWarnInterval.
      if (r != last_warned_[i] || now - last_warn_[i] >= kWarnInterval) {
        last_warn_[i] = now;
        last_warned_[i] = r;
        ROS_WARN("localization: %s: message rejected (%s); %ld accepted, %ld rejected so far",
                 mon.name().c_str(), loc::reasonName(r), mon.accepted(), mon.rejected());
      }
    }
  }

  // Mount base_link -> sensor frame from TF; after kMountWait without it, the configured
  // fallback (navsat/lever_arm for the GPS, identity otherwise) stays.
  void resolveMount(loc::SensorId id) {
    const int i = static_cast<int>(id);
    if (mount_done_[i]) return;
    const std::string& frame = filter_.sensorParams(id).frame_id;
    const ros::Time now = ros::Time::now();
    if (mount_first_try_[i] < 0.0) mount_first_try_[i] = now.toSec();
    try {
      const geometry_msgs::TransformStamped t =
          tf_buffer_.lookupTransform(params_.base_link_frame, frame, ros::Time(0));
      const Eigen::Isometry3d T = conv::fromTransformMsg(t.transform);
      if (!std::isfinite(T.matrix().sum())) throw tf2::TransformException("not finite");
      filter_.setMount(id, T);
      mount_done_[i] = true;
      ROS_INFO("localization: mount of %s in %s from TF: (%.3f, %.3f, %.3f) m", frame.c_str(),
               params_.base_link_frame.c_str(), T.translation().x(), T.translation().y(),
               T.translation().z());
    } catch (const tf2::TransformException& e) {
      if (now.toSec() - mount_first_try_[i] >= kMountWait || now.toSec() < mount_first_try_[i]) {
        mount_done_[i] = true;
        if (id == loc::SensorId::kGps0) {
          const Eigen::Vector3d l = filter_.navsat().leverArm();
          ROS_WARN("localization: no TF %s -> %s (%s): GPS lever arm from navsat/lever_arm "
                   "(%.3f, %.3f, %.3f) m",
                   params_.base_link_frame.c_str(), frame.c_str(), e.what(), l.x(), l.y(), l.z());
        } else {
          ROS_WARN("localization: no TF %s -> %s (%s): mount taken as identity",
                   params_.base_link_frame.c_str(), frame.c_str(), e.what());
        }
      }
    }
  }

  void output(const ros::TimerEvent& event) {
    const double now = ros::Time::now().toSec();
    processUpTo(now - params_.reorder_window);  // sensors that went quiet
    // Outputs at the timer's ideal time (a steady `frequency` even when sim time advances in
    // bursts and several events see the same now), never twice for the same instant.
    double t = event.current_expected.toSec();
    if (!(t > 0.0) || t > now) t = now;
    if (!started_ || t <= last_output_) return;
    last_output_ = t;
    // A predicted copy, so that late messages still fit the real filter.
    loc::DualFilter f = filter_;
    if (t > f.local().time()) f.predictTo(t);
    nav_msgs::Odometry local, global;
    bool ok = true;
    if (conv::toOdometryMsg(f.local(), params_.odom_frame, params_.base_link_frame, local))
      local_pub_.publish(local);
    else
      ok = false;
    if (f.global().initialized()) {
      if (conv::toOdometryMsg(f.global(), params_.map_frame, params_.base_link_frame, global))
        global_pub_.publish(global);
      else
        ok = false;
    }
    if (params_.publish_tf && f.local().time() > last_tf_) {
      last_tf_ = f.local().time();
      geometry_msgs::TransformStamped odom_base, map_odom;
      if (conv::toTransformMsg(f.odomToBase(), f.local().time(), params_.odom_frame,
                               params_.base_link_frame, odom_base))
        tf_broadcaster_.sendTransform(odom_base);
      else
        ok = false;
      if (f.global().initialized()) {
        if (conv::toTransformMsg(f.mapToOdom(), f.local().time(), params_.map_frame,
                                 params_.odom_frame, map_odom))
          tf_broadcaster_.sendTransform(map_odom);
        else
          ok = false;
      }
    }
    Eigen::Vector3d lla;
    if (f.gpsFused() && f.fusedGeodetic(lla)) {
      sensor_msgs::NavSatFix fix;
      const Eigen::Matrix3d enu_R_world = f.navsat().worldFromEnu().linear().transpose();
      if (conv::toNavSatFixMsg(lla, f.global(), enu_R_world, params_.base_link_frame, fix))
        filtered_pub_.publish(fix);
      else
        ok = false;
    }
    if (!ok) {
      ++non_finite_;
      ROS_ERROR_THROTTLE(kWarnInterval, "localization: estimate not finite: not published (%ld)",
                         non_finite_);
    }
  }

  void publishGpsOdometry(const loc::FixSample& fix) {
    nav_msgs::Odometry m;
    if (conv::toGpsOdometryMsg(filter_, fix, params_.map_frame, params_.base_link_frame, m))
      gps_odom_pub_.publish(m);
  }

  void publishParameters() {
    if (!started_) return;
    cotton_rover::ModelParameters m;
    if (!conv::toModelParametersMsg(filter_.parameters(), ros::Time::now().toSec(),
                                    params_.base_link_frame, m)) {
      ROS_ERROR_THROTTLE(kWarnInterval, "localization: parameter estimate not finite");
      return;
    }
    params_pub_.publish(m);
  }

  void checkTimeouts() {
    if (!started_) return;
    const double now = ros::Time::now().toSec();
    for (int i = 0; i < loc::kSensorCount; ++i) {
      const auto id = static_cast<loc::SensorId>(i);
      if (!filter_.sensorParams(id).enabled) continue;
      const loc::SensorMonitor& mon = filter_.monitor(id);
      if (mon.timedOut(now) && now - last_timeout_warn_[i] >= kWarnInterval) {
        last_timeout_warn_[i] = now;
        ROS_WARN("localization: %s", mon.summary(now).c_str());
      }
    }
  }

  void diagnose(loc::SensorId id, diagnostic_updater::DiagnosticStatusWrapper& s) {
    const double now = ros::Time::now().toSec();
    const loc::SensorMonitor& mon = filter_.monitor(id);
    using DS = diagnostic_msgs::DiagnosticStatus;
    switch (mon.level(now)) {
      case loc::SensorMonitor::Level::kOk: s.summary(DS::OK, mon.summary(now)); break;
      case loc::SensorMonitor::Level::kWarn: s.summary(DS::WARN, mon.summary(now)); break;
      default: s.summary(DS::ERROR, mon.summary(now)); break;
    }
    const loc::SensorParams& sp = filter_.sensorParams(id);
    s.add("topic", sp.topic);
    s.add("frame_id", sp.frame_id);
    s.add("accepted", mon.accepted());
    s.add("rejected", mon.rejected());
    for (int r = static_cast<int>(loc::RejectReason::kNotFinite);
         r <= static_cast<int>(loc::RejectReason::kEmpty); ++r) {
      const auto reason = static_cast<loc::RejectReason>(r);
      if (reason == loc::RejectReason::kDisabled) continue;
      s.add(std::string("rejected: ") + loc::reasonName(reason), mon.count(reason));
    }
    s.add("last reason", loc::reasonName(mon.lastReason()));
    const double last = mon.lastAcceptedStamp();
    s.add("since last accepted [s]", last > -1e299 ? now - last : -1.0);
    s.add("timed out", mon.timedOut(now));
  }

  loc::LocalizationParams params_;
  loc::DualFilter filter_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  diagnostic_updater::Updater diagnostics_;
  std::vector<ros::Subscriber> subs_;
  ros::Publisher local_pub_, global_pub_, gps_odom_pub_, filtered_pub_, params_pub_;
  ros::Timer output_timer_, slow_timer_;
  std::multimap<double, Item> queue_;
  double newest_ = -1e300;
  double last_output_ = -1e300, last_tf_ = -1e300;
  bool started_ = false;
  long non_finite_ = 0;
  std::array<bool, loc::kSensorCount> mount_done_{};
  std::array<double, loc::kSensorCount> mount_first_try_{{-1.0, -1.0, -1.0, -1.0, -1.0}};
  std::array<double, loc::kSensorCount> last_warn_{{-1e300, -1e300, -1e300, -1e300, -1e300}};
  std::array<loc::RejectReason, loc::kSensorCount> last_warned_{
      {loc::RejectReason::kAccepted, loc::RejectReason::kAccepted, loc::RejectReason::kAccepted,
       loc::RejectReason::kAccepted, loc::RejectReason::kAccepted}};
  std::array<double, loc::kSensorCount> last_timeout_warn_{{-1e300, -1e300, -1e300, -1e300, -1e300}};
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "localization");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  loc::LocalizationParams params;
  if (!cotton_rover::nodes::loadParamsOrComplain(pnh, params)) return 1;
  LocalizationNode node(nh, params);
  ros::spin();
  return 0;
}
