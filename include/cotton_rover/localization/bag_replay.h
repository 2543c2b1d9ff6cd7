#pragma once
/// @file bag_replay.h
/// Read a rosbag (rosbag C++ API, no roscore) into a Replayer.  Header-only; shared by the
/// `evaluate_localization` and `replay_bag` tools (with their common command-line options) and
/// the Jackal agreement test.

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <tf2_msgs/TFMessage.h>

#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "cotton_rover/common/yaml_param_reader.h"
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

/// The topics of `topics` as one list (for a rosbag::TopicQuery).
inline std::vector<std::string> topicList(const BagTopics& topics) {
  std::vector<std::string> all;
  for (const auto& t : topics.imu)
    if (!t.empty()) all.push_back(t);
  if (!topics.odom.empty()) all.push_back(topics.odom);
  if (!topics.gps.empty()) all.push_back(topics.gps);
  return all;
}

/// Convert one bag message on one of `topics` and add it to `replayer`; `before(stamp)` (when
/// set) runs first with its header stamp.  False when the message is on none of the topics or
/// not of the expected type.
inline bool feedMessage(const rosbag::MessageInstance& m, const BagTopics& topics,
                        Replayer& replayer,
                        const std::function<void(double)>& before = nullptr) {
  const std::string& topic = m.getTopic();
  bool fed = false;
  for (size_t i = 0; i < topics.imu.size() && i < 2; ++i) {
    if (topics.imu[i].empty() || topic != topics.imu[i]) continue;
    if (auto msg = m.instantiate<sensor_msgs::Imu>()) {
      const ImuSample s = ros_conversions::fromMsg(*msg);
      if (before) before(s.stamp);
      replayer.addImu(static_cast<int>(i), s);
      fed = true;
    }
  }
  if (!topics.odom.empty() && topic == topics.odom) {
    if (auto msg = m.instantiate<nav_msgs::Odometry>()) {
      const OdomSample s = ros_conversions::fromMsg(*msg);
      if (before) before(s.stamp);
      replayer.addOdometry(s);
      fed = true;
    }
  } else if (!topics.gps.empty() && topic == topics.gps) {
    if (auto msg = m.instantiate<sensor_msgs::NavSatFix>()) {
      const FixSample s = ros_conversions::fromMsg(*msg);
      if (before) before(s.stamp);
      replayer.addFix(s);
      fed = true;
    }
  }
  return fed;
}

/// Feed every message of the topics to `replayer` (then flush).  Returns the number of
/// messages read; throws rosbag::BagException on an unreadable bag.
inline long replayBag(const std::string& path, const BagTopics& topics, Replayer& replayer) {
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  rosbag::View view(bag, rosbag::TopicQuery(topicList(topics)));
  long n = 0;
  for (const rosbag::MessageInstance& m : view)
    if (feedMessage(m, topics, replayer)) ++n;
  replayer.flush();
  return n;
}

/// The static transforms on /tf_static of an open view (e.g. the robot_state_publisher's
/// sensor mounts in a recorded run), in bag order.
inline std::vector<StaticTf> staticTfsOf(rosbag::View& view) {
  std::vector<StaticTf> out;
  for (const rosbag::MessageInstance& m : view) {
    auto msg = m.instantiate<tf2_msgs::TFMessage>();
    if (!msg) continue;
    for (const auto& t : msg->transforms) {
      StaticTf tf;
      tf.parent = t.header.frame_id;
      tf.child = t.child_frame_id;
      tf.transform = ros_conversions::fromTransformMsg(t.transform);
      if (std::isfinite(tf.transform.matrix().sum())) out.push_back(tf);
    }
  }
  return out;
}

/// Command-line options shared by evaluate_localization and replay_bag.
struct LocalizationOptions {
  std::string config = "config/localization.yaml";
  std::vector<std::string> imus, static_tfs;
  std::string odom, gps;
  std::string datum;  ///< "lat lon alt heading": the map frame of the run (navsat use_datum); "" = the config's
};

inline const char* localizationOptionsHelp() {
  return "  --config FILE (default config/localization.yaml); --imu TOPIC (at most twice), --odom\n"
         "  TOPIC, --gps TOPIC override its topics (and enable those sensors); --static-tf\n"
         "  \"parent child x y z roll pitch yaw\" (repeatable) gives sensor mounts; --datum\n"
         "  \"lat lon alt heading\" puts the map frame there (navsat use_datum), as the run did.\n";
}

/// If argv[i] is one of the options above, consume it and its value (i advances) and return 1;
/// 0 when it is not ours; -1 (error set) when its value is missing.
inline int parseLocalizationOption(int argc, char** argv, int& i, LocalizationOptions& o,
                                   std::string& error) {
  const std::string a = argv[i];
  std::string* target = nullptr;
  std::vector<std::string>* list = nullptr;
  if (a == "--config") target = &o.config;
  else if (a == "--odom") target = &o.odom;
  else if (a == "--gps") target = &o.gps;
  else if (a == "--datum") target = &o.datum;
  else if (a == "--imu") list = &o.imus;
  else if (a == "--static-tf") list = &o.static_tfs;
  else return 0;
  if (i + 1 >= argc) {
    error = a + " needs a value";
    return -1;
  }
  const std::string v = argv[++i];
  if (target) *target = v;
  else list->push_back(v);
  return 1;
}

/// Load the config file and apply the topic overrides; parse --static-tf.  0 when fine, 1 when
/// the config cannot be read or is invalid, 2 for a usage error; `error` says why.
inline int loadLocalizationOptions(const LocalizationOptions& o, LocalizationParams& params,
                                   std::vector<StaticTf>& static_tfs, std::string& error) {
  if (o.imus.size() > 2) {
    error = "at most two --imu topics";
    return 2;
  }
  static_tfs.clear();
  for (const auto& text : o.static_tfs) {
    StaticTf tf;
    if (!parseStaticTf(text, tf, &error)) return 2;
    static_tfs.push_back(tf);
  }
  try {
    const auto reader = common::YamlParamReader::fromFile(o.config);
    const auto errors = common::loadParams(reader, params);
    if (!errors.empty()) {
      error = "bad config " + o.config + ":\n" + common::joinErrors(errors);
      return 1;
    }
  } catch (const std::exception& e) {
    error = e.what();
    return 1;
  }
  if (!o.imus.empty()) {
    params.imu0.enabled = true;
    params.imu0.topic = o.imus[0];
    params.imu1.enabled = o.imus.size() > 1;
    if (o.imus.size() > 1) params.imu1.topic = o.imus[1];
  }
  if (!o.odom.empty()) {
    params.odom0.enabled = true;
    params.odom0.topic = o.odom;
  }
  if (!o.gps.empty()) {
    params.gps0.enabled = true;
    params.gps0.topic = o.gps;
  }
  if (!o.datum.empty()) {
    std::istringstream s(o.datum);
    std::vector<double> d(4, 0.0);
    if (!(s >> d[0] >> d[1] >> d[2] >> d[3])) {
      error = "--datum wants \"lat lon alt heading\", got \"" + o.datum + "\"";
      return 2;
    }
    params.navsat.use_datum = true;
    params.navsat.datum = d;
    const auto errors = params.validate();
    if (!errors.empty()) {
      error = "--datum " + o.datum + ":\n" + common::joinErrors(errors);
      return 2;
    }
  }
  return 0;
}

}  // namespace localization
}  // namespace cotton_rover
