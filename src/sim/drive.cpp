// Hydrostatic drive and articulation physics (see drive.h).
#include "cotton_rover/sim/drive.h"

#include <algorithm>
#include <cmath>

namespace cotton_rover {
namespace sim {

namespace {
double finiteOr(double v, double fallback) { return std::isfinite(v) ? v : fallback; }
double clampd(double v, double lo, double hi) { return std::min(hi, std::max(lo, v)); }
}  // namespace

double swashplateDisplacement(const DriveParams& p, double position) {
  const double half = 0.5 * p.swashplate_travel;
  const double db = 0.5 * p.swashplate_dead_band;
  const double a = std::fabs(position);
  if (a <= db || half <= db) return 0.0;
  const double frac = clampd((a - db) / (half - db), 0.0, 1.0);
  return position > 0.0 ? frac : -frac;
}

DrivePhysics::DrivePhysics(const DriveParams& params, const common::Pose2D& start,
                           double start_articulation, uint64_t seed)
    : params_(params), rut_rng_(seed, kStreamRuts) {
  state_.engine_rpm = params_.engine_idle_rpm;
  setPose(start, start_articulation);
}

void DrivePhysics::applyRuts(const Field& field, double ds, common::Pose2D& pose) {
  const RutParams& r = field.params().ruts;
  if (!(r.rate > 0.0) || !(ds > 0.0)) return;
  if (next_rut_ < 0.0) next_rut_ = state_.distance - std::log(1.0 - rut_rng_.uniform()) / r.rate;
  if (rut_left_ <= 0.0 && state_.distance >= next_rut_) {
    // A new rut or clod: a heading kick and a lateral shift spread over `length`.
    rut_left_ = r.length;
    rut_yaw_per_m_ = r.heading_std * rut_rng_.normal() / r.length;
    rut_lat_per_m_ = r.lateral_std * rut_rng_.normal() / r.length;
    next_rut_ = state_.distance + r.length - std::log(1.0 - rut_rng_.uniform()) / r.rate;
    ++state_.ruts;
  }
  if (rut_left_ <= 0.0) return;
  const double d = std::min(ds, rut_left_);
  rut_left_ -= d;
  pose.yaw = common::wrapAngle(pose.yaw + rut_yaw_per_m_ * d);
  pose.x += -std::sin(pose.yaw) * rut_lat_per_m_ * d;
  pose.y += std::cos(pose.yaw) * rut_lat_per_m_ * d;
}

void DrivePhysics::setPose(const common::Pose2D& front, double articulation) {
  const double lim = params_.geometry.max_articulation;
  state_.front = front;
  state_.articulation = clampd(finiteOr(articulation, 0.0), -lim, lim);
  state_.rear = common::rearPose(params_.geometry, state_.front, state_.articulation);
  state_.pot_angle = state_.articulation;
}

void DrivePhysics::settle(const Field& field) {
  field.attitude(state_.front.x, state_.front.y, state_.front.yaw, state_.roll, state_.pitch);
  state_.z = field.height(state_.front.x, state_.front.y);
  state_.roll_rate = state_.pitch_rate = 0.0;
}

void DrivePhysics::step(const DriveActuatorInputs& in, const Field& field, double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) return;
  const DriveParams& p = params_;
  DriveState& s = state_;

  // Engine: throttle servo sets the governed speed; a NaN throttle means idle.
  const double throttle = clampd(finiteOr(in.throttle, 0.0), 0.0, 1.0);
  s.throttle = throttle;
  const double rpm_target = p.engine_idle_rpm + throttle * (p.engine_max_rpm - p.engine_idle_rpm);
  s.engine_rpm += (rpm_target - s.engine_rpm) * (1.0 - std::exp(-dt / p.engine_time_constant));
  const double rpm_frac = clampd(s.engine_rpm / p.engine_max_rpm, 0.0, 1.0);

  // Swashplate servo: slews towards its target at a finite rate; a NaN target means centre.
  const double half = 0.5 * p.swashplate_travel;
  const double target = clampd(finiteOr(in.swashplate, 0.0), -1.0, 1.0) * half;
  const double max_move = p.swashplate_slew_rate * dt;
  s.swashplate_position += clampd(target - s.swashplate_position, -max_move, max_move);
  s.displacement = swashplateDisplacement(p, s.swashplate_position);

  // Pump flow -> wheel motor speed with a first-order lag.
  const double speed_target = p.max_speed * s.displacement * rpm_frac;
  s.wheel_speed += (speed_target - s.wheel_speed) * (1.0 - std::exp(-dt / p.speed_time_constant));

  // Articulation: open-centre DCV; a relay on swings the joint at a rate set by the gear pump
  // flow (engine speed); both off (or both on: spool stays centred) holds it.
  // The valve acts on the relay state of `relay_delay` ago (pull-in, spool shift, pressure).
  s.relay_left = in.relay_left;
  s.relay_right = in.relay_right;
  const int8_t commanded = in.relay_left == in.relay_right ? 0 : (in.relay_left ? 1 : -1);
  if (p.relay_delay > 0.0) {
    relay_history_.emplace_back(time_, commanded);
    while (relay_history_.size() > 1 && relay_history_[1].first <= time_ - p.relay_delay + 1e-12) {
      relay_history_.pop_front();
    }
    s.valve = relay_history_.front().first <= time_ - p.relay_delay + 1e-12 ? relay_history_.front().second
                                                                            : s.valve;
  } else {
    s.valve = commanded;
  }
  time_ += dt;
  double rate = p.articulation_drift;
  if (s.valve != 0) rate = s.valve * p.articulation_rate * rpm_frac;
  const double lim = p.geometry.max_articulation;
  const double gamma0 = s.articulation;
  const double gamma1 = clampd(gamma0 + rate * dt, -lim, lim);
  s.articulation_rate = (gamma1 - gamma0) / dt;

  // Ground: slip from the zone (and row) under the front axle.
  const GroundParams ground = field.tractionAt(s.front.x, s.front.y);
  s.slip_longitudinal = ground.slip_longitudinal;
  const double v = s.wheel_speed * (1.0 - ground.slip_longitudinal);

  // Geometry from the shared kinematics; slip corrections on top.
  const common::Pose2D before = s.front;
  common::Pose2D next = common::integrateFront(p.geometry, before, v, gamma0, gamma1, dt);
  double dyaw = common::wrapAngle(next.yaw - before.yaw);
  if (ground.slip_yaw > 0.0) {
    next.yaw = common::wrapAngle(next.yaw - ground.slip_yaw * dyaw);
    dyaw *= (1.0 - ground.slip_yaw);
  }
  const double yaw_rate = dyaw / dt;
  // Outward skid in turns, plus the downhill drift on a side slope (a tyre slip angle).
  const double drift = -field.params().slope.drift_gain * std::fabs(v) * std::sin(s.roll);
  const double v_lat = -ground.slip_lateral * v * yaw_rate + drift;
  s.drift_speed = drift;
  if (v_lat != 0.0) {
    const double yaw_mid = before.yaw + 0.5 * dyaw;
    next.x += -std::sin(yaw_mid) * v_lat * dt;
    next.y += std::cos(yaw_mid) * v_lat * dt;
  }
  applyRuts(field, std::hypot(next.x - before.x, next.y - before.y), next);
  s.front = next;
  s.articulation = gamma1;
  if (p.pot_time_constant > 0.0)
    s.pot_angle += (gamma1 - s.pot_angle) * (1.0 - std::exp(-dt / p.pot_time_constant));
  else
    s.pot_angle = gamma1;
  const common::Pose2D rear_before = s.rear;
  s.rear = common::rearPose(p.geometry, s.front, s.articulation);
  s.rear_yaw_rate = common::wrapAngle(s.rear.yaw - rear_before.yaw) / dt;
  s.ground_speed = v;
  s.lateral_speed = v_lat;
  s.yaw_rate = common::wrapAngle(next.yaw - before.yaw) / dt;  // ruts included: the gyros see them
  s.distance += std::hypot(next.x - before.x, next.y - before.y);

  // Wheels turn with the hydraulic motors: surface speed at each front wheel.
  const double half_track = 0.5 * p.track_width;
  const double diff = yaw_rate * half_track / (1.0 - ground.slip_longitudinal);
  s.wheel_travel_left += (s.wheel_speed - diff) * dt;
  s.wheel_travel_right += (s.wheel_speed + diff) * dt;

  // Terrain attitude and its rate.
  double roll = 0.0, pitch = 0.0;
  field.attitude(s.front.x, s.front.y, s.front.yaw, roll, pitch);
  s.roll_rate = (roll - s.roll) / dt;
  s.pitch_rate = (pitch - s.pitch) / dt;
  s.roll = roll;
  s.pitch = pitch;
  s.z = field.height(s.front.x, s.front.y);
}

namespace {
int32_t ticksFor(const EncoderParams& e, double travel, double scale_error) {
  const double counts = travel * (1.0 + scale_error) / e.wheel_circumference * (4.0 * e.pulses_per_rev);
  return static_cast<int32_t>(std::floor(counts));
}
}  // namespace

int32_t DrivePhysics::encoderTicksLeft() const {
  return ticksFor(params_.encoders, state_.wheel_travel_left, params_.encoders.scale_error_left);
}

int32_t DrivePhysics::encoderTicksRight() const {
  return ticksFor(params_.encoders, state_.wheel_travel_right, params_.encoders.scale_error_right);
}

int DrivePhysics::potCounts(Rng& rng) const {
  const PotParams& pot = params_.pot;
  const double counts = pot.centre_counts + (state_.pot_angle + pot.bias) * pot.counts_per_rad +
                        pot.noise_counts * rng.normal();
  return static_cast<int>(clampd(std::round(counts), 0.0, 1023.0));
}

}  // namespace sim
}  // namespace cotton_rover
