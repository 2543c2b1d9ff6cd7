#pragma once
// The simulator nodes' shared outputs (field_sim, fake_hardware): /clock and every sensor the
// World produces (IMUs, GPS, stereo pair, ground truth, joint_states, boll truth), and the
// pacing of the simulation loop against the wall clock.  The controllers' statuses are not
// published here: field_sim publishes them in topic mode, the bridges do behind fake_hardware.
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>

#include <chrono>
#include <limits>
#include <memory>
#include <string>
#include <thread>

#include "cotton_rover/common/yaml_param_reader.h"
#include "cotton_rover/sim/world.h"
#include "sim_conversions.h"

namespace cotton_rover {
namespace nodes {

/// Load the scenario file @p path (WorldParams); on error log every problem and return null.
inline std::unique_ptr<sim::World> loadWorld(const std::string& path) {
  const std::string node = ros::this_node::getName();
  sim::WorldParams params;
  try {
    const auto reader = common::YamlParamReader::fromFile(path);
    const auto errors = sim::loadWorldParams(reader, params);
    if (!errors.empty()) {
      ROS_FATAL("%s: scenario %s has %zu problem(s):\n%s", node.c_str(), path.c_str(),
                errors.size(), common::joinErrors(errors).c_str());
      return nullptr;
    }
    return std::make_unique<sim::World>(params);
  } catch (const std::exception& e) {
    ROS_FATAL("%s: cannot load scenario %s: %s", node.c_str(), path.c_str(), e.what());
    return nullptr;
  }
}

/// Sensor faults injected into SimPublisher's outputs (fake_hardware's fault topics, for the
/// fault rostest): the simulation itself runs on unchanged.
struct SensorFaults {
  bool gps_lost = false;       ///< no /gps/fix at all (the receiver's link gone)
  bool camera_frozen = false;  ///< the driver repeats its last stereo pair, old stamp and all
  bool imu_nan = false;        ///< both IMUs publish NaN orientation, rates and accelerations
};

/// What and where SimPublisher publishes.
struct SimPublisherOptions {
  double clock_offset = 100.0;   ///< ROS time at simulation start [s]
  double truth_rate = 50.0;      ///< ground_truth/odom and joint_states [Hz]
  double boll_truth_rate = 1.0;  ///< ground_truth/bolls [Hz]
  bool publish_camera = true;
  std::string imu1_topic = "/imu_link1/data";
  std::string imu2_topic = "/imu_link2/data";
  std::string gps_topic = "/gps/fix";
};

/// From any parameter struct with the field_sim output keys (SimRunParams, FakeHardwareParams).
template <class P>
SimPublisherOptions simPublisherOptions(const P& p) {
  SimPublisherOptions o;
  o.clock_offset = p.clock_offset;
  o.truth_rate = p.truth_rate;
  o.boll_truth_rate = p.boll_truth_rate;
  o.publish_camera = p.publish_camera;
  o.imu1_topic = p.imu1_topic;
  o.imu2_topic = p.imu2_topic;
  o.gps_topic = p.gps_topic;
  return o;
}

class SimPublisher {
 public:
  SimPublisher(ros::NodeHandle& nh, const SimPublisherOptions& o, const sim::World& world)
      : o_(o),
        wheel_radius_(world.params().drive.encoders.wheel_circumference / (2.0 * M_PI)),
        imu2_frame_(world.params().imu2.frame_id) {
    clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
    imu1_pub_ = nh.advertise<sensor_msgs::Imu>(o.imu1_topic, 100);
    imu2_pub_ = nh.advertise<sensor_msgs::Imu>(o.imu2_topic, 100);
    gps_pub_ = nh.advertise<sensor_msgs::NavSatFix>(o.gps_topic, 10);
    truth_pub_ = nh.advertise<nav_msgs::Odometry>("ground_truth/odom", 50);
    bolls_pub_ = nh.advertise<BollTruthArray>("ground_truth/bolls", 1, true);
    joints_pub_ = nh.advertise<sensor_msgs::JointState>("joint_states", 50);
    if (o.publish_camera) {
      left_pub_ = nh.advertise<sensor_msgs::Image>("camera/left/image_raw", 2);
      right_pub_ = nh.advertise<sensor_msgs::Image>("camera/right/image_raw", 2);
      left_info_pub_ = nh.advertise<sensor_msgs::CameraInfo>("camera/left/camera_info", 2);
      right_info_pub_ = nh.advertise<sensor_msgs::CameraInfo>("camera/right/camera_info", 2);
    }
  }

  /// The sensor faults applied from the next publish() on.
  void setFaults(const SensorFaults& f) { faults_ = f; }
  const SensorFaults& faults() const { return faults_; }

  /// ROS time of simulator time @p stamp_ns.
  ros::Time rosTime(int64_t stamp_ns) const { return toRosTime(stamp_ns, o_.clock_offset); }

  /// Publish /clock at the World's time and drain and publish every sensor output since the
  /// last call.  Pick events are drained (their fates are in the boll truth).
  void publish(sim::World& world) {
    const double offset = o_.clock_offset;
    rosgraph_msgs::Clock clock;
    clock.clock = rosTime(world.timeNs());
    clock_pub_.publish(clock);

    for (const auto& s : world.drainImu()) {
      sensor_msgs::Imu m = toMsg(s, offset);
      if (faults_.imu_nan) setImuNan(m);
      (s.frame_id == imu2_frame_ ? imu2_pub_ : imu1_pub_).publish(m);
    }
    for (const auto& s : world.drainGps())
      if (!faults_.gps_lost) gps_pub_.publish(toMsg(s, offset));
    for (const auto& f : world.drainCameraFrames()) {
      if (!o_.publish_camera) continue;
      if (!faults_.camera_frozen || !last_frame_) last_frame_ = std::make_shared<sim::StereoFrame>(f);
      const sim::StereoFrame& p = *last_frame_;  // frozen: the last good pair, its stamp too
      const ros::Time stamp = rosTime(p.stamp_ns);
      left_pub_.publish(toMsg(p.left, p.left_info.frame_id, stamp));
      right_pub_.publish(toMsg(p.right, p.right_info.frame_id, stamp));
      left_info_pub_.publish(toMsg(p.left_info, stamp));
      right_info_pub_.publish(toMsg(p.right_info, stamp));
    }
    world.drainPickEvents();

    if (world.timeNs() >= next_truth_ns_) {
      next_truth_ns_ += static_cast<int64_t>(1e9 / o_.truth_rate);
      const sim::RoverTruth truth = world.truth();
      truth_pub_.publish(toTruthOdometry(truth, offset));
      joints_pub_.publish(toJointState(truth, wheel_radius_, offset));
    }
    if (world.timeNs() >= next_bolls_ns_) {
      next_bolls_ns_ += static_cast<int64_t>(1e9 / o_.boll_truth_rate);
      bolls_pub_.publish(toMsg(world.field(), clock.clock));
    }
  }

 private:
  static void setImuNan(sensor_msgs::Imu& m) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    m.orientation.x = m.orientation.y = m.orientation.z = m.orientation.w = nan;
    m.angular_velocity.x = m.angular_velocity.y = m.angular_velocity.z = nan;
    m.linear_acceleration.x = m.linear_acceleration.y = m.linear_acceleration.z = nan;
  }

  SimPublisherOptions o_;
  SensorFaults faults_;
  std::shared_ptr<const sim::StereoFrame> last_frame_;
  double wheel_radius_;
  std::string imu2_frame_;
  ros::Publisher clock_pub_, imu1_pub_, imu2_pub_, gps_pub_, truth_pub_, bolls_pub_, joints_pub_;
  ros::Publisher left_pub_, right_pub_, left_info_pub_, right_info_pub_;
  int64_t next_truth_ns_ = 0, next_bolls_ns_ = 0;
};

/// Holds simulator time to @p realtime_factor sim seconds per wall second (0 = no pacing).
class SimPacer {
 public:
  explicit SimPacer(double realtime_factor)
      : factor_(realtime_factor), start_(std::chrono::steady_clock::now()) {}
  /// Sleep until the wall clock catches up with simulator time @p sim_ns.  After a stall (the
  /// loop more than 50 ms behind, e.g. starved of CPU) the schedule restarts from now: simulator
  /// time is never run faster to catch up, which would trip sim-time timeouts in the nodes that
  /// need wall time to keep up (the detector: "boll detection stale", found by the fault rostest).
  void wait(int64_t sim_ns) {
    if (factor_ <= 0.0) return;
    auto target = start_ + std::chrono::nanoseconds(static_cast<int64_t>(sim_ns / factor_));
    const auto now = std::chrono::steady_clock::now();
    if (now - target > std::chrono::milliseconds(50)) {
      start_ += now - target;
      target = now;
    }
    std::this_thread::sleep_until(target);
  }
  bool paced() const { return factor_ > 0.0; }

 private:
  double factor_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace nodes
}  // namespace cotton_rover
