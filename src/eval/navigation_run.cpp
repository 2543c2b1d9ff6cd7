// Controller + simulator in lock-step (see navigation_run.h).
#include "cotton_rover/eval/navigation_run.h"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>

#include "cotton_rover/common/params.h"
#include "cotton_rover/control/field_path.h"
#include "cotton_rover/control/pure_pursuit.h"
#include "cotton_rover/control/row_yaw.h"

namespace cotton_rover {
namespace eval {

namespace {

std::string fmt(double v, int digits = 3) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

}  // namespace

control::FieldDescription fieldFromScenario(const sim::WorldParams& world,
                                            const control::NavigationConfig& nav) {
  control::FieldDescription f = nav.field;
  f.row_count = std::max(1, world.field.row_count);
  f.row_length = world.field.row_length;
  f.row_spacing = world.field.row_spacing;
  f.heading = world.field.row_heading;
  f.origin_x = world.field.row_start.size() > 0 ? world.field.row_start[0] : 0.0;
  f.origin_y = world.field.row_start.size() > 1 ? world.field.row_start[1] : 0.0;
  f.first_turn = "right";  // the simulator puts row i to the right of row 0
  return f;
}

control::Path pathForScenario(const sim::WorldParams& world, const control::NavigationConfig& nav) {
  control::Path path = control::generateFieldPath(fieldFromScenario(world, nav),
                                                  nav.navigator.geometry,
                                                  nav.navigator.path.curvature_window);
  const control::FieldDescription f = fieldFromScenario(world, nav);
  path.metadata["source"] = "generated from a scenario's field rows by evaluate_navigation";
  path.metadata["field"] = std::to_string(f.row_count) + " rows x " + fmt(f.row_length, 2) +
                           " m on " + fmt(f.row_spacing, 2) + " m centres from (" +
                           fmt(f.origin_x, 2) + ", " + fmt(f.origin_y, 2) + ") heading " +
                           fmt(f.heading, 4) + " rad, row i to the right of row 0, turn radius " +
                           fmt(f.turn_radius, 2) + " m, headland straight " +
                           fmt(f.headland_straight, 2) + " m";
  return path;
}

std::vector<std::string> checkPathAgainstScenario(const control::Path& path,
                                                  const sim::WorldParams& world,
                                                  const control::NavigationConfig& nav,
                                                  double tolerance) {
  std::vector<std::string> problems;
  const auto& fp = world.field;
  const double h = fp.row_heading;
  const Eigen::Vector2d dir(std::cos(h), std::sin(h));
  const Eigen::Vector2d right(std::sin(h), -std::cos(h));
  const Eigen::Vector2d start0(fp.row_start.size() > 0 ? fp.row_start[0] : 0.0,
                               fp.row_start.size() > 1 ? fp.row_start[1] : 0.0);
  // Row segments in path order.
  std::vector<std::vector<size_t>> rows;
  int last_index = -1;
  for (size_t i = 0; i < path.size(); ++i) {
    const auto& p = path.point(i);
    if (p.segment_type != control::SegmentType::kRow) continue;
    if (p.segment_index != last_index) rows.emplace_back();
    last_index = p.segment_index;
    rows.back().push_back(i);
  }
  if (static_cast<int>(rows.size()) != fp.row_count)
    problems.push_back("the path has " + std::to_string(rows.size()) +
                       " row segments, the scenario " + std::to_string(fp.row_count) + " rows");
  for (size_t k = 0; k < rows.size() && static_cast<int>(k) < fp.row_count; ++k) {
    const Eigen::Vector2d sk = start0 + static_cast<double>(k) * fp.row_spacing * right;
    double worst = 0.0, lo = std::numeric_limits<double>::infinity(), hi = -lo;
    size_t worst_i = rows[k].front();
    for (size_t i : rows[k]) {
      const Eigen::Vector2d d = path.position(i) - sk;
      const double lateral = std::fabs(d.dot(right));
      if (lateral > worst) {
        worst = lateral;
        worst_i = i;
      }
      lo = std::min(lo, d.dot(dir));
      hi = std::max(hi, d.dot(dir));
    }
    if (worst > tolerance)
      problems.push_back("row segment " + std::to_string(k + 1) + " of the path is " +
                         fmt(worst) + " m off simulated row " + std::to_string(k) +
                         " at point " + std::to_string(worst_i) + " (tolerance " +
                         fmt(tolerance) + " m)");
    const double ext = std::max(0.5, 2.0 * nav.field.point_spacing);
    if (lo > ext || hi < fp.row_length - ext)
      problems.push_back("row segment " + std::to_string(k + 1) + " covers " + fmt(lo, 2) +
                         ".." + fmt(hi, 2) + " m along simulated row " + std::to_string(k) +
                         " (0.." + fmt(fp.row_length, 2) + " m)");
  }
  // Start pose: acquirable.
  if (world.start_pose.size() == 3 && !path.empty()) {
    const Eigen::Vector2d p(world.start_pose[0], world.start_pose[1]);
    const auto c = control::closestPoint(path, p, -1e12, 1e12, world.start_pose[2],
                                         nav.navigator.pursuit.acquire_heading);
    if (!c.found || c.distance > nav.navigator.pursuit.acquire_distance)
      problems.push_back("the start pose (" + fmt(p.x(), 2) + ", " + fmt(p.y(), 2) +
                         ") is not within acquire_distance " +
                         fmt(nav.navigator.pursuit.acquire_distance, 2) +
                         " m of an aligned part of the path");
  }
  return problems;
}

std::vector<std::string> FisheyeOptions::validate() const {
  auto errors = common::validateParams(*this);
  for (const auto& e : view.consistency()) errors.push_back("view/" + e);
  for (const auto& e : row_heading.consistency()) errors.push_back("row_heading/" + e);
  return errors;
}

std::unique_ptr<localization::SimLocalizer> startLocalizer(sim::World& world, const sim::WorldParams& world_params,
                                                           const localization::LocalizationParams& params,
                                                           const common::WheelOdometryParams& odometry,
                                                           double period, double warmup) {
  auto localizer = std::make_unique<localization::SimLocalizer>(params, world_params, odometry);
  Eigen::Vector3d est;
  while (!localizer->pose(world.time(), est)) {
    if (world.time() > warmup)
      throw std::runtime_error("localisation gave no pose within " + fmt(warmup, 1) + " s (no fix fused)");
    localizer->add(world.drainImu(), world.drainGps(), world.drainDriveStatus());
    world.drainCameraFrames();
    world.drainManipulatorStatus();
    world.drainPickEvents();
    world.advance(period);
  }
  return localizer;
}

ErrorStats tableEntry(const std::vector<SegmentStats>& table, const std::string& label) {
  for (const auto& e : table)
    if (e.label == label) return e.stats;
  return ErrorStats();
}

RunResult runNavigation(const sim::WorldParams& world_params,
                        const control::NavigationConfig& nav,
                        std::shared_ptr<const control::Path> path, const RunOptions& opt) {
  const auto nav_errors = nav.validate();
  if (!nav_errors.empty())
    throw std::invalid_argument("bad navigation parameters:\n" + common::joinErrors(nav_errors));
  if (!path) throw std::invalid_argument("no path");
  const std::clock_t cpu0 = std::clock();

  sim::World world(world_params);  // throws on bad parameters
  control::Navigator navigator(nav.navigator);
  const auto path_errors = navigator.setPath(path);
  if (!path_errors.empty())
    throw std::invalid_argument("the navigator refuses the path:\n" +
                                common::joinErrors(path_errors));
  if (!navigator.follow(opt.max_speed))
    throw std::invalid_argument("follow refused: " + navigator.message());

  const double period = 1.0 / nav.update_rate;
  // Localisation in the loop: the filter runs from power-up; the rover waits, standing, for the
  // first fused fix (the rover's navigation node waits for its pose topic the same way).
  std::unique_ptr<localization::SimLocalizer> localizer;
  if (opt.localization)
    localizer = startLocalizer(world, world_params, *opt.localization, opt.wheel_odometry, period,
                               opt.localization_warmup);
  // Fisheye row heading: the view from the true pose, the estimator, the path's row heading.
  std::unique_ptr<sim::FisheyeView> fisheye_view;
  std::unique_ptr<perception::RowHeadingEstimator> row_heading;
  if (opt.fisheye) {
    if (!localizer || !opt.localization->heading0.enabled)
      throw std::invalid_argument("the fisheye heading needs localisation in the loop with heading0 enabled");
    const auto errors = opt.fisheye->validate();
    if (!errors.empty()) throw std::invalid_argument("bad fisheye parameters:\n" + common::joinErrors(errors));
    fisheye_view = std::make_unique<sim::FisheyeView>(world.field(), opt.fisheye->camera, opt.fisheye->view,
                                                      world_params.seed + 4242);
    row_heading = std::make_unique<perception::RowHeadingEstimator>(opt.fisheye->camera, opt.fisheye->row_heading);
  }
  double next_frame = world.time();
  double fisheye_sum2 = 0.0;
  const double t0 = world.time();
  std::mt19937_64 rng(opt.noise_seed);
  std::normal_distribution<double> gauss(0.0, 1.0);

  RunResult r;
  r.path_length = path->length();
  sim::DriveControllerStatus status;
  bool have_status = false;
  PathErrorTracker tracker(path, nav.navigator.pursuit.acquire_heading);
  double odometer0 = std::numeric_limits<double>::quiet_NaN();

  r.localization = localizer != nullptr;
  double pose_time = t0;
  common::Pose2D estimate;
  std::vector<double> pose_errors;
  while (true) {
    const double t = world.time();
    const std::vector<sim::DriveControllerStatus> statuses = world.drainDriveStatus();
    for (const auto& s : statuses) {
      status = s;
      have_status = true;
    }
    const sim::RoverTruth truth = world.truth();
    const common::Pose2D& front = truth.drive.front;

    control::NavigatorInput in;
    in.time = t;
    in.pose = front;
    if (localizer) {
      localizer->add(world.drainImu(), world.drainGps(), statuses);
      Eigen::Vector3d est;
      if (localizer->pose(t, est)) {
        estimate.x = est.x();
        estimate.y = est.y();
        estimate.yaw = est.z();
        pose_time = t;
      }
      in.pose = estimate;  // the last good estimate; the navigator judges its age
      if (fisheye_view && t >= next_frame - 1e-9) {
        next_frame += 1.0 / opt.fisheye->view.rate;
        const std::clock_t c0 = std::clock();
        const cv::Mat image = fisheye_view->render(front);
        const perception::RowHeading h = row_heading->estimate(image);
        FisheyeStats& fs = r.fisheye_stats;
        ++fs.frames;
        if (opt.fisheye_frame) opt.fisheye_frame(t, image, h);
        if (h.valid && pose_time == t) {
          const control::RowYaw ry =
              control::rowYaw(*path, estimate, h.relative_yaw, opt.fisheye->max_distance, opt.fisheye->end_margin);
          if (ry.valid) {
            ++fs.estimates;
            const double e = std::remainder(h.relative_yaw - (ry.row_heading - front.yaw), M_PI);
            fisheye_sum2 += e * e;
            fs.error_max = std::max(fs.error_max, std::fabs(e));
            localization::HeadingSample hs;
            hs.stamp = t;
            hs.yaw = ry.yaw;
            hs.variance = h.variance;
            hs.axial = true;
            if (localizer->addHeading(hs).global == localization::RejectReason::kAccepted) ++fs.fused;
            else ++fs.rejected;
          }
        }
        fs.cpu_seconds += static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
      }
    }
    if (opt.pose_noise > 0.0) {
      in.pose.x += opt.pose_noise * gauss(rng);
      in.pose.y += opt.pose_noise * gauss(rng);
    }
    if (opt.pose_noise_yaw > 0.0) in.pose.yaw += opt.pose_noise_yaw * gauss(rng);
    in.pose_time = localizer ? pose_time : t;
    if (have_status) {
      in.speed = status.speed;
      in.odometer = nav.encoder.odometer(status.encoder_left_ticks, status.encoder_right_ticks);
      in.articulation = status.articulation;
      in.drive_target = status.articulation_target;
      // The watchdog bit is set until the first command arrives: not a fault of the drive.
      in.drive_ok = (status.faults & ~static_cast<uint16_t>(sim::kDriveFaultWatchdog)) == 0;
      if (!std::isfinite(odometer0)) odometer0 = in.odometer;
      r.encoder_distance = in.odometer - odometer0;
    }
    const control::NavigatorOutput out = navigator.update(in);

    // The paper's path error: closest distance of the true base_link to the path, along the
    // part of the path the rover follows (never jumping to the other row).
    ErrorSample e;
    const PathErrorTracker::Where where = tracker.add(t - t0, front, e);
    TraceRow row;
    row.time = t - t0;
    row.x = front.x;
    row.y = front.y;
    row.yaw = front.yaw;
    row.articulation = truth.drive.articulation;
    row.speed = truth.drive.ground_speed;
    row.encoder_speed = have_status ? status.speed : 0.0;
    row.articulation_command = out.command.articulation;
    row.swashplate = out.command.swashplate;
    row.speed_setpoint = out.command.speed_setpoint;
    row.lookahead = out.status.lookahead;
    row.cross_track = out.status.cross_track_error;
    row.state = control::navStateName(out.status.state);
    row.ground_zone = truth.ground_zone;
    row.gps_outage = truth.gps_outage;
    row.pose_error = std::hypot(in.pose.x - front.x, in.pose.y - front.y);
    row.yaw_error = std::remainder(in.pose.yaw - front.yaw, 2.0 * M_PI);
    if (where != PathErrorTracker::Where::kNotFound) {
      row.along = e.along;
      row.global_error = e.global_error;
      row.error = e.error;
      row.segment_index = e.segment_index;
      if (where == PathErrorTracker::Where::kBeforeStart) {
        ++r.before_start;
      } else if (where == PathErrorTracker::Where::kAfterEnd) {
        ++r.after_end;
      } else {
        row.sampled = true;
        r.samples.push_back(e);
        pose_errors.push_back(row.pose_error);
      }
    }
    if (opt.keep_trace) r.trace.push_back(row);
    ++r.steps;

    sim::DriveCommandInput cmd;
    cmd.enable = out.command.enable;
    cmd.throttle = out.command.throttle;
    cmd.swashplate = out.command.swashplate;
    cmd.articulation = out.command.articulation;
    cmd.speed_setpoint = out.command.speed_setpoint;
    world.setDriveCommand(cmd);

    const control::NavState state = out.status.state;
    r.distance = truth.drive.distance;
    r.duration = t - t0;
    if (state == control::NavState::kFinished || state == control::NavState::kFault ||
        state == control::NavState::kIdle || t - t0 >= opt.timeout) {
      r.finished = state == control::NavState::kFinished;
      r.final_state = control::navStateName(state);
      r.message = state == control::NavState::kFollowing
                      ? "timeout after " + fmt(opt.timeout, 1) + " s"
                      : out.status.message;
      break;
    }
    world.advance(period);
  }
  r.table = segmentTable(r.samples, *path);
  r.pose_error = computeStats(pose_errors);
  r.fisheye = fisheye_view != nullptr;
  if (r.fisheye_stats.estimates > 0) r.fisheye_stats.error_rms = std::sqrt(fisheye_sum2 / r.fisheye_stats.estimates);
  if (localizer)
    for (int i = 0; i < 2; ++i) r.fisheye_stats.imu_yaw_offset[i] = localizer->filter().imuYawOffset(i);
  r.wall_seconds = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  return r;
}

}  // namespace eval
}  // namespace cotton_rover
