// demo_harvest: the demo's harvest report.  Watches the harvest node (harvest/state), the true
// pose (ground_truth/odom) and the bolls' fates (ground_truth/bolls); when the harvest ends (or
// the time runs out) prints the paper's picking table beside its navigation table and exits
// (0 = the harvest finished and picked bolls; the targets are printed, met or not).
// Core: cotton_rover::demo::HarvestDemo.  The field is rebuilt from the scenario file
// (~scenario), the path from the navigation node's own parameters and the workspace and retries
// from the harvest node's.
#include <nav_msgs/Odometry.h>
#include <ros/package.h>
#include <ros/ros.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdio>
#include <cstdlib>
#include <utility>
#include <vector>

#include "cotton_rover/BollTruthArray.h"
#include "cotton_rover/HarvestState.h"
#include "cotton_rover/common/yaml_param_reader.h"
#include "cotton_rover/control/navigator.h"
#include "cotton_rover/demo/harvest_demo.h"
#include "cotton_rover/eval/harvest_run.h"
#include "cotton_rover/task/harvest_config.h"
#include "navigation_conversions.h"
#include "ros_params.h"

using cotton_rover::BollTruthArray;
using cotton_rover::HarvestState;
using cotton_rover::NavigationStatus;

int main(int argc, char** argv) {
  ros::init(argc, argv, "demo_harvest");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  cotton_rover::demo::HarvestDemoParams params;
  if (!cotton_rover::nodes::loadParamsOrComplain(pnh, params)) return 1;
  std::string scenario;
  if (!pnh.getParam("scenario", scenario)) {
    ROS_FATAL("demo_harvest: ~scenario (the simulator's scenario file) is missing");
    return 1;
  }
  cotton_rover::sim::WorldParams world;
  try {
    const auto reader = cotton_rover::common::YamlParamReader::fromFile(scenario);
    const auto errors = cotton_rover::sim::loadWorldParams(reader, world);
    if (!errors.empty()) {
      ROS_FATAL("demo_harvest: scenario %s:\n%s", scenario.c_str(), cotton_rover::common::joinErrors(errors).c_str());
      return 1;
    }
  } catch (const std::exception& e) {
    ROS_FATAL("demo_harvest: cannot read %s: %s", scenario.c_str(), e.what());
    return 1;
  }
  cotton_rover::control::NavigationConfig nav;
  if (!cotton_rover::nodes::loadParamsOrComplain(ros::NodeHandle("navigation"), nav)) return 1;
  std::shared_ptr<const cotton_rover::control::Path> path;
  try {
    path = cotton_rover::control::configuredPath(nav, ros::package::getPath("cotton_rover") + "/config");
  } catch (const std::exception& e) {
    ROS_FATAL("demo_harvest: cannot load the path: %s", e.what());
    return 1;
  }
  cotton_rover::task::HarvestNodeConfig harvest;
  if (!cotton_rover::nodes::loadParamsOrComplain(ros::NodeHandle("harvest"), harvest)) return 1;
  const cotton_rover::eval::ReachEnvelope reach = cotton_rover::eval::reachEnvelopeFor(world, harvest.harvest);
  cotton_rover::demo::HarvestDemo demo(world, path, params, reach, harvest.harvest.max_attempts);

  HarvestState::ConstPtr state;
  double progress = std::numeric_limits<double>::quiet_NaN();  // along the path [m]
  ros::Subscriber nav_sub = nh.subscribe<NavigationStatus>(
      "navigation/status", 5, [&](const NavigationStatus::ConstPtr& m) { progress = m->progress; });
  ros::Time last_truth_bolls;
  ros::Subscriber state_sub = nh.subscribe<HarvestState>(
      "harvest/state", 10, [&](const HarvestState::ConstPtr& m) {
        state = m;
        if (m->running && !demo.started()) demo.start(m->header.stamp.toSec() - m->elapsed);
      });
  ros::Subscriber truth_sub = nh.subscribe<nav_msgs::Odometry>(
      "ground_truth/odom", 50, [&](const nav_msgs::Odometry::ConstPtr& m) {
        cotton_rover::common::Pose2D pose;
        if (cotton_rover::nodes::poseFromOdometry(*m, pose)) demo.addPose(m->header.stamp.toSec(), pose);
      });
  ros::Subscriber bolls_sub = nh.subscribe<BollTruthArray>(
      "ground_truth/bolls", 2, [&](const BollTruthArray::ConstPtr& m) {
        std::vector<std::pair<uint32_t, cotton_rover::sim::BollState>> states;
        states.reserve(m->bolls.size());
        for (const auto& b : m->bolls)
          states.emplace_back(b.id, static_cast<cotton_rover::sim::BollState>(b.state));
        demo.setBollStates(states);
        last_truth_bolls = m->header.stamp;
      });

  std::printf("demo: harvesting %.1f m of path; the report comes when the harvest ends\n", path->length());
  std::fflush(stdout);
  ros::WallRate rate(20.0);
  ros::Time end;
  std::string outcome;
  ros::Time first;
  ros::WallTime last_progress = ros::WallTime::now();
  while (ros::ok()) {
    ros::spinOnce();
    rate.sleep();
    const ros::Time now = ros::Time::now();
    if (now.isZero()) continue;
    if (first.isZero()) first = now;
    // A progress line every 10 s of wall time, so that a newcomer sees the demo is alive.
    if ((ros::WallTime::now() - last_progress).toSec() >= 10.0) {
      last_progress = ros::WallTime::now();
      if (state)
        std::printf("demo: progress: %.1f s of harvest, %.2f of %.1f m along the path, %u bolls picked (machine "
                    "count), state %s\n",
                    state->elapsed, std::isfinite(progress) ? progress : 0.0, path->length(), state->bolls_picked,
                    state->state.c_str());
      else
        std::printf("demo: progress: waiting for the harvest to start (%.0f s of sim time)\n", (now - first).toSec());
      std::fflush(stdout);
    }
    if (outcome.empty()) {
      if (state && demo.started() && !state->running) {
        outcome = state->fault.empty() ? "ended in " + state->state : "FAULT: " + state->fault;
        end = now;
      } else if ((now - first).toSec() > params.timeout) {
        outcome = "timed out";
        end = now;
      }
      continue;
    }
    // Wait for a boll truth message published after the end (1 Hz), then report.
    if (last_truth_bolls > end || (now - end).toSec() > 3.0) break;
  }
  if (outcome.empty()) return 1;  // shut down from outside
  const double t = end.toSec();
  std::printf("%s", demo.summary(outcome, t).c_str());
  {
    // The conditions of these figures, printed next to them.
    double rtf = 1.0;
    if (!ros::param::get("/fake_hardware/realtime_factor", rtf)) ros::param::get("/field_sim/realtime_factor", rtf);
    std::string weights = "?";
    double confidence = NAN;
    ros::param::get("/boll_detector/detector/model_weights", weights);
    ros::param::get("/boll_detector/detector/confidence_threshold", confidence);
    bool motion = false;
    ros::param::get("/boll_detector/motion/enabled", motion);
    std::printf("conditions: scenario %s (seed %d), sim at %.2fx real time, pose from %s, "
                "detector %s at confidence %.2f, motion triangulation %s, harvest mode %s; one run\n",
                scenario.substr(scenario.find_last_of('/') + 1).c_str(), world.seed, rtf, nav.pose_topic.c_str(),
                weights.c_str(), confidence, motion ? "on" : "off", harvest.harvest.mode.c_str());
  }
  if (state) {
    const int truth = demo.table(t).picked;
    const int diff = static_cast<int>(state->bolls_picked) - truth;
    std::printf("harvest: the machine counted %u picked (hose sensor), %u dropped, %u uncertain, %u failed; "
                "truth %d picked: count error %+d (%.1f %%)\n",
                state->bolls_picked, state->bolls_dropped, state->bolls_uncertain, state->bolls_failed, truth, diff,
                truth > 0 ? 100.0 * std::abs(diff) / truth : 0.0);
  }
  // The demo passes when the whole stack harvested the row to its end without a fault; the
  // issue's targets are reported above, met or not.
  const bool finished = state && state->state.rfind("FINISHED", 0) == 0;
  const bool passed = finished && demo.table(t).picked > 0;
  std::printf("  result: %s (%s; issue targets %s)\n", passed ? "PASS" : "FAIL",
              finished ? "harvest finished" : "harvest did NOT finish", demo.targetsMet(t) ? "met" : "NOT met");
  std::fflush(stdout);
  return passed ? 0 : 1;
}
