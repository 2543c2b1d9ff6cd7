#pragma once
/// @file navigation_run.h
/// Controller + simulator in lock-step, faster than real time, no ROS: the navigation core
/// (control::Navigator) drives the simulated rover (sim::World) along a path, and the true
/// base_link's closest distance to the path is collected per control step for the paper's
/// Table 2 (error_stats.h).  Used by `evaluate_navigation`, its tests and the demo.
///
/// The path error is the paper's: the closest distance of the true base_link to the prescribed
/// path.  The closest point is tracked along the path (a window of 1 m behind and 3 m ahead of
/// the last one, as the controller does), so a rover swinging over the neighbouring row is
/// measured against the row it follows, not the one it is over; `global_error` is the distance
/// to any part of the path.  Steps before the rover reaches the path start (it starts on the
/// extension of the first row) and after the path end are not counted.
///
/// Each control period (1 / update_rate): drain the drive status (the latest one: encoder speed,
/// odometer = mean of both wheels' ticks, measured articulation, faults), read the pose, run
/// Navigator::update, send its DriveCommand to the world, advance the world by one period.  The
/// pose is the global filter's (RunOptions::localization: the dual EKF, navsat transform and
/// parameter filter over the simulator's IMUs, encoders and RTK-GPS, as on the rover) or the
/// ground truth (a tuning aid), optionally with Gaussian noise.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "cotton_rover/control/navigator.h"
#include "cotton_rover/control/path.h"
#include "cotton_rover/common/fisheye_model.h"
#include "cotton_rover/common/wheel_odometry.h"
#include "cotton_rover/eval/error_stats.h"
#include "cotton_rover/localization/dual_filter.h"
#include "cotton_rover/localization/sim_inputs.h"
#include "cotton_rover/perception/row_heading.h"
#include "cotton_rover/sim/fisheye_view.h"
#include "cotton_rover/sim/world.h"

namespace cotton_rover {
namespace eval {

/// Field description of the simulated rows (start, heading, spacing; row i lies to the right of
/// row 0 in the simulator) with the turn settings (radius, headland straight, point spacing) of
/// `nav.field`.
control::FieldDescription fieldFromScenario(const sim::WorldParams& world,
                                            const control::NavigationConfig& nav);

/// Serpentine path over the simulated rows (fieldFromScenario + generateFieldPath).  Throws
/// control::PathError when the turn radius is below r_min.
control::Path pathForScenario(const sim::WorldParams& world, const control::NavigationConfig& nav);

/// Why `path` does not fit the scenario (empty = it fits): its k-th row segment must lie on the
/// simulated row k (within `tolerance` [m]) and run its length, the row counts must agree, and the
/// start pose must be within `acquire_distance` of the path and aligned with its first segment.
std::vector<std::string> checkPathAgainstScenario(const control::Path& path,
                                                  const sim::WorldParams& world,
                                                  const control::NavigationConfig& nav,
                                                  double tolerance = 0.05);

/// The fisheye row heading in the loop (config/fisheye.yaml): the simulator's fisheye view from
/// the true pose, the row heading estimator on it, and the yaw it gives with the path's row
/// heading (control::rowYaw at the filter's pose) fused by the global filter as heading0.
struct FisheyeOptions {
  common::FisheyeCameraParams camera;
  sim::FisheyeViewParams view;
  perception::RowHeadingParams row_heading;
  double max_distance = 0.5;   ///< the filter's pose must be this close to a row segment [m]
  double end_margin = 0.0;     ///< ... and this far from its ends [m]

  template <class V>
  void visit(V& v) {
    v.group("camera", camera);
    v.group("view", view);
    v.group("row_heading", row_heading);
    v.number("max_distance", max_distance, 0.01, 10.0, "m", "largest pose distance to a row segment");
    v.number("end_margin", end_margin, 0.0, 100.0, "m", "no fusion this close to a row's ends");
  }
  std::vector<std::string> validate() const;
};

/// Options of one run.
struct RunOptions {
  double timeout = 900.0;         ///< give up after this much simulated time [s]
  double pose_noise = 0.0;        ///< std of the position noise on the pose fed to the navigator [m]
  double pose_noise_yaw = 0.0;    ///< std of the yaw noise [rad]
  uint64_t noise_seed = 1;        ///< seed of the pose noise
  double max_speed = 0.0;         ///< follow(max_speed); 0 = the configured cruise speed
  bool keep_trace = true;         ///< keep one TraceRow per control step
  /// Localisation in the loop: steer on the global filter's pose (localization::SimLocalizer
  /// with these parameters, the navsat datum at the scenario's origin); null = the true pose.
  const localization::LocalizationParams* localization = nullptr;
  common::WheelOdometryParams wheel_odometry;  ///< /wheel_odom from the encoders, with `localization`
  double localization_warmup = 10.0;  ///< longest wait for the first fused fix, standing [s]
  /// Fisheye row heading in the loop; null = off.  Needs `localization` with heading0 enabled.
  const FisheyeOptions* fisheye = nullptr;
  /// Called with each fisheye frame and its estimate (figures); may be empty.
  std::function<void(double, const cv::Mat&, const perception::RowHeading&)> fisheye_frame;
};

/// What the fisheye row heading did in a run.
struct FisheyeStats {
  long frames = 0;          ///< images rendered
  long estimates = 0;       ///< valid row directions
  long fused = 0;           ///< accepted by the global filter
  long rejected = 0;        ///< offered, not accepted (gate, not ready)
  double error_rms = 0.0;   ///< estimate - true relative direction, valid estimates [rad]
  double error_max = 0.0;   ///< [rad]
  double cpu_seconds = 0.0; ///< rendering + estimation
  double imu_yaw_offset[2] = {0.0, 0.0};  ///< learned IMU yaw offsets at the end [rad]
};

/// One control step, for CSV output and plots.
struct TraceRow {
  double time = 0.0;
  double x = 0.0, y = 0.0, yaw = 0.0;  ///< true base_link [m, rad]
  double articulation = 0.0;           ///< true [rad]
  double speed = 0.0;                  ///< true ground speed [m/s]
  double encoder_speed = 0.0;          ///< DriveStatus speed [m/s]
  double articulation_command = 0.0;   ///< [rad]
  double swashplate = 0.0;             ///< commanded [-1, 1]
  double speed_setpoint = 0.0;         ///< [m/s]
  double lookahead = 0.0;              ///< [m]
  double cross_track = 0.0;            ///< navigator's signed cross-track error [m]
  double error = 0.0;                  ///< true closest distance to the path (tracked window) [m]
  double global_error = 0.0;           ///< true closest distance to any part of the path [m]
  double pose_error = 0.0;             ///< |steering pose - true base_link|, horizontal [m]
  double yaw_error = 0.0;              ///< steering pose yaw - true yaw [rad]
  double along = 0.0;                  ///< true tracked arc length [m]
  int segment_index = 0;
  bool sampled = false;                ///< counted in the statistics
  bool gps_outage = false;             ///< no GPS fix can come at the true position
  std::string state;                   ///< navigator state
  std::string ground_zone;             ///< simulator ground zone ("" = default)
};

/// Result of one run.
struct RunResult {
  bool finished = false;          ///< navigator reached FINISHED
  std::string final_state;        ///< navigator state at the end
  std::string message;            ///< navigator message (fault reason, "end of path reached")
  double duration = 0.0;          ///< simulated time from follow to the end [s]
  double distance = 0.0;          ///< true distance driven by base_link [m]
  double encoder_distance = 0.0;  ///< odometer at the end [m]
  double path_length = 0.0;       ///< [m]
  size_t steps = 0;               ///< control steps
  size_t before_start = 0;        ///< steps not counted: rover not yet at the path start
  size_t after_end = 0;           ///< steps not counted: rover past the path end
  double wall_seconds = 0.0;      ///< CPU time of the run
  bool localization = false;      ///< steered on the global filter's pose
  ErrorStats pose_error;          ///< |steering pose - true base_link| over the counted steps [m]
  bool fisheye = false;           ///< the fisheye row heading was fused
  FisheyeStats fisheye_stats;
  std::vector<ErrorSample> samples;   ///< counted steps
  std::vector<SegmentStats> table;    ///< segmentTable(samples, path)
  std::vector<TraceRow> trace;
};

/// Localisation in the loop from power-up: the dual filter over `world`'s sensors
/// (localization::SimLocalizer), the world advanced by `period` [s] while the rover stands until
/// the first fused fix, as the navigation node waits for its pose; what else the world produced
/// meanwhile (frames, manipulator statuses, pick events) is dropped.  Throws std::runtime_error
/// when no fix is fused within `warmup` [s] of simulated time.
std::unique_ptr<localization::SimLocalizer> startLocalizer(sim::World& world, const sim::WorldParams& world_params,
                                                           const localization::LocalizationParams& params,
                                                           const common::WheelOdometryParams& odometry,
                                                           double period, double warmup);

/// Run the navigator on `path` in a world built from `world` until FINISHED, FAULT or the
/// timeout.  Throws std::invalid_argument for invalid parameters or a path the navigator refuses.
RunResult runNavigation(const sim::WorldParams& world, const control::NavigationConfig& nav,
                        std::shared_ptr<const control::Path> path, const RunOptions& options);

/// Stats of `label` in `table` (zeros when absent).
ErrorStats tableEntry(const std::vector<SegmentStats>& table, const std::string& label);

}  // namespace eval
}  // namespace cotton_rover
