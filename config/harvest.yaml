# harvest node: the harvest task state machine (the paper's Algorithm 1, made faster), struct
# cotton_rover::task::HarvestNodeConfig (include/cotton_rover/task/harvest_config.h): every
# HarvestParams key (include/cotton_rover/task/harvest.h) at the root, then the node's own.
# Loaded into the node's private namespace.  Every key: description [unit] default, range (or the
# allowed values).  docs/harvest.md draws the machine and explains parameters and safety.
# Positions in manipulator_link: x along the row (+ ahead), h = horizontal axis (the nozzle is at
# y = -h), v = vertical axis (up).
# --- alignment and reach (Algorithm 1: "Yb = Ym", "Zm = Zb", "Xm - Xb < 37 cm")
along_tolerance: 0.025                     # a boll within this along x of the nozzle is level with it (paper: 'Yb = Ym') [m] default 0.015, range [0.002, 0.2]
vertical_tolerance: 0.015                  # the nozzle within this of the boll's height is level with it [m] default 0.015, range [0.002, 0.2]
horizontal_reach: 0.58                     # farthest reachable boll across the row (0.60 m travel minus margin; paper: 0.37) [m] default 0.58, range [0.05, 0.6]
vertical_min: 0.0                          # lowest reachable nozzle height [m] default 0.0, range [0, 1.9]
vertical_max: 1.85                         # highest reachable nozzle height [m] default 1.85, range [0, 1.9]
pick_offset: [0.0, 0.0, 0.0]               # added to each boll position (manipulator_link x, y, z) to aim the nozzle [m] default [0.0, 0.0, 0.0], range [-0.2, 0.2]
# --- which bolls are candidates
min_times_seen: 2                          # a track must be seen this often before the rover acts on it [frames] default 2, range [1, 100]
candidate_max_age: 20.0                    # a boll not seen for this long is not a candidate; its row position stays valid while the rover creeps, and stereo loses bolls right under the camera for seconds [s] default 20.0, range [0.05, 600]
max_attempts: 2                            # a boll failed this often is never chased again [attempts] default 2, range [1, 10]
# --- rover: follow until a boll is near, pause, creep the residual (forward or back)
approach_distance: 0.3                     # while following, pause once a candidate is this close ahead, then creep the rest [m] default 0.3, range [0, 5]
max_creep: 0.5                             # while standing, creep to a candidate up to this far ahead (else follow) [m] default 0.5, range [0, 5]
max_creep_back: 0.5                        # creep back to a candidate up to this far behind (farther: skipped) [m] default 0.3, range [0, 2]
cluster_window: 0.02                       # candidates within this along x of the nearest share one stop (creep to their middle) [m] default 0.01, range [0, 0.2]
creep_overhead: 0.5                        # what a creep costs beyond distance / creep_speed (start, settle, fresh frame), to choose the next boll by time: arm travel, or the creep when longer [s] default 0.5, range [0, 30]
sweep_order: true                          # when no boll is level, creep to the rearmost candidate first (a sweep along the row: none is left behind once the rover moves on); false: the nearest by time default false, one of true | false
stop_roll_allowance: false                 # after FOLLOW paused for a boll, max_creep_back is widened by what the rover rolled while stopping, until the next creep or follow (a boll found as the nozzle passed it is not skipped as behind); off: over five seeds it reached more bolls (MRR reachable 88.6 % against 86.7 %) but picked no more (259 against 260) and took 5 % longer per boll, see docs/harvest.md default false, one of true | false
creep_speed: 0.15                          # CREEP speed limit; 0 = navigation default [m/s] default 0.15, range [0, 1]
follow_speed: 0.3                          # FOLLOW / RESUME speed limit while harvesting; 0 = navigation default [m/s] default 0.3, range [0, 3]
# --- crawl (mode crawl): pick while the rover moves; stop and creep back only for a boll the crawl missed
mode: crawl                                # stop: the rover stops and creeps level with every boll (the paper's Algorithm 1); crawl: it keeps moving at a speed set from the bolls ahead and the arm picks them as they pass the nozzle (stop and creep back only for a boll the crawl missed) default stop, one of stop | crawl
crawl_lookahead: 0.6                       # crawl: bolls this far ahead of the nozzle are planned (speed, arm order); none: follow [m] default 0.6, range [0.05, 5]
crawl_dwell_speed: 0.05                    # crawl: rover speed while the nozzle extends onto a boll and dwells (the boll must stay within the nozzle's capture for the dwell) [m/s] default 0.05, range [0.005, 0.3]
crawl_min_speed: 0.03                      # crawl: a planned speed below this stops the rover (PAUSE) until the arm is ready [m/s] default 0.03, range [0, 0.3]
crawl_approach_time: 1.5                   # crawl: approach speed = crawl_dwell_speed + distance to the extension point / this [s] default 1.5, range [0.1, 10]
crawl_stop_lag: 0.5                        # crawl: the rover still covers its speed x this while slowing (drive time constant); the approach counts it as covered [s] default 0.5, range [0, 5]
crawl_engage_lead: 0.015                   # crawl: the nozzle should reach a boll while it is still this far ahead of the nozzle plane [m] default 0.015, range [0, 0.1]
crawl_latency: 0.1                         # crawl: delay from an arm command to motion, plus the status period (times the extension) [s] default 0.1, range [0, 1]
crawl_cluster: 0.02                        # crawl: among the bolls within this along x of the frontmost, the arm takes the quickest to reach first [m] default 0.02, range [0, 0.5]
crawl_fallback_behind: 0.1                 # crawl: a candidate the crawl passed, this far behind the nozzle: stop and creep back to it (stop-and-creep fallback, up to max_creep_back) [m] default 0.1, range [0, 2]
crawl_retry_in_place: true                 # crawl: a boll not in the hose after its dwell is tried again at once, the rover standing, while it is still at the nozzle (up to max_attempts); false: the verification and the fallback decide default true, one of true | false
crawl_hose_wait: 0.25                      # crawl: after the dwell, wait at most this for the hose count before trying again (transit time plus the status period) [s] default 0.25, range [0, 2]
# --- the rover's motion between a frame and the pick
motion_compensation: false                 # each tick, re-express every candidate's last seen place (kept in odom) in manipulator_link through the local filter's odom->manipulator_link now, so the arm's targets follow the rover's motion across the row and in height (along the row the path progress does it); without the pose inputs the frame's place is used default false, one of true | false
refresh_target: false                      # the boll being worked on takes its newest place (frames, motion_compensation) every tick until its extension starts; false: the place it had when it was chosen default false, one of true | false
retarget_distance: 0.006                   # during the extension and the dwell the arm follows the aimed boll's place in odom seen through the pose now: a new MOVE_TO whenever it is this far from the arm's goal in h or v, issued once the arm stands at its last goal (needs the pose inputs); 0 = off, the arm holds the place it was sent to; else above position_tolerance [m] default 0, range [0, 0.1]
# --- manipulator moves and the standoff that clears the row
manipulator_speed: 1.5                     # MOVE_TO belt speed limit (paper: 1.5) [m/s] default 1.5, range [0.05, 1.5]
manipulator_acceleration: 3.0              # belt acceleration assumed for move-time estimates (nearest-first order) [m/s^2] default 3.0, range [0.1, 20]
position_tolerance: 0.005                  # an axis within this of its target has arrived [m] default 0.005, range [0.0005, 0.05]
standoff: 0.08                             # the nozzle retracts to, and waits at, this depth short of its boll (other bolls: clearance_window); beyond engage_distance, so a retry engages afresh [m] default 0.08, range [0, 0.6]
clearance_window: 0.07                     # nozzle radius (0.038) + boll radius (sim: 0.033): a boll closer than this to the nozzle's path (along x and in height) limits how deep the nozzle may be [m] default 0.07, range [0, 1]
retract_clear: 0.04                        # once the retracting nozzle is this far back from its boll (past the boll's radius) the next step starts (a creep moves the rover while the retract finishes) [m] default 0.04, range [0, 0.6]
retract_policy: "standoff"                 # after a pick retract to the standoff, or fully (h = 0) as the paper did default standoff, one of standoff | home
ready_height: 0.5                          # nozzle height while following [m] default 0.5, range [0, 1.9]
move_during_creep: true                    # move the arm to the next boll's height (at a clear standoff) while the rover creeps default true, one of true | false
# --- picking: dwell with suction, vacuum kept on between picks
engage_distance: 0.07                      # the nozzle centre this close to the boll centre engages it: the dwell starts (sim: 0.04 m to the surface of a 0.065 m boll = 0.0725 m) [m] default 0.07, range [0, 0.2]
dwell_time: 0.55                           # time engaged with suction before retracting (the simulator pulls a boll in after 0.5 s) [s] default 0.55, range [0.5, 10]
vacuum_build_time: 0.8                     # the vacuum must have been on this long before a dwell ends (0.5 s time constant) [s] default 0.8, range [0, 10]
keep_vacuum_on: true                       # keep suction on between picks while candidates remain within vacuum_hold_distance default true, one of true | false
vacuum_hold_distance: 0.3                  # along x distance of the remaining candidates that keeps the vacuum on [m] default 0.3, range [0, 5]
brush: true                                # run the brush roll while picking default true, one of true | false
# --- pick verification from the next fresh frames that show the boll's place (no ground truth)
verify_frames: 2                           # fresh frames without the boll near its position before it counts as picked [frames] default 2, range [1, 20]
verify_radius: 0.04                        # a detection this close to a picked boll's position means it is still there [m] default 0.04, range [0.005, 0.3]
verify_delay: 0.0                          # verification frames must be stamped this long after the retract [s] default 0.0, range [0, 5]
verify_in_background: true                 # start the next boll at the same stop while frames confirm the last pick default true, one of true | false
verify_view_half_length: 0.3               # a frame shows a boll's place when it lies within this along x of the camera (a frame that cannot show it says nothing) [m] default 0.3, range [0.01, 5]
verify_timeout: 4.0                        # a pick no frame has settled this long after the retract is settled without the camera (picked on hose evidence, else uncertain) [s] default 4.0, range [0.1, 120]
# --- pick evidence: the hose beam-break sensor (ManipulatorStatus/hose_count)
hose_sensor: true                          # the hose beam-break sensor is fitted: a boll counts as picked only when it passes it; false = camera only (a boll gone from the frames counts as picked: less trustworthy) default true, one of true | false
hose_grace: 0.6                            # hose counts this long after the retract still belong to that pick (transit, status period) [s] default 0.6, range [0, 5]
hose_neighbour_radius: 0.1                 # a second hose count in one attempt is the nearest candidate within this of the target (sucked in with it): it is picked and never chased [m] default 0.1, range [0, 0.5]
hose_check_attempts: 6                     # this many bolls in a row gone from their place without a hose count: warn that the hose sensor may be unplugged or blocked (0 = never) [bolls] default 6, range [0, 1000]
retry_unseen: true                         # a boll gone from the frames but not through the hose is tried again at its remembered place (stereo often loses a boll under the camera) until max_attempts, then counted dropped default true, one of true | false
# --- timing, timeouts and safety
frame_settle: 0.0                          # after the rover stops, frames stamped this much later count as fresh [s] default 0.0, range [0, 5]
frame_timeout: 1.5                         # LOOK waits at most this for a fresh frame [s] default 1.5, range [0.1, 30]
move_timeout: 3.0                          # an arm move that takes longer is a fault [s] default 3.0, range [0.2, 60]
creep_timeout: 15.0                        # a creep that takes longer is a fault [s] default 15.0, range [0.5, 300]
home_timeout: 40.0                         # homing that takes longer is a fault [s] default 40.0, range [1, 600]
pick_timeout: 8.0                          # a whole pick (extend, dwell, retract, verify) that takes longer is a fault [s] default 8.0, range [0.5, 120]
pause_timeout: 5.0                         # the rover must stand this soon after PAUSE [s] default 5.0, range [0.2, 120]
standstill_time: 0.3                       # after PAUSE the rover stands once its progress stayed within standstill_tolerance this long [s] default 0.3, range [0, 10]
standstill_tolerance: 0.005                # progress change allowed over standstill_time for a standing rover [m] default 0.005, range [0.0005, 0.1]
nav_ack_timeout: 1.0                       # a navigation command must show in navigation/status this soon [s] default 1.0, range [0.05, 30]
input_timeout: 0.5                         # manipulator or navigation status older than this is a fault [s] default 0.5, range [0.02, 30]
detection_timeout: 1.0                     # newest boll frame older than this while harvesting is a fault [s] default 1.0, range [0.05, 60]
fault_nav_command: "pause"                 # navigation command on a fault: pause keeps the path progress, stop drops the path default pause, one of pause | stop
always_home: false                         # home at every start, even when already homed default false, one of true | false
# --- harvest node: axis scaling for MOVE_TO -> steps (task::ManipulatorAxes), node keys
manipulator:
  horizontal_steps_per_metre: 6666.666667  # horizontal axis steps per metre of belt (400 steps/rev / (20 teeth x 3 mm)) [steps/m] default 6666.666667, range [1, 1e+06]
  vertical_steps_per_metre: 6666.666667    # vertical axis steps per metre of belt [steps/m] default 6666.666667, range [1, 1e+06]
  horizontal_travel: 0.6                   # horizontal travel (paper: 0.60 used) [m] default 0.6, range [0.05, 5]
  vertical_travel: 1.9                     # vertical travel (paper: 1.90 used) [m] default 1.9, range [0.05, 5]
  switch_margin: 0.004                     # targets stay this far inside the limit switches: a move onto a switch is a LIMIT fault (within position_tolerance of the ends) [m] default 0.004, range [0, 0.05]
rate: 20.0                                 # tick rate; >= 5 Hz keeps the controller's 250 ms watchdog fed [Hz] default 20.0, range [5, 200]
auto_start: false                          # start as soon as every input is there (else call ~start) default false, one of true | false
start_delay: 3.0                           # auto_start: inputs present this long first [s] default 3.0, range [0, 600]
pose_topic: "/odometry/global"             # nav_msgs/Odometry whose flow means localisation is alive default /odometry/global, one of any non-empty text
odom_frame: "odom"                         # the local filter's (continuous) frame: motion_compensation and retarget_distance look up odom -> the detections' frame default odom, one of any non-empty text
wait_for_preflight: false                  # refuse ~start (and auto_start) until the preflight node's preflight/ok is true, answering with its reason; rover.launch sets true (preflight:=false skips it) default false, one of true | false
