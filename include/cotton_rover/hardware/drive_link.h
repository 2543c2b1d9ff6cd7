#pragma once
/// @file drive_link.h
/// The drive bridge without ROS: a Link to the drive controller plus the last command (SI units
/// in, wire units out via protocol/units.h), the motion gate and the decoded status.
///
/// Safety design (issue 4: "losing the link stops the rover"):
///  - The last accepted command is resent every command_period (25 Hz), so the firmware's 250 ms
///    watchdog stays fed while commands keep coming.  Heartbeats never feed it.
///  - Upstream silence: once the last command is older than command_timeout (0.2 s) the bridge
///    sends enable = 0 (the safe state) at the command rate instead, so the drive stops within
///    0.2 s + one command period; the firmware watchdog still covers a dead bridge.
///  - Link loss: UP -> STALE after stale_timeout (0.2 s) without a valid frame.  From then on the
///    gate is closed and the bridge sends enable = 0 (the safe state) at the command rate, so a
///    controller that still hears us stops at once and one that does not is stopped by its own
///    watchdog 250 ms after the last command: the bridge's commanded motion is zero within
///    0.2 s + one update of the link going quiet, the firmware's within 0.25 s.
///  - The gate reopens only when the link is UP again and a command stamped at or after that
///    moment arrives; until then every command is refused (CommandResult::kRefusedLink) and the
///    bridge keeps sending enable = 0.  A controller reboot (unsolicited Hello) counts as a new
///    link.  Non-finite commands are refused and set FAULT_BAD_COMMAND until the next good one.

#include <cstdint>
#include <vector>

#include "cotton_rover/hardware/clock_sync.h"
#include "cotton_rover/hardware/link.h"
#include "cotton_rover/protocol/protocol.h"

namespace cotton_rover {
namespace hardware {

/// cotton_rover/DriveCommand without the header (SI units).
struct DriveCommandSi {
  bool enable = false;
  double throttle = 0.0;        ///< 0 .. 1
  double swashplate = 0.0;      ///< -1 .. 1
  double articulation = 0.0;    ///< target [rad], clamped to +-0.785
  double speed_setpoint = 0.0;  ///< [m/s], informational
};

/// Settings of the drive bridge.
struct DriveLinkConfig {
  LinkConfig link;                     ///< device must stay kDrive
  double command_period = 0.04;        ///< [s] resend period of the last command (25 Hz >= 20 Hz)
  double command_timeout = 0.2;        ///< [s] a command this old is replaced by the safe state; <= 0 = never
  bool deadband_compensation = false;  ///< DriveCommand flag bit1 (firmware dead-band mapping)
};

/// cotton_rover/DriveStatus without the header, SI units, plus wire extras.
struct DriveStatusSi {
  LinkHealth link;
  bool valid = false;                 ///< a status frame has been received since start
  double stamp = 0.0;                 ///< host time at which the controller sampled it [s]
  uint16_t faults = 0;                ///< firmware faults | FAULT_LINK (not UP) | bridge BAD_COMMAND
  bool motion_allowed = false;        ///< firmware allows motion and the link is UP
  int32_t encoder_left_ticks = 0;
  int32_t encoder_right_ticks = 0;
  float speed = 0.0f;                 ///< [m/s]
  float articulation = 0.0f;          ///< [rad]
  float articulation_target = 0.0f;   ///< [rad]
  int8_t articulation_relay = 0;
  float throttle = 0.0f;              ///< applied, 0 .. 1
  float swashplate = 0.0f;            ///< applied, -1 .. 1
  // -- extras
  bool estop_input = false;
  bool deadband = false;
  uint16_t last_command_sequence = 0;
  uint16_t articulation_adc = 0;
  uint32_t uptime_ms = 0;
  uint16_t rx_errors = 0;             ///< the controller's parser error count
};

/// Convert a wire DriveStatus to SI (faults/motion as reported by the firmware, no link info).
DriveStatusSi driveStatusToSi(const protocol::DriveStatus& s);

/// Drive bridge core.  Per cycle (>= 50 Hz): receive(bytes) -> command(...) as they come ->
/// update(now) -> write takeOutput().  Port events go to link().
class DriveLink {
 public:
  explicit DriveLink(const DriveLinkConfig& config = DriveLinkConfig());
  DriveLink(const DriveLink&) = delete;
  DriveLink& operator=(const DriveLink&) = delete;

  /// A command from upstream, stamped @p stamp [s] (<= 0: unstamped, taken as @p now).
  CommandResult command(const DriveCommandSi& cmd, double stamp, double now);
  /// Received bytes.
  void receive(const uint8_t* data, size_t n, double now) { link_.receive(data, n, now); }
  /// Timers and the command resend.
  void update(double now);
  /// Bytes to write to the port.
  std::vector<uint8_t> takeOutput() { return link_.takeOutput(); }

  Link& link() { return link_; }
  const Link& link() const { return link_; }
  const MotionGate& gate() const { return gate_; }
  /// Status as of @p now (last firmware status, link fields and FAULT_LINK filled in).
  DriveStatusSi status(double now) const;
  /// True once per new status frame (publish then).
  bool takeStatusUpdate();
  /// True when the bridge would send a motion-enabling command now (gate open, command fresh).
  bool motionCommanded(double now) const;
  /// The last command frame queued (wire units), and whether any was sent yet.
  const protocol::DriveCommand& lastSent() const { return last_sent_; }
  bool anySent() const { return any_sent_; }

 private:
  void onFrame(const protocol::Frame& f, double now);
  void sendCommand(const protocol::DriveCommand& c, double now);

  DriveLinkConfig cfg_;
  Link link_;
  ClockSync clock_;
  MotionGate gate_;
  protocol::DriveCommand cmd_;  ///< last accepted (wire units)
  bool have_cmd_ = false;
  double cmd_time_ = 0.0;       ///< receive time of the last accepted command
  bool bad_command_ = false;
  uint16_t sequence_ = 0;
  double next_send_ = 0.0;
  LinkState last_state_ = LinkState::kDown;
  protocol::DriveCommand last_sent_;
  bool any_sent_ = false;
  DriveStatusSi status_;
  bool new_status_ = false;
};

}  // namespace hardware
}  // namespace cotton_rover
