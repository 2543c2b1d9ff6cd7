#pragma once
/// @file drive.h
/// Physics of the rover's hydrostatic drive and hydraulic articulation, driven by raw actuator
/// inputs (throttle servo, swashplate servo target, two articulation relays) exactly as the drive
/// Arduino's output pins set them.  A controller model (drive_controller.h) or a future serial
/// emulator of the real firmware produces those inputs; the physics never sees a DriveCommand.

#include <cstdint>
#include <deque>
#include <utility>
#include <string>
#include <vector>

#include "cotton_rover/common/articulated_kinematics.h"
#include "cotton_rover/common/params.h"
#include "cotton_rover/sim/field.h"
#include "cotton_rover/sim/rng.h"

namespace cotton_rover {
namespace sim {

/// Front-wheel quadrature encoders (Koyo TRDA-20R1N1024VD).
struct EncoderParams {
  int pulses_per_rev = 1024;           ///< paper
  double wheel_circumference = 1.9151;  ///< [m] paper
  double scale_error_left = 0.0;       ///< fraction; encoder reads (1 + e) x true rotation
  double scale_error_right = 0.0;

  template <class V>
  void visit(V& v) {
    v.integer("pulses_per_rev", pulses_per_rev, 1, 100000, "pulses/rev",
              "encoder pulses per wheel revolution, counted 4x (paper: 1024)");
    v.number("wheel_circumference", wheel_circumference, 0.1, 10.0, "m",
             "front tyre rolling circumference (paper: 1.9151)");
    v.number("scale_error_left", scale_error_left, -0.2, 0.2, "1",
             "left count scale error, tyre deflection etc. (estimate: 0)");
    v.number("scale_error_right", scale_error_right, -0.2, 0.2, "1", "right count scale error");
  }
};

/// Articulation angle potentiometer read by the drive Arduino's 10-bit ADC.
struct PotParams {
  double centre_counts = 512.0;   ///< ADC counts at gamma = 0
  double counts_per_rad = 300.0;  ///< ADC counts per radian
  double noise_counts = 1.0;      ///< Gaussian noise std [counts]
  double bias = 0.0;              ///< angle offset of the pot [rad]

  template <class V>
  void visit(V& v) {
    v.number("centre_counts", centre_counts, 0.0, 1023.0, "counts",
             "ADC reading at zero articulation (estimate)");
    v.number("counts_per_rad", counts_per_rad, 10.0, 5000.0, "counts/rad",
             "pot gain (estimate: +-45 deg spans ~470 of 1024 counts)");
    v.number("noise_counts", noise_counts, 0.0, 50.0, "counts", "ADC noise std (estimate)");
    v.number("bias", bias, -0.3, 0.3, "rad", "pot mounting offset (estimate: 0)");
  }
};

/// Hydrostatic drive, engine and articulation hydraulics.
struct DriveParams {
  common::ArticulatedGeometry geometry;  ///< 0.91 / 0.91 m, +-45 deg (paper)
  double track_width = 1.82;            ///< [m] 212 cm overall - 30 cm tyre (paper)
  double engine_idle_rpm = 1200.0;      ///< estimate
  double engine_max_rpm = 2500.0;       ///< Kohler CH20S (paper)
  double engine_time_constant = 0.6;    ///< [s] estimate
  double swashplate_travel = 0.1016;    ///< [m] HDA4 servo stroke (paper: 4 in)
  double swashplate_dead_band = 0.025;  ///< [m] total width around centre (paper: ~2.5 cm)
  double swashplate_slew_rate = 0.025;  ///< [m/s] estimate (paper: "slow")
  double max_speed = 1.2;               ///< [m/s] full stroke at max rpm (estimate)
  double speed_time_constant = 0.5;     ///< [s] estimate
  double articulation_rate = 0.15;      ///< [rad/s] at max rpm (estimate, 0.45 cc/rev pump)
  double articulation_drift = 0.0;      ///< [rad/s] creep with both relays off (estimate 0)
  double relay_delay = 0.0;             ///< [s] relay switch -> cylinder flow (transport delay)
  double pot_time_constant = 0.0;       ///< [s] lag of the articulation angle sensor
  EncoderParams encoders;
  PotParams pot;

  template <class V>
  void visit(V& v) {
    v.group("geometry", geometry);
    v.number("track_width", track_width, 0.5, 4.0, "m",
             "front wheel track (paper: 212 cm width - 30 cm tyre)");
    v.number("engine_idle_rpm", engine_idle_rpm, 500.0, 2500.0, "rpm", "engine idle speed (estimate)");
    v.number("engine_max_rpm", engine_max_rpm, 1000.0, 5000.0, "rpm",
             "engine speed at full throttle (paper: Kohler CH20S, 2500)");
    v.number("engine_time_constant", engine_time_constant, 0.01, 10.0, "s",
             "engine speed lag (estimate)");
    v.number("swashplate_travel", swashplate_travel, 0.01, 0.5, "m",
             "swashplate servo stroke (paper: HDA4, 10.16 cm)");
    v.number("swashplate_dead_band", swashplate_dead_band, 0.0, 0.09, "m",
             "servo travel around centre with no flow change (paper: ~2.5 cm)");
    v.number("swashplate_slew_rate", swashplate_slew_rate, 0.001, 1.0, "m/s",
             "servo speed (estimate; the paper calls it slow)");
    v.number("max_speed", max_speed, 0.05, 5.0, "m/s",
             "wheel surface speed at full stroke and max rpm (estimate)");
    v.number("speed_time_constant", speed_time_constant, 0.01, 10.0, "s",
             "lag of wheel speed behind pump flow (estimate)");
    v.number("articulation_rate", articulation_rate, 0.005, 2.0, "rad/s",
             "articulation swing rate with a relay on, at max rpm; scales with rpm (estimate)");
    v.number("articulation_drift", articulation_drift, -0.1, 0.1, "rad/s",
             "articulation creep with both relays off (estimate: 0, the valve holds)");
    v.number("relay_delay", relay_delay, 0.0, 2.0, "s",
             "transport delay from a relay switching to the cylinder moving or stopping: relay "
             "pull-in, DCV spool shift, pressure build-up in the hoses (estimate 0.15; 0 = none)");
    v.number("pot_time_constant", pot_time_constant, 0.0, 2.0, "s",
             "first-order lag of the articulation pot reading: linkage compliance and the ADC's "
             "RC filter (estimate 0.05; 0 = none)");
    v.group("encoders", encoders);
    v.group("pot", pot);
  }
  std::vector<std::string> validate() const { return validateParams(*this); }
};

/// Raw actuator inputs, as set by the drive Arduino's outputs.
struct DriveActuatorInputs {
  double throttle = 0.0;           ///< throttle servo, 0 (idle) .. 1 (full)
  double swashplate = 0.0;         ///< swashplate servo target, -1 .. 1 of half the stroke
  bool relay_left = false;         ///< articulation relay: swing the front half left
  bool relay_right = false;        ///< articulation relay: swing the front half right
};

/// Ground truth of the drive and the rover's pose.
struct DriveState {
  common::Pose2D front;             ///< front axle centre = base_link, map [m, rad]
  common::Pose2D rear;              ///< rear axle centre, map
  double z = 0.0;                   ///< ground height under base_link [m]
  double roll = 0.0, pitch = 0.0;   ///< front half attitude [rad]
  double roll_rate = 0.0, pitch_rate = 0.0;  ///< [rad/s]
  double articulation = 0.0;        ///< gamma [rad]
  double articulation_rate = 0.0;   ///< [rad/s]
  double engine_rpm = 1200.0;
  double swashplate_position = 0.0;  ///< servo position from centre [m]
  double displacement = 0.0;        ///< pump displacement fraction -1..1
  double wheel_speed = 0.0;         ///< wheel surface speed at the front axle centre [m/s]
  double ground_speed = 0.0;        ///< base_link speed along its heading [m/s]
  double lateral_speed = 0.0;       ///< base_link skid speed to its left [m/s]
  double yaw_rate = 0.0;            ///< front half [rad/s]
  double rear_yaw_rate = 0.0;       ///< rear half [rad/s]
  double wheel_travel_left = 0.0;   ///< cumulative signed surface travel, front left [m]
  double wheel_travel_right = 0.0;  ///< front right [m]
  double distance = 0.0;            ///< cumulative path length of base_link [m]
  double slip_longitudinal = 0.0;   ///< slip applied in the last step
  double pot_angle = 0.0;           ///< articulation as the (lagging) pot sees it [rad]
  double drift_speed = 0.0;         ///< downhill drift to the left of base_link [m/s]
  int ruts = 0;                     ///< rut / clod events so far
  bool relay_left = false, relay_right = false;  ///< relays as commanded
  int8_t valve = 0;                 ///< valve state after the relay delay: +1 left, -1 right
  double throttle = 0.0;
};

/// Hydrostatic drive + articulation physics.  No wall clock, no randomness except the pot noise.
class DrivePhysics {
 public:
  /// `seed` draws the ruts and clods (field/ruts).
  DrivePhysics(const DriveParams& params, const common::Pose2D& start, double start_articulation,
               uint64_t seed = 1);

  /// Advance by dt [s] with the given raw inputs over the field's ground.
  void step(const DriveActuatorInputs& in, const Field& field, double dt);

  const DriveState& state() const { return state_; }
  const DriveParams& params() const { return params_; }

  /// Cumulative 4x quadrature counts of the front encoders.
  int32_t encoderTicksLeft() const;
  int32_t encoderTicksRight() const;
  /// Pot ADC reading 0..1023 (with noise from `rng`).
  int potCounts(Rng& rng) const;

  /// Overwrite the pose (tests, teleport); the rear follows.
  void setPose(const common::Pose2D& front, double articulation);
  /// Set height, roll and pitch from the terrain at the current pose (rates zero).
  void settle(const Field& field);

 private:
  void applyRuts(const Field& field, double ds, common::Pose2D& pose);

  DriveParams params_;
  DriveState state_;
  double time_ = 0.0;
  std::deque<std::pair<double, int8_t>> relay_history_;  ///< (time, commanded valve direction)
  Rng rut_rng_;
  double next_rut_ = -1.0;       ///< distance at which the next rut starts [m]; < 0 = not drawn
  double rut_left_ = 0.0;        ///< distance still to apply of the active rut [m]
  double rut_yaw_per_m_ = 0.0;   ///< [rad/m]
  double rut_lat_per_m_ = 0.0;   ///< [m/m]
};

/// Displacement fraction -1..1 for a swashplate servo position [m] (dead band applied).
double swashplateDisplacement(const DriveParams& p, double position);

}  // namespace sim
}  // namespace cotton_rover
