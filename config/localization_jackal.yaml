# Localisation in robot_localization's Jackal-bag test configuration
# (test_ekf_localization_node_bag2.test: one 3-D EKF in odom at 50 Hz fusing the Jackal's wheel
# odometry vx vy vz vyaw and its IMU's orientation, angular velocity and linear acceleration
# with gravity removed, with that test's process noise and initial covariance 1e-9).
# Our local filter is that EKF; the global one runs the same inputs (no GPS).  Used by
# test/unit/test_localization_jackal.cpp and `scripts/evaluate localization --config`.
# Struct: cotton_rover::localization::LocalizationParams (include/cotton_rover/localization/dual_filter.h).
map_frame: map                          # global filter's world frame [string], default map
odom_frame: odom                        # local filter's world frame [string], default odom
base_link_frame: base_link              # robot body frame [string], default base_link
frequency: 50.0                         # output (odometry + TF) rate of the node [Hz], 1..1000, default 50
gravity: 9.80665                        # gravitational acceleration removed from IMU data [m/s^2], 9..10.5, default 9.80665
reorder_window: 0.05                    # measurements are sorted by stamp over this window [s], 0..1, default 0.05
publish_tf: true                        # broadcast odom->base_link and map->odom [bool], default true
heading_imu: 0                          # IMU (0 or 1) whose yaw aligns the navsat transform, 0..1, default 0
local:                         # odom-frame filter (the robot_localization EKF of the test)
  two_d_mode: false                     # planar mode: z, roll, pitch, their rates and az held at 0 [bool], default false
  process_noise: [0.03, 0.03, 0.4, 0.03, 0.03, 0.06, 0.025, 0.025, 0.05, 0.002, 0.002, 0.004, 0.01, 0.01, 0.01]  # diagonal of Q, P += Q dt (x y z roll pitch yaw vx vy vz vroll vpitch vyaw ax ay az) [unit^2/s], 0..1e6 each, default robot_localization's [0.05 0.05 0.06 0.03 0.03 0.06 0.025 0.025 0.04 0.01 0.01 0.02 0.01 0.01 0.015]
  initial_covariance: [1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9]  # diagonal of the initial estimate covariance [unit^2], 1e-12..1e6 each, default all 1e-9
  dynamic_process_noise: false          # scale the pose block of Q by the squared speed [bool], default false
  out_of_order_tolerance: 0.0           # late data within this are fused without prediction, older rejected [s], 0..10, default 0
  min_variance: 1.0e-9                  # floor on the variance of a fused value [unit^2], 1e-15..1, default 1e-9
global:                         # map-frame filter (same inputs here)
  two_d_mode: false                     # planar mode: z, roll, pitch, their rates and az held at 0 [bool], default false
  process_noise: [0.03, 0.03, 0.4, 0.03, 0.03, 0.06, 0.025, 0.025, 0.05, 0.002, 0.002, 0.004, 0.01, 0.01, 0.01]  # diagonal of Q, P += Q dt (x y z roll pitch yaw vx vy vz vroll vpitch vyaw ax ay az) [unit^2/s], 0..1e6 each, default robot_localization's [0.05 0.05 0.06 0.03 0.03 0.06 0.025 0.025 0.04 0.01 0.01 0.02 0.01 0.01 0.015]
  initial_covariance: [1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9]  # diagonal of the initial estimate covariance [unit^2], 1e-12..1e6 each, default all 1e-9
  dynamic_process_noise: false          # scale the pose block of Q by the squared speed [bool], default false
  out_of_order_tolerance: 0.0           # late data within this are fused without prediction, older rejected [s], 0..10, default 0
  min_variance: 1.0e-9                  # floor on the variance of a fused value [unit^2], 1e-15..1, default 1e-9
imu0:                         # the Jackal IMU (robot_localization imu0)
  enabled: true                         # use this sensor [bool], default true
  topic: /imu/data                      # topic [string]
  frame_id: base_link                   # frame of the data; mount base_link->frame from TF / --static-tf [string]
  config: [0, 0, 0,  1, 1, 1,  0, 0, 0,  1, 1, 1,  1, 1, 1]  # fused variables, 0/1 each: x y z, roll pitch yaw, vx vy vz, vroll vpitch vyaw, ax ay az; default all 0
  use_in_local: true                    # fused by the local (odom) filter [bool], default true
  use_in_global: true                   # fused by the global (map) filter [bool], default true
  covariance_override: [0, 0, 0,  0, 0, 0,  0, 0, 0,  0, 0, 0,  0, 0, 0]  # variance used instead of the message's when > 0 [unit^2], 0..1e6 each, default all 0 (use the message)
  pose_rejection_threshold: 1.0e+9       # Mahalanobis gate of the pose part [sigma], 0.1..1e9, default 1e9 (off)
  twist_rejection_threshold: 1.0e+9      # Mahalanobis gate of the twist part [sigma], 0.1..1e9, default 1e9 (off)
  acceleration_rejection_threshold: 1.0e+9  # Mahalanobis gate of the acceleration part [sigma], 0.1..1e9, default 1e9 (off)
  remove_gravitational_acceleration: true  # IMU: subtract gravity using the message orientation [bool], default true
  timeout: 0.1                          # timed out (diagnostic ERROR) after this long without accepted data [s], 0.001..1e4, default 0.5
  max_age: 1.0                          # data older than the newest stamp by more than this are stale [s], 0.001..1e4, default 1.0
imu1:                         # unused
  enabled: false                        # use this sensor [bool], default true
  topic: /imu2/data                     # topic [string]
  frame_id: base_link                   # frame of the data; mount base_link->frame from TF / --static-tf [string]
  config: [0, 0, 0,  0, 0, 0,  0, 0, 0,  0, 0, 0,  0, 0, 0]  # fused variables, 0/1 each: x y z, roll pitch yaw, vx vy vz, vroll vpitch vyaw, ax ay az; default all 0
  use_in_local: true                    # fused by the local (odom) filter [bool], default true
  use_in_global: true                   # fused by the global (map) filter [bool], default true
  covariance_override: [0, 0, 0,  0, 0, 0,  0, 0, 0,  0, 0, 0,  0, 0, 0]  # variance used instead of the message's when > 0 [unit^2], 0..1e6 each, default all 0 (use the message)
  pose_rejection_threshold: 1.0e+9       # Mahalanobis gate of the pose part [sigma], 0.1..1e9, default 1e9 (off)
  twist_rejection_threshold: 1.0e+9      # Mahalanobis gate of the twist part [sigma], 0.1..1e9, default 1e9 (off)
  acceleration_rejection_threshold: 1.0e+9  # Mahalanobis gate of the acceleration part [sigma], 0.1..1e9, default 1e9 (off)
  remove_gravitational_acceleration: true  # IMU: subtract gravity using the message orientation [bool], default true
  timeout: 0.5                          # timed out (diagnostic ERROR) after this long without accepted data [s], 0.001..1e4, default 0.5
  max_age: 1.0                          # data older than the newest stamp by more than this are stale [s], 0.001..1e4, default 1.0
odom0:                         # the Jackal wheel odometry (robot_localization odom0)
  enabled: true                         # use this sensor [bool], default true
  topic: /jackal_velocity_controller/odom  # topic [string]
  frame_id: base_link                   # frame of the data; mount base_link->frame from TF / --static-tf [string]
  config: [0, 0, 0,  0, 0, 0,  1, 1, 1,  0, 0, 1,  0, 0, 0]  # fused variables, 0/1 each: x y z, roll pitch yaw, vx vy vz, vroll vpitch vyaw, ax ay az; default all 0
  use_in_local: true                    # fused by the local (odom) filter [bool], default true
  use_in_global: true                   # fused by the global (map) filter [bool], default true
  covariance_override: [0, 0, 0,  0, 0, 0,  0, 0, 0,  0, 0, 0,  0, 0, 0]  # variance used instead of the message's when > 0 [unit^2], 0..1e6 each, default all 0 (use the message)
  pose_rejection_threshold: 1.0e+9       # Mahalanobis gate of the pose part [sigma], 0.1..1e9, default 1e9 (off)
  twist_rejection_threshold: 1.0e+9      # Mahalanobis gate of the twist part [sigma], 0.1..1e9, default 1e9 (off)
  acceleration_rejection_threshold: 1.0e+9  # Mahalanobis gate of the acceleration part [sigma], 0.1..1e9, default 1e9 (off)
  remove_gravitational_acceleration: false  # IMU: subtract gravity using the message orientation [bool], default true
  timeout: 0.1                          # timed out (diagnostic ERROR) after this long without accepted data [s], 0.001..1e4, default 0.5
  max_age: 1.0                          # data older than the newest stamp by more than this are stale [s], 0.001..1e4, default 1.0
gps0:                         # unused
  enabled: false                        # use this sensor [bool], default true
  topic: /gps/fix                       # topic [string]
  frame_id: gps_link                    # frame of the data; mount base_link->frame from TF / --static-tf [string]
  config: [1, 1, 0,  0, 0, 0,  0, 0, 0,  0, 0, 0,  0, 0, 0]  # fused variables, 0/1 each: x y z, roll pitch yaw, vx vy vz, vroll vpitch vyaw, ax ay az; default all 0
  use_in_local: false                   # fused by the local (odom) filter [bool], default true
  use_in_global: true                   # fused by the global (map) filter [bool], default true
  covariance_override: [0, 0, 0,  0, 0, 0,  0, 0, 0,  0, 0, 0,  0, 0, 0]  # variance used instead of the message's when > 0 [unit^2], 0..1e6 each, default all 0 (use the message)
  pose_rejection_threshold: 1.0e+9       # Mahalanobis gate of the pose part [sigma], 0.1..1e9, default 1e9 (off)
  twist_rejection_threshold: 1.0e+9      # Mahalanobis gate of the twist part [sigma], 0.1..1e9, default 1e9 (off)
  acceleration_rejection_threshold: 1.0e+9  # Mahalanobis gate of the acceleration part [sigma], 0.1..1e9, default 1e9 (off)
  remove_gravitational_acceleration: false  # IMU: subtract gravity using the message orientation [bool], default true
  timeout: 0.5                          # timed out (diagnostic ERROR) after this long without accepted data [s], 0.001..1e4, default 0.5
  max_age: 1.0                          # data older than the newest stamp by more than this are stale [s], 0.001..1e4, default 1.0
heading0:                      # unused here (the Jackal bags have no fisheye camera); see config/localization.yaml
  enabled: false                        # use this sensor [bool], default false
  topic: /row_heading/yaw               # geometry_msgs/PoseWithCovarianceStamped, yaw and its variance (covariance[35]) used [string]
  frame_id: base_link                   # frame of the data; mount base_link->frame from TF / --static-tf [string]
  config: [0, 0, 0,  0, 0, 1,  0, 0, 0,  0, 0, 0,  0, 0, 0]  # fused variables, 0/1 each: x y z, roll pitch yaw, vx vy vz, vroll vpitch vyaw, ax ay az; default yaw only
  use_in_local: false                   # fused by the local (odom) filter [bool], default false
  use_in_global: true                   # fused by the global (map) filter [bool], default true
  covariance_override: [0, 0, 0,  0, 0, 0,  0, 0, 0,  0, 0, 0,  0, 0, 0]  # variance used instead of the message's when > 0 [unit^2], 0..1e6 each, default all 0 (use the message)
  pose_rejection_threshold: 5.0         # Mahalanobis gate of the yaw [sigma], 0.1..1e9, default 5
  twist_rejection_threshold: 1.0e+9      # unused (no twist part) [sigma], 0.1..1e9, default 1e9 (off)
  acceleration_rejection_threshold: 1.0e+9  # unused [sigma], 0.1..1e9, default 1e9 (off)
  remove_gravitational_acceleration: false  # unused [bool], default true
  timeout: 2.0                          # timed out (diagnostic ERROR) after this long without accepted data; no estimate in the headland turns [s], 0.001..1e4, default 2
  max_age: 1.0                          # data older than the newest stamp by more than this are stale [s], 0.001..1e4, default 1.0
imu_yaw_offset:                  # IMU compass offsets learned from heading0 (each IMU's yaw - the heading; subtracted before the global filter fuses the IMU yaw); only while heading0 samples arrive
  enabled: true                         # learn and apply the offsets [bool], default true
  sigma: 0.1                            # prior std of each offset [rad], 1e-6..1, default 0.1
  random_walk: 1.0e-4                   # random walk of the offsets [rad/sqrt(s)], 0..1, default 1e-4
  imu_noise: 0.01                       # std of the IMU yaw's white noise, not its offset (sim: imu/heading_noise) [rad], 1e-6..1, default 0.01
  rejection_threshold: 5.0              # Mahalanobis gate of an offset update [sigma], 0.1..1e9, default 5
  max_age: 0.2                          # the IMU yaw used is at most this older than the heading sample [s], 0.001..10, default 0.2
navsat:                          # GPS fix <-> map frame (GeographicLib local tangent plane: no UTM zones)
  use_datum: false                      # map frame from datum instead of the first good fix [bool], default false
  datum: [0.0, 0.0, 0.0, 0.0]           # latitude [deg], longitude [deg], altitude [m], heading of map x in ENU [rad, 0 = east]; -360..1e5, default [0 0 0 0]
  magnetic_declination: 0.0             # added to the IMU yaw, east positive [rad], -3.1416..3.1416, default 0
  yaw_offset: 0.0                       # IMU yaw + offset = 0 when facing east [rad], -6.2832..6.2832, default 0
  lever_arm: [0.0, 0.0, 0.0]            # GPS antenna in base_link, used unless TF gives base_link->gps_link [m], -10..10 each, default [0.24 0 2.46] (URDF: 2.46 m mast)
  min_status: 0                         # lowest accepted NavSatStatus (-1 no fix, 0 fix, 1 SBAS, 2 RTK), -1..2, default 0
  degraded_hold_time: 0.0                # after an RTK-fixed fix, float/single fixes are not fused for this long: dead reckoning through short float stretches (their errors are correlated for tens of seconds) [s], 0..3600, default 0 (off)
  zero_altitude: false                  # force the map z of fixes to 0 [bool], default false
  min_variance: 1.0e-6                  # floor on the fix position variance [m^2], 1e-12..1e4, default 1e-6
parameter_estimation:            # Wan-Nelson parameter filter (odometry scale, lateral slip, gyro biases), fed back
  enabled: false                        # run it and feed the estimates back [bool], default false
  estimate_odometry_scale: true         # estimate true/encoder distance [bool], default true
  estimate_slip: false                  # estimate the lateral slip coefficient [bool], default false
  estimate_gyro_bias: true              # estimate the gyro bias of each IMU [bool], default true
  initial_scale: 1.0                    # prior odometry scale [-], 0.5..1.5, default 1
  scale_sigma: 0.05                     # prior std of the scale [-], 1e-6..1, default 0.05
  scale_random_walk: 1.0e-4             # random walk of the scale [1/sqrt(s)], 0..1, default 1e-4
  scale_min: 0.5                        # lowest scale [-], 0.1..1, default 0.5
  scale_max: 1.5                        # highest scale [-], 1..10, default 1.5
  slip_sigma: 0.05                      # prior std of the lateral slip [1/(rad/s)], 1e-6..10, default 0.05
  slip_random_walk: 1.0e-4              # random walk of the slip [1/(rad/s)/sqrt(s)], 0..1, default 1e-4
  bias_sigma: 0.01                      # prior std of each gyro bias [rad/s], 1e-8..1, default 0.01
  bias_random_walk: 1.0e-5              # random walk of the biases [rad/s/sqrt(s)], 0..1, default 1e-5
  bias_max: 0.2                         # clamp on each bias [rad/s], 0..10, default 0.2
  scale_window: 2.0                     # odometry window between two fixes [s], 0.05..600, default 2
  min_distance: 0.5                     # windows with less odometry travel are skipped [m], 0..1000, default 0.5
  odometry_noise: 1.0e-3                # odometry displacement variance per metre travelled [m^2/m], 0..10, default 1e-3
  bias_window: 2.0                      # gyro window [s], 0.05..600, default 2
  max_window: 10.0                      # longer windows (GPS outages) are dropped [s], 0.1..3600, default 10
  rejection_threshold: 5.0              # Mahalanobis gate [sigma], 0.1..1e9, default 5
