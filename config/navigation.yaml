# navigation node: path following (modified pure pursuit + speed PID), pause / resume / creep.
# Loaded into the node's private namespace; struct cotton_rover::control::NavigationConfig
# (include/cotton_rover/control/navigator.h).  Every key: meaning [unit], range, default.
# docs/steering.md explains the controller and every parameter.
update_rate: 20.0                  # control loop and speed PID rate [Hz], 1.0..200.0, default 20.0
path_source: "file"                # follow path_file, or a path generated from `field`, one of file | field, default file
path_file: "paths/paper_field_wide_turn.path" # path file; relative paths are under the package config/, non-empty text, default paths/paper_field.path (paper_field_wide_turn.path: the same field with 3.0 m turns, drivable on the wet headland)
pose_topic: "ground_truth/odom"     # nav_msgs/Odometry pose of base_link in map (ground_truth/odom until localisation runs, then /odometry/global), non-empty text, default ground_truth/odom
field:
  row_count: 2                     # number of rows to drive [rows], 1..1000, default 2
  row_length: 18.5                 # row length (paper: 18.5) [m], 0.5..2000.0, default 18.5
  row_spacing: 0.91                # row centre spacing (paper: 0.91) [m], 0.1..50.0, default 0.91
  heading: 0.0                     # direction of the first row, map frame [rad], -3.1416..3.1416, default 0.0
  origin_x: 0.0                    # start of the first row, map x [m], -1000000.0..1000000.0, default 0.0
  origin_y: 0.0                    # start of the first row, map y [m], -1000000.0..1000000.0, default 0.0
  first_turn: "right"              # side the following rows lie on, one of left | right, default left (right: the simulator puts row i to the right of row 0)
  turn_radius: 3.0                 # headland arc radius; must be >= r_min = Lf cot(max_articulation / 2) [m], 0.5..50.0, default 2.6 (3.0: r_min / (1 - slip_yaw) on the wet headland is 2.93 m)
  headland_straight: 1.0           # straight run out of and into each row, part of the headland segment [m], 0.0..50.0, default 1.0
  point_spacing: 0.1               # distance between path points [m], 0.02..2.0, default 0.1
encoder:
  ticks_per_revolution: 4096       # encoder counts per wheel revolution (x4 quadrature of 1024 pulses) [counts/rev], 1.0..1000000.0, default 4096
  wheel_circumference: 1.9151      # front wheel rolling circumference (paper: 1.9151) [m], 0.1..10.0, default 1.9151
geometry:
  front_length: 0.91               # front axle to articulation joint [m], 0.1..5.0, default 0.91
  rear_length: 0.91                # articulation joint to rear axle [m], 0.1..5.0, default 0.91
  max_articulation: 0.7854         # articulation limit [rad], 0.01..1.4, default 0.7854 (paper: 45 deg)
path:
  curvature_window: 1.0            # half-chord over which the local curvature of a point is measured [m], 0.05..10.0, default 1.0
  curvature_tolerance: 1.05        # a point is too sharp when its curvature exceeds this times 1/r_min [1], 1.0..2.0, default 1.05
  min_point_spacing: 0.01          # consecutive points closer than this are duplicates [m], 0.0001..1.0, default 0.01
  max_point_spacing: 5.0           # consecutive points farther apart than this are a gap [m], 0.1..100.0, default 5.0
pursuit:
  lookahead_base: 1.0              # look-ahead at standstill [m], 0.2..20.0, default 1.0
  lookahead_gain: 1.0              # look-ahead added per m/s [s], 0.0..30.0, default 1.0
  lookahead_min: 1.0               # smallest look-ahead [m], 0.2..20.0, default 1.0
  lookahead_max: 3.5               # largest look-ahead [m], 0.2..20.0, default 3.5
  path_error_gain: 1.5             # K of eq. (11): goal pushed K x path error towards the path (paper: 1.5) [1], 0.0..10.0, default 1.5
  search_ahead: 3.0                # closest-point search window ahead of the last closest point [m], 0.1..50.0, default 3.0
  search_behind: 1.0               # closest-point search window behind the last closest point [m], 0.0..50.0, default 1.0
  acquire_distance: 3.0            # farthest the rover may be from the path when following starts [m], 0.1..100.0, default 3.0
  acquire_heading: 1.5708          # at start only path parts within this heading difference are considered [rad], 0.1..3.1416, default 1.5708
  articulation_rate: 0.15          # modelled articulation swing rate (prediction, speed limit) [rad/s], 0.005..5.0, default 0.15
  prediction_time: 0.0             # actuator delay the pose is predicted over; 0 = no prediction [s], 0.0..5.0, default 0.5 (0: on the simulator 0.5 s makes the relays chatter at the steering rate, docs/steering.md "Evaluation")
speed:
  cruise_speed: 0.4                # speed on straight path [m/s], 0.01..3.0, default 0.4
  turn_speed: 0.2                  # speed at the curvature of the articulation limit [m/s], 0.01..3.0, default 0.2
  min_speed: 0.08                  # slowest following speed [m/s], 0.01..1.0, default 0.08
  preview_distance: 4.0            # path ahead whose curvature sets the speed [m], 0.0..50.0, default 4.0
  end_deceleration: 0.1            # deceleration towards the end of the path [m/s^2], 0.01..5.0, default 0.1
  articulation_rate_limit: true    # limit speed so the modelled articulation rate can follow the curvature ahead, true|false, default true
pid:
  kp: 0.6                          # proportional gain on speed error [1/(m/s)], 0.0..20.0, default 0.6
  ki: 0.8                          # integral gain on speed error [1/m], 0.0..50.0, default 0.8
  kd: 0.0                          # derivative gain on measured acceleration [s^2/m], 0.0..10.0, default 0.0
  derivative_filter: 0.1           # low-pass time constant of the derivative term [s], 0.0..5.0, default 0.1
  full_speed: 1.2                  # ground speed at full displacement with throttle_run (feed-forward) [m/s], 0.05..5.0, default 1.2
  feed_forward_gain: 1.0           # scale of the feed-forward set-point / full_speed [1], 0.0..2.0, default 1.0
  integral_limit: 0.4              # largest integral contribution, fraction of swashplate travel [1], 0.0..1.0, default 0.4
  deadband: 0.25                   # swashplate no-flow band, fraction of half travel (sim/paper: 0.0125/0.0508 = 0.25) [1], 0.0..0.9, default 0.25
  zero_speed: 0.005                # set-points below this stop the rover with a neutral swashplate [m/s], 0.0..0.2, default 0.005
  throttle_run: 1.0                # engine throttle while enabled [1], 0.0..1.0, default 1.0
  throttle_idle: 0.0               # engine throttle when disabled [1], 0.0..1.0, default 0.0
creep:
  max_speed: 0.15                  # fastest creep speed [m/s], 0.01..1.0, default 0.15
  min_speed: 0.04                  # slowest approach speed [m/s], 0.005..0.5, default 0.03
  position_gain: 1.0               # approach speed = position_gain x distance to go, within [min_speed, max_speed] [1/s], 0.05..10.0, default 0.5
  tolerance: 0.015                 # final position tolerance [m], 0.001..0.2, default 0.01
  stop_lag: 0.5                    # coasting after a stop command: distance = speed x stop_lag (drive time constant) [s], 0.0..5.0, default 0.5
  settle_speed: 0.003              # speed counted as standing still [m/s], 0.0005..0.1, default 0.003
  settle_time: 0.2                 # standstill before judging the position [s], 0.0..10.0, default 0.4
  max_attempts: 5                  # approaches before giving up [1], 1..20, default 5
  timeout: 60.0                    # creep fails after this long [s], 1.0..600.0, default 60.0
  max_distance: 5.0                # largest creep distance accepted [m], 0.01..50.0, default 5.0
steering_rate: 5.0                 # pure pursuit update rate (paper: 10 Hz oscillated, 1-3 Hz tracked) [Hz], 0.2..100.0, default 5.0
pose_timeout: 0.5                  # a pose older than this while following stops the rover (FAULT) [s], 0.02..10.0, default 0.5
goal_tolerance: 0.15               # FINISHED when the closest point is this close to the path end [m], 0.01..5.0, default 0.15
max_cross_track: 1.5               # cross-track error beyond this stops the rover (FAULT) [m], 0.1..20.0, default 1.5
pose_smoothing: 0.5                # time constant of the steering pose's complementary filter with the encoders (prediction from the odometer and the measured articulation, pulled to each pose); 0 = off [s], 0..10, default 0
pose_reset_distance: 0.3           # a pose this far from the smoothed one replaces it [m], 0.01..10, default 0.3
pose_smoothing_distance: 0.0       # slower than this / pose_smoothing the smoothing's time constant is this / speed, up to pose_smoothing_max (the crawl's 5 cm/s: 2 s at 0.1), so the estimate's centimetre errors do not swing the nozzle under a boll; 0 = time only [m], 0..10, default 0 (0.1: docs/harvest.md, "What the pose costs")
pose_smoothing_max: 5.0            # with pose_smoothing_distance: the longest time constant, slow or standing [s], 0.01..60, default 5
steer_while_creeping: true         # forward creeps steer by pure pursuit, as following does; false = hold the last articulation command (drives every creep along the same arc) [bool], default true
wait_for_drive: true               # rate-aware steering: a new articulation target only once the drive reports the last one as its target (DriveStatus.articulation_target), never faster than the drive takes them [bool], default false
drive_wait_timeout: 1.0            # with wait_for_drive: steer anyway after waiting this long for the drive [s], 0.05..10, default 1.0
