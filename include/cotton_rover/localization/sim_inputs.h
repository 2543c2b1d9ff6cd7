#pragma once
/// @file sim_inputs.h
/// The simulator's sensor samples as the localisation cores' inputs (the same conversions the
/// ROS side does: sim_conversions.h -> ros_conversions.h), and SimLocalizer: the dual filter fed
/// online from a running simulator, as the localization node is fed in sim.launch (the navsat
/// datum at the scenario's field origin, so that its map frame is the simulator's).  Used by the
/// localisation benchmark and by the lock-step navigation evaluation with localisation in the loop.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "cotton_rover/common/wheel_odometry.h"
#include "cotton_rover/localization/dual_filter.h"
#include "cotton_rover/sim/world.h"

namespace cotton_rover {
namespace localization {

ImuSample fromSim(const sim::ImuSample& s);
FixSample fromSim(const sim::GpsSample& s);
/// As the wheel_odometry node publishes /wheel_odom: twist only (pose covariance[0] = -1).
OdomSample fromWheelTwist(const common::WheelTwist& t, double stamp, const common::WheelOdometryParams& p);

/// One sensor input of the recorded stream.
struct SimInput {
  enum Kind : int { kImu0 = 0, kImu1 = 1, kOdom = 2, kFix = 3 } kind = kImu0;
  double stamp = 0.0;
  ImuSample imu;
  OdomSample odom;
  FixSample fix;
};

/// The samples the simulator produced since the last call as inputs in stamp order (stable):
/// IMU 0 = frames named `imu0_frame`, the other IMU 1; wheel odometry from the drive statuses
/// through `odometry` (as the wheel_odometry node makes /wheel_odom; `last_twist`, when given,
/// gets the newest twist); the fixes.
std::vector<SimInput> toSimInputs(const std::vector<sim::ImuSample>& imu, const std::vector<sim::GpsSample>& gps,
                                  const std::vector<sim::DriveControllerStatus>& drive,
                                  const std::string& imu0_frame, common::WheelOdometry& odometry,
                                  const common::WheelOdometryParams& odometry_params,
                                  common::WheelTwist* last_twist = nullptr);

/// Hand one input to the filter.
FilterOutcome feed(DualFilter& filter, const SimInput& in);

/// The dual filter over a running simulator's sensors.
class SimLocalizer {
 public:
  /// `params` as in config/localization.yaml; its navsat datum is replaced by the scenario's
  /// field origin (heading 0: the simulator's map is ENU there), as sim.launch does.  Throws
  /// std::invalid_argument when the parameters are invalid.
  SimLocalizer(const LocalizationParams& params, const sim::WorldParams& world,
               const common::WheelOdometryParams& odometry);

  /// Feed what the simulator produced since the last call, in stamp order.
  void add(const std::vector<sim::ImuSample>& imu, const std::vector<sim::GpsSample>& gps,
           const std::vector<sim::DriveControllerStatus>& drive);

  /// A yaw measurement (heading0, e.g. the fisheye row heading), in stamp order with add().
  FilterOutcome addHeading(const HeadingSample& heading);

  /// The global filter's base_link in map, predicted to `stamp`: x, y [m], yaw [rad]; false
  /// before a fix was fused or when the estimate is not finite.
  bool pose(double stamp, Eigen::Vector3d& x_y_yaw);

  const DualFilter& filter() const { return filter_; }
  long messages() const { return messages_; }

 private:
  DualFilter filter_;
  common::WheelOdometryParams odometry_params_;
  common::WheelOdometry odometry_;
  std::string imu1_frame_;
  long messages_ = 0;
};

}  // namespace localization
}  // namespace cotton_rover
