// Trapezoidal step generation (DDA at kTickHz, acceleration update at 1 kHz).
#include "stepper_axis.h"

namespace cotton_rover {
namespace firmware {

constexpr uint32_t StepperAxis::kTickHz;
constexpr uint16_t StepperAxis::kProfileDivider;
constexpr uint16_t StepperAxis::kMaxSpeed;
constexpr uint16_t StepperAxis::kMinSpeed;

void StepperAxis::setAcceleration(uint32_t accel_sps2) {
  if (accel_sps2 < 5000) accel_sps2 = 5000;
  if (accel_sps2 > 100000) accel_sps2 = 100000;
  dv_ = static_cast<uint16_t>(accel_sps2 / (kTickHz / kProfileDivider));
  two_accel_ = 2UL * dv_ * (kTickHz / kProfileDivider);
}

void StepperAxis::moveTo(int32_t target, uint16_t speed_sps) {
  if (speed_sps > kMaxSpeed) speed_sps = kMaxSpeed;
  if (speed_sps < kMinSpeed) speed_sps = kMinSpeed;
  target_ = target;
  max_speed_ = speed_sps;
  busy_ = target_ != position_ || speed_ != 0;
}

void StepperAxis::stop() {
  // New target = where the axis comes to rest at the acceleration limit.
  const uint32_t brake = static_cast<uint32_t>(speed_) * speed_ / two_accel_;
  target_ = position_ + static_cast<int32_t>(direction_) * static_cast<int32_t>(brake);
}

void StepperAxis::halt() {
  target_ = position_;
  speed_ = 0;
  direction_ = 0;
  phase_ = 0;
  busy_ = false;
}

void StepperAxis::setPosition(int32_t pos) {
  halt();
  position_ = pos;
  target_ = pos;
}

void StepperAxis::updateProfile() {
  const int32_t remaining = target_ - position_;
  if (speed_ == 0) {
    if (remaining == 0) {
      direction_ = 0;
      busy_ = false;
      return;
    }
    direction_ = remaining > 0 ? 1 : -1;
    speed_ = kMinSpeed;
    busy_ = true;
    return;
  }
  const int8_t want = remaining > 0 ? 1 : (remaining < 0 ? -1 : 0);
  uint32_t dist = 0;  // steps left in the current direction
  if (want == direction_) dist = static_cast<uint32_t>(remaining > 0 ? remaining : -remaining);
  if (dist == 0) {
    if (speed_ <= kMinSpeed || want == 0) {
      // At the target (or must reverse) and slow enough: stop, reverse on the next update.
      speed_ = 0;
      phase_ = 0;
      direction_ = 0;
      busy_ = remaining != 0;
      return;
    }
    speed_ = speed_ > dv_ + kMinSpeed ? static_cast<uint16_t>(speed_ - dv_) : kMinSpeed;
    return;
  }
  // Brake when v^2 >= 2 a d (d clamped: beyond 16383 steps no speed here needs braking).
  const uint32_t d = dist > 16383u ? 16383u : dist;
  const uint32_t v2 = static_cast<uint32_t>(speed_) * speed_;
  if (v2 >= two_accel_ * d || speed_ > max_speed_) {
    speed_ = speed_ > dv_ + kMinSpeed ? static_cast<uint16_t>(speed_ - dv_) : kMinSpeed;
  } else if (speed_ < max_speed_) {
    const uint16_t next = static_cast<uint16_t>(speed_ + dv_);
    speed_ = next > max_speed_ ? max_speed_ : next;
  }
}

int8_t StepperAxis::tick() {
  if (++divider_ >= kProfileDivider) {
    divider_ = 0;
    updateProfile();
  }
  if (speed_ == 0 || direction_ == 0) return 0;
  phase_ += speed_;
  if (phase_ < kTickHz) return 0;
  phase_ -= kTickHz;
  // Never step past the target; a target behind us (retarget) is reached by braking through it:
  // keep stepping forward while the profile decelerates, then reverse.
  const int32_t remaining = target_ - position_;
  if (remaining == 0) return 0;
  position_ += direction_;
  return direction_;
}

}  // namespace firmware
}  // namespace cotton_rover
