#pragma once
/// @file manipulator_core.h
/// Manipulator controller logic without Arduino headers: command semantics (execute a MOVE or
/// HOME once per sequence number), soft travel limits, homing and limit switches, watchdog,
/// vacuum and brush, status.  The firmware calls stepTick() from its 20 kHz timer interrupt,
/// switchTick() at 1 kHz and update() from the main loop.

#include <stdint.h>

#include "command_watchdog.h"
#include "cotton_rover/protocol/messages.h"
#include "stepper_axis.h"

namespace cotton_rover {
namespace firmware {

/// Limit switch levels (true = pressed).
struct Switches {
  bool horizontal_home = false;
  bool horizontal_end = false;
  bool vertical_home = false;
  bool vertical_end = false;
  /// Hose beam-break sensor: true = beam interrupted (a boll or lint passing).
  bool hose_beam_blocked = false;
};

/// Debounce of the hose beam-break input, in 1 kHz switch ticks: the beam must read blocked
/// (or clear) this many ticks in a row to change state; each change to blocked counts a boll.
constexpr uint8_t kHoseDebounceTicks = 3;

struct ManipulatorConfig {
  int32_t horizontal_travel_steps = protocol::kHorizontalTravelSteps;
  int32_t vertical_travel_steps = protocol::kVerticalTravelSteps;
  uint16_t default_speed_mm_s = 1000;
  uint16_t homing_speed_mm_s = 300;
  uint32_t accel_sps2 = 20000;  ///< 3 m/s^2
};

class ManipulatorCore {
 public:
  enum Axis : uint8_t { kHorizontal = 0, kVertical = 1 };

  explicit ManipulatorCore(const ManipulatorConfig& cfg = ManipulatorConfig());

  /// Apply a decoded, range-checked command (feeds the watchdog).  @return kNone, or the code
  /// of the Error reply (kNotHomed, kBadValue for a move beyond travel, kEstop).
  protocol::ErrorCode handleCommand(const protocol::ManipulatorCommand& cmd, uint32_t now_ms);
  /// A command frame failed decode(): latch the bad-command fault.
  void rejectCommand() { faults_ |= protocol::manipulator_fault::kBadCommand; }
  /// Main loop: watchdog and e-stop.  Call often (>= 100 Hz).
  void update(uint32_t now_ms, bool estop);
  /// 20 kHz: bit0 = horizontal step now, bit1 = vertical step now.
  uint8_t stepTick();
  /// 1 kHz: limit switches and homing.
  void switchTick(const Switches& sw);

  protocol::ManipulatorStatus status(uint32_t now_ms, uint16_t rx_errors) const;
  const StepperAxis& axis(Axis a) const { return axes_[a]; }
  bool vacuum() const { return vacuum_; }
  bool brush() const { return brush_; }
  bool homed() const { return homed_[0] && homed_[1]; }
  bool busy() const { return axes_[0].busy() || axes_[1].busy() || homing_[0] || homing_[1]; }
  uint16_t faults() const { return faults_; }
  /// Bolls counted by the hose beam-break sensor since boot (wraps).
  uint16_t hoseCount() const { return hose_count_; }

 private:
  static uint16_t mmsToSps(uint16_t mm_s);
  void haltAll();

  ManipulatorConfig cfg_;
  StepperAxis axes_[2];
  int32_t travel_[2];
  bool homing_[2] = {false, false};
  bool homed_[2] = {false, false};
  bool vacuum_ = false;
  bool brush_ = false;
  bool estop_ = false;
  bool have_sequence_ = false;
  uint16_t last_sequence_ = 0;
  uint16_t faults_ = protocol::manipulator_fault::kWatchdog | protocol::manipulator_fault::kNotHomed;
  Switches switches_;
  CommandWatchdog watchdog_;
  bool hose_blocked_ = false;  ///< debounced beam state
  uint8_t hose_run_ = 0;       ///< ticks in a row the raw input has differed from it
  uint16_t hose_count_ = 0;
};

}  // namespace firmware
}  // namespace cotton_rover
