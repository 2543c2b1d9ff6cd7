#pragma once
// Shared by drive_bridge and manipulator_bridge: LinkHealth -> LinkStatus / diagnostics, the
// names of command results, and the finite-output check of published statuses.
#include <diagnostic_msgs/DiagnosticStatus.h>
#include <diagnostic_updater/DiagnosticStatusWrapper.h>
#include <ros/console.h>
#include <ros/time.h>

#include <cmath>
#include <string>

#include "cotton_rover/LinkStatus.h"
#include "cotton_rover/hardware/link.h"
#include "cotton_rover/hardware/serial_port.h"

namespace cotton_rover {
namespace nodes {

/// Seconds -> ros::Time (non-negative).
inline ros::Time toRosTime(double seconds) { return ros::Time(seconds > 0.0 ? seconds : 0.0); }

/// Published floats are finite or NaN ("unknown"): an infinite age (no frame yet) becomes NaN.
inline float finiteOrNan(float v) { return std::isfinite(v) ? v : std::nanf(""); }

inline LinkStatus toMsg(const hardware::LinkHealth& h) {
  LinkStatus m;
  m.state = static_cast<uint8_t>(h.state);
  m.protocol_version = h.protocol_version;
  m.frames_received = h.frames_received;
  m.frame_errors = h.frame_errors;
  m.reconnects = h.reconnects;
  m.round_trip_latency = finiteOrNan(h.round_trip_latency);
  m.last_frame_age = finiteOrNan(h.last_frame_age);
  return m;
}

inline const char* commandResultName(hardware::CommandResult r) {
  switch (r) {
    case hardware::CommandResult::kAccepted: return "accepted";
    case hardware::CommandResult::kRefusedLink:
      return "refused: link not up, or the command predates the link coming up";
    case hardware::CommandResult::kRefusedValue: return "refused: a field is NaN or infinite";
  }
  return "?";
}

/// Link part of a bridge's diagnostic status: level from the state, every counter as a value.
inline void fillLinkDiagnostics(diagnostic_updater::DiagnosticStatusWrapper& stat,
                                const hardware::LinkHealth& h, const std::string& port,
                                const std::string& port_error) {
  using diagnostic_msgs::DiagnosticStatus;
  const char* state = hardware::linkStateName(h.state);
  if (h.state == hardware::LinkState::kUp)
    stat.summaryf(DiagnosticStatus::OK, "link UP on %s", port.c_str());
  else if (h.version_mismatch || h.wrong_device)
    stat.summaryf(DiagnosticStatus::ERROR, "link %s on %s: %s", state, port.c_str(),
                  h.version_mismatch ? "protocol version mismatch" : "wrong controller");
  else
    stat.summaryf(DiagnosticStatus::ERROR, "link %s on %s%s%s", state, port.c_str(),
                  port_error.empty() ? "" : ": ", port_error.c_str());
  stat.add("link state", state);
  stat.add("port", port);
  stat.add("port error", port_error);
  stat.add("protocol version", h.protocol_version);
  stat.add("firmware version", h.firmware_version);
  stat.add("frames received", h.frames_received);
  stat.add("frame errors", h.frame_errors);
  stat.add("decode errors", h.decode_errors);
  stat.add("garbage bytes", h.garbage_bytes);
  stat.add("error replies", h.error_replies);
  stat.add("last error reply", static_cast<int>(h.last_error_reply));
  stat.add("reconnects", h.reconnects);
  stat.add("reconnect delay [s]", h.reconnect_delay);
  stat.add("controller resets", h.controller_resets);
  stat.add("reset flags", static_cast<int>(h.reset_flags));
  stat.add("round-trip latency [s]", h.round_trip_latency);
  stat.add("last frame age [s]", h.last_frame_age);
}

/// One bridge cycle: read the port (reconnecting when due), run the link core `bridge`
/// (DriveLink or ManipulatorLink), write what it queued; log a link state change.
/// Returns true when the link state changed (the caller publishes its status at once).
template <class Bridge>
bool runLinkCycle(const char* node, const std::string& port, hardware::SerialLinkRunner& runner,
                  Bridge& bridge, double t) {
  const hardware::LinkState before = bridge.link().state();
  runner.pollInput(t);
  bridge.update(t);
  runner.flushOutput(t);
  const hardware::LinkState after = bridge.link().state();
  if (after == before) return false;
  if (after == hardware::LinkState::kUp)
    ROS_INFO("%s: link UP on %s", node, port.c_str());
  else
    ROS_WARN("%s: link %s on %s%s%s", node, hardware::linkStateName(after), port.c_str(),
             runner.lastError().empty() ? "" : ": ", runner.lastError().c_str());
  return true;
}

}  // namespace nodes
}  // namespace cotton_rover
