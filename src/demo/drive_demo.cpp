// The foundation demo's state machine (see drive_demo.h).
#include "cotton_rover/demo/drive_demo.h"

#include <Eigen/Dense>

#include <cmath>
#include <cstdio>
#include <limits>

namespace cotton_rover {
namespace demo {

double fitCircleRadius(const std::vector<common::Pose2D>& points) {
  if (points.size() < 3) return std::numeric_limits<double>::quiet_NaN();
  // x^2 + y^2 = a x + b y + c ; centre (a/2, b/2), r^2 = c + (a^2 + b^2)/4
  Eigen::MatrixXd m(points.size(), 3);
  Eigen::VectorXd rhs(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    m(i, 0) = points[i].x;
    m(i, 1) = points[i].y;
    m(i, 2) = 1.0;
    rhs(i) = points[i].x * points[i].x + points[i].y * points[i].y;
  }
  const Eigen::Vector3d p = m.colPivHouseholderQr().solve(rhs);
  return std::sqrt(p(2) + 0.25 * (p(0) * p(0) + p(1) * p(1)));
}

DriveDemo::DriveDemo(const DriveDemoParams& params) : params_(params) {
  summary_.status_period = params_.status_period;
}

void DriveDemo::finish(const std::string& failure) {
  phase_ = Phase::Done;
  summary_.finished = true;
  summary_.failure = failure;
  summary_.passed = failure.empty();
}

DriveInput DriveDemo::step(const DemoObservation& obs, bool& send) {
  send = true;
  DriveInput cmd;
  cmd.enable = true;
  cmd.throttle = params_.throttle;
  cmd.swashplate = params_.swashplate;
  if (!started_) {
    started_ = true;
    start_time_ = obs.time;
    start_ticks_ = 0.5 * (obs.encoder_left_ticks + obs.encoder_right_ticks);
    last_truth_ = obs.truth;
  }
  // Bookkeeping shared by every phase.
  summary_.true_distance += std::hypot(obs.truth.x - last_truth_.x, obs.truth.y - last_truth_.y);
  const double yaw_step = common::wrapAngle(obs.truth.yaw - last_truth_.yaw);
  last_truth_ = obs.truth;
  const double counts_per_m = 4.0 * params_.encoder_pulses / params_.wheel_circumference;
  const double ticks = 0.5 * (obs.encoder_left_ticks + obs.encoder_right_ticks);
  summary_.encoder_distance = std::fabs(ticks - start_ticks_) / counts_per_m;

  if (phase_ != Phase::Done && obs.time - start_time_ > params_.timeout) {
    finish("timed out in phase " + std::to_string(static_cast<int>(phase_)));
  }

  const bool swing_stopped = obs.articulation == last_articulation_;
  last_articulation_ = obs.articulation;
  switch (phase_) {
    case Phase::Straight:
      cmd.articulation = 0.0;
      if (summary_.encoder_distance >= params_.straight_distance) phase_ = Phase::Articulate;
      break;
    case Phase::Articulate:
      cmd.articulation = params_.articulation;
      // Start measuring once the swing has stopped near the target (relays off).
      if (std::fabs(obs.articulation - params_.articulation) < 0.02 &&
          swing_stopped) {
        phase_ = Phase::Circle;
        circle_turned_ = 0.0;
      }
      break;
    case Phase::Circle:
      cmd.articulation = params_.articulation;
      circle_turned_ += yaw_step;
      circle_points_.push_back(obs.truth);
      articulation_sum_ += obs.articulation;
      if (std::fabs(circle_turned_) >= params_.arc_angle) {
        phase_ = Phase::Silent;
        silent_since_ = obs.time;
        summary_.radius_measured = fitCircleRadius(circle_points_);
        summary_.articulation_held = articulation_sum_ / circle_points_.size();
        // The geometry check uses the angle really held (the valve's hysteresis stops short).
        summary_.radius_expected = common::turningRadius(params_.geometry, summary_.articulation_held);
      }
      break;
    case Phase::Silent:
      send = false;
      // From the last command sent to the stamp of the first status with safe outputs
      // (motion refused, swashplate neutral, throttle idle).
      if (summary_.safe_time < 0.0 && !obs.motion_allowed && obs.swashplate == 0.0 &&
          obs.throttle == 0.0)
        summary_.safe_time = obs.status_time - silent_since_;
      if (summary_.safe_time >= 0.0 && std::fabs(obs.speed) < 0.02) {
        summary_.stop_time = obs.time - silent_since_;
        std::string failure;
        const double radius_err =
            std::fabs(summary_.radius_measured - summary_.radius_expected) /
            summary_.radius_expected;
        if (!(radius_err < 0.02)) failure = "turning radius off by more than 2 %";
        // The outputs went safe at most one status period before the status that shows it.
        if (summary_.safe_time - params_.status_period > params_.watchdog_limit + 1e-6)
          failure = "drive outputs not safe within the watchdog limit";
        finish(failure);
      } else if (obs.time - silent_since_ > 5.0) {
        finish("rover still moving 5 s after the commands stopped");
      }
      break;
    case Phase::Done:
      send = false;
      break;
  }
  return cmd;
}

std::string DemoSummary::text() const {
  char buf[1024];
  std::snprintf(buf, sizeof(buf),
                "=== cotton_rover demo: drive the simulated rover ===\n"
                "  distance, encoders         %8.3f m\n"
                "  distance, ground truth     %8.3f m\n"
                "  articulation held          %8.2f deg\n"
                "  turning radius, measured   %8.3f m\n"
                "  turning radius, Lf*cot(g/2)%8.3f m (g = angle held)\n"
                "  outputs safe after silence %8.3f s (first safe status; one status = %.3f s)\n"
                "  rover stopped after silence%8.3f s (plus the drive's lag)\n"
                "  result: %s%s\n",
                encoder_distance, true_distance, articulation_held * 180.0 / M_PI,
                radius_measured, radius_expected, safe_time, status_period, stop_time, passed ? "PASS" : "FAIL ",
                failure.c_str());
  return buf;
}

}  // namespace demo
}  // namespace cotton_rover
