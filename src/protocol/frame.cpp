// Frame encoding and the resynchronising byte-stream parser.
#include "cotton_rover/protocol/frame.h"

#include <string.h>

#include "cotton_rover/protocol/crc16.h"
#include "cotton_rover/protocol/wire.h"

namespace cotton_rover {
namespace protocol {

int expectedPayloadLength(uint8_t type) {
  switch (static_cast<MsgType>(type)) {
    case MsgType::kHello: return 6;
    case MsgType::kHeartbeat: return 12;
    case MsgType::kError: return 4;
    case MsgType::kDriveCommand: return 11;
    case MsgType::kDriveStatus: return 32;
    case MsgType::kManipulatorCommand: return 14;
    case MsgType::kManipulatorStatus: return 21;
  }
  return -1;
}

size_t encodeFrame(MsgType type, const uint8_t* payload, size_t length, uint8_t* out,
                   size_t out_size) {
  const int expected = expectedPayloadLength(static_cast<uint8_t>(type));
  if (expected < 0 || static_cast<size_t>(expected) != length || length > kMaxPayload) return 0;
  const size_t total = kHeaderSize + length + kCrcSize;
  if (out == nullptr || out_size < total) return 0;
  out[0] = kStartByte;
  out[1] = static_cast<uint8_t>(length);
  out[2] = static_cast<uint8_t>(type);
  if (length > 0) memcpy(out + kHeaderSize, payload, length);
  putU16(out + kHeaderSize + length, crc16(out + 1, 2 + length));
  return total;
}

void Parser::reset() {
  count_ = 0;
  error_ = ErrorCode::kNone;
  stats_ = ParserStats();
  memset(&frame_, 0, sizeof(frame_));
}

void Parser::drop(size_t n) {
  if (n >= count_) {
    count_ = 0;
    return;
  }
  memmove(buf_, buf_ + n, count_ - n);
  count_ -= n;
}

Parser::Event Parser::feed(uint8_t byte) {
  ++stats_.bytes;
  if (count_ >= kMaxFrameSize) {  // cannot happen (see scan()); keep the bound anyway
    drop(1);
    ++stats_.garbage_bytes;
  }
  buf_[count_++] = byte;
  return scan();
}

Parser::Event Parser::poll() { return scan(); }

Parser::Event Parser::scan() {
  for (;;) {
    // Hunt for a start byte.
    size_t skip = 0;
    while (skip < count_ && buf_[skip] != kStartByte) ++skip;
    if (skip > 0) {
      stats_.garbage_bytes += static_cast<uint32_t>(skip);
      drop(skip);
    }
    if (count_ < kHeaderSize) return Event::kNone;

    // Header: type must be known and LEN must be that type's length.
    const int expected = expectedPayloadLength(buf_[2]);
    if (expected < 0) {
      ++stats_.type_errors;
      error_ = ErrorCode::kBadType;
      drop(1);  // drop only the start byte, rescan the rest
      return Event::kError;
    }
    if (buf_[1] != static_cast<uint8_t>(expected)) {
      ++stats_.length_errors;
      error_ = ErrorCode::kBadLength;
      drop(1);
      return Event::kError;
    }
    const size_t total = kHeaderSize + static_cast<size_t>(expected) + kCrcSize;
    if (count_ < total) return Event::kNone;

    const uint16_t crc = crc16(buf_ + 1, 2 + static_cast<size_t>(expected));
    if (crc != getU16(buf_ + kHeaderSize + expected)) {
      ++stats_.crc_errors;
      error_ = ErrorCode::kBadCrc;
      drop(1);
      return Event::kError;
    }
    frame_.type = static_cast<MsgType>(buf_[2]);
    frame_.length = buf_[1];
    memcpy(frame_.payload, buf_ + kHeaderSize, frame_.length);
    ++stats_.frames;
    error_ = ErrorCode::kNone;
    drop(total);  // bytes after the frame stay buffered for the next scan
    return Event::kFrame;
  }
}

}  // namespace protocol
}  // namespace cotton_rover
