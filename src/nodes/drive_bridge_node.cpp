// drive_bridge: the serial link to the drive controller (cotton_rover::hardware::DriveLink over a
// SerialLinkRunner).  drive/command in, drive/status and /diagnostics out.  Losing the link
// stops the rover: the core refuses motion until the link and a fresh command are back.
#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>

#include <cmath>

#include "bridge_common.h"
#include "cotton_rover/DriveCommand.h"
#include "cotton_rover/DriveStatus.h"
#include "cotton_rover/hardware/bridge_params.h"
#include "cotton_rover/hardware/serial_port.h"
#include "ros_params.h"

namespace ch = cotton_rover::hardware;
namespace cn = cotton_rover::nodes;

namespace {

float finiteOrZero(float v) { return std::isfinite(v) ? v : 0.0f; }

cotton_rover::DriveStatus toMsg(const ch::DriveStatusSi& s, double now, bool fresh) {
  cotton_rover::DriveStatus m;
  // A status just received carries the controller's sample time (encoder ticks are read then);
  // a repeated one (link not up) is stamped now.
  m.header.stamp = cn::toRosTime(fresh && s.valid ? s.stamp : now);
  m.link = cn::toMsg(s.link);
  m.faults = s.faults;
  m.motion_allowed = s.motion_allowed;
  m.encoder_left_ticks = s.encoder_left_ticks;
  m.encoder_right_ticks = s.encoder_right_ticks;
  m.speed = finiteOrZero(s.speed);
  m.articulation = finiteOrZero(s.articulation);
  m.articulation_target = finiteOrZero(s.articulation_target);
  m.articulation_relay = s.articulation_relay;
  m.throttle = finiteOrZero(s.throttle);
  m.swashplate = finiteOrZero(s.swashplate);
  // A non-finite reading never reaches a consumer as "motion allowed".
  if (!std::isfinite(s.speed) || !std::isfinite(s.throttle) || !std::isfinite(s.swashplate))
    m.motion_allowed = false;
  return m;
}

class DriveBridge {
 public:
  DriveBridge(ros::NodeHandle& nh, ros::NodeHandle& pnh, const ch::DriveBridgeParams& p)
      : params_(p), drive_(p.toConfig()), runner_(drive_.link(), p.port, p.baud), updater_(nh, pnh) {
    status_pub_ = nh.advertise<cotton_rover::DriveStatus>("drive/status", 50);
    command_sub_ = nh.subscribe("drive/command", 20, &DriveBridge::onCommand, this);
    updater_.setHardwareID("drive controller on " + p.port);
    updater_.add("drive link", this, &DriveBridge::diagnose);
    timer_ = nh.createSteadyTimer(ros::WallDuration(1.0 / p.update_rate), &DriveBridge::cycle, this);
    ROS_INFO("drive_bridge: %s at %d baud, %.0f Hz", p.port.c_str(), p.baud, p.update_rate);
  }

 private:
  static double now() { return ros::Time::now().toSec(); }

  void onCommand(const cotton_rover::DriveCommand::ConstPtr& m) {
    const double t = now();
    if (t <= 0.0) return;  // no clock yet (sim time before the first /clock)
    ch::DriveCommandSi c;
    c.enable = m->enable;
    c.throttle = m->throttle;
    c.swashplate = m->swashplate;
    c.articulation = m->articulation;
    c.speed_setpoint = m->speed_setpoint;
    const ch::CommandResult r = drive_.command(c, m->header.stamp.toSec(), t);
    if (r != ch::CommandResult::kAccepted && c.enable)
      ROS_WARN_THROTTLE(params_.warn_period, "drive_bridge: command %s (link %s)",
                        cn::commandResultName(r), ch::linkStateName(drive_.link().state()));
  }

  void cycle(const ros::SteadyTimerEvent&) {
    const double t = now();
    if (t <= 0.0) return;
    const bool changed = cn::runLinkCycle("drive_bridge", params_.port, runner_, drive_, t);
    // A status per firmware status frame; without frames (link not up) at down_status_rate, so
    // FAULT_LINK is visible to every consumer; a link state change at once.
    const bool fresh = drive_.takeStatusUpdate();
    if (fresh || changed || t - last_publish_ >= 1.0 / params_.down_status_rate ||
        t < last_publish_) {
      status_pub_.publish(toMsg(drive_.status(t), t, fresh));
      last_publish_ = t;
    }
    updater_.update();
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    const double t = now();
    const ch::DriveStatusSi s = drive_.status(t);
    cn::fillLinkDiagnostics(stat, s.link, params_.port, runner_.lastError());
    if (s.link.state == ch::LinkState::kUp && s.faults != 0)
      stat.mergeSummaryf(diagnostic_msgs::DiagnosticStatus::WARN, "drive faults 0x%04x", s.faults);
    stat.add("faults", s.faults);
    stat.add("motion allowed", s.motion_allowed);
    stat.add("motion commanded", drive_.motionCommanded(t));
    stat.add("e-stop input", s.estop_input);
    stat.add("controller rx errors", s.rx_errors);
    stat.add("controller uptime [ms]", s.uptime_ms);
  }

  ch::DriveBridgeParams params_;
  ch::DriveLink drive_;
  ch::SerialLinkRunner runner_;
  diagnostic_updater::Updater updater_;
  ros::Publisher status_pub_;
  ros::Subscriber command_sub_;
  ros::SteadyTimer timer_;
  double last_publish_ = 0.0;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "drive_bridge");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  ch::DriveBridgeParams params;
  if (!cn::loadParamsOrComplain(pnh, params)) return 1;
  DriveBridge bridge(nh, pnh, params);
  ros::spin();
  return 0;
}
