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
  struct Input {
    double stamp;
    int kind;  // 0 / 1 IMU, 2 odometry, 3 fix
    size_t index;
    OdomSample odom;
  };
  std::vector<Input> batch;
  for (size_t i = 0; i < imu.size(); ++i)
    batch.push_back({imu[i].stamp_ns * 1e-9, imu[i].frame_id == imu1_frame_ ? 0 : 1, i, {}});
  for (size_t i = 0; i < gps.size(); ++i) batch.push_back({gps[i].stamp_ns * 1e-9, 3, i, {}});
  for (const auto& s : drive) {
    common::WheelTwist twist;
    const double stamp = s.stamp_ns * 1e-9;
    if (odometry_.update(stamp, s.encoder_left_ticks, s.encoder_right_ticks, s.articulation, twist) !=
        common::WheelOdometry::Result::kOk)
      continue;
    batch.push_back({stamp, 2, 0, fromWheelTwist(twist, stamp, odometry_params_)});
  }
  std::stable_sort(batch.begin(), batch.end(), [](const Input& a, const Input& b) { return a.stamp < b.stamp; });
  for (const Input& in : batch) {
    switch (in.kind) {
      case 0:
      case 1: filter_.addImu(in.kind, fromSim(imu[in.index])); break;
      case 2: filter_.addOdometry(in.odom); break;
      default: filter_.addFix(fromSim(gps[in.index])); break;
    }
    ++messages_;
  }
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
