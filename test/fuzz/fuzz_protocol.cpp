// libFuzzer target: arbitrary bytes into the Parser.  Every frame it accepts must carry a valid
// CRC, a known type with that type's length, and, when its fields decode as valid, re-encode to
// the identical bytes; rejected fields must be rejected by encode() too.  Crashes, out-of-bounds
// reads (ASan) and undefined behaviour (UBSan) abort the run.
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "cotton_rover/protocol/protocol.h"

using namespace cotton_rover::protocol;

namespace {

void check(bool ok) {
  if (!ok) abort();
}

template <class M>
void reencode(const Frame& f, const uint8_t* original, size_t original_size) {
  M m;
  const ErrorCode e = decode(f, m);
  uint8_t buf[kMaxFrameSize];
  const size_t n = encode(m, buf, sizeof(buf));
  if (e == ErrorCode::kNone) {
    check(n == original_size);
    check(memcmp(buf, original, n) == 0);
    check(crc16(buf + 1, n - 3) == getU16(buf + n - 2));
    check(validate(m) == ErrorCode::kNone);
  } else {
    check(e == ErrorCode::kBadValue);  // type and length were already checked by the parser
    check(n == 0);                     // encode() refuses what decode() refused
  }
}

void checkFrame(const Frame& f) {
  const int expected = expectedPayloadLength(static_cast<uint8_t>(f.type));
  check(expected >= 0 && expected == static_cast<int>(f.length));
  uint8_t raw[kMaxFrameSize];
  const size_t n = encodeFrame(f.type, f.payload, f.length, raw, sizeof(raw));
  check(n == kHeaderSize + f.length + kCrcSize);
  check(crc16(raw + 1, n - 3) == getU16(raw + n - 2));
  switch (f.type) {
    case MsgType::kHello: reencode<Hello>(f, raw, n); break;
    case MsgType::kHeartbeat: reencode<Heartbeat>(f, raw, n); break;
    case MsgType::kError: reencode<ErrorReply>(f, raw, n); break;
    case MsgType::kDriveCommand: reencode<DriveCommand>(f, raw, n); break;
    case MsgType::kDriveStatus: reencode<DriveStatus>(f, raw, n); break;
    case MsgType::kManipulatorCommand: reencode<ManipulatorCommand>(f, raw, n); break;
    case MsgType::kManipulatorStatus: reencode<ManipulatorStatus>(f, raw, n); break;
    default: check(false);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Parser p;
  uint32_t events = 0;
  for (size_t i = 0; i < size; ++i) {
    Parser::Event e = p.feed(data[i]);
    while (e != Parser::Event::kNone) {
      ++events;
      if (e == Parser::Event::kFrame) checkFrame(p.frame());
      else check(p.error() != ErrorCode::kNone);
      e = p.poll();
    }
    check(p.buffered() <= kMaxFrameSize);
  }
  // Drain: nothing left that poll() could still deliver must be lost silently.
  for (Parser::Event e = p.poll(); e != Parser::Event::kNone; e = p.poll()) {
    if (e == Parser::Event::kFrame) checkFrame(p.frame());
  }
  const ParserStats& s = p.stats();
  check(s.bytes == size);
  check(s.frames + s.errors() <= events + 1u);
  return 0;
}
