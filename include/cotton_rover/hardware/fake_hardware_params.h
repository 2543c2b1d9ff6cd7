#pragma once
/// @file fake_hardware_params.h
/// Parameters of the fake_hardware node (config/fake_hardware.yaml): the field simulator's run
/// settings (the same keys as field_sim's sim::SimRunParams) plus the
/// pseudo-terminals the two emulated controllers listen on.

#include <string>
#include <vector>

#include "cotton_rover/common/params.h"

namespace cotton_rover {
namespace hardware {

struct FakeHardwareParams {
  std::string scenario = "paper_field.yaml";  ///< scenario file (absolute path in launch files)
  double realtime_factor = 1.0;   ///< sim seconds per wall second (> 0: the bridges run on wall time)
  double publish_period = 0.005;  ///< sim time between /clock ticks, serial exchanges, drains [s]
  double clock_offset = 100.0;    ///< ROS time at simulation start [s]
  double truth_rate = 50.0;       ///< ground_truth/odom and joint_states rate [Hz]
  double boll_truth_rate = 1.0;   ///< ground_truth/bolls rate [Hz]
  bool publish_camera = true;     ///< publish the rendered stereo pair and camera_info
  std::string imu1_topic = "/imu_link1/data";
  std::string imu2_topic = "/imu_link2/data";
  std::string gps_topic = "/gps/fix";
  std::string drive_port = "fake_drive";              ///< symlink to the drive controller's pty
  std::string manipulator_port = "fake_manipulator";  ///< symlink to the manipulator's pty
  bool rescale_pot = true;  ///< map the World's pot calibration onto the firmware's

  template <class V>
  void visit(V& v) {
    v.text("scenario", scenario, {}, "scenario file");
    v.number("realtime_factor", realtime_factor, 0.05, 20.0, "x", "sim seconds per wall second");
    v.number("publish_period", publish_period, 0.0005, 0.02, "s", "clock tick and serial exchange");
    v.number("clock_offset", clock_offset, 1.0, 1e9, "s", "ROS time at start");
    v.number("truth_rate", truth_rate, 1.0, 1000.0, "Hz", "ground truth rate");
    v.number("boll_truth_rate", boll_truth_rate, 0.01, 100.0, "Hz", "boll truth rate");
    v.flag("publish_camera", publish_camera, "publish images");
    v.text("imu1_topic", imu1_topic, {}, "IMU 1 topic");
    v.text("imu2_topic", imu2_topic, {}, "IMU 2 topic");
    v.text("gps_topic", gps_topic, {}, "GPS topic");
    v.text("drive_port", drive_port, {}, "symlink to the drive controller's pty");
    v.text("manipulator_port", manipulator_port, {}, "symlink to the manipulator's pty");
    v.flag("rescale_pot", rescale_pot, "map the World's pot calibration onto the firmware's");
  }
  std::vector<std::string> validate() const { return common::validateParams(*this); }
};

}  // namespace hardware
}  // namespace cotton_rover
