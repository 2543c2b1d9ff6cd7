// Manipulator physics and firmware model (see manipulator.h).
#include "cotton_rover/sim/manipulator.h"

#include <algorithm>
#include <cmath>

namespace cotton_rover {
namespace sim {

// ---------------------------------------------------------------- physics
ManipulatorPhysics::ManipulatorPhysics(const ManipulatorParams& params) : params_(params) {
  pos_[0] = params_.horizontal.start_position;
  pos_[1] = params_.vertical.start_position;
}

void ManipulatorPhysics::step(const ManipulatorActuatorInputs& in, double dt) {
  const AxisParams* axes[2] = {&params_.horizontal, &params_.vertical};
  const int64_t steps[2] = {in.horizontal_steps, in.vertical_steps};
  for (int i = 0; i < 2; ++i) {
    const AxisParams& a = *axes[i];
    const int64_t delta = steps[i] - last_steps_[i];
    last_steps_[i] = steps[i];
    if (delta == 0) continue;
    const double lo = -a.overtravel, hi = a.travel + a.overtravel;
    const double want = pos_[i] + delta / a.stepsPerMetre();
    const double got = std::min(hi, std::max(lo, want));
    if (got != want) lost_[i] += static_cast<int64_t>(std::llround(std::fabs(want - got) * a.stepsPerMetre()));
    pos_[i] = got;
  }
  vacuum_ = in.vacuum;
  brush_ = in.brush;
  if (dt > 0.0) {
    const double target = vacuum_ ? 1.0 : 0.0;
    suction_ += (target - suction_) * (1.0 - std::exp(-dt / params_.vacuum_time_constant));
  }
}

ManipulatorSwitches ManipulatorPhysics::switches() const {
  ManipulatorSwitches s;
  s.horizontal_home = !broken_[0] && pos_[0] <= 0.0;
  s.horizontal_end = pos_[0] >= params_.horizontal.travel;
  s.vertical_home = !broken_[1] && pos_[1] <= 0.0;
  s.vertical_end = pos_[1] >= params_.vertical.travel;
  return s;
}

// ---------------------------------------------------------------- firmware model
ManipulatorControllerModel::ManipulatorControllerModel(const ManipulatorParams& params) : params_(params) {
  axes_[0].p = params_.horizontal;
  axes_[1].p = params_.vertical;
  for (auto& a : axes_) a.spm = a.p.stepsPerMetre();
}

void ManipulatorControllerModel::stopAxis(Axis& a) {
  a.homing = 0;
  const double accel = a.p.acceleration * a.spm;
  const double stop_steps = a.speed * a.speed / (2.0 * accel);
  const int64_t n = static_cast<int64_t>(std::ceil(stop_steps));
  a.target = a.position + (a.speed > 0.0 ? n : (a.speed < 0.0 ? -n : 0));
}

void ManipulatorControllerModel::command(const ManipulatorCommandInput& cmd, int64_t now_ns) {
  const bool dirs_ok = cmd.horizontal_direction >= -1 && cmd.horizontal_direction <= 1 &&
                       cmd.vertical_direction >= -1 && cmd.vertical_direction <= 1;
  const bool speed_ok = std::isfinite(cmd.max_speed) && cmd.max_speed >= 0.0;
  if (!dirs_ok || !speed_ok || cmd.action > ManipulatorCommandInput::kStop) {
    latched_ |= kManipFaultBadCommand;
    return;  // rejected: not a valid command, so it does not feed the watchdog either
  }
  have_cmd_ = true;
  last_cmd_ns_ = now_ns;
  latched_ &= static_cast<uint16_t>(~kManipFaultBadCommand);
  vacuum_ = cmd.vacuum;
  brush_ = cmd.brush;
  if (estop_) return;
  switch (cmd.action) {
    case ManipulatorCommandInput::kMove: {
      if (!homed_) {
        latched_ |= kManipFaultNotHomed;
        return;
      }
      const uint32_t steps[2] = {cmd.horizontal_steps, cmd.vertical_steps};
      const int8_t dir[2] = {cmd.horizontal_direction, cmd.vertical_direction};
      int64_t target[2];
      for (int i = 0; i < 2; ++i) {
        // Relative to the axis's current target, as the firmware's ManipulatorCore does (so a
        // move sent while the last one is finishing adds to where that one ends).
        target[i] = axes_[i].target + static_cast<int64_t>(dir[i]) * static_cast<int64_t>(steps[i]);
        const int64_t max_steps = static_cast<int64_t>(std::floor(axes_[i].p.travel * axes_[i].spm));
        if (target[i] < 0 || target[i] > max_steps) {
          latched_ |= kManipFaultBadCommand;
          return;
        }
      }
      for (int i = 0; i < 2; ++i) {
        Axis& a = axes_[i];
        const double v = cmd.max_speed > 0.0 ? cmd.max_speed : params_.default_speed;
        a.max_speed = std::min(v, a.p.max_speed) * a.spm;
        a.target = target[i];
      }
      break;
    }
    case ManipulatorCommandInput::kHome:
      latched_ &= static_cast<uint16_t>(~(kManipFaultHomingFailed | kManipFaultLimit | kManipFaultNotHomed));
      homed_ = false;
      for (auto& a : axes_) {
        a.homing = 1;
        a.homing_travel = 0.0;
        a.speed = 0.0;
        a.frac = 0.0;
      }
      break;
    case ManipulatorCommandInput::kStop:
      for (auto& a : axes_) stopAxis(a);
      break;
    default:
      break;
  }
}

void ManipulatorControllerModel::stepAxis(Axis& a, double dt, bool home_pressed, bool end_pressed,
                                          uint16_t& faults) {
  const double accel = a.p.acceleration * a.spm;
  double v_des = 0.0;
  if (a.homing == 1) {
    if (home_pressed) {
      a.homing = 2;
      a.speed = 0.0;
      a.frac = 0.0;
    } else if (a.homing_travel > 1.2 * (a.p.travel + a.p.overtravel) * a.spm) {
      a.homing = 0;
      a.speed = 0.0;
      a.target = a.position;
      faults |= kManipFaultHomingFailed;
      return;
    } else {
      v_des = -a.p.home_speed * a.spm;
    }
  }
  if (a.homing == 2) {
    if (!home_pressed) {  // switch released: this is zero
      a.homing = 0;
      a.position = 0;
      a.target = 0;
      a.speed = 0.0;
      a.frac = 0.0;
      return;
    }
    v_des = 0.1 * a.p.home_speed * a.spm;
  }
  const bool homing = a.homing != 0;
  if (!homing) {
    const int64_t d = a.target - a.position;
    if (d == 0 && std::fabs(a.speed) < accel * dt) {
      a.speed = 0.0;
      a.frac = 0.0;
      return;
    }
    const double v_stop = std::sqrt(2.0 * accel * std::fabs(static_cast<double>(d)));
    v_des = (d > 0 ? 1.0 : (d < 0 ? -1.0 : 0.0)) * std::min(a.max_speed, v_stop);
  }
  const double dv = std::min(accel * dt, std::fabs(v_des - a.speed));
  a.speed += (v_des > a.speed ? dv : -dv);
  if (homing) a.speed = v_des;  // homing runs at its constant crawl speed
  a.frac += a.speed * dt;
  int64_t n = static_cast<int64_t>(a.frac);  // truncates towards zero
  if (!homing) {
    const int64_t d = a.target - a.position;
    if (d >= 0) n = std::max<int64_t>(0, std::min(n, d));
    else n = std::min<int64_t>(0, std::max(n, d));
  }
  a.frac -= static_cast<double>(n);
  a.position += n;
  a.pulses += n;
  if (a.homing == 1) a.homing_travel += std::fabs(static_cast<double>(n));
  if (!homing) {
    // An unexpected switch stops the axis: the firmware's count disagrees with the hardware.
    const int64_t tol = static_cast<int64_t>(0.005 * a.spm);
    const int64_t max_steps = static_cast<int64_t>(std::floor(a.p.travel * a.spm));
    if ((home_pressed && a.speed < 0.0 && a.position > tol) ||
        (end_pressed && a.speed > 0.0 && a.position < max_steps - tol)) {
      a.speed = 0.0;
      a.frac = 0.0;
      a.target = a.position;
      faults |= kManipFaultLimit;
    }
  }
}

ManipulatorActuatorInputs ManipulatorControllerModel::update(int64_t now_ns, double dt,
                                                             const ManipulatorSwitches& sw) {
  uint16_t faults = 0;
  const bool watchdog = !have_cmd_ || (params_.watchdog_timeout > 0.0 &&
                                       now_ns - last_cmd_ns_ > static_cast<int64_t>(params_.watchdog_timeout * 1e9));
  if (watchdog) faults |= kManipFaultWatchdog;
  if (estop_) faults |= kManipFaultEstop;
  if (watchdog || estop_) {
    if (!halted_)
      for (auto& a : axes_) stopAxis(a);  // decelerate once to a stop
    halted_ = true;
    vacuum_ = false;
    brush_ = false;
  } else {
    halted_ = false;
  }
  const bool was_homing = axes_[0].homing != 0 || axes_[1].homing != 0;
  stepAxis(axes_[0], dt, sw.horizontal_home, sw.horizontal_end, latched_);
  stepAxis(axes_[1], dt, sw.vertical_home, sw.vertical_end, latched_);
  const bool homing = axes_[0].homing != 0 || axes_[1].homing != 0;
  if (was_homing && !homing && !(latched_ & kManipFaultHomingFailed)) {
    homed_ = true;
    latched_ &= static_cast<uint16_t>(~kManipFaultNotHomed);
  }
  faults |= latched_;

  ManipulatorActuatorInputs out;
  out.horizontal_steps = axes_[0].pulses;
  out.vertical_steps = axes_[1].pulses;
  out.vacuum = vacuum_;
  out.brush = brush_;

  status_.stamp_ns = now_ns;
  status_.faults = faults;
  status_.homed = homed_;
  status_.busy = axes_[0].moving() || axes_[1].moving();
  status_.horizontal_position_steps = static_cast<int32_t>(axes_[0].position);
  status_.vertical_position_steps = static_cast<int32_t>(axes_[1].position);
  status_.horizontal_position = axes_[0].position / axes_[0].spm;
  status_.vertical_position = axes_[1].position / axes_[1].spm;
  status_.switches = sw;
  if (sw.hose_beam_blocked && !hose_blocked_) ++status_.hose_count;  // as the firmware, without debounce
  hose_blocked_ = sw.hose_beam_blocked;
  status_.vacuum = vacuum_;
  status_.brush = brush_;
  return out;
}

}  // namespace sim
}  // namespace cotton_rover
