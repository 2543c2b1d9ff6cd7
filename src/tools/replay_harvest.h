#pragma once
// replay_bag --stack harvest: the harvest task core (task::HarvestMachine) open-loop over the
// recorded manipulator and navigation statuses and the replayed detections and pose.  It shows
// what the task decides on the recorded inputs; it cannot act (the statuses stay the recorded
// ones whatever it commands).
#include <rosbag/view.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "cotton_rover/BollDetectionArray.h"
#include "cotton_rover/HarvestState.h"
#include "cotton_rover/ManipulatorStatus.h"
#include "cotton_rover/NavigationStatus.h"
#include "cotton_rover/task/harvest_config.h"
#include "replay_output.h"

namespace cotton_rover {
namespace replay {

/// The harvest node without ROS.  Inputs are added in time order (add*(t, ...), t = arrival:
/// the bag time of a recorded status, the stamp of a replayed frame or pose); before each, the
/// node's ticks (1/rate of that clock) up to t run.  Started as the recorded run was (the first
/// recorded /harvest/state that is running), or, with no recorded state, as auto_start would.
/// Writes /manipulator/command, /navigation/command (on change), /harvest/state,
/// /harvest/events, /harvest/structure (at the start and on each state change), stamped with
/// the tick, through the node's conversions (src/nodes/task_conversions.h).
class HarvestStack {
 public:
  /// Throws std::invalid_argument on bad parameters (as the machine does).
  HarvestStack(const task::HarvestNodeConfig& config, bool start_from_recording, OutputBag& out);
  ~HarvestStack();

  void addManipulator(double t, const cotton_rover::ManipulatorStatus& m);
  void addNavigation(double t, const cotton_rover::NavigationStatus& m);
  void addDetections(double t, const cotton_rover::BollDetectionArray& m);
  void addPose(double t);
  void addRecordedState(double t, const cotton_rover::HarvestState& m);
  /// The poses motion_compensation and retarget_distance read, as the node looks them up in TF:
  /// the replayed local filter's odom -> base_link (stamp order) and the fixed base_link ->
  /// detections' frame mount.
  void setMotion(std::vector<std::pair<double, Eigen::Isometry3d>> odom_from_base,
                 const Eigen::Isometry3d& base_from_manipulator);

  long ticks() const;
  long events() const;
  /// Ticks that had the odom pose (motion_compensation, retarget_distance).
  long ticksWithPose() const;
  /// One line: state, counts (detected, attempted, picked, failed, dropped, uncertain).
  std::string summary() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The harvest task over the recorded /manipulator/status, /navigation/status and
/// /harvest/state of `view` (at their bag time) merged with the replayed detections and pose
/// stamps (at their stamps; at equal times detections, then poses, then the recorded message).
/// Returns the messages read from the view.
long runHarvest(rosbag::View& view, const std::vector<cotton_rover::BollDetectionArray>& detections,
                const std::vector<double>& poses, HarvestStack& harvest);

}  // namespace replay
}  // namespace cotton_rover
