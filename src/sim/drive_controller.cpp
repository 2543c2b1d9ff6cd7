// Drive firmware model (see drive_controller.h).
#include "cotton_rover/sim/drive_controller.h"

#include <algorithm>
#include <cmath>

namespace cotton_rover {
namespace sim {

DriveControllerModel::DriveControllerModel(const DriveControllerParams& params) : params_(params) {}

int64_t DriveControllerModel::periodNs() const {
  return static_cast<int64_t>(std::llround(1e9 / params_.control_rate));
}

void DriveControllerModel::command(const DriveCommandInput& cmd, int64_t now_ns) {
  if (!std::isfinite(cmd.throttle) || !std::isfinite(cmd.swashplate) ||
      !std::isfinite(cmd.articulation) || !std::isfinite(cmd.speed_setpoint)) {
    bad_cmd_ = true;
    have_cmd_ = false;  // drop to the safe state now, not after the watchdog
    return;
  }
  DriveCommandInput c = cmd;
  c.throttle = std::min(1.0, std::max(0.0, c.throttle));
  c.swashplate = std::min(1.0, std::max(-1.0, c.swashplate));
  c.articulation = std::min(params_.max_articulation, std::max(-params_.max_articulation, c.articulation));
  if (stalled_ && std::fabs(c.articulation - cmd_.articulation) > params_.articulation_on_error)
    stalled_ = false;  // a new target clears the stall latch
  if (!c.enable) stalled_ = false;
  if (params_.articulation_queue > 0) {
    // The paper's firmware (estimate): a target that differs from the last one received is a new
    // move and waits its turn; repeats (keep-alives) only refresh the watchdog.
    if (!have_cmd_ && queue_.empty()) {
      active_target_ = c.articulation;
      active_since_ns_ = now_ns;
    } else if (c.articulation != last_received_) {
      if (static_cast<int>(queue_.size()) < params_.articulation_queue) queue_.push_back(c.articulation);
      else ++queue_lost_;
    }
    last_received_ = c.articulation;
    if (!c.enable) {
      queue_.clear();
      active_target_ = c.articulation;
    }
  } else {
    active_target_ = c.articulation;
  }
  cmd_ = c;
  have_cmd_ = true;
  bad_cmd_ = false;
  last_cmd_ns_ = now_ns;
}

DriveActuatorInputs DriveControllerModel::update(int64_t now_ns, int pot_counts, int32_t ticks_left,
                                                 int32_t ticks_right) {
  const DriveControllerParams& p = params_;
  uint16_t faults = 0;
  if (estop_) faults |= kDriveFaultEstop;
  if (bad_cmd_) faults |= kDriveFaultBadCommand;
  const bool watchdog = !have_cmd_ || (p.watchdog_timeout > 0.0 &&
                                       (now_ns - last_cmd_ns_) > static_cast<int64_t>(p.watchdog_timeout * 1e9));
  if (watchdog && !bad_cmd_) faults |= kDriveFaultWatchdog;
  const bool pot_ok = pot_counts >= p.pot_min_valid && pot_counts <= p.pot_max_valid;
  if (!pot_ok) faults |= kDriveFaultArticulationSensor;
  const double angle = (pot_counts - p.pot_centre_counts) / p.pot_counts_per_rad;

  const bool active = have_cmd_ && !watchdog && cmd_.enable && !estop_ && !bad_cmd_;
  DriveActuatorInputs out;
  if (p.articulation_queue > 0 && !queue_.empty() &&
      now_ns - active_since_ns_ >= static_cast<int64_t>(p.articulation_move_time * 1e9)) {
    active_target_ = queue_.front();
    queue_.pop_front();
    active_since_ns_ = now_ns;
  }
  if (active) {
    out.throttle = cmd_.throttle;
    out.swashplate = cmd_.swashplate;
    // Bang-bang articulation with hysteresis on the pot reading, and a minimum off time.
    const double err = active_target_ - angle;
    const int8_t before = relay_;
    if (relay_ == 0) {
      const bool settled = relay_off_ns_ < 0 || now_ns - relay_off_ns_ >= static_cast<int64_t>(p.min_off_time * 1e9);
      if (settled && err > p.articulation_on_error) relay_ = 1;
      else if (settled && err < -p.articulation_on_error) relay_ = -1;
    } else if ((relay_ > 0 && err < p.articulation_off_error) ||
               (relay_ < 0 && err > -p.articulation_off_error)) {
      relay_ = 0;
    }
    if (before != 0 && relay_ == 0) relay_off_ns_ = now_ns;
    // Stall check: a relay on must move the angle.
    if (relay_ == 0 || std::fabs(angle - stall_ref_angle_) > p.stall_min_change) {
      stall_ref_angle_ = angle;
      stall_ref_ns_ = now_ns;
    } else if (now_ns - stall_ref_ns_ > static_cast<int64_t>(p.stall_timeout * 1e9)) {
      stalled_ = true;
    }
    if (stalled_ || !pot_ok) relay_ = 0;
  } else {
    relay_ = 0;
    stall_ref_angle_ = angle;
    stall_ref_ns_ = now_ns;
  }
  if (stalled_) faults |= kDriveFaultArticulationStall;
  out.relay_left = relay_ > 0;
  out.relay_right = relay_ < 0;
  out_ = out;

  // Encoder speed over a sliding window.
  const double avg = 0.5 * (static_cast<double>(ticks_left) + ticks_right);
  ticks_hist_.emplace_back(now_ns, avg);
  const int64_t window_ns = static_cast<int64_t>(p.speed_window * 1e9);
  while (ticks_hist_.size() > 2 && now_ns - ticks_hist_[1].first >= window_ns) ticks_hist_.pop_front();
  double speed = 0.0;
  if (ticks_hist_.size() >= 2) {
    const double dt = (now_ns - ticks_hist_.front().first) * 1e-9;
    if (dt > 0.0)
      speed = (avg - ticks_hist_.front().second) / (4.0 * p.pulses_per_rev) * p.wheel_circumference / dt;
  }

  status_.stamp_ns = now_ns;
  status_.faults = faults;
  status_.motion_allowed = active && !stalled_ && pot_ok;
  status_.encoder_left_ticks = ticks_left;
  status_.encoder_right_ticks = ticks_right;
  status_.speed = speed;
  status_.articulation = angle;
  status_.articulation_target = active ? active_target_ : angle;
  status_.articulation_relay = relay_;
  status_.throttle = out.throttle;
  status_.swashplate = out.swashplate;
  return out;
}

}  // namespace sim
}  // namespace cotton_rover
