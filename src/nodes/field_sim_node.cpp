// field_sim: the simulated field, rover and sensors (cotton_rover::sim::World) on ROS topics.
// Publishes /clock and every sensor at its own rate (SimPublisher, shared with fake_hardware);
// runs as fast as it can or at a set factor of real time.  It takes drive/manipulator commands
// and publishes their statuses itself (topic-level adapter, the World's own controller models);
// fake_hardware puts the serial bridges in that place.
#include <ros/ros.h>

#include <memory>

#include "cotton_rover/sim/run_params.h"
#include "ros_params.h"
#include "sim_conversions.h"
#include "sim_publisher.h"

namespace cn = cotton_rover::nodes;
namespace cs = cotton_rover::sim;

int main(int argc, char** argv) {
  ros::init(argc, argv, "field_sim");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  cs::SimRunParams run;
  if (!cn::loadParamsOrComplain(pnh, run)) return 1;
  std::unique_ptr<cs::World> world = cn::loadWorld(run.scenario);
  if (!world) return 1;
  const double offset = run.clock_offset;

  cn::SimPublisher outputs(nh, cn::simPublisherOptions(run), *world);
  ros::Publisher drive_status_pub = nh.advertise<cotton_rover::DriveStatus>("drive/status", 50);
  ros::Publisher manip_status_pub =
      nh.advertise<cotton_rover::ManipulatorStatus>("manipulator/status", 50);
  ros::Subscriber drive_sub = nh.subscribe<cotton_rover::DriveCommand>(
      "drive/command", 20, [&](const cotton_rover::DriveCommand::ConstPtr& m) {
        world->setDriveCommand(cn::toSim(*m));  // the controller model rejects non-finite input
      });
  ros::Subscriber manip_sub = nh.subscribe<cotton_rover::ManipulatorCommand>(
      "manipulator/command", 20, [&](const cotton_rover::ManipulatorCommand::ConstPtr& m) {
        world->setManipulatorCommand(cn::toSim(*m));
      });

  const int64_t tick_ns = static_cast<int64_t>(run.publish_period * 1e9);
  cn::SimPacer pacer(run.realtime_factor);
  ROS_INFO("field_sim: %s, %zu bolls, topic adapter, %s", run.scenario.c_str(),
           world->field().bolls().size(), pacer.paced() ? "paced" : "as fast as possible");

  while (ros::ok()) {
    ros::spinOnce();
    const int64_t target = world->timeNs() + tick_ns;
    while (world->timeNs() < target) world->step();

    outputs.publish(*world);
    for (const auto& s : world->drainDriveStatus()) drive_status_pub.publish(cn::toMsg(s, offset));
    for (const auto& s : world->drainManipulatorStatus())
      manip_status_pub.publish(cn::toMsg(s, offset));

    pacer.wait(world->timeNs());
  }
  return 0;
}
