#pragma once
/// @file drive_core.h
/// Drive controller logic without Arduino headers: command handling, watchdog, e-stop,
/// articulation, servo pulse mapping (with optional swashplate dead-band compensation), speed
/// from the encoders and the status message.  The firmware's main loop only moves pins.

#include <stdint.h>

#include "articulation_controller.h"
#include "command_watchdog.h"
#include "cotton_rover/protocol/messages.h"

namespace cotton_rover {
namespace firmware {

struct DriveConfig {
  uint16_t throttle_idle_us = 1000;   ///< servo pulse at idle
  uint16_t throttle_full_us = 2000;   ///< servo pulse at full throttle
  uint16_t swash_neutral_us = 1500;   ///< linear servo pulse at swashplate centre
  uint16_t swash_span_us = 500;       ///< pulse change at full forward / reverse
  bool swash_reverse = false;         ///< invert the swashplate servo direction
  int16_t deadband_permille = 250;    ///< pump dead band (~2.5 cm of the 10.16 cm stroke)
  int16_t deadband_input_permille = 5;///< |command| below this maps to neutral when compensating
  uint16_t speed_window_ms = 100;     ///< encoder speed averaging window
  uint16_t encoder_fault_hold_ms = 1000;
  ArticulationConfig articulation;
};

/// Inputs sampled by the firmware each control step.
struct DriveInputs {
  uint16_t articulation_adc = 512;
  bool estop = false;               ///< e-stop active (input open)
  int32_t encoder_left = 0;         ///< cumulative counts from the ISR
  int32_t encoder_right = 0;
  uint16_t encoder_illegal = 0;     ///< cumulative illegal transitions (both wheels)
};

/// Outputs the firmware must apply.
struct DriveOutputs {
  uint16_t throttle_us = 1000;
  uint16_t swash_us = 1500;
  int8_t relay = 0;  ///< +1 left relay on, -1 right relay on, 0 both off
};

class DriveCore {
 public:
  explicit DriveCore(const DriveConfig& cfg = DriveConfig());

  /// Apply a decoded, range-checked command received at @p now_ms (feeds the watchdog).
  void handleCommand(const protocol::DriveCommand& cmd, uint32_t now_ms);
  /// A command frame arrived but failed decode(): latch the bad-command fault.
  void rejectCommand() { bad_command_ = true; }
  /// One control step (call at >= 50 Hz).
  DriveOutputs update(const DriveInputs& in, uint32_t now_ms);
  /// Status as of the last update().
  protocol::DriveStatus status(uint32_t now_ms, uint16_t rx_errors) const;

  /// Safe outputs: throttle idle, swashplate neutral, relays off.
  DriveOutputs safeOutputs() const;
  /// Swashplate per-mille -> pulse width, with or without dead-band compensation.
  uint16_t swashToUs(int16_t permille, bool deadband) const;
  uint16_t throttleToUs(uint16_t permille) const;
  bool motionAllowed() const { return motion_allowed_; }
  uint16_t faults() const { return faults_; }

 private:
  DriveConfig cfg_;
  ArticulationController articulation_;
  CommandWatchdog watchdog_;
  protocol::DriveCommand cmd_;
  bool bad_command_ = false;
  bool motion_allowed_ = false;
  uint16_t faults_ = protocol::drive_fault::kWatchdog;
  DriveOutputs out_;
  DriveInputs in_;
  uint16_t applied_throttle_ = 0;
  int16_t applied_swash_ = 0;
  int16_t speed_mm_s_ = 0;
  int32_t window_ticks_ = 0;
  uint32_t window_start_ms_ = 0;
  bool window_valid_ = false;
  uint16_t last_illegal_ = 0;
  uint32_t encoder_fault_ms_ = 0;
  bool encoder_fault_ = false;
};

}  // namespace firmware
}  // namespace cotton_rover
