#pragma once
/// @file frame.h
/// Framing layer of the Jetson <-> Arduino serial protocol (see docs/protocol.md).
///
/// Frame on the wire:
/// @code
///   [0xA5][LEN][TYPE][PAYLOAD: LEN bytes][CRC lo][CRC hi]
/// @endcode
/// CRC = CRC-16/CCITT-FALSE over LEN, TYPE and PAYLOAD, sent little-endian.  Every type has a
/// fixed payload length; a header whose (TYPE, LEN) pair is not in the table is rejected before
/// the CRC is even read, so a flipped LEN bit can never move the CRC window.  Type codes all have
/// even parity (pairwise Hamming distance >= 2), so one flipped TYPE bit never yields another
/// valid type.  Together with the CRC's Hamming distance of 4 this rejects every 1- and 2-bit
/// error of a valid frame.
///
/// Freestanding C++11: no standard library, no heap, no exceptions (builds with avr-gcc).

#include <stddef.h>
#include <stdint.h>

namespace cotton_rover {
namespace protocol {

constexpr uint8_t kStartByte = 0xA5;      ///< first byte of every frame
constexpr uint16_t kProtocolVersion = 2;  ///< carried in Hello; bump on any wire change
constexpr size_t kHeaderSize = 3;         ///< start, length, type
constexpr size_t kCrcSize = 2;
constexpr size_t kMaxPayload = 40;        ///< largest payload of any type (bytes)
constexpr size_t kMaxFrameSize = kHeaderSize + kMaxPayload + kCrcSize;
constexpr uint32_t kDefaultBaud = 115200; ///< 8N1, no flow control

/// Message type codes (all of even parity).
enum class MsgType : uint8_t {
  kHello = 0x03,               ///< both ways: protocol version and device identity
  kHeartbeat = 0x05,           ///< both ways: sequence + sender time, echo of the peer's last
  kError = 0x0F,               ///< controller -> host: frame or command rejected
  kDriveCommand = 0x11,        ///< host -> drive controller
  kDriveStatus = 0x12,         ///< drive controller -> host, fixed rate
  kManipulatorCommand = 0x21,  ///< host -> manipulator controller
  kManipulatorStatus = 0x22,   ///< manipulator controller -> host, fixed rate
};

/// Error codes: parser events and the code field of an Error reply.
enum class ErrorCode : uint8_t {
  kNone = 0,
  kBadCrc = 1,        ///< CRC mismatch
  kBadLength = 2,     ///< LEN does not match the type's payload length
  kBadType = 3,       ///< unknown TYPE byte
  kBadValue = 4,      ///< a decoded field is out of its range (bad command)
  kNotHomed = 5,      ///< manipulator move refused before homing
  kEstop = 6,         ///< command refused: e-stop active
  kBadDirection = 7,  ///< message type not accepted in this direction / by this device
  kBadVersion = 8,    ///< peer's protocol version differs
};

/// Payload length of @p type, or -1 if the type is unknown.
int expectedPayloadLength(uint8_t type);

/// One received (CRC-checked) or to-be-sent frame.
struct Frame {
  MsgType type;
  uint8_t length;                ///< payload length
  uint8_t payload[kMaxPayload];
};

/// Build a complete frame (start, header, payload, CRC) into @p out.
/// @return bytes written, or 0 if the (type, length) pair is invalid or @p out_size too small.
size_t encodeFrame(MsgType type, const uint8_t* payload, size_t length, uint8_t* out,
                   size_t out_size);

/// Counters kept by the Parser (wrap around at 2^32).
struct ParserStats {
  uint32_t bytes = 0;          ///< bytes fed
  uint32_t frames = 0;         ///< valid frames delivered
  uint32_t crc_errors = 0;
  uint32_t length_errors = 0;
  uint32_t type_errors = 0;
  uint32_t garbage_bytes = 0;  ///< bytes skipped while hunting for a start byte
  /// Rejected frame candidates (crc + length + type errors).
  uint32_t errors() const { return crc_errors + length_errors + type_errors; }
};

/// Byte-at-a-time frame parser.  Survives any byte stream: after a rejected candidate it drops
/// only that candidate's start byte and rescans the bytes it already holds, so a valid frame
/// hidden behind garbage, a truncated frame or a corrupt header is still found.  Use:
/// @code
///   Parser::Event e = parser.feed(byte);
///   while (e != Parser::Event::kNone) {
///     if (e == Parser::Event::kFrame) handle(parser.frame()); else count(parser.error());
///     e = parser.poll();
///   }
/// @endcode
class Parser {
 public:
  enum class Event : uint8_t { kNone = 0, kFrame = 1, kError = 2 };

  Parser() { reset(); }

  /// Add one received byte and scan; returns the first event found.
  Event feed(uint8_t byte);
  /// Continue scanning the buffered bytes without new input (call until kNone after an event).
  Event poll();
  /// The frame delivered by the last kFrame event.
  const Frame& frame() const { return frame_; }
  /// The error of the last kError event.
  ErrorCode error() const { return error_; }
  const ParserStats& stats() const { return stats_; }
  /// Bytes held (a partial frame candidate or not yet scanned bytes).
  size_t buffered() const { return count_; }
  /// Drop buffered bytes (counters are kept).
  void clear() { count_ = 0; }
  /// Drop buffered bytes and zero the counters.
  void reset();

 private:
  Event scan();
  void drop(size_t n);

  uint8_t buf_[kMaxFrameSize];
  size_t count_;
  Frame frame_;
  ErrorCode error_;
  ParserStats stats_;
};

}  // namespace protocol
}  // namespace cotton_rover
