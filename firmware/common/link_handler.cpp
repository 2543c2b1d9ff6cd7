// Hello, heartbeat echo and rate-limited error replies for the firmware.
#include "link_handler.h"

namespace cotton_rover {
namespace firmware {

void LinkHandler::sendHello(uint8_t reset_flags) {
  protocol::Hello h;
  h.protocol_version = protocol::kProtocolVersion;
  h.device = device_;
  h.firmware_version = kFirmwareVersion;
  h.reset_flags = reset_flags;
  send(h);
}

void LinkHandler::answerHeartbeat(const protocol::Heartbeat& in, uint32_t now_ms) {
  protocol::Heartbeat out;
  out.sequence = ++heartbeat_sequence_;
  out.time_ms = now_ms;
  out.echo_sequence = in.sequence;
  out.echo_time_ms = in.time_ms;
  send(out);
}

void LinkHandler::sendError(protocol::ErrorCode code, uint8_t rejected_type, uint16_t detail,
                            uint32_t now_ms) {
  if (error_sent_ && static_cast<uint32_t>(now_ms - last_error_ms_) < 20) return;
  error_sent_ = true;
  last_error_ms_ = now_ms;
  protocol::ErrorReply e;
  e.code = code;
  e.rejected_type = rejected_type;
  e.detail = detail;
  send(e);
}

bool LinkHandler::handleLinkFrame(const protocol::Frame& f, protocol::MsgType command_type,
                                  uint8_t reset_flags, uint32_t now_ms) {
  if (f.type == command_type) return false;
  switch (f.type) {
    case protocol::MsgType::kHello: {
      protocol::Hello h;
      if (protocol::decode(f, h) == protocol::ErrorCode::kNone) sendHello(reset_flags);
      break;
    }
    case protocol::MsgType::kHeartbeat: {
      protocol::Heartbeat h;
      if (protocol::decode(f, h) == protocol::ErrorCode::kNone) answerHeartbeat(h, now_ms);
      break;
    }
    default:
      sendError(protocol::ErrorCode::kBadDirection, static_cast<uint8_t>(f.type), 0, now_ms);
      break;
  }
  return true;
}

}  // namespace firmware
}  // namespace cotton_rover
