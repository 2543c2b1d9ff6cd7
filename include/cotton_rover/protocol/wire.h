#pragma once
/// @file wire.h
/// Explicit little-endian field encoding used by every payload (never struct memcpy).
/// Freestanding: only <stdint.h>, so it builds for the AVR firmware and the host alike.

#include <stdint.h>

namespace cotton_rover {
namespace protocol {

/// Write a uint16 at p[0..1], least significant byte first.
inline void putU16(uint8_t* p, uint16_t v) {
  p[0] = static_cast<uint8_t>(v & 0xFFu);
  p[1] = static_cast<uint8_t>((v >> 8) & 0xFFu);
}
/// Write a uint24 (low 24 bits of v) at p[0..2], least significant byte first.
inline void putU24(uint8_t* p, uint32_t v) {
  p[0] = static_cast<uint8_t>(v & 0xFFu);
  p[1] = static_cast<uint8_t>((v >> 8) & 0xFFu);
  p[2] = static_cast<uint8_t>((v >> 16) & 0xFFu);
}
/// Write a uint32 at p[0..3], least significant byte first.
inline void putU32(uint8_t* p, uint32_t v) {
  putU16(p, static_cast<uint16_t>(v & 0xFFFFu));
  putU16(p + 2, static_cast<uint16_t>((v >> 16) & 0xFFFFu));
}
inline void putI8(uint8_t* p, int8_t v) { p[0] = static_cast<uint8_t>(v); }
inline void putI16(uint8_t* p, int16_t v) { putU16(p, static_cast<uint16_t>(v)); }
inline void putI32(uint8_t* p, int32_t v) { putU32(p, static_cast<uint32_t>(v)); }

inline uint16_t getU16(const uint8_t* p) {
  return static_cast<uint16_t>(static_cast<uint16_t>(p[0]) | (static_cast<uint16_t>(p[1]) << 8));
}
inline uint32_t getU24(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | (static_cast<uint32_t>(p[1]) << 8) |
         (static_cast<uint32_t>(p[2]) << 16);
}
inline uint32_t getU32(const uint8_t* p) {
  return static_cast<uint32_t>(getU16(p)) | (static_cast<uint32_t>(getU16(p + 2)) << 16);
}
/// Two's-complement reinterpretation, written out so it is defined on every compiler.
inline int8_t getI8(const uint8_t* p) {
  return p[0] < 0x80u ? static_cast<int8_t>(p[0]) : static_cast<int8_t>(static_cast<int16_t>(p[0]) - 256);
}
inline int16_t getI16(const uint8_t* p) {
  const uint16_t u = getU16(p);
  return u < 0x8000u ? static_cast<int16_t>(u) : static_cast<int16_t>(static_cast<int32_t>(u) - 65536L);
}
inline int32_t getI32(const uint8_t* p) {
  const uint32_t u = getU32(p);
  return u < 0x80000000UL ? static_cast<int32_t>(u)
                          : static_cast<int32_t>(u - 0x80000000UL) + static_cast<int32_t>(-2147483647L - 1);
}

}  // namespace protocol
}  // namespace cotton_rover
