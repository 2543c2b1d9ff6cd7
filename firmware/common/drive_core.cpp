// Drive controller logic: safety gating, output mapping, encoder speed, status.
#include "drive_core.h"

namespace cotton_rover {
namespace firmware {

namespace df = protocol::drive_fault;

DriveCore::DriveCore(const DriveConfig& cfg) : cfg_(cfg), articulation_(cfg.articulation) {
  out_ = safeOutputs();
}

DriveOutputs DriveCore::safeOutputs() const {
  DriveOutputs o;
  o.throttle_us = cfg_.throttle_idle_us;
  o.swash_us = cfg_.swash_neutral_us;
  o.relay = 0;
  return o;
}

uint16_t DriveCore::throttleToUs(uint16_t permille) const {
  if (permille > 1000) permille = 1000;
  const int32_t span = static_cast<int32_t>(cfg_.throttle_full_us) - cfg_.throttle_idle_us;
  return static_cast<uint16_t>(cfg_.throttle_idle_us + span * permille / 1000);
}

uint16_t DriveCore::swashToUs(int16_t permille, bool deadband) const {
  int32_t p = permille;
  if (p > 1000) p = 1000;
  if (p < -1000) p = -1000;
  if (deadband) {
    const int32_t mag = p < 0 ? -p : p;
    if (mag < cfg_.deadband_input_permille) {
      p = 0;
    } else {
      const int32_t db = cfg_.deadband_permille;
      const int32_t out = db + mag * (1000 - db) / 1000;  // jump over the pump's dead band
      p = p < 0 ? -out : out;
    }
  }
  if (cfg_.swash_reverse) p = -p;
  return static_cast<uint16_t>(cfg_.swash_neutral_us + p * cfg_.swash_span_us / 1000);
}

void DriveCore::handleCommand(const protocol::DriveCommand& cmd, uint32_t now_ms) {
  cmd_ = cmd;
  bad_command_ = false;
  watchdog_.feed(now_ms);
}

DriveOutputs DriveCore::update(const DriveInputs& in, uint32_t now_ms) {
  in_ = in;
  // Encoder speed over a fixed window (mean of both wheels).
  const int32_t ticks = (in.encoder_left / 2) + (in.encoder_right / 2);
  if (!window_valid_) {
    window_ticks_ = ticks;
    window_start_ms_ = now_ms;
    window_valid_ = true;
  } else {
    const uint32_t dt = now_ms - window_start_ms_;
    if (dt >= cfg_.speed_window_ms) {
      const float mps = static_cast<float>(ticks - window_ticks_) *
                        (protocol::kWheelCircumference / protocol::kEncoderTicksPerRev) /
                        (static_cast<float>(dt) * 0.001f);
      float mm = mps * 1000.0f;
      if (mm > 32767.0f) mm = 32767.0f;
      if (mm < -32768.0f) mm = -32768.0f;
      speed_mm_s_ = static_cast<int16_t>(mm);
      window_ticks_ = ticks;
      window_start_ms_ = now_ms;
    }
  }
  if (in.encoder_illegal != last_illegal_) {
    last_illegal_ = in.encoder_illegal;
    encoder_fault_ = true;
    encoder_fault_ms_ = now_ms;
  } else if (encoder_fault_ &&
             static_cast<uint32_t>(now_ms - encoder_fault_ms_) > cfg_.encoder_fault_hold_ms) {
    encoder_fault_ = false;
  }

  const bool timed_out = watchdog_.expired(now_ms);
  const bool enabled = (cmd_.flags & protocol::DriveCommand::kFlagEnable) != 0;
  motion_allowed_ = !timed_out && !in.estop && enabled;

  const int8_t relay =
      articulation_.update(in.articulation_adc, cmd_.articulation_mrad, motion_allowed_, now_ms);
  out_ = safeOutputs();
  applied_throttle_ = 0;
  applied_swash_ = 0;
  if (motion_allowed_) {
    applied_throttle_ = cmd_.throttle_permille;
    applied_swash_ = cmd_.swashplate_permille;
    out_.throttle_us = throttleToUs(applied_throttle_);
    out_.swash_us =
        swashToUs(applied_swash_, (cmd_.flags & protocol::DriveCommand::kFlagDeadband) != 0);
    out_.relay = relay;
  }

  uint16_t f = articulation_.faults();
  if (in.estop) f |= df::kEstop;
  if (timed_out) f |= df::kWatchdog;
  if (encoder_fault_) f |= df::kEncoder;
  if (bad_command_) f |= df::kBadCommand;
  faults_ = f;
  return out_;
}

protocol::DriveStatus DriveCore::status(uint32_t now_ms, uint16_t rx_errors) const {
  protocol::DriveStatus s;
  s.faults = faults_;
  s.flags = static_cast<uint8_t>((motion_allowed_ ? protocol::DriveStatus::kFlagMotionAllowed : 0) |
                                 (in_.estop ? protocol::DriveStatus::kFlagEstopInput : 0) |
                                 ((cmd_.flags & protocol::DriveCommand::kFlagDeadband) != 0
                                      ? protocol::DriveStatus::kFlagDeadband
                                      : 0));
  s.last_command_sequence = cmd_.sequence;
  s.encoder_left_ticks = in_.encoder_left;
  s.encoder_right_ticks = in_.encoder_right;
  s.speed_mm_s = speed_mm_s_;
  s.articulation_mrad = articulation_.angleMrad();
  s.articulation_target_mrad = cmd_.articulation_mrad;
  s.articulation_relay = out_.relay;
  s.throttle_permille = applied_throttle_;
  s.swashplate_permille = applied_swash_;
  s.articulation_adc = in_.articulation_adc > 1023 ? 1023 : in_.articulation_adc;
  s.uptime_ms = now_ms;
  s.rx_errors = rx_errors;
  return s;
}

}  // namespace firmware
}  // namespace cotton_rover
