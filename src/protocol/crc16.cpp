// CRC-16/CCITT-FALSE, bitwise implementation (no lookup table: 512 bytes of RAM matter on AVR).
#include "cotton_rover/protocol/crc16.h"

namespace cotton_rover {
namespace protocol {

uint16_t crc16Update(uint16_t crc, uint8_t byte) {
  crc = static_cast<uint16_t>(crc ^ (static_cast<uint16_t>(byte) << 8));
  for (uint8_t i = 0; i < 8; ++i) {
    if (crc & 0x8000u) {
      crc = static_cast<uint16_t>((crc << 1) ^ 0x1021u);
    } else {
      crc = static_cast<uint16_t>(crc << 1);
    }
  }
  return crc;
}

uint16_t crc16(const uint8_t* data, size_t n, uint16_t crc) {
  for (size_t i = 0; i < n; ++i) crc = crc16Update(crc, data[i]);
  return crc;
}

}  // namespace protocol
}  // namespace cotton_rover
