#pragma once
/// @file articulation_controller.h
/// Bang-bang articulation control with hysteresis: two relays on the directional control valve,
/// closed-loop on the articulation potentiometer.  Plain C++ (host-testable).

#include <stdint.h>

namespace cotton_rover {
namespace firmware {

struct ArticulationConfig {
  int16_t on_threshold_mrad = 35;     ///< start turning when |error| exceeds this (~2 deg)
  int16_t off_threshold_mrad = 10;    ///< stop when the error falls inside this band
  uint16_t min_off_ms = 100;          ///< relays stay off this long before switching on again
  uint16_t stall_timeout_ms = 1500;   ///< relay on and the angle moved < stall_min: stall fault
  int16_t stall_min_mrad = 20;
  uint16_t adc_min = 30;              ///< valid pot range; outside = sensor fault
  uint16_t adc_max = 993;
  int16_t adc_center = 512;           ///< reading at straight ahead
  int16_t mrad_per_100_counts = 196;  ///< 785 mrad at 400 counts from centre
};

class ArticulationController {
 public:
  static constexpr uint16_t kFaultSensor = 4;  ///< = drive_fault::kArticulationSensor
  static constexpr uint16_t kFaultStall = 8;   ///< = drive_fault::kArticulationStall

  explicit ArticulationController(const ArticulationConfig& cfg = ArticulationConfig()) : cfg_(cfg) {}

  /// Run one control step.  @return relay output: +1 turn left, -1 turn right, 0 both off.
  int8_t update(uint16_t adc, int16_t target_mrad, bool enable, uint32_t now_ms);

  /// Potentiometer reading -> angle [mrad], + = front half left.
  int16_t adcToMrad(uint16_t adc) const;

  int16_t angleMrad() const { return angle_mrad_; }
  int8_t relay() const { return relay_; }
  uint16_t faults() const { return faults_; }

 private:
  void setRelay(int8_t r, uint32_t now_ms);

  ArticulationConfig cfg_;
  int16_t angle_mrad_ = 0;
  int8_t relay_ = 0;
  uint16_t faults_ = 0;
  uint32_t off_since_ms_ = 0;
  bool off_time_valid_ = false;
  int16_t stall_ref_mrad_ = 0;
  uint32_t stall_ref_ms_ = 0;
  int16_t stall_target_mrad_ = 0;  ///< target when the stall latched; a new target clears it
};

}  // namespace firmware
}  // namespace cotton_rover
