// Simulator samples -> localisation inputs, and the dual filter fed online (see sim_inputs.h).
#include "cotton_rover/localization/sim_inputs.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cotton_rover/common/params.h"

namespace cotton_rover {
namespace localization {

namespace {

Eigen::Matrix3d matrix3(const std::array<double, 9>& a) {
  Eigen::Matrix3d m;
  for (int i = 0; i < 9; ++i) m(i / 3, i % 3) = a[i];
  return m;
}

Eigen::Isometry3d translation(const std::vector<double>& p) {
  Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
  if (p.size() == 3) m.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  return m;
}

LocalizationParams withFieldDatum(LocalizationParams p, const sim::WorldParams& w) {
  p.navsat.use_datum = true;
  p.navsat.datum = {w.field.latitude, w.field.longitude, w.field.altitude, 0.0};
  const auto errors = p.validate();
  if (!errors.empty()) throw std::invalid_argument("bad localisation parameters:\n" + common::joinErrors(errors));
  return p;
}

}  // namespace

ImuSample fromSim(const sim::ImuSample& s) {
  ImuSample o;
  o.stamp = s.stamp_ns * 1e-9;
  o.frame_id = s.frame_id;
  o.orientation = s.orientation;
  o.orientation_covariance = matrix3(s.orientation_covariance);
  o.angular_velocity = s.angular_velocity;
  o.angular_velocity_covariance = matrix3(s.angular_velocity_covariance);
  o.linear_acceleration = s.linear_acceleration;
  o.linear_acceleration_covariance = matrix3(s.linear_acceleration_covariance);
  return o;
}

FixSample fromSim(const sim::GpsSample& s) {
  FixSample o;
  o.stamp = s.stamp_ns * 1e-9;
  o.frame_id = s.frame_id;
  o.status = s.status;
  o.latitude = s.latitude;
  o.longitude = s.longitude;
  o.altitude = s.altitude;
  o.covariance = matrix3(s.position_covariance);
  o.covariance_type = s.position_covariance_type;
  return o;
}

OdomSample fromWheelTwist(const common::WheelTwist& t, double stamp, const common::WheelOdometryParams& p) {
  OdomSample o;
  o.stamp = stamp;
  o.frame_id = "odom";
  o.child_frame_id = "base_link";
  o.pose_covariance(0, 0) = -1.0;
  o.linear_velocity = Eigen::Vector3d(t.speed, 0.0, 0.0);
  o.angular_velocity = Eigen::Vector3d(0.0, 0.0, t.yaw_rate);
  o.twist_covariance = Eigen::Matrix<double, 6, 6>::Identity() * 1e-4;
  o.twist_covariance(0, 0) = p.speed_variance;
  o.twist_covariance(5, 5) = p.yaw_rate_variance;
  return o;
}

std::vector<SimInput> toSimInputs(const std::vector<sim::ImuSample>& imu, const std::vector<sim::GpsSample>& gps,
                                  const std::vector<sim::DriveControllerStatus>& drive,
                                  const std::string& imu0_frame, common::WheelOdometry& odometry,
                                  const common::WheelOdometryParams& odometry_params,
                                  common::WheelTwist* last_twist) {
  std::vector<SimInput> batch;
  batch.reserve(imu.size() + gps.size() + drive.size());
  for (const auto& s : imu) {
    SimInput in;
    in.kind = s.frame_id == imu0_frame ? SimInput::kImu0 : SimInput::kImu1;
    in.imu = fromSim(s);
    in.stamp = in.imu.stamp;
    batch.push_back(std::move(in));
  }
  for (const auto& s : gps) {
    SimInput in;
    in.kind = SimInput::kFix;
    in.fix = fromSim(s);
    in.stamp = in.fix.stamp;
    batch.push_back(std::move(in));
  }
  for (const auto& s : drive) {
    common::WheelTwist twist;
    const double stamp = s.stamp_ns * 1e-9;
    if (odometry.update(stamp, s.encoder_left_ticks, s.encoder_right_ticks, s.articulation, twist) !=
        common::WheelOdometry::Result::kOk)
      continue;
    if (last_twist) *last_twist = twist;
    SimInput in;
    in.kind = SimInput::kOdom;
    in.odom = fromWheelTwist(twist, stamp, odometry_params);
    in.stamp = stamp;
    batch.push_back(std::move(in));
  }
  std::stable_sort(batch.begin(), batch.end(), [](const SimInput& a, const SimInput& b) { return a.stamp < b.stamp; });
  return batch;
}

FilterOutcome feed(DualFilter& filter, const SimInput& in) {
  switch (in.kind) {
    case SimInput::kImu0: return filter.addImu(0, in.imu);
    case SimInput::kImu1: return filter.addImu(1, in.imu);
    case SimInput::kOdom: return filter.addOdometry(in.odom);
    default: return filter.addFix(in.fix);
  }
}

SimLocalizer::SimLocalizer(const LocalizationParams& params, const sim::WorldParams& world,
                           const common::WheelOdometryParams& odometry)
    : filter_(withFieldDatum(params, world)),
      odometry_params_(odometry),
      odometry_(odometry),
      imu1_frame_(world.imu1.frame_id) {
  filter_.setMount(SensorId::kImu0, translation(world.imu1.position));
  filter_.setMount(SensorId::kImu1, translation(world.imu2.position));
  filter_.setMount(SensorId::kGps0, translation(world.gps.position));
}

void SimLocalizer::add(const std::vector<sim::ImuSample>& imu, const std::vector<sim::GpsSample>& gps,
                       const std::vector<sim::DriveControllerStatus>& drive) {
  for (const SimInput& in : toSimInputs(imu, gps, drive, imu1_frame_, odometry_, odometry_params_)) {
    feed(filter_, in);
    ++messages_;
  }
}

FilterOutcome SimLocalizer::addHeading(const HeadingSample& heading) {
  ++messages_;
  return filter_.addHeading(heading);
}

bool SimLocalizer::pose(double stamp, Eigen::Vector3d& x_y_yaw) {
  if (!filter_.gpsFused()) return false;
  filter_.predictTo(stamp);
  const auto& x = filter_.global().state();
  x_y_yaw = Eigen::Vector3d(x(kX), x(kY), x(kYaw));
  return x_y_yaw.allFinite();
}

}  // namespace localization
}  // namespace cotton_rover
