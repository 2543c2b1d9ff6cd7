#pragma once
/// @file units.h
/// SI <-> wire-unit conversions for the bridges and the fake hardware (header-only).
/// Wire units: per-mille (throttle, swashplate), milliradians (articulation), mm/s (speed).

#include <stdint.h>

namespace cotton_rover {
namespace protocol {

/// True when @p v is neither NaN nor infinite (no <cmath> on the AVR).
inline bool isFiniteValue(float v) { return v == v && v <= 3.4e38f && v >= -3.4e38f; }

/// round(value * scale) clamped to [lo, hi]; returns false (and leaves @p out) if not finite.
inline bool scaleToInt(float value, float scale, int32_t lo, int32_t hi, int32_t& out) {
  if (!isFiniteValue(value)) return false;
  const float x = value * scale;
  if (x <= static_cast<float>(lo)) {
    out = lo;
  } else if (x >= static_cast<float>(hi)) {
    out = hi;
  } else {
    out = static_cast<int32_t>(x >= 0.0f ? x + 0.5f : x - 0.5f);
  }
  return true;
}

/// Wire integer -> SI value.
inline float fromMilli(int32_t v) { return static_cast<float>(v) * 0.001f; }

/// Fill @p out (a DriveCommand) from SI values, clamping each field to its range.
/// @return false if any value is NaN or infinite (the bridge then refuses the command).
template <class DriveCommandT>
bool driveCommandFromSi(bool enable, float throttle, float swashplate, float articulation_rad,
                        float speed_mps, bool deadband, uint16_t sequence, DriveCommandT& out) {
  int32_t t = 0, s = 0, a = 0, v = 0;
  if (!scaleToInt(throttle, 1000.0f, 0, 1000, t) || !scaleToInt(swashplate, 1000.0f, -1000, 1000, s) ||
      !scaleToInt(articulation_rad, 1000.0f, -785, 785, a) ||
      !scaleToInt(speed_mps, 1000.0f, -32768, 32767, v)) {
    return false;
  }
  out.sequence = sequence;
  out.flags = static_cast<uint8_t>((enable ? DriveCommandT::kFlagEnable : 0) |
                                   (deadband ? DriveCommandT::kFlagDeadband : 0));
  out.throttle_permille = static_cast<uint16_t>(t);
  out.swashplate_permille = static_cast<int16_t>(s);
  out.articulation_mrad = static_cast<int16_t>(a);
  out.speed_setpoint_mm_s = static_cast<int16_t>(v);
  return true;
}

}  // namespace protocol
}  // namespace cotton_rover
