// Host side of one serial link: Hello / version check, heartbeats, state, back-off, motion gate.
#include "cotton_rover/hardware/link.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cotton_rover {
namespace hardware {

namespace {
constexpr double kNever = -std::numeric_limits<double>::infinity();
}  // namespace

const char* linkStateName(LinkState s) {
  switch (s) {
    case LinkState::kDown:
      return "DOWN";
    case LinkState::kConnecting:
      return "CONNECTING";
    case LinkState::kUp:
      return "UP";
    case LinkState::kStale:
      return "STALE";
  }
  return "?";
}

uint32_t toWireMs(double seconds) {
  if (!std::isfinite(seconds)) return 0;
  const double ms = std::floor(seconds * 1000.0 + 0.5);
  const double wrapped = std::fmod(ms, 4294967296.0);
  return static_cast<uint32_t>(wrapped < 0 ? wrapped + 4294967296.0 : wrapped);
}

Link::Link(const LinkConfig& config)
    : cfg_(config),
      up_since_(kNever),
      delay_(config.reconnect_initial),
      next_reconnect_(kNever),
      rtt_(std::numeric_limits<float>::quiet_NaN()) {}

void Link::setState(LinkState s, double now) {
  if (s == LinkState::kUp && state_ != LinkState::kUp) {
    up_since_ = now;
    ++up_epoch_;
    reached_up_ = true;
    next_heartbeat_ = now;  // first heartbeat at once: latency known quickly
  }
  if (s == LinkState::kDown) rtt_ = std::numeric_limits<float>::quiet_NaN();
  state_ = s;
}

void Link::portOpened(double now) {
  if (ever_opened_) ++extra_.reconnects;
  ever_opened_ = true;
  ++open_count_;
  reached_up_ = false;
  hello_ok_ = false;
  parser_.clear();
  out_.clear();
  setState(LinkState::kConnecting, now);
  next_hello_ = now;  // queued by update(); also queue one now so a single cycle suffices
  update(now);
}

void Link::portClosed(double now) {
  if (state_ == LinkState::kDown) return;
  // A port that never got a valid Hello keeps doubling; one that was UP starts over.
  delay_ = reached_up_ ? cfg_.reconnect_initial : std::min(delay_ * 2.0, cfg_.reconnect_max);
  next_reconnect_ = now + delay_;
  hello_ok_ = false;
  out_.clear();
  parser_.clear();
  setState(LinkState::kDown, now);
}

void Link::openFailed(double now) {
  if (next_reconnect_ != kNever) delay_ = std::min(delay_ * 2.0, cfg_.reconnect_max);
  next_reconnect_ = now + delay_;
}

bool Link::reconnectDue(double now) const {
  return state_ == LinkState::kDown && now >= next_reconnect_;
}

void Link::receive(const uint8_t* data, size_t n, double now) {
  if (state_ == LinkState::kDown) return;
  for (size_t i = 0; i < n; ++i) {
    protocol::Parser::Event e = parser_.feed(data[i]);
    while (e != protocol::Parser::Event::kNone) {
      if (e == protocol::Parser::Event::kFrame) handleFrame(parser_.frame(), now);
      e = parser_.poll();  // errors are counted by the parser; nothing else to do
    }
  }
}

void Link::handleFrame(const protocol::Frame& f, double now) {
  using protocol::ErrorCode;
  using protocol::MsgType;
  switch (f.type) {
    case MsgType::kHello: {
      protocol::Hello h;
      if (protocol::decode(f, h) != ErrorCode::kNone) {
        ++extra_.decode_errors;
        return;
      }
      last_frame_ = now;
      have_frame_ = true;
      extra_.protocol_version = h.protocol_version;
      extra_.firmware_version = h.firmware_version;
      extra_.reset_flags = h.reset_flags;
      extra_.version_mismatch = h.protocol_version != protocol::kProtocolVersion;
      extra_.wrong_device = h.device != cfg_.device;
      if (extra_.version_mismatch || extra_.wrong_device) {
        // Refused: never act on this controller; keep asking (it may be reflashed).
        hello_ok_ = false;
        if (state_ != LinkState::kConnecting) setState(LinkState::kConnecting, now);
        return;
      }
      // A Hello within hello_interval of our last request may be its answer; any other Hello
      // while UP / STALE is the boot Hello of a controller that rebooted.
      const bool solicited = now - last_hello_request_ <= cfg_.hello_interval;
      if (state_ == LinkState::kConnecting) {
        hello_ok_ = true;
        setState(LinkState::kUp, now);
      } else if (!solicited) {
        // The controller rebooted: its outputs are safe and it forgot our command.  Treat it as
        // a new link so the motion gate wants a fresh command.
        ++extra_.controller_resets;
        state_ = LinkState::kConnecting;
        setState(LinkState::kUp, now);
      } else if (state_ == LinkState::kStale) {
        setState(LinkState::kUp, now);
      }
      return;
    }
    case MsgType::kHeartbeat: {
      protocol::Heartbeat h;
      if (protocol::decode(f, h) != ErrorCode::kNone) {
        ++extra_.decode_errors;
        return;
      }
      if (!hello_ok_) return;
      last_frame_ = now;
      have_frame_ = true;
      last_peer_seq_ = h.sequence;
      last_peer_ms_ = h.time_ms;
      for (int i = 0; i < kHeartbeatHistory; ++i) {
        if (sent_valid_[i] && sent_seq_[i] == h.echo_sequence && sent_ms_[i] == h.echo_time_ms) {
          rtt_ = static_cast<float>(static_cast<uint32_t>(toWireMs(now) - h.echo_time_ms)) * 0.001f;
          break;
        }
      }
      if (state_ == LinkState::kStale) setState(LinkState::kUp, now);
      return;
    }
    case MsgType::kError: {
      protocol::ErrorReply e;
      if (protocol::decode(f, e) != ErrorCode::kNone) {
        ++extra_.decode_errors;
        return;
      }
      ++extra_.error_replies;
      extra_.last_error_reply = e.code;
      break;
    }
    default:
      break;
  }
  if (!hello_ok_) return;  // no statuses from an unidentified or refused controller
  last_frame_ = now;
  have_frame_ = true;
  if (state_ == LinkState::kStale) setState(LinkState::kUp, now);
  if (handler_) handler_(f, now);
}

void Link::sendHeartbeat(double now) {
  protocol::Heartbeat h;
  h.sequence = ++heartbeat_seq_;
  h.time_ms = toWireMs(now);
  h.echo_sequence = last_peer_seq_;
  h.echo_time_ms = last_peer_ms_;
  const int slot = heartbeat_seq_ % kHeartbeatHistory;
  sent_seq_[slot] = h.sequence;
  sent_ms_[slot] = h.time_ms;
  sent_valid_[slot] = true;
  send(h);
}

void Link::update(double now) {
  switch (state_) {
    case LinkState::kDown:
      return;
    case LinkState::kConnecting:
      if (now >= next_hello_) {
        protocol::Hello h;
        h.device = protocol::Device::kHost;
        send(h);
        last_hello_request_ = now;
        next_hello_ = now + cfg_.hello_interval;
      }
      return;
    case LinkState::kUp:
      if (!have_frame_ || now - last_frame_ > cfg_.stale_timeout) setState(LinkState::kStale, now);
      break;
    case LinkState::kStale:
      break;
  }
  if (now >= next_heartbeat_) {
    sendHeartbeat(now);
    next_heartbeat_ = now + cfg_.heartbeat_interval;
  }
}

std::vector<uint8_t> Link::takeOutput() {
  std::vector<uint8_t> out;
  out.swap(out_);
  return out;
}

LinkHealth Link::health(double now) const {
  LinkHealth h = extra_;
  h.state = state_;
  h.frames_received = parser_.stats().frames;
  h.frame_errors = parser_.stats().errors();
  h.garbage_bytes = parser_.stats().garbage_bytes;
  h.round_trip_latency = rtt_;
  h.last_frame_age = have_frame_ ? static_cast<float>(std::max(0.0, now - last_frame_))
                                 : std::numeric_limits<float>::infinity();
  h.reconnect_delay = delay_;
  return h;
}

// ---------------------------------------------------------------- MotionGate

void MotionGate::update(const Link& link) {
  if (!link.isUp() || link.upEpoch() != epoch_) open_ = false;
  epoch_ = link.upEpoch();
}

bool MotionGate::offer(const Link& link, double stamp) {
  update(link);
  if (!link.isUp() || !(stamp >= link.upSince())) return false;
  open_ = true;
  return true;
}

}  // namespace hardware
}  // namespace cotton_rover
