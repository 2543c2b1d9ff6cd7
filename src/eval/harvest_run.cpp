// The whole harvest in lock-step (see harvest_run.h).
#include "cotton_rover/eval/harvest_run.h"

#include "cotton_rover/control/field_path.h"
#include "cotton_rover/eval/navigation_run.h"
#include "cotton_rover/perception/nms.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <ctime>
#include <deque>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <tuple>
#include <stdexcept>

namespace cotton_rover {
namespace eval {

namespace {

/// A frame's tracked bolls, waiting for their delivery time.
struct PendingFrame {
  double deliver = 0.0;
  double stamp = 0.0;
  std::vector<task::BollTarget> bolls;
  task::ManipulatorPose pose;  ///< odom -> manipulator_link at the capture
};

void applyNavigation(const task::NavigationRequest& r, control::Navigator& nav,
                     const std::shared_ptr<const control::Path>& path) {
  switch (r.command) {
    case task::NavigationRequest::kFollow:
      if (!nav.path()) nav.setPath(path);
      nav.follow(r.max_speed);
      break;
    case task::NavigationRequest::kPause: nav.pause(); break;
    case task::NavigationRequest::kResume: nav.resume(r.max_speed); break;
    case task::NavigationRequest::kCreep: nav.creep(r.creep_distance, r.max_speed); break;
    case task::NavigationRequest::kStop: nav.stop(); break;
  }
}

sim::ManipulatorCommandInput toSim(const task::ManipulatorCommandOut& c) {
  sim::ManipulatorCommandInput in;
  in.action = c.action;
  in.horizontal_steps = c.horizontal_steps;
  in.horizontal_direction = c.horizontal_direction;
  in.vertical_steps = c.vertical_steps;
  in.vertical_direction = c.vertical_direction;
  in.max_speed = c.max_speed;
  in.vacuum = c.vacuum;
  in.brush = c.brush;
  return in;
}

}  // namespace

std::vector<perception::Detection> truthDetections(const sim::StereoFrame& frame, double min_visible) {
  std::vector<perception::Detection> out;
  for (const sim::BollLabel& l : frame.left_labels) {
    if (l.state != sim::BollState::kOpen || !(l.visible_fraction >= min_visible)) continue;
    perception::Detection d;
    d.box = l.box;
    d.confidence = static_cast<float>(std::min(1.0, l.visible_fraction));
    d.class_id = 0;
    out.push_back(d);
  }
  // Best first, like the detector's output.
  std::stable_sort(out.begin(), out.end(), [](const perception::Detection& a, const perception::Detection& b) {
    return a.confidence > b.confidence;
  });
  return out;
}

ReachEnvelope reachEnvelopeFor(const sim::WorldParams& world, const task::HarvestParams& harvest) {
  ReachEnvelope reach;
  reach.base_y = world.manipulator.base_position[1];
  reach.base_z = world.manipulator.base_position[2];
  reach.horizontal_reach = harvest.horizontal_reach;
  reach.vertical_travel = std::min(harvest.vertical_max, world.manipulator.vertical.travel);
  return reach;
}

control::Path harvestPathForScenario(const sim::WorldParams& world, const control::NavigationConfig& nav,
                                     double lead_in) {
  control::FieldDescription f = fieldFromScenario(world, nav);
  f.origin_x -= lead_in * std::cos(f.heading);
  f.origin_y -= lead_in * std::sin(f.heading);
  f.row_length += lead_in;
  control::Path path = control::generateFieldPath(f, nav.navigator.geometry, nav.navigator.path.curvature_window);
  path.metadata["source"] = "the scenario's rows with a " + std::to_string(lead_in) + " m lead-in (evaluate_harvest)";
  return path;
}

ReachCauses reachCauses(const sim::Field& field, const std::vector<sim::BollState>& start,
                        const ReachEnvelope& reach, const std::map<uint32_t, std::set<uint32_t>>& tracks_at,
                        const std::set<uint32_t>& attempted, const std::map<uint32_t, std::string>& skipped,
                        double match_radius) {
  ReachCauses c;
  c.match_radius = match_radius;
  const std::set<uint32_t> none;
  for (const BollFate& f : bollFates(field, start, 0, reach)) {
    if (f.start != sim::BollState::kOpen) continue;
    if (f.end == sim::BollState::kPicked || f.end == sim::BollState::kReached || f.end == sim::BollState::kDropped)
      continue;
    ++c.never_reached;
    const auto it = tracks_at.find(f.id);
    const std::set<uint32_t>& ids = it != tracks_at.end() ? it->second : none;
    auto any = [&](const std::set<uint32_t>& s) {
      for (uint32_t id : ids)
        if (s.count(id)) return true;
      return false;
    };
    // The last skip message of its tracks: harvest_states words them "... m behind",
    // "... beyond the path's end", "path finished ...", harvest.cpp "... out of reach ...".
    std::string skip;
    for (uint32_t id : ids)
      if (const auto it = skipped.find(id); it != skipped.end()) skip = it->second;
    const bool behind = skip.find(" behind") != std::string::npos;
    const bool path_end = skip.find("path") != std::string::npos;
    UnreachedBoll u;
    u.id = f.id;
    u.arm = envelopePosition(field, 0, f.position, reach);
    u.skip_reason = skip;
    if (!f.reachable) ++c.outside_workspace, u.cause = "outside the workspace";
    else if (ids.empty()) ++c.never_detected, u.cause = "never tracked";
    else if (any(attempted)) ++c.attempted_missed, u.cause = "picked at, not engaged";
    else if (behind) ++c.skipped_behind, u.cause = "skipped behind";
    else if (path_end) ++c.skipped_path_end, u.cause = "skipped at the path's end";
    else if (!skip.empty()) ++c.skipped_out_of_reach, u.cause = "judged out of reach";
    else ++c.detected_not_attempted, u.cause = "tracked, not picked at";
    c.bolls.push_back(u);
  }
  return c;
}

double BollSightings::medianError() const {
  if (errors.empty()) return std::numeric_limits<double>::infinity();
  std::vector<double> e = errors;
  std::nth_element(e.begin(), e.begin() + static_cast<long>(e.size() / 2), e.end());
  return e[e.size() / 2];
}

std::string BollSightings::mainFailure() const {
  std::string best;
  int n = 0;
  for (const auto& [reason, count] : stereo_failures)
    if (count > n) best = reason, n = count;
  return best;
}

void tallySightings(const std::vector<sim::BollLabel>& labels, const perception::FrameResult& result,
                    const std::map<uint32_t, Eigen::Vector3d>& truth_in_odom,
                    std::map<uint32_t, BollSightings>& sightings) {
  for (const sim::BollLabel& l : labels) {
    if (l.state != sim::BollState::kOpen) continue;
    const auto truth = truth_in_odom.find(l.boll_id);
    if (truth == truth_in_odom.end()) continue;
    BollSightings& s = sightings[l.boll_id];
    s.max_visible = std::max(s.max_visible, l.visible_fraction);
    if (!(l.visible_fraction >= 0.3)) continue;
    ++s.in_view;
    const perception::BollResult* best = nullptr;
    double best_iou = 0.0;
    for (const perception::BollResult& b : result.bolls) {
      const double iou = perception::iou(b.box, l.box);
      if (iou > best_iou) best = &b, best_iou = iou;
    }
    if (!best || best_iou < 0.5) continue;
    ++s.detected;
    if (!best->stereo_valid) {
      ++s.stereo_failures[best->stereo_reason.empty() ? "invalid" : best->stereo_reason];
      continue;
    }
    ++s.located;
    s.errors.push_back((best->position_odom - truth->second).norm());
    s.tracked += best->track_id != 0;
  }
}

std::string formatUnreachedBolls(const ReachCauses& c) {
  std::string out;
  char buf[600];
  for (const UnreachedBoll& u : c.bolls) {
    const BollSightings& s = u.sightings;
    char located[80] = "";
    if (s.located > 0) std::snprintf(located, sizeof located, " (median error %.0f mm)", 1e3 * s.medianError());
    const std::string failure = s.mainFailure();
    std::snprintf(buf, sizeof buf,
                  "  boll %u: %s; along %.3f m, h %.3f m, height %.3f m; in view in %d left frames (max "
                  "visible %.2f), boxed in %d, located by stereo in %d%s, on a track in %d%s%s; nearest track "
                  "%.3f m%s%s\n",
                  u.id, u.cause.c_str(), u.arm.x(), u.arm.y(), u.arm.z(), s.in_view, s.max_visible, s.detected,
                  s.located, located, s.tracked, failure.empty() ? "" : "; stereo mostly: ", failure.c_str(),
                  u.nearest_track, u.skip_reason.empty() ? "" : "; ", u.skip_reason.c_str());
    out += buf;
  }
  return out;
}

std::string formatReachCauses(const ReachCauses& c, int present) {
  char view[120] = "";
  if (c.never_in_view >= 0)
    std::snprintf(view, sizeof view, "; %d of them never in view, visible < 0.3 in every left frame", c.never_in_view);
  char buf[800];
  std::snprintf(buf, sizeof buf,
                "Never reached: %d of %d present bolls: %d outside the workspace, %d never tracked by stereo "
                "(no track within %.0f mm%s), %d picked at but never engaged by the nozzle, %d passed and "
                "skipped as too far behind, %d skipped at the path's end, %d judged out of the arm's reach "
                "by the task, %d tracked but never picked at\n",
                c.never_reached, present, c.outside_workspace, c.never_detected, 1e3 * c.match_radius, view,
                c.attempted_missed, c.skipped_behind, c.skipped_path_end, c.skipped_out_of_reach,
                c.detected_not_attempted);
  return buf;
}

HarvestRunResult runHarvest(const sim::WorldParams& world_params, const control::NavigationConfig& nav,
                            std::shared_ptr<const control::Path> path,
                            const perception::BollPerceptionParams& perception_params,
                            const task::HarvestParams& harvest_params, const ReachEnvelope& reach,
                            const HarvestRunOptions& opt) {
  const auto nav_errors = nav.validate();
  if (!nav_errors.empty())
    throw std::invalid_argument("bad navigation parameters:\n" + common::joinErrors(nav_errors));
  if (!path) throw std::invalid_argument("no path");
  const std::clock_t cpu0 = std::clock();

  sim::WorldParams wp = world_params;
  wp.camera.enabled = true;
  // The detector finds the bolls; with truth_detections the renderer's boxes replace it.
  wp.camera.labels = opt.truth_detections || opt.label_frames;
  sim::World world(wp);
  control::Navigator navigator(nav.navigator);
  const auto path_errors = navigator.setPath(path);
  if (!path_errors.empty())
    throw std::invalid_argument("the navigator refuses the path:\n" + common::joinErrors(path_errors));
  std::unique_ptr<perception::BollPerception> perception_ptr =
      opt.truth_detections
          ? std::make_unique<perception::BollPerception>(perception_params, nullptr)
          : std::make_unique<perception::BollPerception>(perception_params);
  perception::BollPerception& perception = *perception_ptr;
  task::HarvestMachine machine(harvest_params);

  task::ManipulatorAxes axes;
  axes.horizontal_steps_per_metre = wp.manipulator.horizontal.stepsPerMetre();
  axes.vertical_steps_per_metre = wp.manipulator.vertical.stepsPerMetre();
  axes.horizontal_travel = wp.manipulator.horizontal.travel;
  axes.vertical_travel = wp.manipulator.vertical.travel;
  task::ManipulatorCommander commander(axes);

  // Fixed mounts: left optical frame and manipulator_link in base_link.
  const Eigen::Isometry3d base_from_left = sim::opticalInBase(wp.camera, false);
  Eigen::Isometry3d base_from_manip = Eigen::Isometry3d::Identity();
  base_from_manip.translation() = Eigen::Vector3d(wp.manipulator.base_position[0], wp.manipulator.base_position[1],
                                                  wp.manipulator.base_position[2]);
  const Eigen::Isometry3d manip_from_left = base_from_manip.inverse() * base_from_left;
  const sim::CameraInfo li = sim::makeCameraInfo(wp.camera, false);
  const sim::CameraInfo ri = sim::makeCameraInfo(wp.camera, true);
  const perception::StereoCamera cam =
      perception::StereoCamera::fromCameraInfo(li.K.data(), ri.P.data(), li.width, li.height);

  std::vector<sim::BollState> start_states;
  for (const auto& b : world.field().bolls()) start_states.push_back(b.state);
  // For the reach causes: the track ids seen at each boll, the ids picked at and skipped.
  std::map<uint32_t, std::set<uint32_t>> tracks_at;  // boll id -> track ids
  std::set<uint32_t> attempted_ids;
  std::map<uint32_t, std::string> skip_reason;               // track id -> last skip message
  std::vector<double> nearest_track(world.field().bolls().size(),  // per boll: closest track [m]
                                    std::numeric_limits<double>::infinity());
  std::map<uint32_t, BollSightings> sightings;               // boll id -> what perception made of it
  std::map<uint32_t, Eigen::Vector3d> open_at;               // open boll id -> true centre (map = odom here)
  for (size_t i = 0; i < world.field().bolls().size(); ++i)
    if (start_states[i] == sim::BollState::kOpen) open_at[world.field().bolls()[i].id] = world.field().bolls()[i].position;

  std::mt19937_64 rng(opt.noise_seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double period = 1.0 / nav.update_rate;
  // Localisation in the loop: the filters run from power-up and the rover waits, standing, for the
  // first fused fix, as the navigation node waits for its pose.
  std::unique_ptr<localization::SimLocalizer> localizer;
  if (opt.localization)
    localizer = startLocalizer(world, wp, *opt.localization, opt.wheel_odometry, period, opt.localization_warmup);
  common::Pose2D estimate;    // the global filter's last good pose
  double pose_time = world.time();
  std::vector<double> steering_errors;
  const double t0 = world.time();
  PathErrorTracker tracker(path, nav.navigator.pursuit.acquire_heading);
  std::vector<ErrorSample> samples;
  double max_along = 0.0;  // distance covered: the farthest point reached along the row
  HarvestRunResult r;

  sim::DriveControllerStatus drive;
  bool have_drive = false;
  sim::ManipulatorControllerStatus manip;
  bool have_manip = false;
  task::NavigationInput nav_in;
  std::deque<PendingFrame> pending;
  task::HarvestInputs in;
  double perception_seconds = 0.0;
  machine.start();

  if (opt.observer) opt.observer->onStart(world, *path);
  std::vector<perception::FrameResult> frame_results;
  std::vector<double> frame_seconds;
  while (true) {
    const double t = world.time();
    const sim::RoverTruth truth = world.truth();
    const std::vector<sim::ImuSample> imu = world.drainImu();
    const std::vector<sim::GpsSample> gps = world.drainGps();
    const std::vector<sim::DriveControllerStatus> drive_statuses = world.drainDriveStatus();
    for (const auto& s : drive_statuses) {
      drive = s;
      have_drive = true;
    }
    const std::vector<sim::ManipulatorControllerStatus> manip_statuses = world.drainManipulatorStatus();
    for (const auto& s : manip_statuses) {
      manip = s;
      have_manip = true;
    }
    {
      std::vector<sim::PickEvent> picks = world.drainPickEvents();
      r.pick_events += static_cast<int>(picks.size());
      if (opt.keep_log) r.sim_picks.insert(r.sim_picks.end(), picks.begin(), picks.end());
    }

    // The pose: the filters' estimates (localisation in the loop) or the true one.  The tracker
    // works in odom; the truth (map) is compared with its positions through map->odom.
    Eigen::Isometry3d odom_from_base = truth.base_in_map;
    Eigen::Isometry3d map_from_odom = Eigen::Isometry3d::Identity();
    if (localizer) {
      localizer->add(imu, gps, drive_statuses);
      Eigen::Vector3d est;
      if (localizer->pose(t, est)) {  // predicts both filters to t
        estimate.x = est.x();
        estimate.y = est.y();
        estimate.yaw = est.z();
        pose_time = t;
      }
      odom_from_base = localizer->filter().odomToBase();
      map_from_odom = localizer->filter().mapToOdom();
    }
    // Perception on every new frame, with the (optionally noisy) pose of the rover at capture.
    const std::vector<sim::StereoFrame> frames = world.drainCameraFrames();
    frame_results.clear();
    frame_seconds.clear();
    std::map<uint32_t, Eigen::Vector3d> open_in_odom;  // with localisation: the truth in the tracker's frame
    if (localizer && !frames.empty()) {
      const Eigen::Isometry3d odom_from_map = map_from_odom.inverse();
      for (const auto& [id, at] : open_at) open_in_odom[id] = odom_from_map * at;
    }
    const std::map<uint32_t, Eigen::Vector3d>& truth_in_odom = localizer ? open_in_odom : open_at;
    for (const sim::StereoFrame& f : frames) {
      Eigen::Isometry3d odom_from_frame_base = odom_from_base;
      if (!localizer && opt.pose_noise > 0.0)
        odom_from_frame_base.translation() += opt.pose_noise * Eigen::Vector3d(gauss(rng), gauss(rng), 0.0);
      if (!odom_from_frame_base.matrix().allFinite()) {
        ++r.frames_without_pose;  // the node drops a frame without a transform the same way
        continue;
      }
      const double stamp = f.stamp_ns * 1e-9;
      const auto c0 = std::chrono::steady_clock::now();
      const Eigen::Isometry3d odom_from_left = odom_from_frame_base * base_from_left;
      const perception::FrameResult fr =
          opt.truth_detections
              ? perception.processDetections(stamp, truthDetections(f, opt.truth_min_visible), f.left, f.right, cam,
                                             odom_from_left, manip_from_left)
              : perception.process(stamp, f.left, f.right, cam, odom_from_left, manip_from_left);
      const double cpu = std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
      perception_seconds += cpu;
      ++r.frames;
      if (opt.observer) {
        frame_results.push_back(fr);
        frame_seconds.push_back(cpu);
      }
      tallySightings(f.left_labels, fr, truth_in_odom, sightings);
      for (const perception::BollResult& b : fr.bolls) {
        if (!b.triangulated) continue;
        ++r.motion_boxes;
        double nearest = std::numeric_limits<double>::infinity();  // to the nearest boll open at the start
        for (const auto& [id, at] : truth_in_odom) nearest = std::min(nearest, (at - b.position_odom).norm());
        r.motion_phantoms += !(nearest <= r.reach_causes.match_radius);
        const double edges[] = {0.02, 0.05, 0.10, 0.20};
        ++r.motion_error_bins[std::upper_bound(std::begin(edges), std::end(edges), nearest) - std::begin(edges)];
      }
      if (!fr.ok) continue;
      PendingFrame p;
      p.stamp = stamp;
      p.pose.valid = true;
      p.pose.odom_from_manipulator = odom_from_frame_base * base_from_manip;
      p.deliver = stamp + opt.detection_latency;
      const double match = r.reach_causes.match_radius;
      for (const auto& b : fr.bolls) {
        if (!b.stereo_valid || b.track_id == 0) continue;
        const auto& bolls = world.field().bolls();
        for (size_t i = 0; i < bolls.size(); ++i) {
          if (start_states[i] != sim::BollState::kOpen) continue;
          const double d = (bolls[i].position - map_from_odom * b.position_odom).norm();
          if (d <= match) tracks_at[bolls[i].id].insert(b.track_id);
          nearest_track[i] = std::min(nearest_track[i], d);
        }
        task::BollTarget target;
        target.id = b.track_id;
        target.position = b.position_target;
        target.times_seen = b.times_seen;
        p.bolls.push_back(target);
      }
      pending.push_back(std::move(p));
    }
    while (!pending.empty() && pending.front().deliver <= t + 1e-9) {
      in.bolls = std::move(pending.front().bolls);
      in.bolls_stamp = pending.front().stamp;
      in.bolls_pose = pending.front().pose;
      pending.pop_front();
    }

    // Steering on the global filter's pose, or on the (noisy) true one.
    control::NavigatorInput ni;
    ni.time = t;
    ni.pose = localizer ? estimate : truth.drive.front;  // the last good estimate: the navigator judges its age
    if (!localizer && opt.pose_noise > 0.0) {
      ni.pose.x += opt.pose_noise * gauss(rng);
      ni.pose.y += opt.pose_noise * gauss(rng);
    }
    ni.pose_time = localizer ? pose_time : t;
    if (localizer)
      steering_errors.push_back(std::hypot(ni.pose.x - truth.drive.front.x, ni.pose.y - truth.drive.front.y));
    if (have_drive) {
      ni.speed = drive.speed;
      ni.odometer = nav.encoder.odometer(drive.encoder_left_ticks, drive.encoder_right_ticks);
      ni.articulation = drive.articulation;
      ni.drive_target = drive.articulation_target;
      ni.drive_ok = (drive.faults & ~static_cast<uint16_t>(sim::kDriveFaultWatchdog)) == 0;
    }
    const control::NavigatorOutput nav_out = navigator.update(ni);
    nav_in.valid = true;
    nav_in.state = static_cast<task::NavState>(nav_out.status.state);
    nav_in.progress = nav_out.status.progress;
    nav_in.path_length = nav_out.status.path_length;
    nav_in.stamp = t;

    // The task.
    in.now = t;
    in.nav = nav_in;
    in.pose.odom_from_manipulator = odom_from_base * base_from_manip;  // the node's TF lookup
    in.pose.valid = in.pose.odom_from_manipulator.matrix().allFinite();
    if (have_manip) {
      in.manip.valid = true;
      in.manip.link_ok = true;
      // The watchdog bit is set until the first command arrives: not a fault of the arm.
      in.manip.faults = manip.faults & ~static_cast<uint16_t>(sim::kManipFaultWatchdog);
      in.manip.homed = manip.homed;
      in.manip.busy = manip.busy;
      in.manip.horizontal = manip.horizontal_position;
      in.manip.vertical = manip.vertical_position;
      in.manip.vacuum = manip.vacuum;
      in.manip.brush = manip.brush;
      in.manip.hose_count = manip.hose_count;
      in.manip.stamp = manip.stamp_ns * 1e-9;
    }
    const task::HarvestOutputs out = machine.update(in);
    if (out.nav) applyNavigation(*out.nav, navigator, path);
    const task::ManipulatorCommandOut manip_cmd =
        commander.command(out.manip, manip.horizontal_position_steps, manip.vertical_position_steps, manip.busy);
    world.setManipulatorCommand(toSim(manip_cmd));
    for (const auto& e : out.events) {
      if (e.type == task::HarvestEvent::kPickStarted) attempted_ids.insert(e.boll_id);
      if (e.type == task::HarvestEvent::kBollSkipped) {
        skip_reason[e.boll_id] = e.text;
      }
    }
    if (opt.keep_log) r.events.insert(r.events.end(), out.events.begin(), out.events.end());

    // The drive command of this step (after the task's navigation command took effect next step).
    sim::DriveCommandInput cmd;
    cmd.enable = nav_out.command.enable;
    cmd.throttle = nav_out.command.throttle;
    cmd.swashplate = nav_out.command.swashplate;
    cmd.articulation = nav_out.command.articulation;
    cmd.speed_setpoint = nav_out.command.speed_setpoint;
    world.setDriveCommand(cmd);

    ErrorSample e;
    if (tracker.add(t - t0, truth.drive.front, e) == PathErrorTracker::Where::kOnPath) {
      samples.push_back(e);
    }
    const Eigen::Vector2d rel =
        Eigen::Vector2d(truth.drive.front.x, truth.drive.front.y) - world.field().rowStart(0);
    max_along = std::max(max_along, rel.dot(world.field().rowDirection()));

    r.status = out.status;
    r.duration = t - t0;
    const std::string state = machine.activeState();
    const bool ended = out.status.state.rfind("FINISHED", 0) == 0 || out.status.state.rfind("FAULT", 0) == 0 ||
                       (!out.status.running && t - t0 > 1.0);
    const bool last = ended || t - t0 >= opt.timeout;
    if (opt.observer) {
      HarvestRunStep step;
      step.time = t;
      step.elapsed = t - t0;
      step.truth = &truth;
      step.imu = &imu;
      step.gps = &gps;
      step.drive = &drive_statuses;
      step.manipulator = &manip_statuses;
      step.frames = &frames;
      step.frame_results = &frame_results;
      step.frame_seconds = &frame_seconds;
      step.navigation = &nav_out;
      step.harvest = &out;
      step.manipulator_command = &manip_cmd;
      step.field = &world.field();
      step.last = last;
      opt.observer->onStep(step);
    }
    if (last) {
      r.final_state = out.status.state;
      r.finished = out.status.state.rfind("FINISHED", 0) == 0;
      r.message = r.finished ? "finished" : (ended ? out.status.fault : "timeout after " + std::to_string(opt.timeout) + " s");
      r.picking = pickingTable(bollFates(world.field(), start_states, 0, reach), wp.pick,
                               harvest_params.max_attempts, t - t0, max_along);
      r.reach_causes = reachCauses(world.field(), start_states, reach, tracks_at, attempted_ids, skip_reason,
                                   r.reach_causes.match_radius);
      std::map<uint32_t, size_t> index_of;  // boll id -> index in the field's bolls
      for (size_t i = 0; i < world.field().bolls().size(); ++i) index_of[world.field().bolls()[i].id] = i;
      for (UnreachedBoll& u : r.reach_causes.bolls) {
        if (const auto it = index_of.find(u.id); it != index_of.end()) u.nearest_track = nearest_track[it->second];
        if (const auto it = sightings.find(u.id); it != sightings.end()) u.sightings = it->second;
      }
      if (wp.camera.labels) {
        r.reach_causes.never_in_view = 0;
        for (const UnreachedBoll& u : r.reach_causes.bolls)
          r.reach_causes.never_in_view += u.cause == "never tracked" && u.sightings.in_view == 0;
      }
      break;
    }
    world.advance(period);
  }
  r.navigation = segmentTable(samples, *path);
  r.localization = localizer != nullptr;
  r.steering_pose_error = computeStats(steering_errors);
  r.log = machine.transitionLog();
  r.transitions = static_cast<int>(r.log.size());
  if (!opt.keep_log) r.log.clear();
  r.perception_ms = r.frames > 0 ? 1e3 * perception_seconds / r.frames : 0.0;
  r.wall_seconds = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  return r;
}

}  // namespace eval
}  // namespace cotton_rover
