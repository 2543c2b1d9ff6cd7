#pragma once
/// @file bridge_params.h
/// Parameters of the serial bridge nodes (drive_bridge, manipulator_bridge) in the parameter
/// convention of common/params.h (config/drive_bridge.yaml, config/manipulator_bridge.yaml),
/// and their conversion to the link cores' configs (DriveLinkConfig, ManipulatorLinkConfig).

#include <string>
#include <vector>

#include "cotton_rover/common/params.h"
#include "cotton_rover/hardware/drive_link.h"
#include "cotton_rover/hardware/manipulator_link.h"

namespace cotton_rover {
namespace hardware {

/// Timing of one serial link (LinkConfig without the device), under "link/".
struct LinkTimingParams {
  double hello_interval = 0.5;      ///< [s] Hello resend while CONNECTING
  double heartbeat_interval = 0.1;  ///< [s] heartbeat period while UP or STALE
  double stale_timeout = 0.2;       ///< [s] UP -> STALE without a valid frame
  double reconnect_initial = 0.5;   ///< [s] first reconnect delay after the port vanished
  double reconnect_max = 5.0;       ///< [s] the reconnect delay doubles up to this

  template <class V>
  void visit(V& v) {
    v.number("hello_interval", hello_interval, 0.05, 10.0, "s", "Hello resend while connecting");
    v.number("heartbeat_interval", heartbeat_interval, 0.01, 1.0, "s", "heartbeat period");
    v.number("stale_timeout", stale_timeout, 0.05, 2.0, "s", "UP -> STALE without a frame");
    v.number("reconnect_initial", reconnect_initial, 0.05, 10.0, "s", "first reconnect delay");
    v.number("reconnect_max", reconnect_max, 0.1, 60.0, "s", "longest reconnect delay");
  }
  std::vector<std::string> validate() const { return common::validateParams(*this); }

  LinkConfig toConfig(protocol::Device device) const {
    LinkConfig c;
    c.device = device;
    c.hello_interval = hello_interval;
    c.heartbeat_interval = heartbeat_interval;
    c.stale_timeout = stale_timeout;
    c.reconnect_initial = reconnect_initial;
    c.reconnect_max = reconnect_max;
    return c;
  }
};

/// Settings shared by both bridge nodes.
struct BridgePortParams {
  std::string port = "/dev/ttyACM0";  ///< serial device (or a symlink to one)
  int baud = 115200;                  ///< serial baud rate
  double update_rate = 100.0;         ///< [Hz] bridge cycle: read, link timers, write
  double down_status_rate = 5.0;      ///< [Hz] status publishing while no status frames arrive
  double diagnostic_period = 1.0;     ///< [s] /diagnostics period (read by diagnostic_updater too)
  double warn_period = 2.0;           ///< [s] throttle of the "command refused" warnings
};

/// drive_bridge (config/drive_bridge.yaml).
struct DriveBridgeParams : BridgePortParams {
  LinkTimingParams link;
  double command_period = 0.04;        ///< [s] resend period of the last command
  double command_timeout = 0.2;        ///< [s] a command this old is replaced by the safe state; 0 = never
  bool deadband_compensation = false;  ///< firmware swashplate dead-band mapping

  template <class V>
  void visit(V& v) {
    v.text("port", port, {}, "serial port of the drive controller");
    v.integer("baud", baud, 9600, 1000000, "baud", "serial baud rate");
    v.number("update_rate", update_rate, 50.0, 1000.0, "Hz", "bridge cycle rate");
    v.number("down_status_rate", down_status_rate, 0.5, 50.0, "Hz", "status rate without frames");
    v.number("diagnostic_period", diagnostic_period, 0.1, 60.0, "s", "diagnostics period");
    v.number("warn_period", warn_period, 0.1, 600.0, "s", "refused-command warning throttle");
    v.group("link", link);
    v.number("command_period", command_period, 0.005, 0.2, "s", "command resend period");
    v.number("command_timeout", command_timeout, 0.0, 10.0, "s", "safe state after; 0 = never");
    v.flag("deadband_compensation", deadband_compensation, "firmware dead-band mapping");
  }
  std::vector<std::string> validate() const { return common::validateParams(*this); }

  DriveLinkConfig toConfig() const {
    DriveLinkConfig c;
    c.link = link.toConfig(protocol::Device::kDrive);
    c.command_period = command_period;
    c.command_timeout = command_timeout;
    c.deadband_compensation = deadband_compensation;
    return c;
  }
};

/// manipulator_bridge (config/manipulator_bridge.yaml).
struct ManipulatorBridgeParams : BridgePortParams {
  LinkTimingParams link;
  double command_period = 0.04;  ///< [s] keep-alive period of the last command
  double command_timeout = 0.0;  ///< [s] stop the keep-alive after this; 0 = never

  ManipulatorBridgeParams() { port = "/dev/ttyACM1"; }

  template <class V>
  void visit(V& v) {
    v.text("port", port, {}, "serial port of the manipulator controller");
    v.integer("baud", baud, 9600, 1000000, "baud", "serial baud rate");
    v.number("update_rate", update_rate, 50.0, 1000.0, "Hz", "bridge cycle rate");
    v.number("down_status_rate", down_status_rate, 0.5, 50.0, "Hz", "status rate without frames");
    v.number("diagnostic_period", diagnostic_period, 0.1, 60.0, "s", "diagnostics period");
    v.number("warn_period", warn_period, 0.1, 600.0, "s", "refused-command warning throttle");
    v.group("link", link);
    v.number("command_period", command_period, 0.005, 0.2, "s", "keep-alive period");
    v.number("command_timeout", command_timeout, 0.0, 3600.0, "s", "stop keep-alive; 0 = never");
  }
  std::vector<std::string> validate() const { return common::validateParams(*this); }

  ManipulatorLinkConfig toConfig() const {
    ManipulatorLinkConfig c;
    c.link = link.toConfig(protocol::Device::kManipulator);
    c.command_period = command_period;
    c.command_timeout = command_timeout;
    return c;
  }
};

}  // namespace hardware
}  // namespace cotton_rover
