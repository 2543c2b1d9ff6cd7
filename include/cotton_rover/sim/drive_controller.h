#pragma once
/// @file drive_controller.h
/// Model of the drive Arduino's firmware: turns a DriveCommand-like struct into the raw actuator
/// inputs of DrivePhysics (closed-loop articulation with hysteresis on the pot, clamping,
/// watchdog, faults) and reports a DriveStatus-like struct.  A serial emulator of the real
/// firmware replaces this class without touching the physics.

#include <cstdint>
#include <deque>
#include <string>
#include <utility>
#include <vector>

#include "cotton_rover/common/params.h"
#include "cotton_rover/sim/drive.h"

namespace cotton_rover {
namespace sim {

/// Fault bits, numbered as cotton_rover/DriveStatus FAULT_*.
enum DriveFault : uint16_t {
  kDriveFaultNone = 0,
  kDriveFaultEstop = 1,
  kDriveFaultWatchdog = 2,
  kDriveFaultArticulationSensor = 4,
  kDriveFaultArticulationStall = 8,
  kDriveFaultEncoder = 16,
  kDriveFaultLink = 32,
  kDriveFaultBadCommand = 64,
};

/// Firmware settings.
struct DriveControllerParams {
  double control_rate = 50.0;              ///< [Hz]
  double watchdog_timeout = 0.25;          ///< [s] (DriveCommand.msg)
  double articulation_on_error = 0.035;    ///< [rad] relay switches on beyond this error
  double articulation_off_error = 0.01;    ///< [rad] relay switches off within this error
  double min_off_time = 0.0;               ///< [s] relays stay off this long before switching on
  int articulation_queue = 0;              ///< 0 = latest target wins; N = FIFO of N targets
  double articulation_move_time = 0.25;    ///< [s] each queued target is held this long
  double max_articulation = 0.7853981633974483;  ///< [rad] target clamp
  double pot_centre_counts = 512.0;        ///< firmware's pot calibration
  double pot_counts_per_rad = 300.0;
  int pot_min_valid = 20;                  ///< [counts] below = sensor fault
  int pot_max_valid = 1003;                ///< [counts] above = sensor fault
  double stall_timeout = 2.0;              ///< [s] relay on without movement -> stall fault
  double stall_min_change = 0.02;          ///< [rad] movement that resets the stall timer
  double speed_window = 0.2;               ///< [s] encoder speed estimate window
  int pulses_per_rev = 1024;               ///< encoder, for the speed estimate
  double wheel_circumference = 1.9151;     ///< [m]

  template <class V>
  void visit(V& v) {
    v.number("control_rate", control_rate, 1.0, 1000.0, "Hz", "firmware loop rate (estimate)");
    v.number("watchdog_timeout", watchdog_timeout, 0.0, 10.0, "s",
             "safe state without a valid command for this long; 0 = off (DriveCommand.msg: 0.25)");
    v.number("articulation_on_error", articulation_on_error, 0.0, 0.5, "rad",
             "articulation error that switches a relay on (hysteresis, estimate)");
    v.number("articulation_off_error", articulation_off_error, 0.0, 0.5, "rad",
             "articulation error within which the relay switches off (estimate)");
    v.number("min_off_time", min_off_time, 0.0, 2.0, "s",
             "relays stay off this long before switching on again (firmware/common: 0.1; 0 = none)");
    v.integer("articulation_queue", articulation_queue, 0, 1000, "targets",
              "what the firmware does with targets arriving faster than the machine reacts: 0 = "
              "the newest replaces the old (firmware/common DriveCore); N = the paper's firmware "
              "(estimate): each new target is queued (up to N, further ones lost) and executed "
              "for articulation_move_time before the next");
    v.number("articulation_move_time", articulation_move_time, 0.01, 10.0, "s",
             "with articulation_queue > 0: time each queued target is worked on (a relay cycle "
             "of the paper's firmware, estimate 0.25)");
    v.number("max_articulation", max_articulation, 0.01, 1.4, "rad",
             "articulation target clamp (paper: 45 deg)");
    v.number("pot_centre_counts", pot_centre_counts, 0.0, 1023.0, "counts",
             "firmware's pot calibration: counts at zero articulation");
    v.number("pot_counts_per_rad", pot_counts_per_rad, 10.0, 5000.0, "counts/rad",
             "firmware's pot calibration gain");
    v.integer("pot_min_valid", pot_min_valid, 0, 1023, "counts", "lowest plausible pot reading");
    v.integer("pot_max_valid", pot_max_valid, 0, 1023, "counts", "highest plausible pot reading");
    v.number("stall_timeout", stall_timeout, 0.1, 60.0, "s",
             "relay on without movement for this long = stall fault (estimate)");
    v.number("stall_min_change", stall_min_change, 0.001, 0.5, "rad",
             "movement that counts as progress for the stall check");
    v.number("speed_window", speed_window, 0.02, 5.0, "s", "encoder speed estimate window");
    v.integer("pulses_per_rev", pulses_per_rev, 1, 100000, "pulses/rev", "encoder resolution (paper: 1024)");
    v.number("wheel_circumference", wheel_circumference, 0.1, 10.0, "m", "paper: 1.9151");
  }
  std::vector<std::string> validate() const { return common::validateParams(*this); }
};

/// A DriveCommand (cotton_rover/DriveCommand.msg without the header).
struct DriveCommandInput {
  bool enable = false;
  double throttle = 0.0;        ///< 0..1
  double swashplate = 0.0;      ///< -1..1
  double articulation = 0.0;    ///< target [rad]
  double speed_setpoint = 0.0;  ///< [m/s], logged only
};

/// A DriveStatus (cotton_rover/DriveStatus.msg without header and link).
struct DriveControllerStatus {
  int64_t stamp_ns = 0;
  uint16_t faults = 0;
  bool motion_allowed = false;
  int32_t encoder_left_ticks = 0;
  int32_t encoder_right_ticks = 0;
  double speed = 0.0;                ///< from the encoders [m/s]
  double articulation = 0.0;         ///< measured [rad]
  double articulation_target = 0.0;  ///< [rad]
  int8_t articulation_relay = 0;     ///< -1 right, 0 hold, +1 left
  double throttle = 0.0;
  double swashplate = 0.0;
};

/// The drive firmware model.
class DriveControllerModel {
 public:
  explicit DriveControllerModel(const DriveControllerParams& params);

  /// A command arrives at time now [ns].  Non-finite fields reject the command (safe state +
  /// FAULT_BAD_COMMAND until the next valid one); finite values are clamped to their ranges.
  void command(const DriveCommandInput& cmd, int64_t now_ns);
  /// E-stop input.
  void setEstop(bool active) { estop_ = active; }

  /// One firmware loop at time now [ns] with the sensor readings; returns the outputs to hold
  /// until the next loop.
  DriveActuatorInputs update(int64_t now_ns, int pot_counts, int32_t ticks_left, int32_t ticks_right);

  const DriveActuatorInputs& outputs() const { return out_; }
  DriveControllerStatus status() const { return status_; }
  int64_t periodNs() const;
  /// Queue mode: targets waiting, and targets lost because the queue was full.
  size_t queuedTargets() const { return queue_.size(); }
  size_t lostTargets() const { return queue_lost_; }

 private:
  DriveControllerParams params_;
  DriveCommandInput cmd_;
  bool have_cmd_ = false;
  bool bad_cmd_ = false;
  bool estop_ = false;
  int64_t last_cmd_ns_ = 0;
  int8_t relay_ = 0;
  int64_t relay_off_ns_ = -1;                ///< when the relays last switched off
  std::deque<double> queue_;                 ///< queued articulation targets (articulation_queue)
  double active_target_ = 0.0;               ///< target being worked on
  double last_received_ = 0.0;               ///< last target received (queue mode)
  int64_t active_since_ns_ = 0;
  size_t queue_lost_ = 0;
  bool stalled_ = false;
  double stall_ref_angle_ = 0.0;
  int64_t stall_ref_ns_ = 0;
  std::deque<std::pair<int64_t, double>> ticks_hist_;
  DriveActuatorInputs out_;
  DriveControllerStatus status_;
};

}  // namespace sim
}  // namespace cotton_rover
