#pragma once
/// @file articulated_kinematics.h
/// Planar kinematics of a centre-articulated vehicle (Corke & Ridley 2001), shared by the
/// simulator, the steering controller and the fake hardware.
///
/// Conventions (REP-103): x forward, y left, yaw counter-clockwise.  The reference point is the
/// front axle centre (the rover's base_link); the articulation angle gamma = yaw_front - yaw_rear,
/// positive when the front half is turned to the left.  The joint is `front_length` behind the
/// front axle and the rear axle is `rear_length` behind the joint.

namespace cotton_rover {
namespace common {

/// Planar pose [m, m, rad].
struct Pose2D {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

/// Geometry of a centre-articulated vehicle.
struct ArticulatedGeometry {
  double front_length = 0.91;  ///< front axle to articulation joint [m] (paper: 0.91)
  double rear_length = 0.91;   ///< articulation joint to rear axle [m] (paper: 0.91)
  double max_articulation = 0.7853981633974483;  ///< |gamma| limit [rad] (paper: 45 deg)

  template <class V>
  void visit(V& v) {
    v.number("front_length", front_length, 0.1, 5.0, "m", "front axle to articulation joint");
    v.number("rear_length", rear_length, 0.1, 5.0, "m", "articulation joint to rear axle");
    v.number("max_articulation", max_articulation, 0.01, 1.4, "rad", "articulation limit");
  }
};

/// Signed turning radius of the front axle centre for a held articulation gamma [m]:
/// r = (l1 cos(gamma) + l2) / sin(gamma); for equal halves r = Lf cot(gamma/2).
/// Positive = turning left; infinite for gamma = 0.
double turningRadius(const ArticulatedGeometry& g, double gamma);

/// Signed path curvature of the front axle centre for a held articulation [1/m].
double curvatureFromArticulation(const ArticulatedGeometry& g, double gamma);

/// Articulation angle that makes the front axle centre follow curvature `kappa` [rad], not
/// clamped.  For equal halves gamma = 2 atan(Lf kappa).
double articulationFromCurvature(const ArticulatedGeometry& g, double kappa);

/// Yaw rate of the front half [rad/s] for front axle speed v [m/s], articulation gamma [rad]
/// and articulation rate gamma_dot [rad/s]:
/// yaw_rate = (v sin(gamma) + l2 gamma_dot) / (l1 cos(gamma) + l2).
double frontYawRate(const ArticulatedGeometry& g, double v, double gamma, double gamma_dot);

/// Advance the front axle pose by dt [s] with front axle speed v along the front heading, while
/// the articulation moves linearly from gamma0 to gamma1.  Integrates exactly for a held angle
/// and with midpoint sub-steps otherwise.
Pose2D integrateFront(const ArticulatedGeometry& g, const Pose2D& front, double v, double gamma0,
                      double gamma1, double dt);

/// Pose of the articulation joint given the front axle pose.
Pose2D jointPose(const ArticulatedGeometry& g, const Pose2D& front);

/// Pose of the rear axle centre (heading yaw_front - gamma) given the front axle pose.
Pose2D rearPose(const ArticulatedGeometry& g, const Pose2D& front, double gamma);

/// Wrap an angle to (-pi, pi].
double wrapAngle(double a);

}  // namespace common
}  // namespace cotton_rover
