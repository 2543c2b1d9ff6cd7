#pragma once
/// @file wheel_odometry.h
/// Wheel odometry of the articulated rover from the drive controller's status: front-wheel
/// quadrature ticks and the articulation angle give the front axle's speed and the front half's
/// yaw rate (the paper's /wheel_odom).  Time is passed in.

#include <cstdint>
#include <string>
#include <vector>

#include "cotton_rover/common/articulated_kinematics.h"
#include "cotton_rover/common/params.h"

namespace cotton_rover {
namespace common {

struct WheelOdometryParams {
  ArticulatedGeometry geometry;
  double wheel_circumference = 1.9151;  ///< [m] (paper)
  int ticks_per_revolution = 4096;      ///< x4 quadrature of a 1024-pulse encoder (paper)
  double track = 1.82;                  ///< distance between the front wheels [m]
  std::string yaw_rate_source = "articulation";  ///< "articulation" or "differential"
  double max_interval = 0.5;            ///< a longer gap between statuses restarts [s]
  double speed_variance = 0.0025;       ///< reported variance of vx [(m/s)^2]
  double yaw_rate_variance = 0.0025;    ///< reported variance of the yaw rate [(rad/s)^2]

  template <class V>
  void visit(V& v) {
    v.group("geometry", geometry);
    v.number("wheel_circumference", wheel_circumference, 0.1, 10.0, "m", "front wheel");
    v.integer("ticks_per_revolution", ticks_per_revolution, 1, 1000000, "ticks/rev",
              "encoder counts per wheel revolution");
    v.number("track", track, 0.1, 5.0, "m", "front wheel track");
    v.text("yaw_rate_source", yaw_rate_source, {"articulation", "differential"},
           "yaw rate from the articulation kinematics or the wheel difference");
    v.number("max_interval", max_interval, 0.01, 10.0, "s", "restart after a longer gap");
    v.number("speed_variance", speed_variance, 1e-8, 10.0, "(m/s)^2", "vx variance");
    v.number("yaw_rate_variance", yaw_rate_variance, 1e-8, 10.0, "(rad/s)^2",
             "yaw rate variance");
  }
  std::vector<std::string> validate() const { return validateParams(*this); }
};

/// One odometry output.
struct WheelTwist {
  double stamp = 0.0;     ///< [s]
  double speed = 0.0;     ///< front axle speed along the front heading [m/s]
  double yaw_rate = 0.0;  ///< front half [rad/s]
  double distance = 0.0;  ///< cumulative signed distance since start [m]
};

class WheelOdometry {
 public:
  enum class Result { kOk, kFirst, kRestarted, kOutOfOrder, kNotFinite };

  explicit WheelOdometry(const WheelOdometryParams& params);

  /// Feed one status; `out` is valid only for kOk.  Tick counters may wrap around.
  Result update(double stamp, int32_t left_ticks, int32_t right_ticks, double articulation,
                WheelTwist& out);

 private:
  WheelOdometryParams params_;
  bool have_last_ = false;
  double last_stamp_ = 0.0;
  int32_t last_left_ = 0, last_right_ = 0;
  double last_articulation_ = 0.0;
  double distance_ = 0.0;
};

}  // namespace common
}  // namespace cotton_rover
