// First-order fake of the drive controller and rover (see fake_drive.h).
#include "cotton_rover/fake/fake_drive.h"

#include <algorithm>
#include <cmath>

namespace cotton_rover {
namespace fake {

namespace {
double clamp(double v, double lo, double hi) { return std::min(hi, std::max(lo, v)); }
}  // namespace

FakeDrive::FakeDrive(const FakeDriveParams& params) : params_(params) {}

bool FakeDrive::command(const DriveInput& input, double now) {
  if (!std::isfinite(input.throttle) || !std::isfinite(input.swashplate) ||
      !std::isfinite(input.articulation) || !std::isfinite(now))
    return false;
  input_ = input;
  input_.throttle = clamp(input.throttle, 0.0, 1.0);
  input_.swashplate = clamp(input.swashplate, -1.0, 1.0);
  const double lim = params_.geometry.max_articulation;
  input_.articulation = clamp(input.articulation, -lim, lim);
  last_command_time_ = now;
  return true;
}

void FakeDrive::update(double now) {
  const double dt = now - state_.time;
  if (!(dt > 0.0)) return;
  state_.time = now;

  // Watchdog: no valid command for command_timeout -> safe outputs (firmware behaviour).
  state_.watchdog_tripped = (now - last_command_time_) > params_.command_timeout;
  const bool active = input_.enable && !state_.watchdog_tripped;
  state_.throttle = active ? input_.throttle : 0.0;
  state_.swashplate = active ? input_.swashplate : 0.0;
  if (active) state_.articulation_target = input_.articulation;

  // Articulation: bang-bang relays with hysteresis, finite hydraulic rate, hold when off.
  const double err = state_.articulation_target - state_.articulation;
  state_.relay = 0;
  if (active && std::fabs(err) > params_.articulation_hysteresis) state_.relay = err > 0 ? 1 : -1;
  const double gamma0 = state_.articulation;
  if (state_.relay != 0) {
    const double step = std::min(std::fabs(err), params_.articulation_rate * dt);
    state_.articulation += state_.relay * step;
  }

  // Hydrostatic drive: no flow inside the dead band, then linear; first-order lag.
  const double s = state_.swashplate;
  const double band = params_.swashplate_deadband;
  double flow = 0.0;
  if (std::fabs(s) > band) flow = (std::fabs(s) - band) / (1.0 - band) * (s > 0 ? 1.0 : -1.0);
  const double target_speed = flow * state_.throttle * params_.max_speed;
  const double alpha = 1.0 - std::exp(-dt / params_.speed_time_constant);
  const double v0 = state_.speed;
  state_.speed += alpha * (target_speed - state_.speed);
  const double v = 0.5 * (v0 + state_.speed);

  state_.front = common::integrateFront(params_.geometry, state_.front, v, gamma0,
                                        state_.articulation, dt);
  state_.rear = common::rearPose(params_.geometry, state_.front, state_.articulation);
  state_.distance += std::fabs(v) * dt;

  // Encoders: x4 quadrature counts of the front wheels, signed.
  const double counts_per_m = 4.0 * params_.encoder_pulses / params_.wheel_circumference;
  tick_remainder_ += v * dt * counts_per_m;
  const double whole = std::trunc(tick_remainder_);
  state_.encoder_ticks += static_cast<int64_t>(whole);
  tick_remainder_ -= whole;
}

}  // namespace fake
}  // namespace cotton_rover
