#pragma once
/// @file run_params.h
/// How the field_sim node runs a scenario (config/field_sim.yaml); the scenario itself is a
/// WorldParams file in config/scenarios/.

#include <string>
#include <vector>

#include "cotton_rover/common/params.h"

namespace cotton_rover {
namespace sim {

struct SimRunParams {
  std::string scenario = "paper_field.yaml";  ///< scenario file (absolute path in launch files)
  double realtime_factor = 1.0;  ///< sim seconds per wall second; 0 = as fast as possible
  double publish_period = 0.005; ///< sim time between /clock ticks and output drains [s]
  double clock_offset = 100.0;   ///< ROS time at simulation start [s] (ROS treats 0 as unset)
  double truth_rate = 50.0;      ///< ground_truth/odom and joint_states rate [Hz]
  double boll_truth_rate = 1.0;  ///< ground_truth/bolls rate [Hz]
  bool publish_camera = true;    ///< publish the rendered stereo pair and camera_info
  std::string imu1_topic = "/imu_link1/data";  ///< paper's topic names
  std::string imu2_topic = "/imu_link2/data";
  std::string gps_topic = "/gps/fix";

  template <class V>
  void visit(V& v) {
    v.text("scenario", scenario, {}, "scenario file");
    v.number("realtime_factor", realtime_factor, 0.0, 1000.0, "x", "0 = as fast as possible");
    v.number("publish_period", publish_period, 0.0005, 0.1, "s", "clock tick");
    v.number("clock_offset", clock_offset, 1.0, 1e9, "s", "ROS time at start");
    v.number("truth_rate", truth_rate, 1.0, 1000.0, "Hz", "ground truth rate");
    v.number("boll_truth_rate", boll_truth_rate, 0.01, 100.0, "Hz", "boll truth rate");
    v.flag("publish_camera", publish_camera, "publish images");
    v.text("imu1_topic", imu1_topic, {}, "IMU 1 topic");
    v.text("imu2_topic", imu2_topic, {}, "IMU 2 topic");
    v.text("gps_topic", gps_topic, {}, "GPS topic");
  }
  std::vector<std::string> validate() const { return common::validateParams(*this); }
};

}  // namespace sim
}  // namespace cotton_rover
