#pragma once
/// @file harvest_config.h
/// Everything in config/harvest.yaml: the harvest behaviour's parameters (HarvestParams, at the
/// root), the manipulator's axis scaling for turning targets into steps, and the node's own keys.
#include <algorithm>
#include <string>
#include <vector>

#include "cotton_rover/common/params.h"
#include "cotton_rover/task/harvest.h"
#include "cotton_rover/task/manipulator_commander.h"

namespace cotton_rover {
namespace task {

struct HarvestNodeConfig {
  HarvestParams harvest;
  ManipulatorAxes manipulator;
  double rate = 20.0;          ///< [Hz] state machine tick and manipulator keep-alive
  bool auto_start = false;     ///< start harvesting as soon as every input is there
  double start_delay = 3.0;    ///< auto_start: inputs present this long first (filters settle) [s]
  std::string pose_topic = "/odometry/global";  ///< localisation health: this must flow
  std::string odom_frame = "odom";  ///< the local filter's frame: the pose inputs' TF lookups
  bool wait_for_preflight = false;  ///< refuse ~start until preflight/ok is true (rover.launch)

  template <class V>
  void visit(V& v) {
    harvest.visit(v);
    v.group("manipulator", manipulator);
    v.number("rate", rate, 5.0, 200.0, "Hz", "tick rate; >= 5 Hz keeps the controller's 250 ms watchdog fed");
    v.flag("auto_start", auto_start, "start as soon as every input is there (else call ~start)");
    v.number("start_delay", start_delay, 0.0, 600.0, "s", "auto_start: inputs present this long first");
    v.text("pose_topic", pose_topic, {}, "nav_msgs/Odometry whose flow means localisation is alive");
    v.text("odom_frame", odom_frame, {},
           "the local filter's (continuous) frame: motion_compensation and retarget_distance look up odom -> "
           "the detections' frame");
    v.flag("wait_for_preflight", wait_for_preflight, "refuse to start until preflight/ok is true");
  }
  /// Ranges plus HarvestParams' cross-field rules.
  std::vector<std::string> validate() const {
    std::vector<std::string> e = common::validateParams(*this);
    for (const auto& m : harvest.validate())
      if (std::find(e.begin(), e.end(), m) == e.end()) e.push_back(m);
    return e;
  }
};

}  // namespace task
}  // namespace cotton_rover
