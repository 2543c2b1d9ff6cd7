#pragma once
/// @file link.h
/// Host side of one serial link to an Arduino controller (docs/protocol.md), without ROS and
/// without a wall clock: every call takes the current time in seconds from the caller.
///
/// A Link consumes received bytes through protocol::Parser, runs the Hello exchange with the
/// protocol-version check, sends heartbeats and measures their round trip, tracks the link state
/// (DOWN / CONNECTING / UP / STALE, as cotton_rover/LinkStatus) and the reconnect back-off, and
/// queues the bytes to send.  Frames it does not handle itself (status, error replies) go to a
/// frame handler (DriveLink, ManipulatorLink).  The MotionGate turns the link state into the
/// bridge's "refuse motion until the link and a fresh command are back" rule.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "cotton_rover/protocol/protocol.h"

namespace cotton_rover {
namespace hardware {

/// Link state, numbered as cotton_rover/LinkStatus STATE_*.
enum class LinkState : uint8_t {
  kDown = 0,        ///< port absent or closed; motion refused
  kConnecting = 1,  ///< port open, waiting for the controller's Hello (or its version is wrong)
  kUp = 2,          ///< Hello accepted, valid frames flowing
  kStale = 3,       ///< port open but no valid frame within stale_timeout; motion refused
};

/// "DOWN", "CONNECTING", "UP", "STALE".
const char* linkStateName(LinkState s);

/// Timing of one link.  Defaults suit the 20 Hz status of both controllers.
struct LinkConfig {
  protocol::Device device = protocol::Device::kDrive;  ///< controller expected at the far end
  double hello_interval = 0.5;      ///< [s] Hello resend while CONNECTING
  double heartbeat_interval = 0.1;  ///< [s] heartbeat period while UP or STALE (10 Hz)
  double stale_timeout = 0.2;       ///< [s] UP -> STALE without a valid frame (4 status periods)
  double reconnect_initial = 0.5;   ///< [s] first reconnect delay after the port vanished
  double reconnect_max = 5.0;       ///< [s] the delay doubles up to this
};

/// Health of the link: the fields of cotton_rover/LinkStatus plus diagnostics extras.
struct LinkHealth {
  LinkState state = LinkState::kDown;
  uint16_t protocol_version = 0;  ///< from the controller's last Hello (0 = none yet)
  uint32_t frames_received = 0;   ///< valid frames since construction
  uint32_t frame_errors = 0;      ///< rejected candidates: bad CRC + bad length + bad type
  uint32_t reconnects = 0;        ///< times the port was reopened after the first open
  float round_trip_latency = 0;   ///< last heartbeat round trip [s]; NaN when unknown
  float last_frame_age = 0;       ///< [s] since the last valid frame; +inf when none yet
  // -- extras for diagnostic_msgs
  bool version_mismatch = false;  ///< the controller's Hello has another protocol version
  bool wrong_device = false;      ///< the controller's Hello names another device
  uint16_t firmware_version = 0;  ///< from the Hello
  uint8_t reset_flags = 0;        ///< from the Hello (AVR MCUSR)
  uint32_t controller_resets = 0; ///< unsolicited Hellos while UP/STALE (controller rebooted)
  uint32_t decode_errors = 0;     ///< CRC-valid frames whose fields were out of range
  uint32_t garbage_bytes = 0;     ///< bytes skipped between frames
  uint32_t error_replies = 0;     ///< Error frames received from the controller
  protocol::ErrorCode last_error_reply = protocol::ErrorCode::kNone;
  double reconnect_delay = 0;     ///< [s] current back-off (when DOWN)
};

/// Outcome of DriveLink::command() / ManipulatorLink::command().
enum class CommandResult : uint8_t {
  kAccepted = 0,      ///< will be sent (and resent) from the next update()
  kRefusedLink = 1,   ///< link not UP, or the command predates the link coming (back) UP
  kRefusedValue = 2,  ///< a field was NaN / inf (FAULT_BAD_COMMAND until the next good one)
};

/// One serial link (generic over the controller type).  Not copyable.
class Link {
 public:
  /// Called for every valid frame the Link does not consume itself (statuses, errors), and only
  /// after an accepted Hello: a controller of the wrong version or device is never acted on.
  using FrameHandler = std::function<void(const protocol::Frame& frame, double now)>;

  explicit Link(const LinkConfig& config = LinkConfig());
  Link(const Link&) = delete;
  Link& operator=(const Link&) = delete;

  void setFrameHandler(FrameHandler handler) { handler_ = std::move(handler); }
  const LinkConfig& config() const { return cfg_; }

  // -- port events (from SerialPort / SerialLinkRunner)
  /// The port was opened: DOWN -> CONNECTING, buffered input dropped, a Hello queued.
  void portOpened(double now);
  /// The port vanished or was closed: -> DOWN, next reconnect attempt after the back-off.
  void portClosed(double now);
  /// An attempt to open the port failed: the back-off doubles (up to reconnect_max).
  void openFailed(double now);
  /// True when DOWN and the back-off has elapsed (time to try opening the port).
  bool reconnectDue(double now) const;
  /// Time of the next reconnect attempt [s] (meaningful when DOWN).
  double nextReconnectTime() const { return next_reconnect_; }
  /// Current back-off delay [s].
  double reconnectDelay() const { return delay_; }

  // -- data
  /// Feed received bytes (any garbage is fine); frames are handled at once.
  void receive(const uint8_t* data, size_t n, double now);
  /// Timers: state transitions (UP -> STALE), Hello and heartbeat scheduling.  Call at >= 50 Hz.
  void update(double now);
  /// Queue one message for sending (dropped when the port is not open).
  template <class M>
  void send(const M& msg) {
    if (state_ == LinkState::kDown) return;
    uint8_t buf[protocol::kMaxFrameSize];
    const size_t n = protocol::encode(msg, buf, sizeof(buf));
    out_.insert(out_.end(), buf, buf + n);
  }
  /// Bytes to write to the port since the last call (moved out).
  std::vector<uint8_t> takeOutput();
  /// Bytes queued and not yet taken.
  size_t pendingOutput() const { return out_.size(); }

  // -- state
  LinkState state() const { return state_; }
  bool isUp() const { return state_ == LinkState::kUp; }
  /// Times the port was opened (portOpened() calls).
  uint32_t openCount() const { return open_count_; }
  /// Time the link last entered UP [s] (-inf before the first time).
  double upSince() const { return up_since_; }
  /// Increments on every entry into UP (commands from an older epoch are stale).
  uint32_t upEpoch() const { return up_epoch_; }
  LinkHealth health(double now) const;
  /// A frame handler found a CRC-valid frame with out-of-range fields (counted in health()).
  void noteDecodeError() { ++extra_.decode_errors; }
  const protocol::ParserStats& parserStats() const { return parser_.stats(); }

 private:
  void handleFrame(const protocol::Frame& f, double now);
  void setState(LinkState s, double now);
  void sendHeartbeat(double now);

  LinkConfig cfg_;
  FrameHandler handler_;
  protocol::Parser parser_;
  LinkState state_ = LinkState::kDown;
  std::vector<uint8_t> out_;
  bool ever_opened_ = false;
  uint32_t open_count_ = 0;
  bool reached_up_ = false;       ///< UP since the port was last opened
  bool hello_ok_ = false;         ///< a valid Hello of the right version/device since opening
  double last_hello_request_ = -1e300;  ///< time of our last Hello request
  uint16_t last_peer_seq_ = 0;    ///< last heartbeat received from the controller
  uint32_t last_peer_ms_ = 0;
  double up_since_;
  uint32_t up_epoch_ = 0;
  double last_frame_ = 0.0;
  bool have_frame_ = false;
  double next_hello_ = 0.0;
  double next_heartbeat_ = 0.0;
  double delay_ = 0.0;
  double next_reconnect_ = 0.0;
  uint16_t heartbeat_seq_ = 0;
  static constexpr int kHeartbeatHistory = 8;
  uint16_t sent_seq_[kHeartbeatHistory] = {};
  uint32_t sent_ms_[kHeartbeatHistory] = {};
  bool sent_valid_[kHeartbeatHistory] = {};
  float rtt_;
  LinkHealth extra_;  ///< counters and Hello details (state fields filled in health())
};

/// The bridge's motion gate: closed from start-up and whenever the link is not UP; it opens only
/// when the link is UP and a command arrives that was stamped at or after the time the link came
/// (back) UP.  Commands that would move the rover are refused while it is closed.
class MotionGate {
 public:
  /// Track the link (call before offering commands, every cycle).
  void update(const Link& link);
  /// A command stamped @p stamp [s] arrives.  @return true (and the gate opens) when it may be
  /// acted on: link UP and stamp >= link.upSince().
  bool offer(const Link& link, double stamp);
  bool open() const { return open_; }
  /// Close the gate (e.g. the bridge refused a command).
  void close() { open_ = false; }

 private:
  bool open_ = false;
  uint32_t epoch_ = 0;
};

/// Host clock for the protocol: seconds -> u32 milliseconds (wraps every 49.7 days).
uint32_t toWireMs(double seconds);

}  // namespace hardware
}  // namespace cotton_rover
