// Manipulator controller logic: commands, homing, limits, watchdog, status.
#include "manipulator_core.h"

namespace cotton_rover {
namespace firmware {

namespace mf = protocol::manipulator_fault;
using protocol::ErrorCode;
using protocol::ManipulatorAction;

ManipulatorCore::ManipulatorCore(const ManipulatorConfig& cfg) : cfg_(cfg) {
  axes_[0].setAcceleration(cfg.accel_sps2);
  axes_[1].setAcceleration(cfg.accel_sps2);
  axes_[1].setProfilePhase(StepperAxis::kProfileDivider / 2);  // spread ISR load
  travel_[0] = cfg.horizontal_travel_steps;
  travel_[1] = cfg.vertical_travel_steps;
}

uint16_t ManipulatorCore::mmsToSps(uint16_t mm_s) {
  // 6666.7 steps/m = 20/3 steps per mm.
  const uint32_t sps = static_cast<uint32_t>(mm_s) * 20u / 3u;
  return sps > StepperAxis::kMaxSpeed ? StepperAxis::kMaxSpeed : static_cast<uint16_t>(sps);
}

void ManipulatorCore::haltAll() {
  axes_[0].halt();
  axes_[1].halt();
  homing_[0] = homing_[1] = false;
}

ErrorCode ManipulatorCore::handleCommand(const protocol::ManipulatorCommand& cmd, uint32_t now_ms) {
  watchdog_.feed(now_ms);
  faults_ &= static_cast<uint16_t>(~(mf::kWatchdog | mf::kBadCommand));
  if (estop_) {
    vacuum_ = brush_ = false;
    return cmd.action == ManipulatorAction::kNone ? ErrorCode::kNone : ErrorCode::kEstop;
  }
  vacuum_ = (cmd.flags & protocol::ManipulatorCommand::kFlagVacuum) != 0;
  brush_ = (cmd.flags & protocol::ManipulatorCommand::kFlagBrush) != 0;
  if (have_sequence_ && cmd.sequence == last_sequence_) return ErrorCode::kNone;  // keep-alive
  have_sequence_ = true;
  last_sequence_ = cmd.sequence;

  switch (cmd.action) {
    case ManipulatorAction::kNone:
      return ErrorCode::kNone;
    case ManipulatorAction::kStop:
      axes_[0].stop();
      axes_[1].stop();
      homing_[0] = homing_[1] = false;
      return ErrorCode::kNone;
    case ManipulatorAction::kHome: {
      faults_ &= static_cast<uint16_t>(~(mf::kLimit | mf::kHomingFailed));
      const uint16_t sps = mmsToSps(cfg_.homing_speed_mm_s);
      for (uint8_t a = 0; a < 2; ++a) {
        homed_[a] = false;
        homing_[a] = true;
        axes_[a].moveTo(axes_[a].position() - travel_[a] - travel_[a] / 4, sps);
      }
      faults_ |= mf::kNotHomed;
      return ErrorCode::kNone;
    }
    case ManipulatorAction::kMove: {
      if (!homed()) {
        faults_ |= mf::kNotHomed;
        return ErrorCode::kNotHomed;
      }
      const protocol::AxisCommand* ac[2] = {&cmd.horizontal, &cmd.vertical};
      int32_t target[2];
      for (uint8_t a = 0; a < 2; ++a) {
        target[a] = axes_[a].target() + static_cast<int32_t>(ac[a]->direction) *
                                            static_cast<int32_t>(ac[a]->steps);
        if (target[a] < 0 || target[a] > travel_[a]) {
          faults_ |= mf::kBadCommand;
          return ErrorCode::kBadValue;  // beyond travel: nothing moves
        }
      }
      faults_ &= static_cast<uint16_t>(~mf::kLimit);
      const uint16_t sps =
          mmsToSps(cmd.max_speed_mm_s == 0 ? cfg_.default_speed_mm_s : cmd.max_speed_mm_s);
      for (uint8_t a = 0; a < 2; ++a) axes_[a].moveTo(target[a], sps);
      return ErrorCode::kNone;
    }
  }
  return ErrorCode::kBadValue;
}

void ManipulatorCore::update(uint32_t now_ms, bool estop) {
  estop_ = estop;
  if (estop) {
    faults_ |= mf::kEstop;
  } else {
    faults_ &= static_cast<uint16_t>(~mf::kEstop);
  }
  const bool timed_out = watchdog_.expired(now_ms);
  if (timed_out) faults_ |= mf::kWatchdog;
  if (timed_out || estop) {
    haltAll();
    vacuum_ = brush_ = false;
  }
}

uint8_t ManipulatorCore::stepTick() {
  uint8_t bits = 0;
  if (axes_[0].tick() != 0) bits |= 1u;
  if (axes_[1].tick() != 0) bits |= 2u;
  return bits;
}

void ManipulatorCore::switchTick(const Switches& sw) {
  switches_ = sw;
  // Hose beam: a debounced change to blocked is one boll through the hose.
  if (sw.hose_beam_blocked != hose_blocked_) {
    if (++hose_run_ >= kHoseDebounceTicks) {
      hose_blocked_ = sw.hose_beam_blocked;
      hose_run_ = 0;
      if (hose_blocked_) ++hose_count_;
    }
  } else {
    hose_run_ = 0;
  }
  const bool home[2] = {sw.horizontal_home, sw.vertical_home};
  const bool end[2] = {sw.horizontal_end, sw.vertical_end};
  for (uint8_t a = 0; a < 2; ++a) {
    StepperAxis& ax = axes_[a];
    if (homing_[a]) {
      if (home[a]) {
        ax.setPosition(0);
        homing_[a] = false;
        homed_[a] = true;
        if (homed()) faults_ &= static_cast<uint16_t>(~mf::kNotHomed);
      } else if (!ax.busy()) {
        homing_[a] = false;
        faults_ |= mf::kHomingFailed;
      }
      continue;
    }
    if ((home[a] && ax.direction() < 0) || (end[a] && ax.direction() > 0)) {
      ax.halt();
      faults_ |= mf::kLimit;
    }
  }
}

protocol::ManipulatorStatus ManipulatorCore::status(uint32_t now_ms, uint16_t rx_errors) const {
  using S = protocol::ManipulatorStatus;
  S s;
  s.faults = faults_;
  s.flags = static_cast<uint8_t>(
      (homed() ? S::kFlagHomed : 0) | (busy() ? S::kFlagBusy : 0) |
      (switches_.horizontal_home ? S::kFlagHorizontalHome : 0) |
      (switches_.horizontal_end ? S::kFlagHorizontalEnd : 0) |
      (switches_.vertical_home ? S::kFlagVerticalHome : 0) |
      (switches_.vertical_end ? S::kFlagVerticalEnd : 0) | (vacuum_ ? S::kFlagVacuum : 0) |
      (brush_ ? S::kFlagBrush : 0));
  s.last_command_sequence = last_sequence_;
  s.horizontal_position_steps = axes_[0].position();
  s.vertical_position_steps = axes_[1].position();
  s.uptime_ms = now_ms;
  s.rx_errors = rx_errors;
  s.hose_count = hose_count_;
  return s;
}

}  // namespace firmware
}  // namespace cotton_rover
