#pragma once
/// @file harvest.h
/// The harvest behaviour: the paper's Algorithm 1 ("get an image, look for bolls; creep the
/// rover forward / back, move the arm up / down, pick, or keep following the path") on the
/// task state machine library (state_machine.h), made faster: several bolls per rover stop,
/// nearest-first, the arm pre-positioned while the rover creeps, suction kept on between picks,
/// a short standoff retract, picks verified in the background; with mode "crawl" (the shipped
/// default) the rover keeps moving and the arm picks each boll as it passes the nozzle
/// (harvest_crawl.cpp), stop and creep being the fallback.  ROS-free: the `harvest` node
/// converts messages into HarvestInputs, calls update() every tick and sends the outputs.
/// docs/harvest.md draws the machine and explains every parameter.
///
/// Frames and units: boll positions are in manipulator_link [m] (x forward along the row, y
/// left, z up; the nozzle is at (0, -h, v) for the horizontal axis h and the vertical axis v).
/// Time is passed in [s] (ROS time in the node); nothing reads a clock.

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "cotton_rover/common/params.h"
#include "cotton_rover/task/state_machine.h"

namespace cotton_rover {
namespace task {

/// Every tuning knob of the harvest behaviour (config/harvest.yaml).
struct HarvestParams {
  // Alignment and reach
  double along_tolerance = 0.015;     ///< |x| within this = level with the nozzle [m]
  double vertical_tolerance = 0.015;  ///< |v - z| within this = level [m]
  double horizontal_reach = 0.58;     ///< farthest boll h (0.60 m travel - margin) [m]
  double vertical_min = 0.0;          ///< lowest reachable nozzle height [m]
  double vertical_max = 1.85;         ///< highest reachable nozzle height [m]
  std::vector<double> pick_offset{0.0, 0.0, 0.0};  ///< added to a boll's position [m]
  // Candidates
  int min_times_seen = 2;             ///< a track must be seen this often before acting on it
  double candidate_max_age = 20.0;    ///< a boll not seen for this long is not a candidate [s]
  int max_attempts = 2;               ///< failed this often = never chased again
  // Rover
  double approach_distance = 0.30;    ///< following, pause once a candidate is this close ahead [m]
  double max_creep = 0.50;            ///< standing, creep to candidates up to this far ahead [m]
  double max_creep_back = 0.30;       ///< creep back to candidates up to this far behind [m]
  double cluster_window = 0.01;       ///< bolls within this along x share one stop [m]
  double creep_speed = 0.15;          ///< CREEP speed limit [m/s] (0 = navigation default)
  double creep_overhead = 0.5;        ///< a creep's cost beyond distance / creep_speed (choice of the next boll) [s]
  bool sweep_order = false;           ///< creep to the rearmost candidate first (none is left behind)
  bool stop_roll_allowance = false;   ///< after FOLLOW paused for a boll, widen max_creep_back by the roll
  double follow_speed = 0.30;         ///< FOLLOW / RESUME speed limit [m/s] (0 = default)
  // Crawl (mode "crawl": pick while the rover moves)
  std::string mode = "stop";          ///< stop (stop and creep to every boll) | crawl
  double crawl_lookahead = 0.60;      ///< the crawl plans the bolls this far ahead of the nozzle [m]
  double crawl_dwell_speed = 0.05;    ///< rover speed while the nozzle extends onto a boll and dwells [m/s]
  double crawl_min_speed = 0.03;      ///< a crawl slower than this stops the rover instead [m/s]
  double crawl_approach_time = 1.5;   ///< approach speed = dwell speed + distance to go / this [s]
  double crawl_stop_lag = 0.5;        ///< the rover covers speed x this while its speed settles [s]
  double crawl_engage_lead = 0.015;   ///< the nozzle should reach a boll this far before it passes [m]
  double crawl_latency = 0.10;        ///< command-to-motion delay of arm and status (timing the extension) [s]
  double crawl_cluster = 0.02;        ///< bolls within this along x of the frontmost: arm order by time [m]
  double crawl_fallback_behind = 0.10;  ///< a passed candidate this far behind: stop and creep back [m]
  bool crawl_retry_in_place = true;   ///< no hose count after a crawl's dwell: stop and try again at once
  double crawl_hose_wait = 0.25;      ///< after the dwell, wait this long for the hose count [s]
  // Rover motion between a frame and the pick
  bool motion_compensation = false;   ///< re-express each boll's last seen place in the manipulator frame now (odom)
  bool refresh_target = false;        ///< the boll worked on follows its newest place until the extension starts
  double retarget_distance = 0.0;     ///< re-aim the arm during extension and dwell beyond this [m]; 0 = off
  // Manipulator
  double manipulator_speed = 1.5;     ///< MOVE_TO speed limit [m/s]
  double manipulator_acceleration = 3.0;  ///< assumed belt acceleration (move-time estimates) [m/s^2]
  double position_tolerance = 0.005;  ///< an axis within this of its target has arrived [m]
  double standoff = 0.08;             ///< between picks the nozzle stays this short of its target [m]
  double clearance_window = 0.07;     ///< nozzle + boll radius: closer bolls are in the way [m]
  double retract_clear = 0.04;        ///< backed off this far from its boll, the nozzle lets the rover creep [m]
  std::string retract_policy = "standoff";  ///< standoff | home (h = 0 after every pick)
  double ready_height = 0.5;          ///< nozzle height while following [m]
  bool move_during_creep = true;      ///< pre-position the arm (at a clear standoff) while creeping
  // Picking
  double engage_distance = 0.07;      ///< the nozzle this close to the target engages the boll [m]
  double dwell_time = 0.55;           ///< time engaged with suction (sim picks after 0.5 s) [s]
  double vacuum_build_time = 0.8;     ///< vacuum on at least this long before a dwell ends [s]
  bool keep_vacuum_on = true;         ///< keep suction on while candidates remain near
  double vacuum_hold_distance = 0.30; ///< "near" for keep_vacuum_on, along x [m]
  bool brush = true;                  ///< run the brush roll while picking
  // Verification
  int verify_frames = 2;              ///< fresh frames without the boll = picked
  double verify_radius = 0.04;        ///< a detection this close to the picked boll = still there [m]
  double verify_delay = 0.0;          ///< frames must be stamped this long after the retract [s]
  bool verify_in_background = true;   ///< go on with the next boll while frames confirm the last
  double verify_view_half_length = 0.3;  ///< a boll's place is in view within this along x of the camera [m]
  double verify_timeout = 4.0;        ///< a pick the frames have not settled this long after the retract [s]
  // Pick evidence
  bool hose_sensor = true;            ///< the hose beam-break sensor is fitted: only it counts a boll picked
  double hose_grace = 0.6;            ///< hose counts this long after the retract still belong to the pick [s]
  bool retry_unseen = true;           ///< a boll neither in the hose nor seen is tried again (max_attempts)
  double hose_neighbour_radius = 0.10;  ///< a second count in one attempt: the nearest candidate this close went in [m]
  int hose_check_attempts = 6;        ///< this many bolls in a row gone without a hose count: warn (0 = off)
  // Timing, timeouts, safety
  double frame_settle = 0.0;          ///< after the rover stops, frames stamped this much later count [s]
  double frame_timeout = 1.5;         ///< LOOK waits at most this for a fresh frame [s]
  double move_timeout = 3.0;          ///< any arm move [s]
  double creep_timeout = 15.0;        ///< a CREEP until CREEP_DONE [s]
  double home_timeout = 40.0;         ///< HOME until homed [s]
  double pick_timeout = 8.0;          ///< the whole PICK (extend, dwell, retract, verify) [s]
  double pause_timeout = 5.0;         ///< PAUSE until the rover stands [s]
  double standstill_time = 0.3;       ///< the rover stands when its progress stayed ... [s]
  double standstill_tolerance = 0.005;  ///< ... within this for standstill_time [m]
  double nav_ack_timeout = 1.0;       ///< a navigation command shows in its status within this [s]
  double input_timeout = 0.5;         ///< manipulator / navigation status older than this = fault [s]
  double detection_timeout = 1.0;     ///< newest frame older than this while harvesting = fault [s]
  std::string fault_nav_command = "pause";  ///< pause | stop: navigation command on a fault
  bool always_home = false;           ///< home at every start, even when already homed

  template <class V>
  void visit(V& v) {
    v.number("along_tolerance", along_tolerance, 0.002, 0.2, "m",
             "a boll within this along x of the nozzle is level with it (paper: 'Yb = Ym')");
    v.number("vertical_tolerance", vertical_tolerance, 0.002, 0.2, "m",
             "the nozzle within this of the boll's height is level with it");
    v.number("horizontal_reach", horizontal_reach, 0.05, 0.60, "m",
             "farthest reachable boll across the row (0.60 m travel minus margin; paper: 0.37)");
    v.number("vertical_min", vertical_min, 0.0, 1.90, "m", "lowest reachable nozzle height");
    v.number("vertical_max", vertical_max, 0.0, 1.90, "m", "highest reachable nozzle height");
    v.numbers("pick_offset", pick_offset, 3, -0.2, 0.2, "m",
              "added to each boll position (manipulator_link x, y, z) to aim the nozzle");
    v.integer("min_times_seen", min_times_seen, 1, 100, "frames",
              "a track must be seen this often before the rover acts on it");
    v.number("candidate_max_age", candidate_max_age, 0.05, 600.0, "s",
             "a track not seen for this long is not a candidate");
    v.integer("max_attempts", max_attempts, 1, 10, "attempts",
              "a boll failed this often is never chased again");
    v.number("approach_distance", approach_distance, 0.0, 5.0, "m",
             "while following, pause once a candidate is this close ahead, then creep the rest");
    v.number("max_creep", max_creep, 0.0, 5.0, "m",
             "while standing, creep to a candidate up to this far ahead (else follow)");
    v.number("max_creep_back", max_creep_back, 0.0, 2.0, "m",
             "creep back to a candidate up to this far behind (farther: skipped)");
    v.number("cluster_window", cluster_window, 0.0, 0.2, "m",
             "candidates within this along x of the nearest share one stop (creep to their middle)");
    v.number("creep_overhead", creep_overhead, 0.0, 30.0, "s",
             "what a creep costs beyond distance / creep_speed (start, settle, fresh frame), to choose the "
             "next boll by time: arm travel, or the creep when longer");
    v.flag("sweep_order", sweep_order,
           "when no boll is level, creep to the rearmost candidate first (a sweep along the row: none is left "
           "behind once the rover moves on); false: the nearest by time");
    v.flag("stop_roll_allowance", stop_roll_allowance,
           "after FOLLOW paused for a boll, max_creep_back is widened by what the rover rolled while "
           "stopping, until the next creep or follow (a boll found as the nozzle passed it is not skipped "
           "as behind)");
    v.number("creep_speed", creep_speed, 0.0, 1.0, "m/s", "CREEP speed limit; 0 = navigation default");
    v.number("follow_speed", follow_speed, 0.0, 3.0, "m/s",
             "FOLLOW / RESUME speed limit while harvesting; 0 = navigation default");
    v.text("mode", mode, {"stop", "crawl"},
           "stop: the rover stops and creeps level with every boll (the paper's Algorithm 1); crawl: it "
           "keeps moving at a speed set from the bolls ahead and the arm picks them as they pass the nozzle "
           "(stop and creep back only for a boll the crawl missed)");
    v.number("crawl_lookahead", crawl_lookahead, 0.05, 5.0, "m",
             "crawl: bolls this far ahead of the nozzle are planned (speed, arm order); none: follow");
    v.number("crawl_dwell_speed", crawl_dwell_speed, 0.005, 0.3, "m/s",
             "crawl: rover speed while the nozzle extends onto a boll and dwells (the boll must stay within the "
             "nozzle's capture for the dwell)");
    v.number("crawl_min_speed", crawl_min_speed, 0.0, 0.3, "m/s",
             "crawl: a planned speed below this stops the rover (PAUSE) until the arm is ready");
    v.number("crawl_approach_time", crawl_approach_time, 0.1, 10.0, "s",
             "crawl: approach speed = crawl_dwell_speed + distance to the extension point / this");
    v.number("crawl_stop_lag", crawl_stop_lag, 0.0, 5.0, "s",
             "crawl: the rover still covers its speed x this while slowing (drive time constant); the approach "
             "counts it as covered");
    v.number("crawl_engage_lead", crawl_engage_lead, 0.0, 0.1, "m",
             "crawl: the nozzle should reach a boll while it is still this far ahead of the nozzle plane");
    v.number("crawl_latency", crawl_latency, 0.0, 1.0, "s",
             "crawl: delay from an arm command to motion, plus the status period (times the extension)");
    v.number("crawl_cluster", crawl_cluster, 0.0, 0.5, "m",
             "crawl: among the bolls within this along x of the frontmost, the arm takes the quickest to reach "
             "first");
    v.flag("crawl_retry_in_place", crawl_retry_in_place,
           "crawl: a boll not in the hose after its dwell is tried again at once, the rover standing, while it "
           "is still at the nozzle (up to max_attempts); false: the verification and the fallback decide");
    v.number("crawl_hose_wait", crawl_hose_wait, 0.0, 2.0, "s",
             "crawl: after the dwell, wait at most this for the hose count before trying again (transit time "
             "plus the status period)");
    v.flag("motion_compensation", motion_compensation,
           "each tick, re-express every candidate's last seen place (kept in odom) in manipulator_link through "
           "the local filter's odom->manipulator_link now, so the arm's targets follow the rover's motion across "
           "the row and in height between a frame and the pick (along the row the path progress does it); needs "
           "the pose inputs, without them the frame's place is used");
    v.flag("refresh_target", refresh_target,
           "the boll being worked on takes its newest place (frames, motion_compensation) every tick until its "
           "extension starts; false: the place it had when it was chosen");
    v.number("retarget_distance", retarget_distance, 0.0, 0.1, "m",
             "during the extension and the dwell the arm follows the aimed boll's place in odom seen through the "
             "pose now: a new MOVE_TO whenever it is this far from the arm's goal in h or v, issued once the arm "
             "stands at its last goal (needs the pose inputs); 0 = off, the arm holds the place it was sent to; "
             "else above position_tolerance");
    v.number("crawl_fallback_behind", crawl_fallback_behind, 0.0, 2.0, "m",
             "crawl: a candidate the crawl passed, this far behind the nozzle: stop and creep back to it "
             "(stop-and-creep fallback, up to max_creep_back)");
    v.number("manipulator_speed", manipulator_speed, 0.05, 1.5, "m/s", "MOVE_TO belt speed limit (paper: 1.5)");
    v.number("manipulator_acceleration", manipulator_acceleration, 0.1, 20.0, "m/s^2",
             "belt acceleration assumed for move-time estimates (nearest-first order)");
    v.number("position_tolerance", position_tolerance, 0.0005, 0.05, "m",
             "an axis within this of its target has arrived");
    v.number("standoff", standoff, 0.0, 0.6, "m",
             "the nozzle retracts to, and waits at, this depth short of its boll (other bolls: clearance_window); "
             "beyond engage_distance, so a retry engages afresh");
    v.number("clearance_window", clearance_window, 0.0, 1.0, "m",
             "nozzle radius (0.038) + boll radius (sim: 0.033): a boll closer than this to the nozzle's path "
             "(along x and in height) limits how deep the nozzle may be");
    v.number("retract_clear", retract_clear, 0.0, 0.6, "m",
             "once the retracting nozzle is this far back from its boll (past the boll's radius) the next "
             "step starts (a creep moves the rover while the retract finishes)");
    v.text("retract_policy", retract_policy, {"standoff", "home"},
           "after a pick retract to the standoff, or fully (h = 0) as the paper did");
    v.number("ready_height", ready_height, 0.0, 1.90, "m", "nozzle height while following");
    v.flag("move_during_creep", move_during_creep,
           "move the arm to the next boll's height (at a clear standoff) while the rover creeps");
    v.number("engage_distance", engage_distance, 0.0, 0.2, "m",
             "the nozzle centre this close to the boll centre engages it: the dwell starts (sim: 0.04 m to "
             "the surface of a 0.065 m boll = 0.0725 m)");
    v.number("dwell_time", dwell_time, 0.5, 10.0, "s",
             "time engaged with suction before retracting (the simulator pulls a boll in after 0.5 s)");
    v.number("vacuum_build_time", vacuum_build_time, 0.0, 10.0, "s",
             "the vacuum must have been on this long before a dwell ends (0.5 s time constant)");
    v.flag("keep_vacuum_on", keep_vacuum_on,
           "keep suction on between picks while candidates remain within vacuum_hold_distance");
    v.number("vacuum_hold_distance", vacuum_hold_distance, 0.0, 5.0, "m",
             "along x distance of the remaining candidates that keeps the vacuum on");
    v.flag("brush", brush, "run the brush roll while picking");
    v.integer("verify_frames", verify_frames, 1, 20, "frames",
              "fresh frames without the boll near its position before it counts as picked");
    v.number("verify_radius", verify_radius, 0.005, 0.3, "m",
             "a detection this close to a picked boll's position means it is still there");
    v.number("verify_delay", verify_delay, 0.0, 5.0, "s",
             "verification frames must be stamped this long after the retract");
    v.flag("verify_in_background", verify_in_background,
           "start the next boll at the same stop while frames confirm the last pick");
    v.number("verify_view_half_length", verify_view_half_length, 0.01, 5.0, "m",
             "a frame shows a boll's place when it lies within this along x of the camera (a frame that "
             "cannot show it says nothing)");
    v.number("verify_timeout", verify_timeout, 0.1, 120.0, "s",
             "a pick no frame has settled this long after the retract is settled without the camera "
             "(picked on hose evidence, else uncertain)");
    v.flag("hose_sensor", hose_sensor,
           "the hose beam-break sensor is fitted: a boll counts as picked only when it passes it; "
           "false = camera only (a boll gone from the frames counts as picked: less trustworthy)");
    v.number("hose_grace", hose_grace, 0.0, 5.0, "s",
             "hose counts this long after the retract still belong to that pick (transit, status period)");
    v.number("hose_neighbour_radius", hose_neighbour_radius, 0.0, 0.5, "m",
             "a second hose count in one attempt is the nearest candidate within this of the target "
             "(sucked in with it): it is picked and never chased");
    v.integer("hose_check_attempts", hose_check_attempts, 0, 1000, "bolls",
              "this many bolls in a row gone from their place without a hose count: warn that the hose "
              "sensor may be unplugged or blocked (0 = never)");
    v.flag("retry_unseen", retry_unseen,
           "a boll gone from the frames but not through the hose is tried again at its remembered place "
           "(stereo often loses a boll under the camera) until max_attempts, then counted uncertain");
    v.number("frame_settle", frame_settle, 0.0, 5.0, "s",
             "after the rover stops, frames stamped this much later count as fresh");
    v.number("frame_timeout", frame_timeout, 0.1, 30.0, "s", "LOOK waits at most this for a fresh frame");
    v.number("move_timeout", move_timeout, 0.2, 60.0, "s", "an arm move that takes longer is a fault");
    v.number("creep_timeout", creep_timeout, 0.5, 300.0, "s", "a creep that takes longer is a fault");
    v.number("home_timeout", home_timeout, 1.0, 600.0, "s", "homing that takes longer is a fault");
    v.number("pick_timeout", pick_timeout, 0.5, 120.0, "s",
             "a whole pick (extend, dwell, retract, verify) that takes longer is a fault");
    v.number("pause_timeout", pause_timeout, 0.2, 120.0, "s", "the rover must stand this soon after PAUSE");
    v.number("standstill_time", standstill_time, 0.0, 10.0, "s",
             "after PAUSE the rover stands once its progress stayed within standstill_tolerance this long");
    v.number("standstill_tolerance", standstill_tolerance, 0.0005, 0.1, "m",
             "progress change allowed over standstill_time for a standing rover");
    v.number("nav_ack_timeout", nav_ack_timeout, 0.05, 30.0, "s",
             "a navigation command must show in navigation/status this soon");
    v.number("input_timeout", input_timeout, 0.02, 30.0, "s",
             "manipulator or navigation status older than this is a fault");
    v.number("detection_timeout", detection_timeout, 0.05, 60.0, "s",
             "newest boll frame older than this while harvesting is a fault");
    v.text("fault_nav_command", fault_nav_command, {"pause", "stop"},
           "navigation command on a fault: pause keeps the path progress, stop drops the path");
    v.flag("always_home", always_home, "home at every start, even when already homed");
  }
  /// Ranges plus the cross-field rules (vertical_min < vertical_max, approach <= max_creep).
  std::vector<std::string> validate() const;
  /// The task reads the odom -> manipulator_link inputs (HarvestInputs::pose, bolls_pose).
  bool usesPose() const { return motion_compensation || retarget_distance > 0.0; }
};

/// Navigation states; values match cotton_rover/NavigationStatus (and control::NavState, which
/// the task does not link).
enum class NavState : uint8_t {
  kIdle = 0,
  kFollowing = 1,
  kPaused = 2,
  kCreeping = 3,
  kCreepDone = 4,
  kFinished = 5,
  kFault = 6,
};

/// Fault bits, numbered as cotton_rover/ManipulatorStatus FAULT_*.
enum ManipulatorFaultBits : uint16_t {
  kFaultEstop = 1,
  kFaultWatchdog = 2,
  kFaultLimit = 4,
  kFaultNotHomed = 8,
  kFaultHomingFailed = 16,
  kFaultLink = 32,
  kFaultBadCommand = 64,
};

/// cotton_rover/ManipulatorStatus, as much as the task needs.
struct ManipulatorInput {
  bool valid = false;    ///< a status has arrived
  bool link_ok = false;  ///< link UP
  uint16_t faults = 0;   ///< FAULT_* bits
  bool homed = false;
  bool busy = false;
  double horizontal = 0.0;  ///< [m] 0..0.60
  double vertical = 0.0;    ///< [m] 0..1.90
  bool vacuum = false, brush = false;
  uint32_t hose_count = 0;  ///< bolls through the hose beam-break sensor (cumulative, never goes back)
  double stamp = -std::numeric_limits<double>::infinity();  ///< [s]
};

/// cotton_rover/NavigationStatus, as much as the task needs.
struct NavigationInput {
  bool valid = false;
  NavState state = NavState::kIdle;
  double progress = 0.0;     ///< along the path [m]
  double path_length = 0.0;  ///< [m]
  double stamp = -std::numeric_limits<double>::infinity();  ///< [s]
};

/// One tracked boll of the newest frame (cotton_rover/BollDetection).
struct BollTarget {
  uint32_t id = 0;  ///< tracker id, stable per real boll
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< manipulator_link [m]
  uint32_t times_seen = 0;
};

/// cotton_rover/DriveStatus, as much as the task needs: the drive bridge alive and its link up.
/// Navigation faults on a silent drive only while it is active; the harvest checks it itself, so
/// that a drive bridge dying while navigation is IDLE (the arm picking at a standstill) stops
/// the harvest too.  Not checked before the first status (valid).
struct DriveInput {
  bool valid = false;
  double stamp = -std::numeric_limits<double>::infinity();  ///< arrival time [s]
  bool ok = false;  ///< link up and no drive fault but the watchdog's
};

/// odom -> manipulator_link: the local filter's (continuous) pose and the fixed mount.
struct ManipulatorPose {
  bool valid = false;
  Eigen::Isometry3d odom_from_manipulator = Eigen::Isometry3d::Identity();
};

/// Everything update() reads.  `bolls` is the newest frame (repeat it until a newer one
/// arrives: a frame counts once, by its stamp), `bolls_pose` the pose at its capture; `pose` is
/// the pose now (motion_compensation, retarget_distance; invalid = the frames' places are used as
/// they are).
struct HarvestInputs {
  double now = 0.0;  ///< [s]
  ManipulatorInput manip;
  NavigationInput nav;
  DriveInput drive;
  std::vector<BollTarget> bolls;
  double bolls_stamp = -std::numeric_limits<double>::infinity();  ///< frame capture time [s]
  ManipulatorPose bolls_pose;  ///< odom -> manipulator_link at bolls_stamp
  ManipulatorPose pose;        ///< odom -> manipulator_link now
  bool localization_ok = true;
  bool detection_ok = true;
};

/// What the manipulator should do.  The request is repeated every tick; the node acts on a new
/// `sequence` once (MOVE_TO becomes a relative move from the reported position: the task only
/// issues MOVE_TO when the previous move has finished) and otherwise sends ACTION_NONE with
/// `vacuum` / `brush` as the keep-alive.
struct ManipulatorRequest {
  enum Action : uint8_t { kNone = 0, kMoveTo = 1, kHome = 2, kStop = 3 };
  Action action = kNone;
  double horizontal = 0.0;  ///< MOVE_TO target [m]
  double vertical = 0.0;    ///< MOVE_TO target [m]
  double max_speed = 0.0;   ///< [m/s], 0 = controller default
  bool vacuum = false, brush = false;
  uint32_t sequence = 0;    ///< +1 for each new MOVE_TO / HOME / STOP
};

/// A navigation command (cotton_rover/NavigationCommand), emitted once per change.
struct NavigationRequest {
  enum Command : uint8_t { kFollow = 0, kPause = 1, kResume = 2, kCreep = 3, kStop = 4 };
  Command command = kPause;
  double creep_distance = 0.0;  ///< [m], + forward
  double max_speed = 0.0;       ///< [m/s], 0 = navigation default
};

/// Something worth logging.
struct HarvestEvent {
  enum Type : uint8_t {
    kTransition,
    kBollDetected,
    kPickStarted,
    kPickConfirmed,
    kPickFailed,
    kBollSkipped,
    kFault,
    kCommand,  ///< an operator command accepted or refused
    kWarning,  ///< something the operator should check (e.g. a silent hose sensor)
  };
  Type type = kTransition;
  double stamp = 0.0;
  uint32_t boll_id = 0;
  std::string text;
};
const char* eventTypeName(HarvestEvent::Type t);

/// cotton_rover/HarvestState without the header.
struct HarvestStatus {
  std::string state;           ///< active leaf path, e.g. "HARVEST/PICK/EXTEND"
  std::string previous_state;
  std::string last_outcome;
  std::string last_transition_reason;
  double last_transition_stamp = 0.0;
  bool running = false;        ///< started and not finished
  bool paused = false;
  bool estop = false;
  std::string fault;           ///< non-empty in FAULT
  uint32_t bolls_detected = 0; ///< distinct tracks seen min_times_seen times
  uint32_t bolls_attempted = 0;  ///< distinct bolls reached by the nozzle
  uint32_t bolls_picked = 0;   ///< bolls in the hose (hose sensor), or gone from the frames (camera only)
  uint32_t bolls_failed = 0;   ///< bolls given up on after max_attempts, still on the plant
  /// Bolls seen to fall: needs positive evidence of the fall, which no shipped sensor gives, so 0.
  /// (Until the seventh session a boll gone from the frames without a hose count was counted
  /// here; most were still on the plant, hidden from the stereo: they now count uncertain.)
  uint32_t bolls_dropped = 0;
  /// Not picked (no hose count) and where they are unknown: not seen again at their place, or
  /// no frame showed the place in time.
  uint32_t bolls_uncertain = 0;
  double distance_travelled = 0.0;  ///< [m] (navigation progress)
  double elapsed = 0.0;        ///< since start [s]
};

/// One tick's outputs.
struct HarvestOutputs {
  ManipulatorRequest manip;
  std::optional<NavigationRequest> nav;
  std::vector<HarvestEvent> events;
  HarvestStatus status;
};

struct HarvestContext;  // the machine's shared data (src/task/harvest_context.h)

/// The harvest task: IDLE -start-> HOMING -> HARVEST (LOOK, FOLLOW, CRAWL, CREEP, MOVE_VERTICAL,
/// PICK (EXTEND, DWELL, RETRACT, VERIFY)) -> FINISHED; any fault -> FAULT (recovery by reset()
/// or start() once the fault has cleared).  Operator commands take effect at the next update().
/// The harvest node's auto_start rule (also replayed by `scripts/replay --stack harvest`): the
/// inputs are ready (manipulator link up, navigation and localisation alive, a boll frame younger
/// than 1 s) and have been so without a break for `start_delay` [s].
class AutoStartRule {
 public:
  explicit AutoStartRule(double start_delay) : start_delay_(start_delay) {}
  /// Call every tick; true while the start is due.
  bool due(const HarvestInputs& in);

 private:
  double start_delay_;
  double ready_since_ = std::numeric_limits<double>::quiet_NaN();
};

class HarvestMachine {
 public:
  /// Throws std::invalid_argument listing every bad parameter.
  explicit HarvestMachine(const HarvestParams& params);
  ~HarvestMachine();
  HarvestMachine(const HarvestMachine&) = delete;
  HarvestMachine& operator=(const HarvestMachine&) = delete;

  /// IDLE / FINISHED -> HOMING (refused while a fault is present; made before the first
  /// manipulator status, it waits for it); FAULT -> HOMING once cleared; resumes a pause.
  void start();
  /// Graceful end: a retract in progress finishes (EXTEND / DWELL are left at once), then IDLE
  /// stops and parks the arm (h = 0) and sends navigation STOP.
  void stop();
  void pause();                ///< hold: arm STOP, suction off, nav PAUSE; timeouts stand still
  void resume();               ///< continue after pause()
  void setEstop(bool active);  ///< true: abort to FAULT at once; latched until released + reset
  void reset();                ///< FAULT -> IDLE once every fault has cleared

  /// One tick.  Non-finite or decreasing `now` is rejected (outputs held, nothing ticks).
  HarvestOutputs update(const HarvestInputs& inputs);

  HarvestStatus status() const;
  MachineStructure structure() const;
  std::vector<TransitionRecord> transitionLog() const;
  const HarvestParams& params() const;
  /// Full path of the active leaf state.
  std::string activeState() const;

 private:
  void applyCommands();

  std::unique_ptr<HarvestContext> ctx_;
  std::unique_ptr<StateMachine<HarvestContext>> root_;
  StateMachine<HarvestContext>* harvest_ = nullptr;  ///< the nested HARVEST machine
  bool started_ = false;
  bool pending_start_ = false, pending_stop_ = false, pending_pause_ = false;
  bool pending_resume_ = false, pending_reset_ = false;
  std::optional<bool> pending_estop_;
};

/// The machine's structure without running it (docs, StateMachineStructure at start-up).
MachineStructure harvestStructure(const HarvestParams& params = HarvestParams());

}  // namespace task
}  // namespace cotton_rover
