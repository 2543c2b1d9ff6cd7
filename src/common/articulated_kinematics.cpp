// Planar kinematics of a centre-articulated vehicle (see articulated_kinematics.h).
#include "cotton_rover/common/articulated_kinematics.h"

#include <cmath>
#include <limits>

namespace cotton_rover {
namespace common {

double wrapAngle(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a <= 0.0) a += 2.0 * M_PI;
  return a - M_PI;
}

double turningRadius(const ArticulatedGeometry& g, double gamma) {
  const double s = std::sin(gamma);
  if (s == 0.0) return std::numeric_limits<double>::infinity();
  return (g.front_length * std::cos(gamma) + g.rear_length) / s;
}

double curvatureFromArticulation(const ArticulatedGeometry& g, double gamma) {
  // Inverse of turningRadius, finite everywhere.
  return std::sin(gamma) / (g.front_length * std::cos(gamma) + g.rear_length);
}

double articulationFromCurvature(const ArticulatedGeometry& g, double kappa) {
  // Solve kappa (l1 cos g + l2) = sin g.  With A = kappa l1, B = kappa l2:
  // sin g - A cos g = B  ->  sqrt(1 + A^2) sin(g - phi) = B, phi = atan(A).
  const double a = kappa * g.front_length;
  const double b = kappa * g.rear_length;
  const double norm = std::sqrt(1.0 + a * a);
  double ratio = b / norm;
  if (ratio > 1.0) ratio = 1.0;
  if (ratio < -1.0) ratio = -1.0;
  return std::asin(ratio) + std::atan(a);
}

double frontYawRate(const ArticulatedGeometry& g, double v, double gamma, double gamma_dot) {
  return (v * std::sin(gamma) + g.rear_length * gamma_dot) /
         (g.front_length * std::cos(gamma) + g.rear_length);
}

namespace {
// Exact arc step for a constant yaw rate.
Pose2D arcStep(const Pose2D& p, double v, double yaw_rate, double dt) {
  Pose2D out;
  const double dyaw = yaw_rate * dt;
  if (std::fabs(dyaw) < 1e-9) {
    out.x = p.x + v * dt * std::cos(p.yaw + 0.5 * dyaw);
    out.y = p.y + v * dt * std::sin(p.yaw + 0.5 * dyaw);
  } else {
    const double r = v / yaw_rate;
    out.x = p.x + r * (std::sin(p.yaw + dyaw) - std::sin(p.yaw));
    out.y = p.y - r * (std::cos(p.yaw + dyaw) - std::cos(p.yaw));
  }
  out.yaw = wrapAngle(p.yaw + dyaw);
  return out;
}
}  // namespace

Pose2D integrateFront(const ArticulatedGeometry& g, const Pose2D& front, double v, double gamma0,
                      double gamma1, double dt) {
  if (!(dt > 0.0)) return front;
  const double gamma_dot = (gamma1 - gamma0) / dt;
  if (gamma_dot == 0.0) return arcStep(front, v, frontYawRate(g, v, gamma0, 0.0), dt);
  // Articulation moving: midpoint sub-steps (yaw rate varies with gamma).
  const int n = 8;
  const double h = dt / n;
  Pose2D p = front;
  for (int i = 0; i < n; ++i) {
    const double gamma_mid = gamma0 + gamma_dot * (i + 0.5) * h;
    p = arcStep(p, v, frontYawRate(g, v, gamma_mid, gamma_dot), h);
  }
  return p;
}

Pose2D jointPose(const ArticulatedGeometry& g, const Pose2D& front) {
  Pose2D j;
  j.x = front.x - g.front_length * std::cos(front.yaw);
  j.y = front.y - g.front_length * std::sin(front.yaw);
  j.yaw = front.yaw;
  return j;
}

Pose2D rearPose(const ArticulatedGeometry& g, const Pose2D& front, double gamma) {
  const Pose2D j = jointPose(g, front);
  Pose2D r;
  r.yaw = wrapAngle(front.yaw - gamma);
  r.x = j.x - g.rear_length * std::cos(r.yaw);
  r.y = j.y - g.rear_length * std::sin(r.yaw);
  return r;
}

}  // namespace common
}  // namespace cotton_rover
