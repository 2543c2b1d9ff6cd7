// The localisation cores against the simulator's ground truth: record a run once, replay it
// through DualFilter with or without a GPS outage / the parameter filter, score and time it.
#include "cotton_rover/localization/sim_benchmark.h"
#include "cotton_rover/localization/sim_inputs.h"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "cotton_rover/control/field_path.h"
#include "cotton_rover/control/navigator.h"

namespace cotton_rover {
namespace localization {

namespace {

double processCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

Eigen::Isometry3d translation(const std::vector<double>& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (p.size() == 3) T.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  return T;
}

double yawOf(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

void applyMounts(DualFilter& f, const SimRecording& rec) {
  f.setMount(SensorId::kImu0, rec.base_T_imu0);
  f.setMount(SensorId::kImu1, rec.base_T_imu1);
  f.setMount(SensorId::kGps0, rec.base_T_gps);
}

}  // namespace

SimRecording recordSimRun(const sim::WorldParams& world_params,
                          const common::WheelOdometryParams& odom_params,
                          const DriveOptions& drive, double truth_rate) {
  const double cpu0 = processCpuSeconds();
  sim::WorldParams wp = world_params;
  wp.camera.enabled = false;  // localisation needs no images
  sim::World world(wp);
  SimRecording rec;
  rec.latitude = wp.field.latitude;
  rec.longitude = wp.field.longitude;
  rec.altitude = wp.field.altitude;
  rec.base_T_imu0 = translation(wp.imu1.position);
  rec.base_T_imu1 = translation(wp.imu2.position);
  rec.base_T_gps = translation(wp.gps.position);
  const std::string imu1_frame = wp.imu1.frame_id;

  common::WheelOdometry odometry(odom_params);
  common::WheelTwist last_twist;
  double speed = 0.0, articulation = 0.0;

  std::unique_ptr<control::Navigator> nav;
  if (drive.script.empty()) {
    control::NavigatorParams np;
    nav = std::make_unique<control::Navigator>(np);
    // The scenario's rows; the simulator puts row i to the right of row 0.
    control::FieldDescription fd;
    fd.row_count = std::max(1, wp.field.row_count);
    fd.row_length = wp.field.row_length;
    fd.row_spacing = wp.field.row_spacing;
    fd.heading = wp.field.row_heading;
    if (wp.field.row_start.size() == 2) {
      fd.origin_x = wp.field.row_start[0];
      fd.origin_y = wp.field.row_start[1];
    }
    fd.first_turn = "right";
    const auto errors = nav->setPath(
        std::make_shared<control::Path>(control::generateFieldPath(fd, np.geometry)));
    if (!errors.empty()) throw std::invalid_argument("field path: " + errors.front());
    if (!nav->follow(drive.max_speed)) throw std::invalid_argument("navigator refused to follow");
  }
  double script_end = 0.0;
  for (const auto& c : drive.script) script_end += c.duration;
  const double duration = drive.script.empty() ? drive.max_duration
                                               : std::min(drive.max_duration, script_end);

  const double command_dt = 1.0 / drive.command_rate, truth_dt = 1.0 / truth_rate;
  double next_command = 0.0, next_truth = 0.0;
  while (world.time() < duration - 1e-9) {
    const double t = world.time();
    if (t >= next_command - 1e-9) {
      next_command += command_dt;
      sim::DriveCommandInput cmd;
      if (nav) {
        const sim::RoverTruth truth = world.truth();
        control::NavigatorInput in;
        in.time = t;
        in.pose.x = truth.base_in_map.translation().x();
        in.pose.y = truth.base_in_map.translation().y();
        in.pose.yaw = yawOf(truth.base_in_map.linear());
        in.pose_time = t;
        in.speed = speed;
        in.odometer = last_twist.distance;
        in.articulation = articulation;
        in.drive_ok = true;
        const control::NavigatorOutput out = nav->update(in);
        cmd.enable = out.command.enable;
        cmd.throttle = out.command.throttle;
        cmd.swashplate = out.command.swashplate;
        cmd.articulation = out.command.articulation;
        cmd.speed_setpoint = out.command.speed_setpoint;
        if (nav->state() == control::NavState::kFinished) {
          rec.path_finished = true;
          break;
        }
        if (nav->state() == control::NavState::kFault)
          throw std::runtime_error("navigator fault: " + nav->message());
      } else {
        double end = 0.0;
        for (const auto& c : drive.script) {
          end += c.duration;
          if (t < end) {
            cmd.enable = true;
            cmd.throttle = c.throttle;
            cmd.swashplate = c.swashplate;
            cmd.articulation = c.articulation;
            break;
          }
        }
      }
      world.setDriveCommand(cmd);
    }
    world.step();

    const std::vector<sim::DriveControllerStatus> statuses = world.drainDriveStatus();
    for (const auto& s : statuses) {
      speed = s.speed;
      articulation = s.articulation;
    }
    std::vector<SimInput> batch =
        toSimInputs(world.drainImu(), world.drainGps(), statuses, imu1_frame, odometry, odom_params, &last_twist);
    for (auto& in : batch) rec.inputs.push_back(std::move(in));

    if (world.time() >= next_truth - 1e-9) {
      next_truth += truth_dt;
      const sim::RoverTruth truth = world.truth();
      SimTruth st;
      st.stamp = truth.stamp_ns * 1e-9;
      st.position = truth.base_in_map.translation();
      st.yaw = yawOf(truth.base_in_map.linear());
      st.ground_zone = truth.ground_zone;
      st.rtk_fixed = truth.gps_fix == sim::FixMode::kRtkFixed;
      rec.truth.push_back(st);
    }
  }
  // Batches are sorted; across steps stamps only grow, but keep the whole stream ordered.
  std::stable_sort(rec.inputs.begin(), rec.inputs.end(),
                   [](const SimInput& a, const SimInput& b) { return a.stamp < b.stamp; });
  rec.duration = world.time();
  rec.sim_cpu_seconds = processCpuSeconds() - cpu0;
  return rec;
}

ReplayResult replayRecording(const SimRecording& rec, const LocalizationParams& params,
                             const ReplayOptions& o) {
  DualFilter filter(params);
  applyMounts(filter, rec);
  const sim::GeodeticFrame geo(rec.latitude, rec.longitude, rec.altitude);
  const bool outage = o.outage_start >= 0.0;
  const double outage_end = o.outage_start + o.outage_length;
  auto in_outage = [&](double t) { return outage && t >= o.outage_start && t < outage_end; };
  auto recovering = [&](double t) {
    return outage && t >= o.outage_start && t < outage_end + o.recovery;
  };

  ReplayResult r;
  double sum2 = 0.0, sum2_3d = 0.0;
  bool local_aligned = false;
  Eigen::Vector3d local0 = Eigen::Vector3d::Zero(), truth0 = Eigen::Vector3d::Zero();
  Eigen::Matrix3d align = Eigen::Matrix3d::Identity();
  Eigen::Vector3d last_truth = Eigen::Vector3d::Zero();
  size_t next = 0;
  for (const SimTruth& truth : rec.truth) {
    for (; next < rec.inputs.size() && rec.inputs[next].stamp <= truth.stamp; ++next) {
      const SimInput& in = rec.inputs[next];
      if (in.kind == SimInput::kFix && in_outage(in.stamp)) continue;
      feed(filter, in);
      ++r.messages;
    }
    if (truth.stamp < o.score_from || truth.stamp > o.score_until) continue;
    if (!filter.local().initialized()) continue;
    filter.predictTo(truth.stamp);

    // Local filter: odom frame aligned to the truth at the first scored instant.
    const Eigen::Vector3d pl = filter.local().state().segment<3>(kX);
    if (!std::isfinite(pl.sum())) r.all_finite = false;
    if (!local_aligned) {
      local_aligned = true;
      local0 = pl;
      truth0 = truth.position;
      align = Eigen::AngleAxisd(truth.yaw - filter.local().state()(kYaw),
                                Eigen::Vector3d::UnitZ())
                  .toRotationMatrix();
      last_truth = truth.position;
    }
    r.local_distance += (truth.position - last_truth).head<2>().norm();
    last_truth = truth.position;
    r.local_drift = ((align * (pl - local0)) - (truth.position - truth0)).head<2>().norm();

    // Global filter through the navsat transform into the simulator's map.
    Eigen::Vector3d lla;
    if (!filter.gpsFused() || !filter.fusedGeodetic(lla)) continue;
    const Eigen::Vector3d pg = geo.toLocal(lla.x(), lla.y(), lla.z());
    if (!std::isfinite(pg.sum())) {
      r.all_finite = false;
      continue;
    }
    const Eigen::Vector3d e = pg - truth.position;
    const double eh = e.head<2>().norm();
    if (in_outage(truth.stamp)) {
      r.outage_max = std::max(r.outage_max, eh);
      r.outage_end = eh;
    } else if (!recovering(truth.stamp) && truth.rtk_fixed) {
      sum2 += eh * eh;
      sum2_3d += e.squaredNorm();
      r.rtk_max = std::max(r.rtk_max, eh);
      ++r.rtk_samples;
    }
  }
  for (; next < rec.inputs.size(); ++next) ++r.messages;  // tail after the last truth sample
  if (r.rtk_samples > 0) {
    r.rtk_rms = std::sqrt(sum2 / r.rtk_samples);
    r.rtk_rms_3d = std::sqrt(sum2_3d / r.rtk_samples);
  }
  r.final_scale = filter.parameters().odometryScale();
  r.final_gyro_bias_z[0] = filter.parameters().gyroBias(0).z();
  r.final_gyro_bias_z[1] = filter.parameters().gyroBias(1).z();
  r.parameter_updates = filter.parameters().updates();
  for (int i = 0; i < kSensorCount; ++i) {
    r.accepted[i] = filter.monitor(static_cast<SensorId>(i)).accepted();
    r.rejected[i] = filter.monitor(static_cast<SensorId>(i)).rejected();
  }
  return r;
}

double timeReplay(const SimRecording& rec, const LocalizationParams& params, int repeat,
                  long* messages) {
  double total = 0.0;
  repeat = std::max(1, repeat);
  for (int k = 0; k < repeat; ++k) {
    DualFilter filter(params);
    applyMounts(filter, rec);
    const double t0 = processCpuSeconds();
    for (const SimInput& in : rec.inputs) feed(filter, in);
    total += processCpuSeconds() - t0;
  }
  if (messages) *messages = static_cast<long>(rec.inputs.size());
  return total / repeat;
}

double firstTimeNear(const SimRecording& rec, double x, double y, double radius, double after) {
  for (const SimTruth& t : rec.truth)
    if (t.stamp >= after && (t.position.head<2>() - Eigen::Vector2d(x, y)).norm() <= radius)
      return t.stamp;
  return -1.0;
}

double firstTimeInZone(const SimRecording& rec, const std::string& zone, double after) {
  for (const SimTruth& t : rec.truth)
    if (t.stamp >= after && t.ground_zone == zone) return t.stamp;
  return -1.0;
}

}  // namespace localization
}  // namespace cotton_rover
