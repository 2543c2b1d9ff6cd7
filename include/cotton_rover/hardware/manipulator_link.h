#pragma once
/// @file manipulator_link.h
/// The manipulator bridge without ROS: a Link to the manipulator controller, the last command
/// (a new sequence number per upstream command, so a MOVE / HOME / STOP runs exactly once), the
/// keep-alive resend, the motion gate and the decoded status.
///
/// Safety design: the last command is resent every command_period (25 Hz) with the same
/// sequence as keep-alive (feeds the 250 ms watchdog, updates vacuum/brush only).  By default
/// the keep-alive never times out (command_timeout <= 0), because a MOVE is sent once and must
/// be kept alive until it finishes.  On link loss (STALE) the gate closes: the bridge sends a
/// STOP with a new sequence and vacuum/brush off (kept alive as long as the port is open); a
/// controller that does not hear it halts by its own watchdog 250 ms after the last command.
/// The gate reopens on UP + a command stamped after the link came back.  No command is sent
/// before the first status frame of a link, so a new sequence never collides with the one the
/// controller already holds (e.g. after a bridge restart).
///
/// Upstream must publish a MOVE once per intended move: moves are relative, so two messages
/// mean two moves.

#include <cstdint>
#include <vector>

#include "cotton_rover/hardware/link.h"
#include "cotton_rover/protocol/protocol.h"

namespace cotton_rover {
namespace hardware {

/// cotton_rover/ManipulatorCommand without the header.
struct ManipulatorCommandSi {
  uint8_t action = 0;                ///< ACTION_NONE / MOVE / HOME / STOP (0..3)
  uint32_t horizontal_steps = 0;     ///< <= 16 777 215
  int8_t horizontal_direction = 0;   ///< -1, 0, +1
  uint32_t vertical_steps = 0;
  int8_t vertical_direction = 0;
  double max_speed = 0.0;            ///< [m/s], 0 = controller default; clamped to 1.5
  bool vacuum = false;
  bool brush = false;
};

/// Wire command from SI (sequence 0).  @return false for a bad action, direction, step count or
/// a non-finite / negative speed.
bool manipulatorCommandFromSi(const ManipulatorCommandSi& in, protocol::ManipulatorCommand& out);

/// Settings of the manipulator bridge.
struct ManipulatorLinkConfig {
  LinkConfig link;                ///< device is set to kManipulator by the constructor
  double command_period = 0.04;   ///< [s] keep-alive period (25 Hz)
  double command_timeout = 0.0;   ///< [s] stop the keep-alive after this; <= 0 = never
};

/// cotton_rover/ManipulatorStatus without the header, SI units, plus wire extras.
struct ManipulatorStatusSi {
  LinkHealth link;
  bool valid = false;
  double stamp = 0.0;                    ///< receive time of the last status frame [s]
  uint16_t faults = 0;                   ///< firmware faults | FAULT_LINK | bridge BAD_COMMAND
  bool homed = false;
  bool busy = false;
  int32_t horizontal_position_steps = 0;
  int32_t vertical_position_steps = 0;
  float horizontal_position = 0.0f;      ///< [m] = steps / kStepsPerMeter
  float vertical_position = 0.0f;        ///< [m]
  bool horizontal_home_switch = false;
  bool horizontal_end_switch = false;
  bool vertical_home_switch = false;
  bool vertical_end_switch = false;
  bool vacuum = false;
  bool brush = false;
  /// Bolls through the hose's beam-break sensor: the controller's 16-bit count unwrapped, and
  /// carried across controller reboots while the bridge runs (never goes back).
  uint32_t hose_count = 0;
  // -- extras
  uint16_t last_command_sequence = 0;    ///< as reported by the controller
  uint16_t command_sequence = 0;         ///< the bridge's current command sequence
  bool acknowledged = false;             ///< the controller has taken the current command
  /// Error reply of the controller to the current command (kNone if none): kNotHomed and
  /// kBadValue also set FAULT_NOT_HOMED / FAULT_BAD_COMMAND until the next command.
  protocol::ErrorCode rejected = protocol::ErrorCode::kNone;
  uint32_t uptime_ms = 0;
  uint16_t rx_errors = 0;
};

/// Convert a wire ManipulatorStatus to SI (no link info).
ManipulatorStatusSi manipulatorStatusToSi(const protocol::ManipulatorStatus& s);

/// Manipulator bridge core; same cycle as DriveLink.
class ManipulatorLink {
 public:
  explicit ManipulatorLink(const ManipulatorLinkConfig& config = ManipulatorLinkConfig());
  ManipulatorLink(const ManipulatorLink&) = delete;
  ManipulatorLink& operator=(const ManipulatorLink&) = delete;

  /// A command from upstream, stamped @p stamp [s] (<= 0: taken as @p now).
  CommandResult command(const ManipulatorCommandSi& cmd, double stamp, double now);
  void receive(const uint8_t* data, size_t n, double now) { link_.receive(data, n, now); }
  void update(double now);
  std::vector<uint8_t> takeOutput() { return link_.takeOutput(); }

  Link& link() { return link_; }
  const Link& link() const { return link_; }
  const MotionGate& gate() const { return gate_; }
  ManipulatorStatusSi status(double now) const;
  bool takeStatusUpdate();
  const protocol::ManipulatorCommand& lastSent() const { return last_sent_; }
  bool anySent() const { return any_sent_; }

 private:
  void onFrame(const protocol::Frame& f, double now);
  uint16_t nextSequence();
  void sendCommand(const protocol::ManipulatorCommand& c, double now);

  ManipulatorLinkConfig cfg_;
  Link link_;
  MotionGate gate_;
  protocol::ManipulatorCommand cmd_;
  bool have_cmd_ = false;
  bool cmd_sequence_pending_ = false;
  protocol::ErrorCode rejected_ = protocol::ErrorCode::kNone;  ///< Error reply to cmd_
  double cmd_time_ = 0.0;
  bool bad_command_ = false;
  uint16_t sequence_ = 0;
  protocol::ManipulatorCommand safe_;  ///< STOP, vacuum/brush off
  bool safe_pending_ = true;           ///< a new STOP sequence is due
  uint32_t status_open_ = 0;           ///< Link::openCount() at the last status (0 = none)
  double next_send_ = 0.0;
  LinkState last_state_ = LinkState::kDown;
  protocol::ManipulatorCommand last_sent_;
  bool any_sent_ = false;
  ManipulatorStatusSi status_;
  bool new_status_ = false;
  uint32_t hose_total_ = 0;     ///< unwrapped hose count
  uint16_t hose_raw_ = 0;       ///< controller's count in the last status
  uint32_t hose_uptime_ms_ = 0; ///< controller's uptime in the last status
  bool have_hose_ = false;
};

}  // namespace hardware
}  // namespace cotton_rover
