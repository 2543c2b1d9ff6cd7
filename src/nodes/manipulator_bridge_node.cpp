// manipulator_bridge: the serial link to the manipulator controller
// (cotton_rover::hardware::ManipulatorLink over a SerialLinkRunner).  manipulator/command in,
// manipulator/status and /diagnostics out.  On link loss the core sends STOP with vacuum and
// brush off and refuses commands until the link and a fresh command are back.
#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>

#include <cmath>

#include "bridge_common.h"
#include "cotton_rover/ManipulatorCommand.h"
#include "cotton_rover/ManipulatorStatus.h"
#include "cotton_rover/hardware/bridge_params.h"
#include "cotton_rover/hardware/serial_port.h"
#include "ros_params.h"

namespace ch = cotton_rover::hardware;
namespace cn = cotton_rover::nodes;

namespace {

float finiteOrZero(float v) { return std::isfinite(v) ? v : 0.0f; }

cotton_rover::ManipulatorStatus toMsg(const ch::ManipulatorStatusSi& s, double now) {
  cotton_rover::ManipulatorStatus m;
  m.header.stamp = cn::toRosTime(now);
  m.link = cn::toMsg(s.link);
  m.faults = s.faults;
  m.homed = s.homed;
  m.busy = s.busy;
  m.horizontal_position_steps = s.horizontal_position_steps;
  m.vertical_position_steps = s.vertical_position_steps;
  m.horizontal_position = finiteOrZero(s.horizontal_position);
  m.vertical_position = finiteOrZero(s.vertical_position);
  m.horizontal_home_switch = s.horizontal_home_switch;
  m.horizontal_end_switch = s.horizontal_end_switch;
  m.vertical_home_switch = s.vertical_home_switch;
  m.vertical_end_switch = s.vertical_end_switch;
  m.vacuum = s.vacuum;
  m.brush = s.brush;
  m.hose_count = s.hose_count;
  return m;
}

class ManipulatorBridge {
 public:
  ManipulatorBridge(ros::NodeHandle& nh, ros::NodeHandle& pnh,
                    const ch::ManipulatorBridgeParams& p)
      : params_(p), manip_(p.toConfig()), runner_(manip_.link(), p.port, p.baud), updater_(nh, pnh) {
    status_pub_ = nh.advertise<cotton_rover::ManipulatorStatus>("manipulator/status", 50);
    command_sub_ = nh.subscribe("manipulator/command", 20, &ManipulatorBridge::onCommand, this);
    updater_.setHardwareID("manipulator controller on " + p.port);
    updater_.add("manipulator link", this, &ManipulatorBridge::diagnose);
    timer_ = nh.createSteadyTimer(ros::WallDuration(1.0 / p.update_rate),
                                  &ManipulatorBridge::cycle, this);
    ROS_INFO("manipulator_bridge: %s at %d baud, %.0f Hz", p.port.c_str(), p.baud, p.update_rate);
  }

 private:
  static double now() { return ros::Time::now().toSec(); }

  void onCommand(const cotton_rover::ManipulatorCommand::ConstPtr& m) {
    const double t = now();
    if (t <= 0.0) return;  // no clock yet (sim time before the first /clock)
    ch::ManipulatorCommandSi c;
    c.action = m->action;
    c.horizontal_steps = m->horizontal_steps;
    c.horizontal_direction = m->horizontal_direction;
    c.vertical_steps = m->vertical_steps;
    c.vertical_direction = m->vertical_direction;
    c.max_speed = m->max_speed;
    c.vacuum = m->vacuum;
    c.brush = m->brush;
    const ch::CommandResult r = manip_.command(c, m->header.stamp.toSec(), t);
    if (r != ch::CommandResult::kAccepted)
      ROS_WARN_THROTTLE(params_.warn_period, "manipulator_bridge: command (action %u) %s (link %s)",
                        static_cast<unsigned>(c.action), cn::commandResultName(r),
                        ch::linkStateName(manip_.link().state()));
  }

  void cycle(const ros::SteadyTimerEvent&) {
    const double t = now();
    if (t <= 0.0) return;
    const bool changed = cn::runLinkCycle("manipulator_bridge", params_.port, runner_, manip_, t);
    // A link state change is published at once: a fault must not wait for the next tick.
    if (manip_.takeStatusUpdate() || changed ||
        t - last_publish_ >= 1.0 / params_.down_status_rate || t < last_publish_) {
      const ch::ManipulatorStatusSi s = manip_.status(t);
      if (s.rejected != cotton_rover::protocol::ErrorCode::kNone && s.command_sequence != warned_sequence_) {
        warned_sequence_ = s.command_sequence;
        ROS_WARN("manipulator_bridge: the controller rejected command %u (error %d)",
                 static_cast<unsigned>(s.command_sequence), static_cast<int>(s.rejected));
      }
      status_pub_.publish(toMsg(s, t));
      last_publish_ = t;
    }
    updater_.update();
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    const ch::ManipulatorStatusSi s = manip_.status(now());
    cn::fillLinkDiagnostics(stat, s.link, params_.port, runner_.lastError());
    if (s.link.state == ch::LinkState::kUp && s.faults != 0)
      stat.mergeSummaryf(diagnostic_msgs::DiagnosticStatus::WARN, "manipulator faults 0x%04x",
                         s.faults);
    stat.add("faults", s.faults);
    stat.add("homed", s.homed);
    stat.add("busy", s.busy);
    stat.add("command sequence", s.command_sequence);
    stat.add("acknowledged", s.acknowledged);
    stat.add("rejected (error code)", static_cast<int>(s.rejected));
    stat.add("controller rx errors", s.rx_errors);
    stat.add("controller uptime [ms]", s.uptime_ms);
  }

  ch::ManipulatorBridgeParams params_;
  ch::ManipulatorLink manip_;
  ch::SerialLinkRunner runner_;
  diagnostic_updater::Updater updater_;
  ros::Publisher status_pub_;
  ros::Subscriber command_sub_;
  ros::SteadyTimer timer_;
  double last_publish_ = 0.0;
  uint16_t warned_sequence_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "manipulator_bridge");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  ch::ManipulatorBridgeParams params;
  if (!cn::loadParamsOrComplain(pnh, params)) return 1;
  ManipulatorBridge bridge(nh, pnh, params);
  ros::spin();
  return 0;
}
