// field_sim: the simulated field, rover and sensors (cotton_rover::sim::World) on ROS topics.
// Publishes /clock and every sensor at its own rate; runs as fast as it can or at a set factor of
// real time.  With hardware_interface "topic" it takes drive/manipulator commands and publishes
// their statuses itself (topic-level adapter).
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>

#include <chrono>
#include <memory>
#include <thread>

#include "cotton_rover/common/yaml_param_reader.h"
#include "cotton_rover/sim/run_params.h"
#include "ros_params.h"
#include "sim_conversions.h"

namespace cn = cotton_rover::nodes;
namespace cs = cotton_rover::sim;

namespace {

/// Load the scenario file; on error log every problem and return null.
std::unique_ptr<cs::World> loadWorld(const std::string& path) {
  cs::WorldParams params;
  try {
    const auto reader = cotton_rover::common::YamlParamReader::fromFile(path);
    const auto errors = cs::loadWorldParams(reader, params);
    if (!errors.empty()) {
      ROS_FATAL("field_sim: scenario %s has %zu problem(s):\n%s", path.c_str(), errors.size(),
                cotton_rover::common::joinErrors(errors).c_str());
      return nullptr;
    }
    return std::make_unique<cs::World>(params);
  } catch (const std::exception& e) {
    ROS_FATAL("field_sim: cannot load scenario %s: %s", path.c_str(), e.what());
    return nullptr;
  }
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "field_sim");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  cs::SimRunParams run;
  if (!cn::loadParamsOrComplain(pnh, run)) return 1;
  std::unique_ptr<cs::World> world = loadWorld(run.scenario);
  if (!world) return 1;
  const double offset = run.clock_offset;
  const bool topic_adapter = run.hardware_interface == "topic";

  ros::Publisher clock_pub = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
  ros::Publisher imu1_pub = nh.advertise<sensor_msgs::Imu>(run.imu1_topic, 100);
  ros::Publisher imu2_pub = nh.advertise<sensor_msgs::Imu>(run.imu2_topic, 100);
  ros::Publisher gps_pub = nh.advertise<sensor_msgs::NavSatFix>(run.gps_topic, 10);
  ros::Publisher truth_pub = nh.advertise<nav_msgs::Odometry>("ground_truth/odom", 50);
  ros::Publisher bolls_pub =
      nh.advertise<cotton_rover::BollTruthArray>("ground_truth/bolls", 1, true);
  ros::Publisher joints_pub = nh.advertise<sensor_msgs::JointState>("joint_states", 50);
  ros::Publisher left_pub, right_pub, left_info_pub, right_info_pub;
  if (run.publish_camera) {
    left_pub = nh.advertise<sensor_msgs::Image>("camera/left/image_raw", 2);
    right_pub = nh.advertise<sensor_msgs::Image>("camera/right/image_raw", 2);
    left_info_pub = nh.advertise<sensor_msgs::CameraInfo>("camera/left/camera_info", 2);
    right_info_pub = nh.advertise<sensor_msgs::CameraInfo>("camera/right/camera_info", 2);
  }
  ros::Publisher drive_status_pub, manip_status_pub;
  ros::Subscriber drive_sub, manip_sub;
  if (topic_adapter) {
    drive_status_pub = nh.advertise<cotton_rover::DriveStatus>("drive/status", 50);
    manip_status_pub = nh.advertise<cotton_rover::ManipulatorStatus>("manipulator/status", 50);
    drive_sub = nh.subscribe<cotton_rover::DriveCommand>(
        "drive/command", 20, [&](const cotton_rover::DriveCommand::ConstPtr& m) {
          world->setDriveCommand(cn::toSim(*m));  // the controller model rejects non-finite input
        });
    manip_sub = nh.subscribe<cotton_rover::ManipulatorCommand>(
        "manipulator/command", 20, [&](const cotton_rover::ManipulatorCommand::ConstPtr& m) {
          world->setManipulatorCommand(cn::toSim(*m));
        });
  }

  const double wheel_radius = world->params().drive.encoders.wheel_circumference / (2.0 * M_PI);
  const int64_t tick_ns = static_cast<int64_t>(run.publish_period * 1e9);
  int64_t next_truth_ns = 0, next_bolls_ns = 0;
  const auto wall_start = std::chrono::steady_clock::now();
  ROS_INFO("field_sim: %s, %zu bolls, %s, %s", run.scenario.c_str(),
           world->field().bolls().size(), topic_adapter ? "topic adapter" : "external hardware",
           run.realtime_factor > 0 ? "paced" : "as fast as possible");

  while (ros::ok()) {
    ros::spinOnce();
    const int64_t target = world->timeNs() + tick_ns;
    while (world->timeNs() < target) world->step();

    rosgraph_msgs::Clock clock;
    clock.clock = cn::toRosTime(world->timeNs(), offset);
    clock_pub.publish(clock);

    for (const auto& s : world->drainImu()) {
      const auto msg = cn::toMsg(s, offset);
      (s.frame_id == world->params().imu2.frame_id ? imu2_pub : imu1_pub).publish(msg);
    }
    for (const auto& s : world->drainGps()) gps_pub.publish(cn::toMsg(s, offset));
    for (const auto& s : world->drainDriveStatus())
      if (topic_adapter) drive_status_pub.publish(cn::toMsg(s, offset));
    for (const auto& s : world->drainManipulatorStatus())
      if (topic_adapter) manip_status_pub.publish(cn::toMsg(s, offset));
    for (const auto& f : world->drainCameraFrames()) {
      if (!run.publish_camera) continue;
      const ros::Time stamp = cn::toRosTime(f.stamp_ns, offset);
      left_pub.publish(cn::toMsg(f.left, f.left_info.frame_id, stamp));
      right_pub.publish(cn::toMsg(f.right, f.right_info.frame_id, stamp));
      left_info_pub.publish(cn::toMsg(f.left_info, stamp));
      right_info_pub.publish(cn::toMsg(f.right_info, stamp));
    }
    world->drainPickEvents();  // fates are in the field's ground truth

    if (world->timeNs() >= next_truth_ns) {
      next_truth_ns += static_cast<int64_t>(1e9 / run.truth_rate);
      const cs::RoverTruth truth = world->truth();
      truth_pub.publish(cn::toTruthOdometry(truth, offset));
      joints_pub.publish(cn::toJointState(truth, wheel_radius, offset));
    }
    if (world->timeNs() >= next_bolls_ns) {
      next_bolls_ns += static_cast<int64_t>(1e9 / run.boll_truth_rate);
      bolls_pub.publish(cn::toMsg(world->field(), clock.clock));
    }

    if (run.realtime_factor > 0.0) {
      const auto due = wall_start + std::chrono::nanoseconds(static_cast<int64_t>(
                                        world->timeNs() / run.realtime_factor));
      std::this_thread::sleep_until(due);
    }
  }
  return 0;
}
