# GPS outage (issue 16): the paper field (paper_field.yaml, same seed, zones and hydraulics) with a
# 10 s GPS outage in the middle of row 1: no fix over the 4 m of row 0 (the paper's 1st row) that
# the rover covers in 10 s at its 0.40 m/s cruise speed, x = 7.25 .. 11.25 m.  The filter bridges
# it on the IMUs and the wheel encoders.
# Every key: value  # description [unit] default <default>, range [lo, hi].  Units SI, angles rad.
# map = ENU at field/latitude, longitude, altitude; rows start at field/row_start and run along
# field/row_heading; row i lies i x row_spacing to the right of row 0.
seed: 2019  # random seed: same seed, same run [-] default 1, range [0, 2147483647]
step: 0.005  # physics step [s] default 0.005, range [0.0005, 0.05]
noise: true  # sensor noise and biases on [bool] default true
start_pose: [-2.5, 0, 0]  # base_link [x, y, yaw] in map at t = 0 [m, m, rad] default [-3, 0, 0]
start_articulation: 0  # articulation at t = 0 [rad] default 0, range [-1.4, 1.4]
drive_status_rate: 20  # drive status (encoders) rate (estimate) [Hz] default 20, range [1, 500]
manipulator_status_rate: 20  # manipulator status rate [Hz] default 20, range [1, 500]
field:
  latitude: 31.472985  # geodetic origin of map (paper field) [deg] default 31.472985, range [-89, 89]
  longitude: -83.531228  # geodetic origin of map (paper field) [deg] default -83.531228, range [-180, 180]
  altitude: 110  # ellipsoidal height of the origin (estimate) [m] default 110, range [-500, 9000]
  row_count: 2  # number of crop rows (paper: 2) [rows] default 2, range [0, 200]
  row_length: 18.5  # row length (paper: 18.5) [m] default 18.5, range [0.5, 2000]
  row_spacing: 0.91  # row centre spacing (paper: 0.91) [m] default 0.91, range [0.3, 3]
  row_heading: 0  # ENU yaw of the rows, 0 = east [rad] default 0, range [-3.141592654, 3.141592654]
  row_start: [0, 0]  # map [x, y] of the first row's start; further rows lie to its right [m] default [0, 0]
  headland_width: 6  # headland beyond both row ends (turning space) (estimate) [m] default 6, range [0, 100]
  plant_spacing: 0.25  # plant spacing along a row (estimate) [m] default 0.25, range [0.05, 2]
  plant_height: 1.2  # mean plant height (estimate) [m] default 1.2, range [0.2, 2.5]
  plant_height_std: 0.1  # plant height spread (estimate) [m] default 0.1, range [0, 1]
  canopy_radius: 0.35  # foliage radius around the row (estimate) [m] default 0.35, range [0.05, 1]
  leaves_per_plant: 16  # leaves drawn per plant (estimate) [leaves] default 16, range [0, 500]
  leaf_size: 0.06  # leaf half-length (estimate) [m] default 0.06, range [0.01, 0.3]
  bolls_per_plant: 4  # mean bolls per plant, Poisson (estimate, ~16-22 bolls/m as in the paper's tests) [bolls] default 4, range [0, 50]
  open_fraction: 0.9  # probability a boll is open (estimate) [1] default 0.9, range [0, 1]
  boll_height_min: 0.25  # lowest boll, fraction of plant height [1] default 0.25, range [0, 1.2]
  boll_height_max: 1  # highest boll, fraction of plant height [1] default 1, range [0, 1.2]
  boll_lateral_std: 0.14  # boll offset across the row, std (estimate; some fall outside the 0.60 m reach) [m] default 0.14, range [0, 1]
  boll_along_std: 0.05  # boll offset along the row, std (estimate) [m] default 0.05, range [0, 1]
  boll_diameter: 0.065  # mean open-boll diameter (estimate) [m] default 0.065, range [0.01, 0.2]
  boll_diameter_std: 0.01  # boll diameter std (estimate) [m] default 0.01, range [0, 0.1]
  ground:
    slip_longitudinal: 0.02  # longitudinal slip: ground distance = wheel distance x (1 - s) (estimate) [1] default 0.02, range [0, 0.9]
    slip_lateral: 0  # outward lateral skid velocity per unit of speed x yaw rate (estimate) [1/(rad/s)] default 0, range [0, 2]
    slip_yaw: 0  # fraction of the kinematic yaw rate lost to tyre scrub (estimate) [1] default 0, range [0, 0.9]
  terrain:
    amplitude: 0.02  # ground height undulation amplitude (per wave, 3 waves) (estimate) [m] default 0.02, range [0, 0.5]
    wavelength: 4  # undulation wavelength (estimate) [m] default 4, range [0.5, 100]
  slope:
    cross_slope: 0  # side slope across the rows, + = ground rises to the rows' left; 0 = flat (estimate) [rad] default 0, range [-0.35, 0.35]
    drift_gain: 0  # downhill drift: v_lat = gain x |v| x sin(roll); 1 / normalised cornering stiffness [1/rad], estimate 0.15 on soft soil; 0 = off [1] default 0, range [0, 2]
  ruts:
    rate: 0  # ruts and clods per metre driven (Poisson); 0 = off (estimate) [1/m] default 0, range [0, 20]
    heading_std: 0  # heading kick std per event (estimate) [rad] default 0, range [0, 0.3]
    lateral_std: 0  # lateral shift std per event (estimate) [m] default 0, range [0, 0.3]
    length: 0.3  # distance over which one kick is spread (estimate) [m] default 0.3, range [0.02, 5]
  row_slip_std: 0  # each row's slip_longitudinal = the zone's + N(0, std), drawn per row from the seed; 0 = off (estimate) [1] default 0, range [0, 0.3]
drive:
  geometry:
    front_length: 0.91  # front axle to articulation joint [m] default 0.91, range [0.1, 5]
    rear_length: 0.91  # articulation joint to rear axle [m] default 0.91, range [0.1, 5]
    max_articulation: 0.7853981634  # articulation limit [rad] default 0.7853981634, range [0.01, 1.4]
  track_width: 1.82  # front wheel track (paper: 212 cm width - 30 cm tyre) [m] default 1.82, range [0.5, 4]
  engine_idle_rpm: 1200  # engine idle speed (estimate) [rpm] default 1200, range [500, 2500]
  engine_max_rpm: 2500  # engine speed at full throttle (paper: Kohler CH20S, 2500) [rpm] default 2500, range [1000, 5000]
  engine_time_constant: 0.6  # engine speed lag (estimate) [s] default 0.6, range [0.01, 10]
  swashplate_travel: 0.1016  # swashplate servo stroke (paper: HDA4, 10.16 cm) [m] default 0.1016, range [0.01, 0.5]
  swashplate_dead_band: 0.025  # servo travel around centre with no flow change (paper: ~2.5 cm) [m] default 0.025, range [0, 0.09]
  swashplate_slew_rate: 0.025  # servo speed (estimate; the paper calls it slow) [m/s] default 0.025, range [0.001, 1]
  max_speed: 1.2  # wheel surface speed at full stroke and max rpm (estimate) [m/s] default 1.2, range [0.05, 5]
  speed_time_constant: 0.5  # lag of wheel speed behind pump flow (estimate) [s] default 0.5, range [0.01, 10]
  articulation_rate: 0.15  # articulation swing rate with a relay on, at max rpm; scales with rpm (estimate) [rad/s] default 0.15, range [0.005, 2]
  articulation_drift: 0  # articulation creep with both relays off (estimate: 0, the valve holds) [rad/s] default 0, range [-0.1, 0.1]
  relay_delay: 0.15  # transport delay from a relay switching to the cylinder moving or stopping: relay pull-in, DCV spool shift, pressure build-up in the hoses (estimate 0.15; 0 = none) [s] default 0, range [0, 2]
  pot_time_constant: 0.05  # first-order lag of the articulation pot reading: linkage compliance and the ADC's RC filter (estimate 0.05; 0 = none) [s] default 0, range [0, 2]
  encoders:
    pulses_per_rev: 1024  # encoder pulses per wheel revolution, counted 4x (paper: 1024) [pulses/rev] default 1024, range [1, 100000]
    wheel_circumference: 1.9151  # front tyre rolling circumference (paper: 1.9151) [m] default 1.9151, range [0.1, 10]
    scale_error_left: 0  # left count scale error, tyre deflection etc. (estimate: 0) [1] default 0, range [-0.2, 0.2]
    scale_error_right: 0  # right count scale error [1] default 0, range [-0.2, 0.2]
  pot:
    centre_counts: 512  # ADC reading at zero articulation (estimate) [counts] default 512, range [0, 1023]
    counts_per_rad: 300  # pot gain (estimate: +-45 deg spans ~470 of 1024 counts) [counts/rad] default 300, range [10, 5000]
    noise_counts: 1  # ADC noise std (estimate) [counts] default 1, range [0, 50]
    bias: 0  # pot mounting offset (estimate: 0) [rad] default 0, range [-0.3, 0.3]
drive_controller:
  control_rate: 50  # firmware loop rate (estimate) [Hz] default 50, range [1, 1000]
  watchdog_timeout: 0.25  # safe state without a valid command for this long; 0 = off (DriveCommand.msg: 0.25) [s] default 0.25, range [0, 10]
  articulation_on_error: 0.035  # articulation error that switches a relay on (hysteresis, estimate) [rad] default 0.035, range [0, 0.5]
  articulation_off_error: 0.01  # articulation error within which the relay switches off (estimate) [rad] default 0.01, range [0, 0.5]
  min_off_time: 0.1  # relays stay off this long before switching on again (firmware/common: 0.1; 0 = none) [s] default 0, range [0, 2]
  articulation_queue: 0  # targets arriving faster than the machine reacts: 0 = the newest replaces the old (firmware/common DriveCore); N = the paper's firmware (estimate): each new target queued (up to N, further ones lost) and worked on for articulation_move_time before the next [targets] default 0, range [0, 1000]
  articulation_move_time: 0.25  # with articulation_queue > 0: time each queued target is worked on (a relay cycle of the paper's firmware, estimate 0.25) [s] default 0.25, range [0.01, 10]
  max_articulation: 0.7853981634  # articulation target clamp (paper: 45 deg) [rad] default 0.7853981634, range [0.01, 1.4]
  pot_centre_counts: 512  # firmware's pot calibration: counts at zero articulation [counts] default 512, range [0, 1023]
  pot_counts_per_rad: 300  # firmware's pot calibration gain [counts/rad] default 300, range [10, 5000]
  pot_min_valid: 20  # lowest plausible pot reading [counts] default 20, range [0, 1023]
  pot_max_valid: 1003  # highest plausible pot reading [counts] default 1003, range [0, 1023]
  stall_timeout: 2  # relay on without movement for this long = stall fault (estimate) [s] default 2, range [0.1, 60]
  stall_min_change: 0.02  # movement that counts as progress for the stall check [rad] default 0.02, range [0.001, 0.5]
  speed_window: 0.2  # encoder speed estimate window [s] default 0.2, range [0.02, 5]
  pulses_per_rev: 1024  # encoder resolution (paper: 1024) [pulses/rev] default 1024, range [1, 100000]
  wheel_circumference: 1.9151  # paper: 1.9151 [m] default 1.9151, range [0.1, 10]
manipulator:
  horizontal:
    travel: 0.6  # travel between home and end switch (paper: 0.60 / 1.90) [m] default 0.6, range [0.05, 5]
    steps_per_rev: 400  # micro-stepping drive setting (paper: 400) [steps/rev] default 400, range [1, 100000]
    pulley_teeth: 20  # belt pulley tooth count (estimate: 20 -> 60 mm/rev) [teeth] default 20, range [5, 200]
    belt_pitch: 0.003  # toothed belt pitch (paper: 3 mm) [m] default 0.003, range [0.001, 0.02]
    max_speed: 1.5  # belt speed limit (paper: 1.5) [m/s] default 1.5, range [0.01, 5]
    acceleration: 3  # move acceleration (estimate) [m/s^2] default 3, range [0.05, 50]
    home_speed: 0.1  # homing approach speed (estimate) [m/s] default 0.1, range [0.005, 1]
    overtravel: 0.01  # switch to hard stop distance (estimate) [m] default 0.01, range [0, 0.2]
    start_position: 0.1  # true axis position at power-up, unknown to the firmware until homing [m] default 0.1, range [-0.2, 5]
  vertical:
    travel: 1.9  # travel between home and end switch (paper: 0.60 / 1.90) [m] default 1.9, range [0.05, 5]
    steps_per_rev: 400  # micro-stepping drive setting (paper: 400) [steps/rev] default 400, range [1, 100000]
    pulley_teeth: 20  # belt pulley tooth count (estimate: 20 -> 60 mm/rev) [teeth] default 20, range [5, 200]
    belt_pitch: 0.003  # toothed belt pitch (paper: 3 mm) [m] default 0.003, range [0.001, 0.02]
    max_speed: 1.5  # belt speed limit (paper: 1.5) [m/s] default 1.5, range [0.01, 5]
    acceleration: 3  # move acceleration (estimate) [m/s^2] default 3, range [0.05, 50]
    home_speed: 0.1  # homing approach speed (estimate) [m/s] default 0.1, range [0.005, 1]
    overtravel: 0.01  # switch to hard stop distance (estimate) [m] default 0.01, range [0, 0.2]
    start_position: 0.3  # true axis position at power-up, unknown to the firmware until homing [m] default 0.3, range [-0.2, 5]
  base_position: [0.54, 0.3, 0.27]  # manipulator_link (nozzle at home) in base_link (choice: x at the camera, 0.27 m clearance) [m] default [0.54, 0.3, 0.27]
  default_speed: 0.5  # belt speed when max_speed = 0 (estimate) [m/s] default 0.5, range [0.01, 5]
  watchdog_timeout: 0.25  # stop and vacuum/brush off without a command for this long; 0 = off (ManipulatorStatus.msg: 0.25) [s] default 0.25, range [0, 10]
  vacuum_time_constant: 0.5  # suction build-up lag (estimate) [s] default 0.5, range [0.01, 10]
  hose_transit_time: 0.15  # a picked boll's travel from the nozzle to the hose beam-break sensor (estimate) [s] default 0.15, range [0, 5]
  hose_pulse_time: 0.03  # beam interrupted while a boll passes the sensor; the firmware needs >= 3 ms (estimate) [s] default 0.03, range [0.004, 1]
pick:
  capture_distance: 0.04  # nozzle centre to boll surface distance at which suction engages the boll (estimate) [m] default 0.04, range [0, 0.5]
  dwell_time: 0.5  # engaged time before the pick resolves (estimate) [s] default 0.5, range [0, 10]
  max_success: 0.97  # success probability at zero error (calibrated) [1] default 0.97, range [0, 1]
  alignment_std: 0.05  # alignment error scale (calibrated) [m] default 0.05, range [0.001, 1]
  nozzle_diameter: 0.076  # vacuum hose diameter (paper: 3 in) [m] default 0.076, range [0.01, 0.3]
  oversize_slope: 3  # success loss per unit of diameter/nozzle above 0.8 (estimate) [1] default 3, range [0, 100]
  adhesion_weight: 0.15  # success loss for a firmly held boll (estimate) [1] default 0.15, range [0, 1]
  brush_off_factor: 0.3  # success factor without the brush roll (estimate) [1] default 0.3, range [0, 1]
  retry_factor: 0.6  # success factor per earlier failed attempt (estimate) [1] default 0.6, range [0, 1]
  drop_probability: 0.05  # probability a failed pick knocks the boll to the ground (estimate) [1] default 0.05, range [0, 1]
imu1:
  enabled: true  # publish this IMU [bool] default true
  rate: 100  # sample rate (estimate; the 1044 does up to 250) [Hz] default 100, range [1, 1000]
  frame_id: imu1_link  # frame of the samples [text] default imu1_link
  position: [0.23, 0, 0.95]  # mount point in base_link [m] default [0.23, 0, 0.95]
  gyro_noise: 0.0017  # gyro white noise std per sample (estimate) [rad/s] default 0.0017, range [0, 1]
  gyro_bias: 0.002  # std of the turn-on gyro bias per axis (estimate) [rad/s] default 0.002, range [0, 0.5]
  gyro_bias_walk: 2e-05  # gyro bias random walk (estimate) [rad/s/sqrt(s)] default 2e-05, range [0, 0.1]
  accel_noise: 0.05  # accelerometer noise std incl. engine vibration (estimate) [m/s^2] default 0.05, range [0, 10]
  accel_bias: 0.02  # std of the turn-on accelerometer bias (estimate) [m/s^2] default 0.02, range [0, 2]
  tilt_noise: 0.003  # roll/pitch noise of the fused orientation (estimate) [rad] default 0.003, range [0, 0.5]
  heading_noise: 0.01  # yaw noise of the fused orientation (estimate) [rad] default 0.01, range [0, 1]
  heading_bias: 0.03  # constant heading error of the compass after calibration (estimate) [rad] default 0.03, range [-1, 1]
imu2:
  enabled: true  # publish this IMU [bool] default true
  rate: 100  # sample rate (estimate; the 1044 does up to 250) [Hz] default 100, range [1, 1000]
  frame_id: imu2_link  # frame of the samples [text] default imu2_link
  position: [0.08, 0, 1.32]  # mount point in base_link [m] default [0.08, 0, 1.32]
  gyro_noise: 0.0017  # gyro white noise std per sample (estimate) [rad/s] default 0.0017, range [0, 1]
  gyro_bias: 0.002  # std of the turn-on gyro bias per axis (estimate) [rad/s] default 0.002, range [0, 0.5]
  gyro_bias_walk: 2e-05  # gyro bias random walk (estimate) [rad/s/sqrt(s)] default 2e-05, range [0, 0.1]
  accel_noise: 0.05  # accelerometer noise std incl. engine vibration (estimate) [m/s^2] default 0.05, range [0, 10]
  accel_bias: 0.02  # std of the turn-on accelerometer bias (estimate) [m/s^2] default 0.02, range [0, 2]
  tilt_noise: 0.003  # roll/pitch noise of the fused orientation (estimate) [rad] default 0.003, range [0, 0.5]
  heading_noise: 0.01  # yaw noise of the fused orientation (estimate) [rad] default 0.01, range [0, 1]
  heading_bias: 0.03  # constant heading error of the compass after calibration (estimate) [rad] default 0.03, range [-1, 1]
gps:
  enabled: true  # publish fixes [bool] default true
  rate: 5  # fix rate (estimate; Reach RS up to 14 Hz) [Hz] default 5, range [0.1, 50]
  frame_id: gps_link  # frame of the fixes [text] default gps_link
  position: [0.24, 0, 2.46]  # antenna in base_link (paper: 2.46 m mast) [m] default [0.24, 0, 2.46]
  fix: rtk_fixed  # fix mode outside GPS zones [rtk_fixed|rtk_float|single|none] default rtk_fixed
  dropout_probability: 0  # probability a fix is lost outside GPS zones [1] default 0, range [0, 1]
  rtk_fixed_std: 0.01  # horizontal error std, RTK fixed (estimate) [m] default 0.01, range [0, 10]
  rtk_float_std: 0.25  # horizontal error std, RTK float (estimate) [m] default 0.25, range [0, 10]
  single_std: 1.5  # horizontal error std, single point (estimate) [m] default 1.5, range [0, 50]
  vertical_factor: 2  # vertical / horizontal std (estimate) [1] default 2, range [0.1, 10]
  error_time_constant: 20  # correlation time of the position error; 0 = white (estimate) [s] default 20, range [0, 3600]
  covariance_scale: 1  # reported covariance = scale x true error variance [1] default 1, range [0.01, 100]
camera:
  enabled: true  # render the stereo pair [bool] default true
  rate: 10  # frame rate (paper: 10 Hz ROS rate tested) [Hz] default 10, range [0.1, 60]
  width: 1280  # image width (ZED HD720: 1280) [px] default 1280, range [16, 4416]
  height: 720  # image height (ZED HD720: 720) [px] default 720, range [16, 2484]
  fx: 700  # focal length x (ZED HD720 ~700, estimate) [px] default 700, range [10, 10000]
  fy: 700  # focal length y [px] default 700, range [10, 10000]
  cx: 640  # principal point x [px] default 640, range [0, 5000]
  cy: 360  # principal point y [px] default 360, range [0, 5000]
  baseline: 0.12  # stereo baseline (ZED: 0.12) [m] default 0.12, range [0.01, 2]
  position: [0.54, 0, 1.83]  # lens midpoint in base_link (paper: 1.83 m high) [m] default [0.54, 0, 1.83]
  left_frame_id: camera_left_optical_frame  # left optical frame [text] default camera_left_optical_frame
  right_frame_id: camera_right_optical_frame  # right optical frame [text] default camera_right_optical_frame
  lighting: sun  # direct sun (shadows) or overcast [sun|cloud] default sun
  sun_azimuth: 2.4  # ENU azimuth of the sun (estimate) [rad] default 2.4, range [-7, 7]
  sun_elevation: 0.8  # sun elevation (estimate) [rad] default 0.8, range [0.05, 1.5708]
  exposure: 1  # brightness gain [1] default 1, range [0.1, 3]
  noise: 2  # pixel noise std (estimate) [grey levels] default 2, range [0, 50]
  labels: false  # compute boxes of the visible bolls (costs time) [bool] default false
# Zones: lists of maps (keys ground_zones/<i>/..., gps_zones/<i>/...); the last listed zone that
# contains a point wins.  polygon: [x_min, y_min, x_max, y_max] (rectangle) or x0, y0, x1, y1, ...
# (>= 3 vertices), map frame [m].
#   ground_zones/<i>/name: text, for logs
#   ground_zones/<i>/ground/slip_longitudinal [1] default 0.02, range [0, 0.9]
#   ground_zones/<i>/ground/slip_lateral [1/(rad/s)] default 0, range [0, 2]
#   ground_zones/<i>/ground/slip_yaw [1] default 0, range [0, 0.9]
#   gps_zones/<i>/name: text;  gps_zones/<i>/fix: rtk_fixed|rtk_float|single|none, default rtk_float
#   gps_zones/<i>/dropout_probability [1] default 0, range [0, 1]
#   gps_zones/<i>/multipath_std: multipath under canopy, an extra Gauss-Markov horizontal error
#     (not in the reported covariance) [m] default 0, range [0, 10] (estimate)
#   gps_zones/<i>/multipath_time_constant: its correlation time [s] default 5, range [0.1, 3600] (estimate)
ground_zones:
  - name: west_headland_grass  # dry grass headland at the row starts [text]
    polygon: [-8.5, -7, 0, 6]  # rectangle [x_min, y_min, x_max, y_max] in map [m]
    ground:
      slip_longitudinal: 0.04  # ground distance = wheel distance x (1 - s) [1] default 0.02 (estimate)
      slip_lateral: 0.05  # outward skid per unit speed x yaw rate [1/(rad/s)] default 0 (estimate)
      slip_yaw: 0.05  # fraction of kinematic yaw rate lost [1] default 0 (estimate)
  - name: east_headland_wet_grass  # wet grass headland where the rover turns (paper: tyre slip) [text]
    polygon: [18.5, -7, 26, 6]  # rectangle [x_min, y_min, x_max, y_max] in map [m]
    ground:
      slip_longitudinal: 0.15  # ground distance = wheel distance x (1 - s) [1] default 0.02 (estimate)
      slip_lateral: 0.35  # outward skid per unit speed x yaw rate [1/(rad/s)] default 0 (estimate)
      slip_yaw: 0.25  # fraction of kinematic yaw rate lost [1] default 0 (estimate)
gps_zones:
  - name: outage_row_1  # no fix for 10 s in the middle of the 1st row [text]
    polygon: [7.25, -0.45, 11.25, 0.45]  # rectangle [x_min, y_min, x_max, y_max] in map [m]: 4 m = 10 s at 0.40 m/s
    fix: none  # best fix mode inside [rtk_fixed|rtk_float|single|none] default rtk_float
    dropout_probability: 1  # probability a fix is lost [1] default 0 (estimate)
    multipath_std: 0  # multipath: extra correlated horizontal error std inside [m] default 0, range [0, 10] (estimate)
    multipath_time_constant: 5  # correlation time of the multipath error [s] default 5, range [0.1, 3600] (estimate)
