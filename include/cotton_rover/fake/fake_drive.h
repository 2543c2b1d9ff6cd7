#pragma once
/// @file fake_drive.h
/// Topic-level stand-in for the drive controller and the rover it moves, used by the
/// `fake_hardware` node until the field simulator and the Arduino emulation replace it.
/// First-order models only: the articulation swings towards its target at a fixed hydraulic
/// rate, speed follows the swashplate with a lag (no motion inside the dead band), the front
/// axle follows the articulated kinematics and the encoders count the distance it rolls.

#include <cstdint>
#include <string>
#include <vector>

#include "cotton_rover/common/articulated_kinematics.h"
#include "cotton_rover/common/params.h"

namespace cotton_rover {
namespace fake {

/// Parameters of the fake drive (keys as in config/fake_hardware.yaml).
struct FakeDriveParams {
  common::ArticulatedGeometry geometry;
  double articulation_rate = 0.17;   ///< hydraulic swing rate [rad/s]
  double articulation_hysteresis = 0.01;  ///< controller dead zone around the target [rad]
  double max_speed = 1.0;            ///< ground speed at full swashplate and full throttle [m/s]
  double swashplate_deadband = 0.25; ///< fraction of half travel around centre with no flow
  double speed_time_constant = 0.5;  ///< pump/drive lag [s]
  double wheel_circumference = 1.9151;  ///< [m] (paper)
  int encoder_pulses = 1024;         ///< pulses per revolution (x4 quadrature counts)
  double command_timeout = 0.25;     ///< watchdog [s] (firmware value)

  template <class V>
  void visit(V& v) {
    v.group("geometry", geometry);
    v.number("articulation_rate", articulation_rate, 0.01, 2.0, "rad/s", "hydraulic swing rate");
    v.number("articulation_hysteresis", articulation_hysteresis, 0.0, 0.2, "rad",
             "dead zone around the articulation target");
    v.number("max_speed", max_speed, 0.05, 5.0, "m/s", "speed at full swashplate");
    v.number("swashplate_deadband", swashplate_deadband, 0.0, 0.9, "fraction",
             "no-flow band around centre");
    v.number("speed_time_constant", speed_time_constant, 0.01, 10.0, "s", "drive lag");
    v.number("wheel_circumference", wheel_circumference, 0.1, 10.0, "m", "front wheel");
    v.integer("encoder_pulses", encoder_pulses, 1, 100000, "pulses/rev", "encoder resolution");
    v.number("command_timeout", command_timeout, 0.01, 5.0, "s", "watchdog");
  }
  std::vector<std::string> validate() const { return common::validateParams(*this); }
};

/// Everything in config/fake_hardware.yaml.
struct FakeHardwareParams {
  FakeDriveParams drive;
  double update_rate = 100.0;  ///< model update rate [Hz]
  double status_rate = 50.0;   ///< DriveStatus / joint_states / ground truth rate [Hz]

  template <class V>
  void visit(V& v) {
    v.group("drive", drive);
    v.number("update_rate", update_rate, 10.0, 1000.0, "Hz", "model update rate");
    v.number("status_rate", status_rate, 1.0, 200.0, "Hz", "status publishing rate");
  }
  std::vector<std::string> validate() const { return common::validateParams(*this); }
};

/// Drive command as the controller receives it.
struct DriveInput {
  bool enable = false;
  double throttle = 0.0;      ///< 0..1
  double swashplate = 0.0;    ///< -1..1
  double articulation = 0.0;  ///< target [rad]
};

/// Drive state as the controller reports it, plus ground truth.
struct DriveState {
  double time = 0.0;            ///< [s]
  common::Pose2D front;         ///< front axle pose in the world [m, rad] (ground truth)
  common::Pose2D rear;          ///< rear axle pose (ground truth)
  double speed = 0.0;           ///< [m/s]
  double articulation = 0.0;    ///< [rad]
  double articulation_target = 0.0;
  int relay = 0;                ///< -1 right, 0 hold, +1 left
  double throttle = 0.0;        ///< applied
  double swashplate = 0.0;      ///< applied
  int64_t encoder_ticks = 0;    ///< cumulative x4 counts (both front wheels alike)
  double distance = 0.0;        ///< path length rolled by the front axle [m]
  bool watchdog_tripped = true; ///< no valid command within command_timeout
};

/// Fake drive controller + rover.  Time is passed in.
class FakeDrive {
 public:
  explicit FakeDrive(const FakeDriveParams& params);

  /// Accept a command received at time `now` [s].  Non-finite fields reject the whole command.
  /// @return false when rejected.
  bool command(const DriveInput& input, double now);

  /// Advance the model to time `now` [s] (ignored if not after the current time).
  void update(double now);

  const DriveState& state() const { return state_; }

 private:
  FakeDriveParams params_;
  DriveInput input_;
  double last_command_time_ = -1e9;
  DriveState state_;
  double tick_remainder_ = 0.0;
};

}  // namespace fake
}  // namespace cotton_rover
