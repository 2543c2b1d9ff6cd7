#pragma once
/// @file drive_demo.h
/// The foundation's end-to-end demo on the fake hardware: drive straight, hold an articulation
/// angle on a circle, then go silent and check that the drive's watchdog stops the rover.
/// It measures what the paper's geometry predicts: encoder distance against true distance, and
/// the turning radius of the front axle against r = Lf cot(gamma/2).

#include <string>
#include <vector>

#include "cotton_rover/common/articulated_kinematics.h"
#include "cotton_rover/common/params.h"

namespace cotton_rover {
namespace demo {

struct DriveDemoParams {
  common::ArticulatedGeometry geometry;
  double straight_distance = 3.0;   ///< [m]
  double articulation = 0.349;      ///< held angle for the circle [rad] (20 deg)
  double arc_angle = 1.57;          ///< heading change to drive on the circle [rad]
  double swashplate = 0.8;          ///< -1..1
  double throttle = 1.0;            ///< 0..1
  double watchdog_limit = 0.3;      ///< time allowed to stop after the commands stop [s]
  double status_period = 0.05;      ///< drive status period: a safe state shows up to this late [s]
  double timeout = 60.0;            ///< give up after [s]
  double wheel_circumference = 1.9151;  ///< [m]
  int encoder_pulses = 1024;        ///< pulses per revolution

  template <class V>
  void visit(V& v) {
    v.group("geometry", geometry);
    v.number("straight_distance", straight_distance, 0.1, 100.0, "m", "straight leg");
    v.number("articulation", articulation, 0.02, 0.785, "rad", "held articulation");
    v.number("arc_angle", arc_angle, 0.2, 6.3, "rad", "heading change on the circle");
    v.number("swashplate", swashplate, 0.3, 1.0, "fraction", "swashplate command");
    v.number("throttle", throttle, 0.1, 1.0, "fraction", "throttle command");
    v.number("watchdog_limit", watchdog_limit, 0.05, 2.0, "s", "allowed stop time");
    v.number("status_period", status_period, 0.0, 1.0, "s", "drive status period");
    v.number("timeout", timeout, 5.0, 3600.0, "s", "demo time limit");
    v.number("wheel_circumference", wheel_circumference, 0.1, 10.0, "m", "front wheel");
    v.integer("encoder_pulses", encoder_pulses, 1, 100000, "pulses/rev", "encoder resolution");
  }
  std::vector<std::string> validate() const { return common::validateParams(*this); }
};

/// Drive command the demo sends (DriveCommand message fields).
struct DriveInput {
  bool enable = false;
  double throttle = 0.0;      ///< 0..1
  double swashplate = 0.0;    ///< -1..1
  double articulation = 0.0;  ///< target [rad]
};

/// What the demo observes at one instant.
struct DemoObservation {
  double time = 0.0;          ///< when this step runs (a command sent now leaves at this time) [s]
  double status_time = 0.0;   ///< stamp of the drive status below [s]
  common::Pose2D truth;       ///< ground-truth front axle pose
  double articulation = 0.0;  ///< measured [rad]
  double speed = 0.0;         ///< measured [m/s]
  long long encoder_left_ticks = 0;   ///< front wheels; their mean follows the front axle centre
  long long encoder_right_ticks = 0;
  bool motion_allowed = true;  ///< the drive controller reports motion allowed
  double swashplate = 0.0;    ///< swashplate output applied by the controller, -1..1
  double throttle = 0.0;      ///< throttle output applied by the controller, 0..1
};

/// Result of the demo.
struct DemoSummary {
  bool finished = false;
  bool passed = false;
  double encoder_distance = 0.0;      ///< [m]
  double true_distance = 0.0;         ///< [m]
  double radius_measured = 0.0;       ///< fitted front-axle circle [m]
  double radius_expected = 0.0;       ///< Lf cot(gamma/2) for the gamma held [m]
  double articulation_held = 0.0;     ///< mean measured articulation on the circle [rad]
  double safe_time = -1.0;            ///< last command -> first status with safe outputs [s]
  double status_period = 0.0;         ///< its resolution [s]
  double stop_time = -1.0;            ///< commands silent -> speed ~0 [s]
  std::string failure;                ///< why it did not pass
  std::string text() const;           ///< printable table
};

/// Demo state machine; call step() at a fixed rate with the latest observation.
class DriveDemo {
 public:
  enum class Phase { Straight, Articulate, Circle, Silent, Done };

  explicit DriveDemo(const DriveDemoParams& params);

  /// Returns the command to send now, or false in `send` when the demo stays silent.
  DriveInput step(const DemoObservation& obs, bool& send);

  Phase phase() const { return phase_; }
  const DemoSummary& summary() const { return summary_; }

 private:
  void finish(const std::string& failure);

  DriveDemoParams params_;
  Phase phase_ = Phase::Straight;
  bool started_ = false;
  double start_time_ = 0.0;
  double start_ticks_ = 0.0;  ///< mean of both wheels at the start
  common::Pose2D last_truth_;
  double last_articulation_ = 0.0;
  double circle_turned_ = 0.0;
  double silent_since_ = 0.0;
  std::vector<common::Pose2D> circle_points_;
  double articulation_sum_ = 0.0;
  DemoSummary summary_;
};

/// Least-squares (Kasa) circle fit; returns the radius, or NaN for fewer than 3 points.
double fitCircleRadius(const std::vector<common::Pose2D>& points);

}  // namespace demo
}  // namespace cotton_rover
