#pragma once
/// @file harvest_run.h
/// The whole harvest in lock-step, faster than real time, no ROS: the simulator (sim::World)
/// renders the stereo pair at the camera rate, the perception core (detector, stereo, tracker)
/// turns each frame into tracked bolls in manipulator_link, the harvest state machine decides,
/// the navigator steers and creeps, and the manipulator commands go through the simulator's
/// controller model (steps + direction, as on the wire).  Figures come from the ground truth: the
/// paper's picking table (picking_table.h) and its navigation Table 2 (error_stats.h).
///
/// Pose for steering and tracking: with HarvestRunOptions::localization the dual EKF runs in the
/// loop on the simulator's IMUs, encoders and RTK fixes, as on the rover: the navigator steers on
/// the global filter's map pose, the tracker places bolls with the local filter's odom pose; without
/// it the simulator's true pose (optionally with Gaussian noise).  Detections reach the task a
/// fixed `detection_latency` after their capture (the ROS stack's is what the detector takes).
#include <array>
#include <cstdint>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "cotton_rover/control/navigator.h"
#include "cotton_rover/control/path.h"
#include "cotton_rover/eval/error_stats.h"
#include "cotton_rover/eval/picking_table.h"
#include "cotton_rover/common/wheel_odometry.h"
#include "cotton_rover/localization/dual_filter.h"
#include "cotton_rover/sim/picking.h"
#include "cotton_rover/perception/boll_perception.h"
#include "cotton_rover/sim/world.h"
#include "cotton_rover/task/harvest.h"
#include "cotton_rover/task/manipulator_commander.h"

namespace cotton_rover {
namespace eval {

/// What one lock-step step produced, handed to a HarvestRunObserver.  Every pointer is valid
/// during the call only; the vectors hold what the simulator produced since the previous step.
struct HarvestRunStep {
  double time = 0.0;                                   ///< simulator time [s]
  double elapsed = 0.0;                                ///< since the start of the harvest [s]
  const sim::RoverTruth* truth = nullptr;
  const std::vector<sim::ImuSample>* imu = nullptr;    ///< both IMUs (frame_id tells which)
  const std::vector<sim::GpsSample>* gps = nullptr;
  const std::vector<sim::DriveControllerStatus>* drive = nullptr;
  const std::vector<sim::ManipulatorControllerStatus>* manipulator = nullptr;
  /// Stereo frames captured, with the perception result and CPU time [s] of each (same order).
  const std::vector<sim::StereoFrame>* frames = nullptr;
  const std::vector<perception::FrameResult>* frame_results = nullptr;
  const std::vector<double>* frame_seconds = nullptr;
  const control::NavigatorOutput* navigation = nullptr;     ///< includes the drive command
  const task::HarvestOutputs* harvest = nullptr;            ///< status, events, navigation request
  const task::ManipulatorCommandOut* manipulator_command = nullptr;
  const sim::Field* field = nullptr;
  bool last = false;                                   ///< the run ends after this step
};

/// Sees a lock-step harvest as it runs (`evaluate harvest --record` writes it as a field bag).
class HarvestRunObserver {
 public:
  virtual ~HarvestRunObserver() = default;
  /// Once, before the first step, with the simulator as built and the path followed.
  virtual void onStart(const sim::World& world, const control::Path& path) = 0;
  virtual void onStep(const HarvestRunStep& step) = 0;
};

struct HarvestRunOptions {
  double timeout = 900.0;            ///< simulated time limit [s]
  double detection_latency = 0.1;    ///< capture to task [s] (inference + transport)
  double pose_noise = 0.0;           ///< std of the pose noise for steering and tracking [m] (true pose only)
  /// Localisation in the loop (the dual EKF over the simulator's sensors, localization::SimLocalizer):
  /// steer on the global filter's pose, track in the local filter's odom frame; null = the true pose.
  const localization::LocalizationParams* localization = nullptr;
  common::WheelOdometryParams wheel_odometry;  ///< /wheel_odom from the encoders, with `localization`
  double localization_warmup = 10.0;           ///< longest wait, standing, for the first fused fix [s]
  uint64_t noise_seed = 1;
  bool keep_log = true;              ///< keep the transition log and events
  /// Replace the detector by the renderer's labels (open bolls with visible_fraction >=
  /// truth_min_visible; stereo and tracker still run): fast runs for tuning the task.
  bool truth_detections = false;
  double truth_min_visible = 0.3;    ///< [0..1] with truth_detections
  /// Let the renderer label every frame (costs time), so that the unreached bolls' records say in
  /// how many frames each was in view.
  bool label_frames = false;
  HarvestRunObserver* observer = nullptr;  ///< sees every step (not owned; null = none)
};

/// What perception made of one boll over a run: the left frames in which the renderer shows it
/// (open, visible >= 0.3), and in how many of them a box found it, stereo placed that box and a
/// confirmed track took it (labels on: `--truth-detections` or `label_frames`).
struct BollSightings {
  int in_view = 0;           ///< left frames with the boll open and visible >= 0.3
  double max_visible = 0.0;  ///< its largest visible fraction in any left frame
  int detected = 0;          ///< of those, frames with a box overlapping its own (IoU >= 0.5)
  int located = 0;           ///< of those, the box's stereo position was valid
  int tracked = 0;           ///< of those, the position went to a confirmed track
  std::map<std::string, int> stereo_failures;  ///< stereo's reason -> frames, for the detected boxes
  std::vector<double> errors;                  ///< |stereo position - truth| of the located boxes [m]
  /// The median of `errors` (infinity when none).
  double medianError() const;
  /// The most frequent stereo failure ("" when none).
  std::string mainFailure() const;
};

/// Adds one frame to `sightings` (boll id -> tally): each open label of `labels` matched to the
/// result's box with the largest IoU; `truth_in_odom` = boll id -> its true centre in the frame of
/// the result's position_odom.  Labels of bolls not in `truth_in_odom` are skipped.
void tallySightings(const std::vector<sim::BollLabel>& labels, const perception::FrameResult& result,
                    const std::map<uint32_t, Eigen::Vector3d>& truth_in_odom,
                    std::map<uint32_t, BollSightings>& sightings);

/// One present boll the end-effector never reached, with what the run saw of it.
struct UnreachedBoll {
  uint32_t id = 0;
  std::string cause;  ///< outside the workspace | never tracked | picked at, not engaged | skipped behind |
                      ///< skipped at the path's end | judged out of reach | tracked, not picked at
  Eigen::Vector3d arm = Eigen::Vector3d::Zero();  ///< truth: along the row, axis position h, height above the arm [m]
  double nearest_track = std::numeric_limits<double>::infinity();  ///< closest stereo-valid track position [m]
  BollSightings sightings;     ///< what perception made of it (labels on; else all zero)
  std::string skip_reason;     ///< the machine's last "boll skipped" message on a track of it
};

/// Why the present bolls that the end-effector never reached were not (ground truth + the
/// machine's events): each such boll falls in the first class that applies.
struct ReachCauses {
  int never_reached = 0;           ///< present, never touched by the end-effector
  int outside_workspace = 0;       ///< outside the ReachEnvelope
  int never_detected = 0;          ///< no stereo-valid track came within match_radius of it
  /// Of never_detected, with labels on: never visible >= 0.3 in any left frame (no camera-guided
  /// rover could have found them from this camera); -1 when the run had no labels.
  int never_in_view = -1;
  int attempted_missed = 0;        ///< a pick started on a track of it, the nozzle never engaged it
  int skipped_behind = 0;          ///< the rover passed it: skipped as too far behind to creep back
  int skipped_path_end = 0;        ///< skipped beyond the path's end or once the path was finished
  int skipped_out_of_reach = 0;    ///< the machine judged a track of it out of the arm's reach
  int detected_not_attempted = 0;  ///< tracked, but never picked at (lost, too few sightings, path end)
  double match_radius = 0.05;      ///< a track this close to a boll (3-D, map) is of that boll [m]
  std::vector<UnreachedBoll> bolls;  ///< each of them (runHarvest fills in the nearest track and frames)
};

struct HarvestRunResult {
  bool finished = false;         ///< the machine reached FINISHED
  std::string final_state;       ///< its active state at the end
  std::string message;           ///< fault or timeout text
  PickingTable picking;          ///< ground truth
  task::HarvestStatus status;    ///< the machine's own counts at the end
  std::vector<SegmentStats> navigation;  ///< Table 2 of the true base_link
  double duration = 0.0;         ///< from start to the end [s]
  int frames = 0;                ///< stereo frames processed
  double perception_ms = 0.0;    ///< mean CPU time per frame of the perception core [ms]
  double wall_seconds = 0.0;     ///< CPU time of the whole run [s]
  int pick_events = 0;           ///< attempts resolved by the simulator
  int motion_boxes = 0;          ///< boxes placed from the camera's motion (BollResult::triangulated)
  int motion_phantoms = 0;       ///< of those, farther than the reach causes' match_radius from every boll open at the start
  /// Of motion_boxes, by the distance to the nearest boll open at the start: < 0.02, < 0.05, < 0.10, < 0.20 m, farther.
  std::array<int, 5> motion_error_bins{};
  ReachCauses reach_causes;      ///< why the bolls never reached were not
  bool localization = false;     ///< steered and tracked on the filters' estimates
  /// With localization: |steering pose - true base_link| [m] (x, y) over the steps.
  ErrorStats steering_pose_error;
  int frames_without_pose = 0;   ///< with localization: frames dropped for want of a finite odom pose
  int transitions = 0;
  std::vector<task::TransitionRecord> log;
  std::vector<task::HarvestEvent> events;
  /// The simulator's resolved pick attempts (with keep_log): the truth behind the machine's events.
  std::vector<sim::PickEvent> sim_picks;
};

/// The renderer's boxes of the open bolls of `frame` (left image) with visible_fraction >=
/// `min_visible`, as detections (confidence = visible fraction, best first).
std::vector<perception::Detection> truthDetections(const sim::StereoFrame& frame, double min_visible);

/// The workspace the picking table counts as reachable: the scenario's manipulator mount with the
/// harvest's horizontal reach and the shorter of its vertical limit and the axis' travel.
ReachEnvelope reachEnvelopeFor(const sim::WorldParams& world, const task::HarvestParams& harvest);

/// The scenario's rows as a path that starts `lead_in` [m] before the first row (the rover starts
/// on the row's extension; the harvest needs path progress, and room to creep back, from there).
control::Path harvestPathForScenario(const sim::WorldParams& world, const control::NavigationConfig& nav,
                                     double lead_in);

/// The causes for the present bolls of row 0 that were never reached: `tracks_at[id]` = track ids
/// seen within `match_radius` of the boll with that id; `attempted` = ids of the machine's
/// kPickStarted events; `skipped` = id -> text of its last kBollSkipped event (the text tells a boll
/// left behind, one past the path's end and one out of the arm's reach apart).
ReachCauses reachCauses(const sim::Field& field, const std::vector<sim::BollState>& start,
                        const ReachEnvelope& reach, const std::map<uint32_t, std::set<uint32_t>>& tracks_at,
                        const std::set<uint32_t>& attempted, const std::map<uint32_t, std::string>& skipped,
                        double match_radius);
/// One line for the report.
std::string formatReachCauses(const ReachCauses& c, int present);
/// One line per unreached boll (evaluate_harvest --log).
std::string formatUnreachedBolls(const ReachCauses& c);

/// Run a harvest of `path` on a world built from `world`.  Throws std::invalid_argument for bad
/// parameters and std::runtime_error when the model cannot be loaded.
HarvestRunResult runHarvest(const sim::WorldParams& world, const control::NavigationConfig& nav,
                            std::shared_ptr<const control::Path> path,
                            const perception::BollPerceptionParams& perception,
                            const task::HarvestParams& harvest, const ReachEnvelope& reach,
                            const HarvestRunOptions& options);

}  // namespace eval
}  // namespace cotton_rover
