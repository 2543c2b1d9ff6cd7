// Payload encode/decode for every message type: explicit little-endian, range-checked.
#include "cotton_rover/protocol/messages.h"

#include "cotton_rover/protocol/wire.h"

namespace cotton_rover {
namespace protocol {

// Out-of-class definitions so the constants may be odr-used under C++11/14.
constexpr uint8_t DriveCommand::kFlagEnable;
constexpr uint8_t DriveCommand::kFlagDeadband;
constexpr uint8_t DriveStatus::kFlagMotionAllowed;
constexpr uint8_t DriveStatus::kFlagEstopInput;
constexpr uint8_t DriveStatus::kFlagDeadband;
constexpr uint32_t AxisCommand::kMaxSteps;
constexpr uint8_t ManipulatorCommand::kFlagVacuum;
constexpr uint8_t ManipulatorCommand::kFlagBrush;
constexpr uint16_t ManipulatorCommand::kMaxSpeedLimit;
constexpr uint8_t ManipulatorStatus::kFlagHomed;
constexpr uint8_t ManipulatorStatus::kFlagBusy;
constexpr uint8_t ManipulatorStatus::kFlagHorizontalHome;
constexpr uint8_t ManipulatorStatus::kFlagHorizontalEnd;
constexpr uint8_t ManipulatorStatus::kFlagVerticalHome;
constexpr uint8_t ManipulatorStatus::kFlagVerticalEnd;
constexpr uint8_t ManipulatorStatus::kFlagVacuum;
constexpr uint8_t ManipulatorStatus::kFlagBrush;

namespace {

bool inRange(int32_t v, int32_t lo, int32_t hi) { return v >= lo && v <= hi; }
bool validDirection(int8_t d) { return d >= -1 && d <= 1; }

/// Common prologue of every decode(): type and length must match.
ErrorCode checkFrame(const Frame& f, MsgType type) {
  if (f.type != type) return ErrorCode::kBadType;
  if (static_cast<int>(f.length) != expectedPayloadLength(static_cast<uint8_t>(type))) {
    return ErrorCode::kBadLength;
  }
  return ErrorCode::kNone;
}

/// Validate, then frame the payload written by @p fill.
template <class M, class Fill>
size_t encodeWith(const M& m, MsgType type, uint8_t* out, size_t out_size, Fill fill) {
  if (validate(m) != ErrorCode::kNone) return 0;
  uint8_t p[kMaxPayload];
  const int n = expectedPayloadLength(static_cast<uint8_t>(type));
  fill(m, p);
  return encodeFrame(type, p, static_cast<size_t>(n), out, out_size);
}

void putAxis(uint8_t* p, const AxisCommand& a) {
  putU24(p, a.steps);
  putI8(p + 3, a.direction);
}
void getAxis(const uint8_t* p, AxisCommand& a) {
  a.steps = getU24(p);
  a.direction = getI8(p + 3);
}

}  // namespace

// ---------------------------------------------------------------- validate

ErrorCode validate(const Hello& m) {
  return static_cast<uint8_t>(m.device) <= 2 ? ErrorCode::kNone : ErrorCode::kBadValue;
}
ErrorCode validate(const Heartbeat&) { return ErrorCode::kNone; }
ErrorCode validate(const ErrorReply& m) {
  return static_cast<uint8_t>(m.code) <= static_cast<uint8_t>(ErrorCode::kBadVersion)
             ? ErrorCode::kNone
             : ErrorCode::kBadValue;
}
ErrorCode validate(const DriveCommand& m) {
  const bool ok = (m.flags & ~(DriveCommand::kFlagEnable | DriveCommand::kFlagDeadband)) == 0 &&
                  m.throttle_permille <= 1000 && inRange(m.swashplate_permille, -1000, 1000) &&
                  inRange(m.articulation_mrad, -kMaxArticulationMrad, kMaxArticulationMrad);
  return ok ? ErrorCode::kNone : ErrorCode::kBadValue;
}
ErrorCode validate(const DriveStatus& m) {
  const bool ok = (m.faults & ~drive_fault::kAll) == 0 && (m.flags & ~0x07u) == 0 &&
                  validDirection(m.articulation_relay) && m.throttle_permille <= 1000 &&
                  inRange(m.swashplate_permille, -1000, 1000) && m.articulation_adc <= 1023;
  return ok ? ErrorCode::kNone : ErrorCode::kBadValue;
}
ErrorCode validate(const ManipulatorCommand& m) {
  const bool ok =
      static_cast<uint8_t>(m.action) <= static_cast<uint8_t>(ManipulatorAction::kStop) &&
      m.horizontal.steps <= AxisCommand::kMaxSteps && m.vertical.steps <= AxisCommand::kMaxSteps &&
      validDirection(m.horizontal.direction) && validDirection(m.vertical.direction) &&
      m.max_speed_mm_s <= ManipulatorCommand::kMaxSpeedLimit &&
      (m.flags & ~(ManipulatorCommand::kFlagVacuum | ManipulatorCommand::kFlagBrush)) == 0;
  return ok ? ErrorCode::kNone : ErrorCode::kBadValue;
}
ErrorCode validate(const ManipulatorStatus& m) {
  return (m.faults & ~manipulator_fault::kAll) == 0 ? ErrorCode::kNone : ErrorCode::kBadValue;
}

// ---------------------------------------------------------------- encode

size_t encode(const Hello& m, uint8_t* out, size_t out_size) {
  return encodeWith(m, MsgType::kHello, out, out_size, [](const Hello& v, uint8_t* p) {
    putU16(p, v.protocol_version);
    p[2] = static_cast<uint8_t>(v.device);
    putU16(p + 3, v.firmware_version);
    p[5] = v.reset_flags;
  });
}

size_t encode(const Heartbeat& m, uint8_t* out, size_t out_size) {
  return encodeWith(m, MsgType::kHeartbeat, out, out_size, [](const Heartbeat& v, uint8_t* p) {
    putU16(p, v.sequence);
    putU32(p + 2, v.time_ms);
    putU16(p + 6, v.echo_sequence);
    putU32(p + 8, v.echo_time_ms);
  });
}

size_t encode(const ErrorReply& m, uint8_t* out, size_t out_size) {
  return encodeWith(m, MsgType::kError, out, out_size, [](const ErrorReply& v, uint8_t* p) {
    p[0] = static_cast<uint8_t>(v.code);
    p[1] = v.rejected_type;
    putU16(p + 2, v.detail);
  });
}

size_t encode(const DriveCommand& m, uint8_t* out, size_t out_size) {
  return encodeWith(m, MsgType::kDriveCommand, out, out_size,
                    [](const DriveCommand& v, uint8_t* p) {
                      putU16(p, v.sequence);
                      p[2] = v.flags;
                      putU16(p + 3, v.throttle_permille);
                      putI16(p + 5, v.swashplate_permille);
                      putI16(p + 7, v.articulation_mrad);
                      putI16(p + 9, v.speed_setpoint_mm_s);
                    });
}

size_t encode(const DriveStatus& m, uint8_t* out, size_t out_size) {
  return encodeWith(m, MsgType::kDriveStatus, out, out_size, [](const DriveStatus& v, uint8_t* p) {
    putU16(p, v.faults);
    p[2] = v.flags;
    putU16(p + 3, v.last_command_sequence);
    putI32(p + 5, v.encoder_left_ticks);
    putI32(p + 9, v.encoder_right_ticks);
    putI16(p + 13, v.speed_mm_s);
    putI16(p + 15, v.articulation_mrad);
    putI16(p + 17, v.articulation_target_mrad);
    putI8(p + 19, v.articulation_relay);
    putU16(p + 20, v.throttle_permille);
    putI16(p + 22, v.swashplate_permille);
    putU16(p + 24, v.articulation_adc);
    putU32(p + 26, v.uptime_ms);
    putU16(p + 30, v.rx_errors);
  });
}

size_t encode(const ManipulatorCommand& m, uint8_t* out, size_t out_size) {
  return encodeWith(m, MsgType::kManipulatorCommand, out, out_size,
                    [](const ManipulatorCommand& v, uint8_t* p) {
                      putU16(p, v.sequence);
                      p[2] = static_cast<uint8_t>(v.action);
                      putAxis(p + 3, v.horizontal);
                      putAxis(p + 7, v.vertical);
                      putU16(p + 11, v.max_speed_mm_s);
                      p[13] = v.flags;
                    });
}

size_t encode(const ManipulatorStatus& m, uint8_t* out, size_t out_size) {
  return encodeWith(m, MsgType::kManipulatorStatus, out, out_size,
                    [](const ManipulatorStatus& v, uint8_t* p) {
                      putU16(p, v.faults);
                      p[2] = v.flags;
                      putU16(p + 3, v.last_command_sequence);
                      putI32(p + 5, v.horizontal_position_steps);
                      putI32(p + 9, v.vertical_position_steps);
                      putU32(p + 13, v.uptime_ms);
                      putU16(p + 17, v.rx_errors);
                      putU16(p + 19, v.hose_count);
                    });
}

// ---------------------------------------------------------------- decode

ErrorCode decode(const Frame& f, Hello& m) {
  const ErrorCode e = checkFrame(f, MsgType::kHello);
  if (e != ErrorCode::kNone) return e;
  const uint8_t* p = f.payload;
  m.protocol_version = getU16(p);
  m.device = static_cast<Device>(p[2]);
  m.firmware_version = getU16(p + 3);
  m.reset_flags = p[5];
  return validate(m);
}

ErrorCode decode(const Frame& f, Heartbeat& m) {
  const ErrorCode e = checkFrame(f, MsgType::kHeartbeat);
  if (e != ErrorCode::kNone) return e;
  const uint8_t* p = f.payload;
  m.sequence = getU16(p);
  m.time_ms = getU32(p + 2);
  m.echo_sequence = getU16(p + 6);
  m.echo_time_ms = getU32(p + 8);
  return validate(m);
}

ErrorCode decode(const Frame& f, ErrorReply& m) {
  const ErrorCode e = checkFrame(f, MsgType::kError);
  if (e != ErrorCode::kNone) return e;
  const uint8_t* p = f.payload;
  m.code = static_cast<ErrorCode>(p[0]);
  m.rejected_type = p[1];
  m.detail = getU16(p + 2);
  return validate(m);
}

ErrorCode decode(const Frame& f, DriveCommand& m) {
  const ErrorCode e = checkFrame(f, MsgType::kDriveCommand);
  if (e != ErrorCode::kNone) return e;
  const uint8_t* p = f.payload;
  m.sequence = getU16(p);
  m.flags = p[2];
  m.throttle_permille = getU16(p + 3);
  m.swashplate_permille = getI16(p + 5);
  m.articulation_mrad = getI16(p + 7);
  m.speed_setpoint_mm_s = getI16(p + 9);
  return validate(m);
}

ErrorCode decode(const Frame& f, DriveStatus& m) {
  const ErrorCode e = checkFrame(f, MsgType::kDriveStatus);
  if (e != ErrorCode::kNone) return e;
  const uint8_t* p = f.payload;
  m.faults = getU16(p);
  m.flags = p[2];
  m.last_command_sequence = getU16(p + 3);
  m.encoder_left_ticks = getI32(p + 5);
  m.encoder_right_ticks = getI32(p + 9);
  m.speed_mm_s = getI16(p + 13);
  m.articulation_mrad = getI16(p + 15);
  m.articulation_target_mrad = getI16(p + 17);
  m.articulation_relay = getI8(p + 19);
  m.throttle_permille = getU16(p + 20);
  m.swashplate_permille = getI16(p + 22);
  m.articulation_adc = getU16(p + 24);
  m.uptime_ms = getU32(p + 26);
  m.rx_errors = getU16(p + 30);
  return validate(m);
}

ErrorCode decode(const Frame& f, ManipulatorCommand& m) {
  const ErrorCode e = checkFrame(f, MsgType::kManipulatorCommand);
  if (e != ErrorCode::kNone) return e;
  const uint8_t* p = f.payload;
  m.sequence = getU16(p);
  m.action = static_cast<ManipulatorAction>(p[2]);
  getAxis(p + 3, m.horizontal);
  getAxis(p + 7, m.vertical);
  m.max_speed_mm_s = getU16(p + 11);
  m.flags = p[13];
  return validate(m);
}

ErrorCode decode(const Frame& f, ManipulatorStatus& m) {
  const ErrorCode e = checkFrame(f, MsgType::kManipulatorStatus);
  if (e != ErrorCode::kNone) return e;
  const uint8_t* p = f.payload;
  m.faults = getU16(p);
  m.flags = p[2];
  m.last_command_sequence = getU16(p + 3);
  m.horizontal_position_steps = getI32(p + 5);
  m.vertical_position_steps = getI32(p + 9);
  m.uptime_ms = getU32(p + 13);
  m.rx_errors = getU16(p + 17);
  m.hose_count = getU16(p + 19);
  return validate(m);
}

}  // namespace protocol
}  // namespace cotton_rover
