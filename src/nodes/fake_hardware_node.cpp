// fake_hardware: the simulated field and rover (sim::World) with both Arduino controllers
// emulated byte for byte (hardware::EmulatedHardware: the firmware's own logic) behind
// pseudo-terminals, so drive_bridge and manipulator_bridge talk to it exactly as to the rover's
// /dev/ttyACM*.  Publishes /clock and every sensor like field_sim (SimPublisher), but not
// drive/status or manipulator/status: the bridges do.
//
// ~cable (std_msgs/Bool): false cuts both serial cables (bytes dropped both ways, the ptys stay
// open), true reconnects them; for link-loss tests.
// ~gps_lost, ~camera_frozen, ~imu_nan (std_msgs/Bool): sensor faults for the fault rostest
// (SensorFaults: no GPS fixes; the last stereo pair repeated with its stamp; NaN IMU samples).
// Publishes fake_hardware/outputs (FakeHardwareOutputs): the emulated controllers' pins each tick,
// so a test sees what the actuators do whatever the bridges believe.
#include <ros/ros.h>
#include <std_msgs/Bool.h>
#include <sys/stat.h>

#include <cerrno>
#include <memory>
#include <string>
#include <vector>

#include "cotton_rover/FakeHardwareOutputs.h"
#include "cotton_rover/hardware/fake_hardware_params.h"
#include "cotton_rover/hardware/serial_port.h"
#include "cotton_rover/hardware/sim_coupling.h"
#include "ros_params.h"
#include "sim_publisher.h"

namespace ch = cotton_rover::hardware;
namespace cn = cotton_rover::nodes;
namespace cs = cotton_rover::sim;

namespace {

/// mkdir -p of the directory holding @p path.
bool makeParentDirs(const std::string& path) {
  for (size_t i = path.find('/', 1); i != std::string::npos; i = path.find('/', i + 1)) {
    const std::string dir = path.substr(0, i);
    if (::mkdir(dir.c_str(), 0755) != 0 && errno != EEXIST) return false;
  }
  return true;
}

/// The emulated controllers' pins at @p stamp.
cotton_rover::FakeHardwareOutputs toOutputsMsg(ch::EmulatedHardware& hw, const ros::Time& stamp) {
  cotton_rover::FakeHardwareOutputs m;
  m.header.stamp = stamp;
  const auto& d = hw.drive().outputs();
  const auto safe = hw.drive().core().safeOutputs();
  m.throttle_us = d.throttle_us;
  m.swash_us = d.swash_us;
  m.articulation_relay = d.relay;
  m.drive_safe = d.throttle_us == safe.throttle_us && d.swash_us == safe.swash_us && d.relay == safe.relay;
  m.vacuum = hw.manipulator().vacuum();
  m.brush = hw.manipulator().brush();
  m.horizontal_pulses = hw.manipulator().horizontalPulses();
  m.vertical_pulses = hw.manipulator().verticalPulses();
  return m;
}

bool openPty(ch::PtyPair& pty, const std::string& link, const char* what) {
  if (!makeParentDirs(link) || !pty.open(link)) {
    ROS_FATAL("fake_hardware: cannot create the %s port %s: %s", what, link.c_str(),
              pty.lastError().c_str());
    return false;
  }
  ROS_INFO("fake_hardware: %s controller on %s -> %s", what, pty.linkPath().c_str(),
           pty.slavePath().c_str());
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "fake_hardware");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  ch::FakeHardwareParams params;
  if (!cn::loadParamsOrComplain(pnh, params)) return 1;
  std::unique_ptr<cs::World> world = cn::loadWorld(params.scenario);
  if (!world) return 1;

  ch::EmulatedHardwareConfig hw_config;
  hw_config.rescale_pot = params.rescale_pot;
  ch::EmulatedHardware hw(*world, hw_config);
  ch::PtyPair drive_pty, manip_pty;
  if (!openPty(drive_pty, params.drive_port, "drive") ||
      !openPty(manip_pty, params.manipulator_port, "manipulator"))
    return 1;

  bool cable = true;
  ros::Subscriber cable_sub = pnh.subscribe<std_msgs::Bool>(
      "cable", 5, [&cable](const std_msgs::Bool::ConstPtr& m) {
        if (m->data != cable) ROS_WARN("fake_hardware: serial cables %s", m->data ? "reconnected" : "cut");
        cable = m->data;
      });

  cn::SimPublisher outputs(nh, cn::simPublisherOptions(params), *world);
  ros::Publisher pins_pub = nh.advertise<cotton_rover::FakeHardwareOutputs>("fake_hardware/outputs", 50);
  std::vector<ros::Subscriber> fault_subs;
  const auto faultTopic = [&](const std::string& name, bool cn::SensorFaults::*flag) {
    fault_subs.push_back(pnh.subscribe<std_msgs::Bool>(
        name, 5, [&outputs, name, flag](const std_msgs::Bool::ConstPtr& m) {
          cn::SensorFaults f = outputs.faults();
          if (f.*flag != m->data) ROS_WARN("fake_hardware: fault %s %s", name.c_str(), m->data ? "ON" : "off");
          f.*flag = m->data;
          outputs.setFaults(f);
        }));
  };
  faultTopic("gps_lost", &cn::SensorFaults::gps_lost);
  faultTopic("camera_frozen", &cn::SensorFaults::camera_frozen);
  faultTopic("imu_nan", &cn::SensorFaults::imu_nan);
  const int64_t tick_ns = static_cast<int64_t>(params.publish_period * 1e9);
  cn::SimPacer pacer(params.realtime_factor);
  ROS_INFO("fake_hardware: %s, %zu bolls, %.2fx real time", params.scenario.c_str(),
           world->field().bolls().size(), params.realtime_factor);

  std::vector<uint8_t> buf;
  while (ros::ok()) {
    ros::spinOnce();
    // Host -> controllers: what the bridges wrote since the last tick.
    buf.clear();
    drive_pty.read(buf);
    if (cable && !buf.empty()) hw.drive().receive(buf.data(), buf.size());
    buf.clear();
    manip_pty.read(buf);
    if (cable && !buf.empty()) hw.manipulator().receive(buf.data(), buf.size());

    const int64_t target = world->timeNs() + tick_ns;
    while (world->timeNs() < target) hw.step();

    // Controllers -> host.
    const std::vector<uint8_t> drive_out = hw.drive().takeOutput();
    const std::vector<uint8_t> manip_out = hw.manipulator().takeOutput();
    if (cable) {
      drive_pty.write(drive_out);
      manip_pty.write(manip_out);
    }

    outputs.publish(*world);
    pins_pub.publish(toOutputsMsg(hw, outputs.rosTime(world->timeNs())));
    world->drainDriveStatus();  // the World's own controller models are bypassed
    world->drainManipulatorStatus();
    pacer.wait(world->timeNs());
  }
  return 0;
}
