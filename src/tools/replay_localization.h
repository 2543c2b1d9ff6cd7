#pragma once
// replay_bag --stack localization: the dual EKF (localization::Replayer) over a bag's IMUs,
// wheel odometry and GPS, with the localization node's output timer emulated on the stamps.
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/message_instance.h>

#include <functional>
#include <string>
#include <vector>

#include "cotton_rover/localization/bag_replay.h"
#include "replay_output.h"

namespace cotton_rover {
namespace replay {

/// The localization node without ROS: messages go to the Replayer (stamp-sorted over
/// reorder_window, as in the node); at every 1/frequency of stamp time (the node's output
/// timer) the filter, predicted to that instant, gives /odometry/local, /odometry/global, /tf
/// odom->base_link and map->odom and /gps/filtered; every second (the node's slow timer)
/// /localization/model_parameters; each fused fix gives /odometry/gps.  After the last message
/// one more output at the filter's final time, so the last /odometry/* is the final estimate.
class LocalizationStack {
 public:
  LocalizationStack(const localization::LocalizationParams& params, OutputBag& out);

  /// Sensor mounts (from --static-tf and the bag's /tf_static); returns the frames set.
  std::vector<std::string> setMounts(const std::vector<localization::StaticTf>& tfs);
  /// Topics to read.
  const localization::BagTopics& topics() const { return topics_; }
  /// One bag message; false when it is not on a sensor topic.
  bool add(const rosbag::MessageInstance& m);
  /// Flush the queue and write the final outputs.
  void finish();

  const localization::Replayer& replayer() const { return replayer_; }
  /// Last /odometry/local and /odometry/global written; false when none.
  bool finalLocal(nav_msgs::Odometry& msg) const;
  bool finalGlobal(nav_msgs::Odometry& msg) const;

  /// Optional: each /tf transform written (the harvest stack feeds perception with them) and
  /// each /odometry/{local,global} written (topic, stamp).
  std::function<void(const geometry_msgs::TransformStamped&)> on_tf;
  std::function<void(const std::string&, double)> on_odometry;

 private:
  /// Output and slow-timer instants up to `clock` (exclusive), gaps capped.
  void ticksBefore(double clock);
  void output(double t);
  void parameters(double t);

  localization::LocalizationParams params_;
  localization::Replayer replayer_;
  localization::BagTopics topics_;
  OutputBag& out_;
  bool started_ = false;
  bool clock_set_ = false;
  long long next_output_ = 0, next_parameters_ = 0;  ///< tick indices: k / frequency, k [s]
  double last_output_ = -1e300, last_tf_ = -1e300;
  nav_msgs::Odometry last_local_, last_global_;
  bool have_local_ = false, have_global_ = false;
};

/// Yaw [rad] of a quaternion message.
double yawOf(const geometry_msgs::Quaternion& q);

}  // namespace replay
}  // namespace cotton_rover
