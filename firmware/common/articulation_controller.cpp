// Articulation relay controller: hysteresis, minimum off time, sensor and stall faults.
#include "articulation_controller.h"

namespace cotton_rover {
namespace firmware {

constexpr uint16_t ArticulationController::kFaultSensor;
constexpr uint16_t ArticulationController::kFaultStall;

int16_t ArticulationController::adcToMrad(uint16_t adc) const {
  const int32_t d = static_cast<int32_t>(adc) - cfg_.adc_center;
  return static_cast<int16_t>(d * cfg_.mrad_per_100_counts / 100);
}

void ArticulationController::setRelay(int8_t r, uint32_t now_ms) {
  if (r == relay_) return;
  if (r == 0) {
    off_since_ms_ = now_ms;
    off_time_valid_ = true;
  } else {
    stall_ref_mrad_ = angle_mrad_;
    stall_ref_ms_ = now_ms;
  }
  relay_ = r;
}

int8_t ArticulationController::update(uint16_t adc, int16_t target_mrad, bool enable,
                                      uint32_t now_ms) {
  angle_mrad_ = adcToMrad(adc);
  if (adc < cfg_.adc_min || adc > cfg_.adc_max) {
    faults_ |= kFaultSensor;
  } else {
    faults_ &= static_cast<uint16_t>(~kFaultSensor);
  }
  if ((faults_ & kFaultStall) != 0) {
    const int32_t moved = static_cast<int32_t>(target_mrad) - stall_target_mrad_;
    if (!enable || moved > cfg_.on_threshold_mrad || moved < -cfg_.on_threshold_mrad) {
      faults_ &= static_cast<uint16_t>(~kFaultStall);  // new target or re-enable: try again
    }
  }
  if (!enable || faults_ != 0) {
    setRelay(0, now_ms);
    return relay_;
  }
  const int32_t error = static_cast<int32_t>(target_mrad) - angle_mrad_;
  int8_t want = relay_;
  if (relay_ == 0) {
    if (error > cfg_.on_threshold_mrad) want = 1;
    if (error < -cfg_.on_threshold_mrad) want = -1;
    if (want != 0 && off_time_valid_ &&
        static_cast<uint32_t>(now_ms - off_since_ms_) < cfg_.min_off_ms) {
      want = 0;  // let the valve settle before switching again
    }
  } else if (relay_ > 0 && error < cfg_.off_threshold_mrad) {
    want = 0;
  } else if (relay_ < 0 && error > -cfg_.off_threshold_mrad) {
    want = 0;
  }
  setRelay(want, now_ms);
  if (relay_ != 0) {
    const int32_t moved = static_cast<int32_t>(angle_mrad_) - stall_ref_mrad_;
    if (moved >= cfg_.stall_min_mrad || moved <= -cfg_.stall_min_mrad) {
      stall_ref_mrad_ = angle_mrad_;
      stall_ref_ms_ = now_ms;
    } else if (static_cast<uint32_t>(now_ms - stall_ref_ms_) > cfg_.stall_timeout_ms) {
      faults_ |= kFaultStall;
      stall_target_mrad_ = target_mrad;
      setRelay(0, now_ms);
    }
  }
  return relay_;
}

}  // namespace firmware
}  // namespace cotton_rover
