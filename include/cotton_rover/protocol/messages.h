#pragma once
/// @file messages.h
/// Payloads of every message type, with explicit little-endian encode/decode and range checks.
/// Units on the wire are integers (see docs/protocol.md): per-mille for throttle and swashplate,
/// milliradians for articulation, mm/s for speeds, steps for manipulator positions, ms for time.
/// Freestanding C++11 (no standard library), shared by firmware, bridges and fake hardware.

#include <stddef.h>
#include <stdint.h>

#include "cotton_rover/protocol/frame.h"

namespace cotton_rover {
namespace protocol {

/// Device identity in Hello.
enum class Device : uint8_t { kHost = 0, kDrive = 1, kManipulator = 2 };

/// Fault bits of DriveStatus.faults (same values as cotton_rover/DriveStatus FAULT_*).
namespace drive_fault {
constexpr uint16_t kEstop = 1;
constexpr uint16_t kWatchdog = 2;
constexpr uint16_t kArticulationSensor = 4;
constexpr uint16_t kArticulationStall = 8;
constexpr uint16_t kEncoder = 16;
constexpr uint16_t kLink = 32;  ///< set by the bridge only
constexpr uint16_t kBadCommand = 64;
constexpr uint16_t kAll = 127;
}  // namespace drive_fault

/// Fault bits of ManipulatorStatus.faults (same values as cotton_rover/ManipulatorStatus).
namespace manipulator_fault {
constexpr uint16_t kEstop = 1;
constexpr uint16_t kWatchdog = 2;
constexpr uint16_t kLimit = 4;
constexpr uint16_t kNotHomed = 8;
constexpr uint16_t kHomingFailed = 16;
constexpr uint16_t kLink = 32;  ///< set by the bridge only
constexpr uint16_t kBadCommand = 64;
constexpr uint16_t kAll = 127;
}  // namespace manipulator_fault

/// Hello (6 bytes).  Host sends it to ask; controllers send it at boot and as the reply.
struct Hello {
  uint16_t protocol_version = kProtocolVersion;
  Device device = Device::kHost;
  uint16_t firmware_version = 0;
  uint8_t reset_flags = 0;  ///< controller: AVR MCUSR at boot (bit0 power-on, bit3 watchdog)
};

/// Heartbeat (12 bytes), both ways.  The receiver answers a heartbeat with its own, echoing
/// sequence and time, so the sender's round trip = now - echo_time_ms.
struct Heartbeat {
  uint16_t sequence = 0;       ///< sender's heartbeat counter
  uint32_t time_ms = 0;        ///< sender's clock [ms]
  uint16_t echo_sequence = 0;  ///< sequence of the last heartbeat received from the peer
  uint32_t echo_time_ms = 0;   ///< time_ms of that heartbeat, unchanged
};

/// Error reply (4 bytes), controller -> host.
struct ErrorReply {
  ErrorCode code = ErrorCode::kNone;
  uint8_t rejected_type = 0;  ///< TYPE byte of the rejected frame (0 if the header was bad)
  uint16_t detail = 0;        ///< command sequence for rejected commands, else 0
};

/// Drive command (11 bytes), host -> drive controller.  Feeds the 250 ms watchdog when valid.
struct DriveCommand {
  static constexpr uint8_t kFlagEnable = 0x01;    ///< 0 = safe state whatever the fields say
  static constexpr uint8_t kFlagDeadband = 0x02;  ///< apply swashplate dead-band compensation
  uint16_t sequence = 0;
  uint8_t flags = 0;
  uint16_t throttle_permille = 0;     ///< 0 (idle) .. 1000 (full)
  int16_t swashplate_permille = 0;    ///< -1000 (full reverse) .. 1000 (full forward)
  int16_t articulation_mrad = 0;      ///< target, + = front half left, -785 .. 785
  int16_t speed_setpoint_mm_s = 0;    ///< informational (logs, fake hardware)
};

/// Drive status (32 bytes), drive controller -> host at 20 Hz.
struct DriveStatus {
  static constexpr uint8_t kFlagMotionAllowed = 0x01;
  static constexpr uint8_t kFlagEstopInput = 0x02;  ///< raw e-stop input active
  static constexpr uint8_t kFlagDeadband = 0x04;    ///< dead-band compensation applied
  uint16_t faults = 0;                  ///< drive_fault bits
  uint8_t flags = 0;
  uint16_t last_command_sequence = 0;   ///< sequence of the last accepted DriveCommand
  int32_t encoder_left_ticks = 0;       ///< cumulative 4x quadrature count (4096 / rev)
  int32_t encoder_right_ticks = 0;
  int16_t speed_mm_s = 0;               ///< mean of both wheels over the last status period
  int16_t articulation_mrad = 0;        ///< measured
  int16_t articulation_target_mrad = 0; ///< target being held
  int8_t articulation_relay = 0;        ///< -1 right, 0 off, +1 left
  uint16_t throttle_permille = 0;       ///< applied, 0 .. 1000
  int16_t swashplate_permille = 0;      ///< applied (before dead-band mapping), -1000 .. 1000
  uint16_t articulation_adc = 0;        ///< raw potentiometer reading 0 .. 1023
  uint32_t uptime_ms = 0;
  uint16_t rx_errors = 0;               ///< frames rejected by the controller's parser (wraps)
};

/// Action of a ManipulatorCommand (same values as cotton_rover/ManipulatorCommand ACTION_*).
enum class ManipulatorAction : uint8_t { kNone = 0, kMove = 1, kHome = 2, kStop = 3 };

/// The paper's 4-byte per-axis command: 24-bit step count + direction byte.
struct AxisCommand {
  static constexpr uint32_t kMaxSteps = 0xFFFFFFUL;
  uint32_t steps = 0;     ///< 0 .. kMaxSteps
  int8_t direction = 0;   ///< -1 (retract / down), 0 (none), +1 (extend / up)
};

/// Manipulator command (14 bytes), host -> manipulator controller.  A MOVE or HOME is executed
/// once per new sequence number; resending the same command (same sequence) only feeds the
/// watchdog, so the bridge repeats its last command as keep-alive.
struct ManipulatorCommand {
  static constexpr uint8_t kFlagVacuum = 0x01;
  static constexpr uint8_t kFlagBrush = 0x02;
  static constexpr uint16_t kMaxSpeedLimit = 1500;  ///< [mm/s]
  uint16_t sequence = 0;
  ManipulatorAction action = ManipulatorAction::kNone;
  AxisCommand horizontal;
  AxisCommand vertical;
  uint16_t max_speed_mm_s = 0;  ///< 0 = controller default, else <= kMaxSpeedLimit
  uint8_t flags = 0;
};

/// Manipulator status (21 bytes), manipulator controller -> host at 20 Hz.
struct ManipulatorStatus {
  static constexpr uint8_t kFlagHomed = 0x01;
  static constexpr uint8_t kFlagBusy = 0x02;
  static constexpr uint8_t kFlagHorizontalHome = 0x04;  ///< switch pressed
  static constexpr uint8_t kFlagHorizontalEnd = 0x08;
  static constexpr uint8_t kFlagVerticalHome = 0x10;
  static constexpr uint8_t kFlagVerticalEnd = 0x20;
  static constexpr uint8_t kFlagVacuum = 0x40;          ///< relay output on
  static constexpr uint8_t kFlagBrush = 0x80;           ///< brush motor output on
  uint16_t faults = 0;  ///< manipulator_fault bits
  uint8_t flags = 0;
  uint16_t last_command_sequence = 0;
  int32_t horizontal_position_steps = 0;
  int32_t vertical_position_steps = 0;
  uint32_t uptime_ms = 0;
  uint16_t rx_errors = 0;
  /// Bolls seen passing the hose's beam-break sensor since boot (debounced interruptions of
  /// the beam; wraps at 65536): the positive evidence of a pick.
  uint16_t hose_count = 0;
};

/// Mechanics shared by firmware and bridges: 400 steps/rev drives, 60 mm of belt per motor rev.
constexpr uint16_t kStepsPerRev = 400;
constexpr float kStepsPerMeter = 400.0f / 0.060f;  ///< 6666.7 steps/m
constexpr int32_t kHorizontalTravelSteps = 4000;   ///< 0.60 m
constexpr int32_t kVerticalTravelSteps = 12667;    ///< 1.90 m
/// Drive mechanics: 4x decoding of 1024-line encoders on 0.3048 m radius wheels.
constexpr int32_t kEncoderTicksPerRev = 4096;
constexpr float kWheelCircumference = 1.9151f;  ///< [m]
constexpr int16_t kMaxArticulationMrad = 785;

/// Range checks (also applied by encode() and decode()); kNone when every field is valid.
ErrorCode validate(const Hello& m);
ErrorCode validate(const Heartbeat& m);
ErrorCode validate(const ErrorReply& m);
ErrorCode validate(const DriveCommand& m);
ErrorCode validate(const DriveStatus& m);
ErrorCode validate(const ManipulatorCommand& m);
ErrorCode validate(const ManipulatorStatus& m);

/// Encode a complete frame into @p out (kMaxFrameSize bytes always suffice).
/// @return bytes written, or 0 if a field is out of range or the buffer is too small.
size_t encode(const Hello& m, uint8_t* out, size_t out_size);
size_t encode(const Heartbeat& m, uint8_t* out, size_t out_size);
size_t encode(const ErrorReply& m, uint8_t* out, size_t out_size);
size_t encode(const DriveCommand& m, uint8_t* out, size_t out_size);
size_t encode(const DriveStatus& m, uint8_t* out, size_t out_size);
size_t encode(const ManipulatorCommand& m, uint8_t* out, size_t out_size);
size_t encode(const ManipulatorStatus& m, uint8_t* out, size_t out_size);

/// Decode a frame delivered by the Parser.  Returns kBadType if the frame is of another type,
/// kBadLength on a length mismatch, kBadValue if a field is out of range (then @p m is
/// unspecified and must not be acted on), kNone on success.
ErrorCode decode(const Frame& f, Hello& m);
ErrorCode decode(const Frame& f, Heartbeat& m);
ErrorCode decode(const Frame& f, ErrorReply& m);
ErrorCode decode(const Frame& f, DriveCommand& m);
ErrorCode decode(const Frame& f, DriveStatus& m);
ErrorCode decode(const Frame& f, ManipulatorCommand& m);
ErrorCode decode(const Frame& f, ManipulatorStatus& m);

}  // namespace protocol
}  // namespace cotton_rover
