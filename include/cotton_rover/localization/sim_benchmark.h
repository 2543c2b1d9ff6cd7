#pragma once
/// @file sim_benchmark.h
/// The localisation cores against the field simulator's ground truth (ROS-free; links the
/// simulator, the steering core and the localisation library).  A run is recorded once — the
/// rover driven along the field path by the steering core on the *true* pose (so the drive does
/// not depend on the filter under test), or by a scripted command sequence — and its sensor
/// stream (both IMUs, GPS, wheel odometry from common::WheelOdometry on the drive status) is
/// then replayed in stamp order through DualFilter as often as needed: with and without a GPS
/// outage, with the parameter filter on and off, and timed.  benchmark_localization and
/// test_localization_sim use it.

#include <Eigen/Geometry>

#include <string>
#include <vector>

#include "cotton_rover/common/wheel_odometry.h"
#include "cotton_rover/localization/dual_filter.h"
#include "cotton_rover/localization/sim_inputs.h"
#include "cotton_rover/sim/world.h"

namespace cotton_rover {
namespace localization {

/// One step of a scripted drive: hold this command for `duration` seconds.
struct ScriptedCommand {
  double duration = 1.0;      ///< [s]
  double throttle = 1.0;      ///< 0..1
  double swashplate = 0.0;    ///< -1..1
  double articulation = 0.0;  ///< target [rad]
};

/// How to drive the simulated rover.
struct DriveOptions {
  /// Empty: follow the scenario's rows (control::generateFieldPath over the scenario's field,
  /// first turn to the right as the simulator lays the rows out) with the steering core on the
  /// true pose until the path is finished or `max_duration`.
  std::vector<ScriptedCommand> script;
  double max_duration = 300.0;  ///< [s] sim time
  double max_speed = 0.0;       ///< navigator speed limit [m/s]; 0 = its configured profile
  double command_rate = 20.0;   ///< [Hz]
};


/// Ground truth of base_link at one instant.
struct SimTruth {
  double stamp = 0.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< map (ENU at the field origin) [m]
  double yaw = 0.0;
  std::string ground_zone;
  bool rtk_fixed = true;  ///< the simulator's fix mode at this instant is RTK fixed
};

/// A recorded simulator run.
struct SimRecording {
  std::vector<SimInput> inputs;  ///< sorted by stamp (stable)
  std::vector<SimTruth> truth;   ///< at `truth_rate`
  double latitude = 0.0, longitude = 0.0, altitude = 0.0;  ///< map origin (scenario field)
  Eigen::Isometry3d base_T_imu0 = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d base_T_imu1 = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d base_T_gps = Eigen::Isometry3d::Identity();
  double duration = 0.0;     ///< [s] sim time
  double sim_cpu_seconds = 0.0;
  bool path_finished = false;
};

/// Simulate and record.  `truth_rate` [Hz].  Throws std::invalid_argument on bad parameters.
SimRecording recordSimRun(const sim::WorldParams& world, const common::WheelOdometryParams& odom,
                          const DriveOptions& drive, double truth_rate = 50.0);

/// What to do when replaying.
struct ReplayOptions {
  double outage_start = -1.0;   ///< GPS fixes in [start, start + length) are dropped; < 0 none
  double outage_length = 10.0;  ///< [s]
  double score_from = 5.0;      ///< errors are scored from this sim time on [s]
  double score_until = 1e300;   ///< ... up to this one [s]
  /// After an outage the global error is excluded from the RTK statistics for this long [s].
  double recovery = 5.0;
};

/// Errors of one replay (horizontal position of base_link; the global filter through
/// fusedGeodetic(), i.e. the map frame the navsat transform built, compared in the simulator's
/// map; the local filter aligned to the truth at its first scored instant).
struct ReplayResult {
  long messages = 0;
  double rtk_rms = 0.0, rtk_max = 0.0;  ///< global filter, RTK fixed, no outage/recovery [m]
  long rtk_samples = 0;
  double rtk_rms_3d = 0.0;              ///< the same in 3-D [m]
  double outage_max = 0.0;              ///< global filter inside the outage [m]
  double outage_end = 0.0;              ///< ... at its last instant [m]
  double local_drift = 0.0;             ///< local filter at the end of the scored span [m]
  double local_distance = 0.0;          ///< true distance travelled in the scored span [m]
  double final_scale = 1.0;             ///< parameter filter's odometry scale
  double final_gyro_bias_z[2] = {0.0, 0.0};
  long parameter_updates = 0;
  long accepted[kSensorCount] = {};
  long rejected[kSensorCount] = {};
  bool all_finite = true;
};

/// Replay a recording through a DualFilter (mounts from the recording) and score it.
ReplayResult replayRecording(const SimRecording& rec, const LocalizationParams& params,
                             const ReplayOptions& options = ReplayOptions());

/// Throughput: replay only, `repeat` times; CPU seconds per pass (process CPU time).
double timeReplay(const SimRecording& rec, const LocalizationParams& params, int repeat,
                  long* messages = nullptr);

/// First truth stamp >= `after` at which the rover is within `radius` of (x, y) in map; -1 if
/// never.
double firstTimeNear(const SimRecording& rec, double x, double y, double radius,
                     double after = 0.0);
/// First truth stamp >= `after` at which the rover is in ground zone `zone`; -1 if never.
double firstTimeInZone(const SimRecording& rec, const std::string& zone, double after = 0.0);

}  // namespace localization
}  // namespace cotton_rover
