// Manipulator bridge core: sequence numbers, keep-alive, motion gate, status decoding.
#include "cotton_rover/hardware/manipulator_link.h"

#include <cmath>

namespace cotton_rover {
namespace hardware {

namespace mf = protocol::manipulator_fault;

bool manipulatorCommandFromSi(const ManipulatorCommandSi& in, protocol::ManipulatorCommand& out) {
  using protocol::AxisCommand;
  using protocol::ManipulatorCommand;
  if (in.action > static_cast<uint8_t>(protocol::ManipulatorAction::kStop)) return false;
  if (in.horizontal_steps > AxisCommand::kMaxSteps || in.vertical_steps > AxisCommand::kMaxSteps) {
    return false;
  }
  if (in.horizontal_direction < -1 || in.horizontal_direction > 1 || in.vertical_direction < -1 ||
      in.vertical_direction > 1) {
    return false;
  }
  if (!std::isfinite(in.max_speed) || in.max_speed < 0.0) return false;
  double mm_s = std::round(in.max_speed * 1000.0);
  if (mm_s > ManipulatorCommand::kMaxSpeedLimit) mm_s = ManipulatorCommand::kMaxSpeedLimit;
  out = ManipulatorCommand();
  out.action = static_cast<protocol::ManipulatorAction>(in.action);
  out.horizontal.steps = in.horizontal_steps;
  out.horizontal.direction = in.horizontal_direction;
  out.vertical.steps = in.vertical_steps;
  out.vertical.direction = in.vertical_direction;
  out.max_speed_mm_s = static_cast<uint16_t>(mm_s);
  out.flags = static_cast<uint8_t>((in.vacuum ? ManipulatorCommand::kFlagVacuum : 0) |
                                   (in.brush ? ManipulatorCommand::kFlagBrush : 0));
  return protocol::validate(out) == protocol::ErrorCode::kNone;
}

ManipulatorStatusSi manipulatorStatusToSi(const protocol::ManipulatorStatus& s) {
  using S = protocol::ManipulatorStatus;
  ManipulatorStatusSi o;
  o.valid = true;
  o.faults = s.faults;
  o.homed = (s.flags & S::kFlagHomed) != 0;
  o.busy = (s.flags & S::kFlagBusy) != 0;
  o.horizontal_home_switch = (s.flags & S::kFlagHorizontalHome) != 0;
  o.horizontal_end_switch = (s.flags & S::kFlagHorizontalEnd) != 0;
  o.vertical_home_switch = (s.flags & S::kFlagVerticalHome) != 0;
  o.vertical_end_switch = (s.flags & S::kFlagVerticalEnd) != 0;
  o.vacuum = (s.flags & S::kFlagVacuum) != 0;
  o.brush = (s.flags & S::kFlagBrush) != 0;
  o.horizontal_position_steps = s.horizontal_position_steps;
  o.vertical_position_steps = s.vertical_position_steps;
  o.horizontal_position = static_cast<float>(s.horizontal_position_steps) / protocol::kStepsPerMeter;
  o.vertical_position = static_cast<float>(s.vertical_position_steps) / protocol::kStepsPerMeter;
  o.last_command_sequence = s.last_command_sequence;
  o.uptime_ms = s.uptime_ms;
  o.rx_errors = s.rx_errors;
  return o;
}

ManipulatorLink::ManipulatorLink(const ManipulatorLinkConfig& config)
    : cfg_(config), link_([&config] {
        LinkConfig c = config.link;
        c.device = protocol::Device::kManipulator;
        return c;
      }()) {
  link_.setFrameHandler([this](const protocol::Frame& f, double now) { onFrame(f, now); });
  safe_.action = protocol::ManipulatorAction::kStop;
}

uint16_t ManipulatorLink::nextSequence() {
  // Never reuse the sequence the controller holds: it would take our command as a keep-alive.
  do {
    ++sequence_;
  } while (status_.valid && sequence_ == status_.last_command_sequence);
  return sequence_;
}

CommandResult ManipulatorLink::command(const ManipulatorCommandSi& in, double stamp, double now) {
  if (!(stamp > 0.0)) stamp = now;
  protocol::ManipulatorCommand c;
  if (!manipulatorCommandFromSi(in, c)) {
    bad_command_ = true;  // nothing moves; the current command stays
    return CommandResult::kRefusedValue;
  }
  if (!gate_.offer(link_, stamp)) return CommandResult::kRefusedLink;
  if (have_cmd_ && cmd_sequence_pending_ && cmd_.action != protocol::ManipulatorAction::kNone &&
      c.action == protocol::ManipulatorAction::kNone) {
    // A keep-alive arriving before the action ahead of it was sent (two commands in one cycle)
    // must not swallow that action: keep it, with the keep-alive's vacuum and brush.
    cmd_.flags = c.flags;
  } else {
    cmd_ = c;
  }
  cmd_sequence_pending_ = true;  // numbered when sent, once the controller's sequence is known
  have_cmd_ = true;
  cmd_time_ = now;
  bad_command_ = false;
  rejected_ = protocol::ErrorCode::kNone;
  safe_pending_ = true;  // the next gate closure issues a new STOP
  next_send_ = now;
  return CommandResult::kAccepted;
}

void ManipulatorLink::sendCommand(const protocol::ManipulatorCommand& c, double now) {
  link_.send(c);
  last_sent_ = c;
  any_sent_ = true;
  next_send_ = now + cfg_.command_period;
}

void ManipulatorLink::update(double now) {
  link_.update(now);
  const bool was_open = gate_.open();
  gate_.update(link_);
  if (was_open && !gate_.open()) {
    have_cmd_ = false;
    safe_pending_ = true;
    next_send_ = now;
  }
  const LinkState state = link_.state();
  const bool entered_stale = state == LinkState::kStale && last_state_ != LinkState::kStale;
  last_state_ = state;
  if (state != LinkState::kUp && state != LinkState::kStale) return;
  if (status_open_ != link_.openCount()) return;  // wait for the controller's sequence
  if (!(now >= next_send_) && !entered_stale) return;
  if (!gate_.open()) {
    if (safe_pending_) {
      safe_.sequence = nextSequence();
      safe_pending_ = false;
    }
    sendCommand(safe_, now);
    return;
  }
  const bool fresh = have_cmd_ && (cfg_.command_timeout <= 0.0 || now - cmd_time_ <= cfg_.command_timeout);
  if (!fresh) return;
  if (cmd_sequence_pending_) {
    cmd_.sequence = nextSequence();
    cmd_sequence_pending_ = false;
  }
  sendCommand(cmd_, now);
}

void ManipulatorLink::onFrame(const protocol::Frame& f, double now) {
  if (f.type == protocol::MsgType::kError) {
    // The firmware clears its BAD_COMMAND / NOT_HOMED fault at the next keep-alive; latch the
    // Error reply for our current command until the next one.
    protocol::ErrorReply e;
    if (protocol::decode(f, e) == protocol::ErrorCode::kNone && any_sent_ &&
        e.rejected_type == static_cast<uint8_t>(protocol::MsgType::kManipulatorCommand) &&
        e.detail == last_sent_.sequence) {
      rejected_ = e.code;
    }
    return;
  }
  if (f.type != protocol::MsgType::kManipulatorStatus) return;
  protocol::ManipulatorStatus s;
  if (protocol::decode(f, s) != protocol::ErrorCode::kNone) {
    link_.noteDecodeError();
    return;
  }
  status_ = manipulatorStatusToSi(s);
  status_.stamp = now;
  // Hose count: unwrap the 16-bit counter; a reboot (uptime going back) restarts it from 0.
  if (!have_hose_) hose_total_ = s.hose_count;
  else if (s.uptime_ms < hose_uptime_ms_) hose_total_ += s.hose_count;
  else hose_total_ += static_cast<uint16_t>(s.hose_count - hose_raw_);
  have_hose_ = true;
  hose_raw_ = s.hose_count;
  hose_uptime_ms_ = s.uptime_ms;
  status_.hose_count = hose_total_;
  status_open_ = link_.openCount();
  new_status_ = true;
}

ManipulatorStatusSi ManipulatorLink::status(double now) const {
  ManipulatorStatusSi s = status_;
  s.link = link_.health(now);
  s.command_sequence = any_sent_ ? last_sent_.sequence : 0;
  s.acknowledged = any_sent_ && s.valid && s.last_command_sequence == last_sent_.sequence;
  // No status from the controller yet (a bridge just started): its fields are not the controller's.
  if (!link_.isUp() || !s.valid) s.faults |= mf::kLink;
  if (bad_command_) s.faults |= mf::kBadCommand;
  s.rejected = rejected_;
  if (rejected_ == protocol::ErrorCode::kNotHomed) s.faults |= mf::kNotHomed;
  if (rejected_ == protocol::ErrorCode::kBadValue) s.faults |= mf::kBadCommand;
  return s;
}

bool ManipulatorLink::takeStatusUpdate() {
  const bool n = new_status_;
  new_status_ = false;
  return n;
}

}  // namespace hardware
}  // namespace cotton_rover
