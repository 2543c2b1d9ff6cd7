#pragma once
/// @file bag_replay.h
/// Read a rosbag (rosbag C++ API, no roscore) into a Replayer.  Header-only; shared by the
/// `evaluate_localization` tool and the Jackal agreement test.

#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "cotton_rover/localization/replay.h"
#include "cotton_rover/localization/ros_conversions.h"

namespace cotton_rover {
namespace localization {

/// A static transform given on the command line: "parent child x y z roll pitch yaw".
struct StaticTf {
  std::string parent, child;
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
};

inline bool parseStaticTf(const std::string& text, StaticTf& out, std::string* error = nullptr) {
  std::istringstream s(text);
  double v[6];
  if (!(s >> out.parent >> out.child >> v[0] >> v[1] >> v[2] >> v[3] >> v[4] >> v[5])) {
    if (error) *error = "expected \"parent child x y z roll pitch yaw\", got \"" + text + "\"";
    return false;
  }
  out.transform = Eigen::Isometry3d::Identity();
  out.transform.linear() = rotationFromRpy(v[3], v[4], v[5]);
  out.transform.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return true;
}

/// Resolve base -> frame for every frame reachable from `base` through the static transforms
/// and set the mounts of the sensors whose frame_id matches.  Returns the frames set.
inline std::vector<std::string> applyStaticTfs(const std::vector<StaticTf>& tfs,
                                               DualFilter& filter) {
  const std::string& base = filter.params().base_link_frame;
  std::map<std::string, Eigen::Isometry3d> known{{base, Eigen::Isometry3d::Identity()}};
  for (size_t pass = 0; pass < tfs.size(); ++pass) {
    for (const StaticTf& tf : tfs) {
      if (known.count(tf.parent) && !known.count(tf.child))
        known[tf.child] = known[tf.parent] * tf.transform;
      else if (known.count(tf.child) && !known.count(tf.parent))
        known[tf.parent] = known[tf.child] * tf.transform.inverse();
    }
  }
  std::vector<std::string> set;
  for (const auto& kv : known) {
    SensorId id;
    if (kv.first != base && filter.sensorForFrame(kv.first, id)) {
      filter.setMount(id, kv.second);
      set.push_back(kv.first);
    }
  }
  return set;
}

/// Topics to read: IMU 0 and IMU 1, odometry, GPS ("" = none).
struct BagTopics {
  std::vector<std::string> imu{"", ""};
  std::string odom, gps;
};

/// The topics a configuration names for its enabled sensors.
inline BagTopics topicsFromParams(const LocalizationParams& p) {
  BagTopics t;
  t.imu = {p.imu0.enabled ? p.imu0.topic : "", p.imu1.enabled ? p.imu1.topic : ""};
  if (p.odom0.enabled) t.odom = p.odom0.topic;
  if (p.gps0.enabled) t.gps = p.gps0.topic;
  return t;
}

/// Feed every message of the topics to `replayer` (then flush).  Returns the number of
/// messages read; throws rosbag::BagException on an unreadable bag.
inline long replayBag(const std::string& path, const BagTopics& topics, Replayer& replayer) {
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  std::vector<std::string> all;
  for (const auto& t : topics.imu)
    if (!t.empty()) all.push_back(t);
  if (!topics.odom.empty()) all.push_back(topics.odom);
  if (!topics.gps.empty()) all.push_back(topics.gps);
  rosbag::View view(bag, rosbag::TopicQuery(all));
  long n = 0;
  for (const rosbag::MessageInstance& m : view) {
    const std::string& topic = m.getTopic();
    for (size_t i = 0; i < topics.imu.size() && i < 2; ++i) {
      if (topics.imu[i].empty() || topic != topics.imu[i]) continue;
      if (auto msg = m.instantiate<sensor_msgs::Imu>()) {
        replayer.addImu(static_cast<int>(i), ros_conversions::fromMsg(*msg));
        ++n;
      }
    }
    if (!topics.odom.empty() && topic == topics.odom) {
      if (auto msg = m.instantiate<nav_msgs::Odometry>()) {
        replayer.addOdometry(ros_conversions::fromMsg(*msg));
        ++n;
      }
    } else if (!topics.gps.empty() && topic == topics.gps) {
      if (auto msg = m.instantiate<sensor_msgs::NavSatFix>()) {
        replayer.addFix(ros_conversions::fromMsg(*msg));
        ++n;
      }
    }
  }
  replayer.flush();
  return n;
}

}  // namespace localization
}  // namespace cotton_rover
