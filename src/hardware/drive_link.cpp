// Drive bridge core: last command, resend, motion gate, status decoding.
#include "cotton_rover/hardware/drive_link.h"

namespace cotton_rover {
namespace hardware {

namespace df = protocol::drive_fault;

DriveStatusSi driveStatusToSi(const protocol::DriveStatus& s) {
  using S = protocol::DriveStatus;
  DriveStatusSi o;
  o.valid = true;
  o.faults = s.faults;
  o.motion_allowed = (s.flags & S::kFlagMotionAllowed) != 0;
  o.estop_input = (s.flags & S::kFlagEstopInput) != 0;
  o.deadband = (s.flags & S::kFlagDeadband) != 0;
  o.last_command_sequence = s.last_command_sequence;
  o.encoder_left_ticks = s.encoder_left_ticks;
  o.encoder_right_ticks = s.encoder_right_ticks;
  o.speed = protocol::fromMilli(s.speed_mm_s);
  o.articulation = protocol::fromMilli(s.articulation_mrad);
  o.articulation_target = protocol::fromMilli(s.articulation_target_mrad);
  o.articulation_relay = s.articulation_relay;
  o.throttle = protocol::fromMilli(s.throttle_permille);
  o.swashplate = protocol::fromMilli(s.swashplate_permille);
  o.articulation_adc = s.articulation_adc;
  o.uptime_ms = s.uptime_ms;
  o.rx_errors = s.rx_errors;
  return o;
}

DriveLink::DriveLink(const DriveLinkConfig& config) : cfg_(config), link_(config.link) {
  link_.setFrameHandler([this](const protocol::Frame& f, double now) { onFrame(f, now); });
}

CommandResult DriveLink::command(const DriveCommandSi& in, double stamp, double now) {
  if (!(stamp > 0.0)) stamp = now;
  protocol::DriveCommand c;
  if (!protocol::driveCommandFromSi(in.enable, static_cast<float>(in.throttle),
                                    static_cast<float>(in.swashplate),
                                    static_cast<float>(in.articulation),
                                    static_cast<float>(in.speed_setpoint),
                                    cfg_.deadband_compensation, 0, c)) {
    // Broken upstream: never send it; hold the safe state until the next good command.
    bad_command_ = true;
    if (have_cmd_) {
      cmd_.flags = static_cast<uint8_t>(cmd_.flags & ~protocol::DriveCommand::kFlagEnable);
      cmd_.throttle_permille = 0;
      cmd_.swashplate_permille = 0;
      cmd_.sequence = ++sequence_;
      cmd_time_ = now;
      next_send_ = now;
    }
    return CommandResult::kRefusedValue;
  }
  if (!gate_.offer(link_, stamp)) return CommandResult::kRefusedLink;
  c.sequence = ++sequence_;
  cmd_ = c;
  have_cmd_ = true;
  cmd_time_ = now;
  bad_command_ = false;
  next_send_ = now;  // a new command goes out on the next update
  return CommandResult::kAccepted;
}

void DriveLink::sendCommand(const protocol::DriveCommand& c, double now) {
  link_.send(c);
  last_sent_ = c;
  any_sent_ = true;
  next_send_ = now + cfg_.command_period;
}

void DriveLink::update(double now) {
  link_.update(now);
  const bool was_open = gate_.open();
  gate_.update(link_);
  if (was_open && !gate_.open()) {
    have_cmd_ = false;  // the command from before the loss is never resent
    next_send_ = now;   // tell the controller at once (if it still hears us)
  }
  const LinkState state = link_.state();
  const bool entered_stale = state == LinkState::kStale && last_state_ != LinkState::kStale;
  last_state_ = state;
  if (state != LinkState::kUp && state != LinkState::kStale) return;  // no Hello: send nothing
  if (!(now >= next_send_) && !entered_stale) return;
  if (!gate_.open()) {
    protocol::DriveCommand safe;  // enable = 0: throttle idle, swashplate neutral, relays off
    safe.sequence = sequence_;
    sendCommand(safe, now);
    return;
  }
  const bool fresh = have_cmd_ && (cfg_.command_timeout <= 0.0 || now - cmd_time_ <= cfg_.command_timeout);
  if (fresh) {
    sendCommand(cmd_, now);
  } else if (have_cmd_) {
    // Upstream went silent: command the safe state at once rather than wait for the firmware
    // watchdog (which still covers a dead bridge or a cut cable).
    protocol::DriveCommand safe;
    safe.sequence = sequence_;
    sendCommand(safe, now);
  }
}

void DriveLink::onFrame(const protocol::Frame& f, double now) {
  if (f.type != protocol::MsgType::kDriveStatus) return;
  protocol::DriveStatus s;
  if (protocol::decode(f, s) != protocol::ErrorCode::kNone) {
    link_.noteDecodeError();  // never acted on
    return;
  }
  status_ = driveStatusToSi(s);
  status_.stamp = clock_.toHost(s.uptime_ms, now);  // when the controller sampled it
  new_status_ = true;
}

DriveStatusSi DriveLink::status(double now) const {
  DriveStatusSi s = status_;
  s.link = link_.health(now);
  if (!link_.isUp()) {
    s.faults |= df::kLink;
    s.motion_allowed = false;
  }
  if (bad_command_) s.faults |= df::kBadCommand;
  return s;
}

bool DriveLink::takeStatusUpdate() {
  const bool n = new_status_;
  new_status_ = false;
  return n;
}

bool DriveLink::motionCommanded(double now) const {
  if (!link_.isUp() || !gate_.open() || !have_cmd_) return false;
  if (cfg_.command_timeout > 0.0 && now - cmd_time_ > cfg_.command_timeout) return false;
  return (cmd_.flags & protocol::DriveCommand::kFlagEnable) != 0;
}

}  // namespace hardware
}  // namespace cotton_rover
