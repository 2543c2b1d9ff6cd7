#pragma once
/// @file crc16.h
/// CRC-16/CCITT-FALSE: polynomial 0x1021, init 0xFFFF, no reflection, no final XOR.
/// Check value: crc16("123456789") == 0x29B1.  Hamming distance 4 for frames this short, so
/// every 1-, 2- and 3-bit error inside a frame of fixed length is detected.

#include <stddef.h>
#include <stdint.h>

namespace cotton_rover {
namespace protocol {

/// Initial value of CRC-16/CCITT-FALSE.
constexpr uint16_t kCrcInit = 0xFFFFu;

/// Update a running CRC with one byte (bitwise; small enough for the AVR, no table).
uint16_t crc16Update(uint16_t crc, uint8_t byte);

/// CRC of @p n bytes at @p data, continuing from @p crc (kCrcInit to start).
uint16_t crc16(const uint8_t* data, size_t n, uint16_t crc = kCrcInit);

}  // namespace protocol
}  // namespace cotton_rover
