#pragma once
/// @file link_handler.h
/// Serial-side helpers shared by both firmware images: frame output through a byte sink,
/// heartbeat echo, hello, rate-limited error replies.  Plain C++ (host-testable).

#include <stdint.h>

#include "cotton_rover/protocol/protocol.h"

namespace cotton_rover {
namespace firmware {

constexpr uint16_t kFirmwareVersion = 0x0100;  ///< 1.0

/// Byte sink implemented by the firmware (Serial.write) or a test.
class ByteSink {
 public:
  virtual void write(const uint8_t* data, uint8_t n) = 0;
};

class LinkHandler {
 public:
  LinkHandler(protocol::Device device, ByteSink& sink) : device_(device), sink_(sink) {}

  /// Send any message (drops it silently if encode fails).
  template <class M>
  void send(const M& m) {
    uint8_t buf[protocol::kMaxFrameSize];
    const size_t n = protocol::encode(m, buf, sizeof(buf));
    if (n > 0) sink_.write(buf, static_cast<uint8_t>(n));
  }
  void sendHello(uint8_t reset_flags);
  /// Answer a host heartbeat with our own, echoing its sequence and time.
  void answerHeartbeat(const protocol::Heartbeat& h, uint32_t now_ms);
  /// Error reply, at most one per 20 ms (a stream of garbage must not flood the link).
  void sendError(protocol::ErrorCode code, uint8_t rejected_type, uint16_t detail, uint32_t now_ms);
  /// Answer the link-level frames shared by both controllers: a Hello with our Hello, a
  /// Heartbeat with its echo, and any type other than this controller's `command_type` with an
  /// error reply.  Returns false only for a `command_type` frame, which the caller handles.
  bool handleLinkFrame(const protocol::Frame& f, protocol::MsgType command_type,
                       uint8_t reset_flags, uint32_t now_ms);

 private:
  protocol::Device device_;
  ByteSink& sink_;
  uint16_t heartbeat_sequence_ = 0;
  uint32_t last_error_ms_ = 0;
  bool error_sent_ = false;
};

}  // namespace firmware
}  // namespace cotton_rover
