#pragma once
/// @file manipulator.h
/// The 2-axis cartesian picking manipulator: belt-driven stepper axes with limit switches, a
/// vacuum and a brush roll (physics, driven by cumulative step pulses as the stepper drives see
/// them), and a model of the manipulation Arduino's firmware (step/direction moves, homing,
/// watchdog, faults) that produces those pulses from a ManipulatorCommand-like struct.
///
/// Frame: manipulator_link is parallel to base_link; its origin is the end-effector nozzle at
/// home (both axes at 0).  The horizontal axis extends towards -y (across the row, to the
/// rover's right), the vertical axis moves up (+z): nozzle = (0, -h, +v) in manipulator_link.

#include <cstdint>
#include <string>
#include <vector>

#include "cotton_rover/common/params.h"

namespace cotton_rover {
namespace sim {

/// One belt-driven stepper axis (ISEL LEZ 1, 3 mm pitch toothed belt, 400 steps/rev drive).
struct AxisParams {
  double travel = 0.60;          ///< [m] between the home and the end switch
  int steps_per_rev = 400;       ///< drive DIP setting (paper)
  int pulley_teeth = 20;         ///< belt pulley teeth (estimate) -> 60 mm per rev
  double belt_pitch = 0.003;     ///< [m] (paper)
  double max_speed = 1.5;        ///< [m/s] belt speed limit (paper)
  double acceleration = 3.0;     ///< [m/s^2] (estimate)
  double home_speed = 0.1;       ///< [m/s] homing approach (estimate)
  double overtravel = 0.01;      ///< [m] beyond a switch to the hard stop (estimate)
  double start_position = 0.1;   ///< [m] true position at power-up (unknown to the firmware)

  template <class V>
  void visit(V& v) {
    v.number("travel", travel, 0.05, 5.0, "m", "travel between home and end switch (paper: 0.60 / 1.90)");
    v.integer("steps_per_rev", steps_per_rev, 1, 100000, "steps/rev", "micro-stepping drive setting (paper: 400)");
    v.integer("pulley_teeth", pulley_teeth, 5, 200, "teeth", "belt pulley tooth count (estimate: 20 -> 60 mm/rev)");
    v.number("belt_pitch", belt_pitch, 0.001, 0.02, "m", "toothed belt pitch (paper: 3 mm)");
    v.number("max_speed", max_speed, 0.01, 5.0, "m/s", "belt speed limit (paper: 1.5)");
    v.number("acceleration", acceleration, 0.05, 50.0, "m/s^2", "move acceleration (estimate)");
    v.number("home_speed", home_speed, 0.005, 1.0, "m/s", "homing approach speed (estimate)");
    v.number("overtravel", overtravel, 0.0, 0.2, "m", "switch to hard stop distance (estimate)");
    v.number("start_position", start_position, -0.2, 5.0, "m",
             "true axis position at power-up, unknown to the firmware until homing");
  }
  /// Steps per metre of belt travel.
  double stepsPerMetre() const { return steps_per_rev / (pulley_teeth * belt_pitch); }
};

/// Manipulator hardware and firmware settings.
struct ManipulatorParams {
  AxisParams horizontal;
  AxisParams vertical;
  std::vector<double> base_position{0.54, 0.30, 0.27};  ///< manipulator_link in base_link [m]
  double default_speed = 0.5;       ///< [m/s] when the command's max_speed is 0
  double watchdog_timeout = 0.25;   ///< [s] 0 = off
  double vacuum_time_constant = 0.5;  ///< [s] suction build-up
  double hose_transit_time = 0.15;  ///< [s] a picked boll from the nozzle to the hose's beam-break sensor
  double hose_pulse_time = 0.03;    ///< [s] beam interrupted while the boll passes it

  ManipulatorParams() {
    vertical.travel = 1.90;
    vertical.start_position = 0.3;
  }

  template <class V>
  void visit(V& v) {
    v.group("horizontal", horizontal);
    v.group("vertical", vertical);
    v.numbers("base_position", base_position, 3, -5.0, 5.0, "m",
              "manipulator_link (nozzle at home) in base_link (choice: x at the camera, 0.27 m clearance)");
    v.number("default_speed", default_speed, 0.01, 5.0, "m/s", "belt speed when max_speed = 0 (estimate)");
    v.number("watchdog_timeout", watchdog_timeout, 0.0, 10.0, "s",
             "stop and vacuum/brush off without a command for this long; 0 = off (ManipulatorStatus.msg: 0.25)");
    v.number("vacuum_time_constant", vacuum_time_constant, 0.01, 10.0, "s", "suction build-up lag (estimate)");
    v.number("hose_transit_time", hose_transit_time, 0.0, 5.0, "s",
             "a picked boll's travel from the nozzle to the hose beam-break sensor (estimate)");
    v.number("hose_pulse_time", hose_pulse_time, 0.004, 1.0, "s",
             "beam interrupted while a boll passes the sensor; the firmware needs >= 3 ms (estimate)");
  }
  std::vector<std::string> validate() const { return common::validateParams(*this); }
};

/// Raw inputs: cumulative signed step pulses per drive and the two relay outputs.
struct ManipulatorActuatorInputs {
  int64_t horizontal_steps = 0;
  int64_t vertical_steps = 0;
  bool vacuum = false;
  bool brush = false;
};

/// Switch states as wired to the firmware.
struct ManipulatorSwitches {
  bool horizontal_home = false, horizontal_end = false, vertical_home = false, vertical_end = false;
  bool hose_beam_blocked = false;  ///< hose beam-break sensor interrupted (a boll passing)
};

/// Axis and end-effector physics.
class ManipulatorPhysics {
 public:
  explicit ManipulatorPhysics(const ManipulatorParams& params);
  void step(const ManipulatorActuatorInputs& in, double dt);

  double horizontalPosition() const { return pos_[0]; }  ///< true [m]
  double verticalPosition() const { return pos_[1]; }    ///< true [m]
  ManipulatorSwitches switches() const;
  double suction() const { return suction_; }  ///< 0..1
  bool vacuum() const { return vacuum_; }
  bool brush() const { return brush_; }
  /// Steps lost against the hard stops so far, per axis.
  int64_t lostSteps(int axis) const { return lost_[axis]; }
  /// Make an axis's home switch never close (fault injection).
  void setHomeSwitchBroken(int axis, bool broken) { broken_[axis] = broken; }
  /// Nozzle position in manipulator_link [m].
  void nozzle(double& y, double& z) const { y = -pos_[0]; z = pos_[1]; }

 private:
  ManipulatorParams params_;
  double pos_[2];
  int64_t last_steps_[2] = {0, 0};
  int64_t lost_[2] = {0, 0};
  bool broken_[2] = {false, false};
  bool vacuum_ = false, brush_ = false;
  double suction_ = 0.0;
};

/// Fault bits, numbered as cotton_rover/ManipulatorStatus FAULT_*.
enum ManipulatorFault : uint16_t {
  kManipFaultNone = 0,
  kManipFaultEstop = 1,
  kManipFaultWatchdog = 2,
  kManipFaultLimit = 4,
  kManipFaultNotHomed = 8,
  kManipFaultHomingFailed = 16,
  kManipFaultLink = 32,
  kManipFaultBadCommand = 64,
};

/// cotton_rover/ManipulatorCommand without the header.
struct ManipulatorCommandInput {
  enum Action : uint8_t { kNone = 0, kMove = 1, kHome = 2, kStop = 3 };
  uint8_t action = kNone;
  uint32_t horizontal_steps = 0;
  int8_t horizontal_direction = 0;  ///< +1 extend, -1 retract
  uint32_t vertical_steps = 0;
  int8_t vertical_direction = 0;    ///< +1 up, -1 down
  double max_speed = 0.0;           ///< [m/s], 0 = default
  bool vacuum = false;
  bool brush = false;
};

/// cotton_rover/ManipulatorStatus without header and link.
struct ManipulatorControllerStatus {
  int64_t stamp_ns = 0;
  uint16_t faults = 0;
  bool homed = false;
  bool busy = false;
  int32_t horizontal_position_steps = 0;
  int32_t vertical_position_steps = 0;
  double horizontal_position = 0.0;  ///< [m]
  double vertical_position = 0.0;    ///< [m]
  ManipulatorSwitches switches;
  bool vacuum = false;
  bool brush = false;
  uint32_t hose_count = 0;  ///< beam interruptions counted since power-up (one per boll)
};

/// The manipulation firmware model.
class ManipulatorControllerModel {
 public:
  explicit ManipulatorControllerModel(const ManipulatorParams& params);
  /// A command arrives at time now [ns].
  void command(const ManipulatorCommandInput& cmd, int64_t now_ns);
  void setEstop(bool active) { estop_ = active; }
  /// One loop of dt [s] at time now [ns] with the switch inputs; returns the outputs.
  ManipulatorActuatorInputs update(int64_t now_ns, double dt, const ManipulatorSwitches& sw);
  ManipulatorControllerStatus status() const { return status_; }

 private:
  struct Axis {
    AxisParams p;
    double spm = 1.0;          // steps per metre
    int64_t position = 0;      // firmware's count [steps]
    int64_t target = 0;
    int64_t pulses = 0;        // cumulative signed pulses emitted
    double speed = 0.0;        // [steps/s], signed
    double max_speed = 0.0;    // [steps/s] for this move
    double frac = 0.0;         // fractional step accumulator
    int homing = 0;            // 0 none, 1 approach, 2 back off
    double homing_travel = 0.0;  // [steps] travelled in the approach
    bool moving() const { return homing != 0 || target != position || speed != 0.0; }
  };
  void stepAxis(Axis& a, double dt, bool home_pressed, bool end_pressed, uint16_t& faults);
  void stopAxis(Axis& a);

  ManipulatorParams params_;
  Axis axes_[2];
  bool homed_ = false;
  bool estop_ = false;
  bool vacuum_ = false, brush_ = false;
  bool have_cmd_ = false;
  bool halted_ = false;  // watchdog / e-stop stop already issued
  int64_t last_cmd_ns_ = 0;
  uint16_t latched_ = 0;
  bool hose_blocked_ = false;
  ManipulatorControllerStatus status_;
};

}  // namespace sim
}  // namespace cotton_rover
