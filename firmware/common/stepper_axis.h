#pragma once
/// @file stepper_axis.h
/// Non-blocking trapezoidal step generation for one step/direction axis.  tick() runs in a
/// fixed-rate timer interrupt (kTickHz) and says when to pulse STEP; every kProfileDivider ticks
/// it updates the speed (acceleration limit, braking distance).  Integer only, no Arduino
/// headers, so the same profile is tested on the host.

#include <stdint.h>

namespace cotton_rover {
namespace firmware {

class StepperAxis {
 public:
  static constexpr uint32_t kTickHz = 20000;        ///< step ISR rate
  static constexpr uint16_t kProfileDivider = 20;   ///< profile update at 1 kHz
  static constexpr uint16_t kMaxSpeed = 10000;      ///< steps/s (1.5 m/s), <= kTickHz / 2
  static constexpr uint16_t kMinSpeed = 200;        ///< start/stop speed, steps/s

  /// @param accel_sps2 acceleration [steps/s^2], 5000 .. 100000 (rounded to 1000s).
  explicit StepperAxis(uint32_t accel_sps2 = 20000) { setAcceleration(accel_sps2); }

  void setAcceleration(uint32_t accel_sps2);
  /// Start (or retarget) a move to absolute @p target at up to @p speed_sps.
  void moveTo(int32_t target, uint16_t speed_sps);
  /// Decelerate to a stop as soon as the acceleration limit allows.
  void stop();
  /// Stop now: no further steps (watchdog, limit switch, homing switch).
  void halt();
  /// Redefine the current position (homing).
  void setPosition(int32_t pos);
  /// Offset this axis' profile updates (so two axes do not update on the same tick).
  void setProfilePhase(uint16_t phase) { divider_ = phase % kProfileDivider; }

  /// Call at kTickHz.  @return +1 or -1 if a step pulse must be issued now (position already
  /// updated), 0 otherwise.
  int8_t tick();

  int32_t position() const { return position_; }
  int32_t target() const { return target_; }
  /// Direction of travel (+1 / -1), 0 when stopped.
  int8_t direction() const { return direction_; }
  uint16_t speed() const { return speed_; }
  bool busy() const { return busy_; }

 private:
  void updateProfile();

  int32_t position_ = 0;
  int32_t target_ = 0;
  uint16_t speed_ = 0;       ///< current speed [steps/s]
  uint16_t max_speed_ = 0;   ///< speed limit of the current move
  uint16_t dv_ = 20;         ///< speed change per profile update
  uint32_t two_accel_ = 40000;
  uint32_t phase_ = 0;       ///< DDA accumulator
  uint16_t divider_ = 0;
  int8_t direction_ = 0;
  bool busy_ = false;
};

}  // namespace firmware
}  // namespace cotton_rover
