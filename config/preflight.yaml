# preflight node: what the rover must show before the harvest may start, struct
# cotton_rover::preflight::PreflightParams (include/cotton_rover/preflight/preflight.h).  Loaded into
# the node's private namespace by launch/include/preflight.launch, which sets the topics from
# rover.launch's arguments.  Every key: description [unit], range (or the allowed values), default.
# Each topic group: enabled (check it, true | false), topic, min_rate (slower FAILs) [Hz] 0..10000,
# max_rate (faster WARNs: a wrong driver setting or two drivers) [Hz] 0..100000 and >= min_rate,
# frame_id (the expected header frame, 'any' = not checked).
window: 5.0                    # observation window before the table (and between tables) [s], 0.5..600, default 5
repeat: true                   # keep checking every window, republish, reprint when a result changes (GPS reaching RTK fixed), true | false, default true
imu1:                          # first Phidget 1044 (sensor_msgs/Imu), default /imu_link1/data 50..1000 Hz in imu1_link
  enabled: true
  topic: /imu_link1/data
  min_rate: 50.0
  max_rate: 1000.0
  frame_id: imu1_link
imu2:                          # second Phidget 1044 (rear half), default /imu_link2/data 50..1000 Hz in imu2_link
  enabled: true
  topic: /imu_link2/data
  min_rate: 50.0
  max_rate: 1000.0
  frame_id: imu2_link
gps:                           # gps_node's sensor_msgs/NavSatFix, default /gps/fix 0.8..50 Hz in gps_link
  enabled: true
  topic: /gps/fix
  min_rate: 0.8
  max_rate: 50.0
  frame_id: gps_link
left_image:                    # ZED left image (sensor_msgs/Image), default camera/left/image_raw 5..120 Hz
  enabled: true
  topic: camera/left/image_raw
  min_rate: 5.0
  max_rate: 120.0
  frame_id: camera_left_optical_frame
right_image:                   # ZED right image, default camera/right/image_raw 5..120 Hz
  enabled: true
  topic: camera/right/image_raw
  min_rate: 5.0
  max_rate: 120.0
  frame_id: camera_right_optical_frame
left_info:                     # left sensor_msgs/CameraInfo, default camera/left/camera_info 5..120 Hz
  enabled: true
  topic: camera/left/camera_info
  min_rate: 5.0
  max_rate: 120.0
  frame_id: camera_left_optical_frame
right_info:                    # right sensor_msgs/CameraInfo, default camera/right/camera_info 5..120 Hz
  enabled: true
  topic: camera/right/camera_info
  min_rate: 5.0
  max_rate: 120.0
  frame_id: camera_right_optical_frame
drive_status:                  # drive_bridge's DriveStatus (also: link up, protocol version), default drive/status 10..1000 Hz
  enabled: true
  topic: drive/status
  min_rate: 10.0
  max_rate: 1000.0
  frame_id: any
manipulator_status:            # manipulator_bridge's ManipulatorStatus (link, protocol version), default manipulator/status 10..1000 Hz
  enabled: true
  topic: manipulator/status
  min_rate: 10.0
  max_rate: 1000.0
  frame_id: any
base_frame: base_link          # robot body frame, non-empty string, default base_link
tf_frames: "imu1_link imu2_link gps_link camera_left_optical_frame camera_right_optical_frame manipulator_link" # space-separated frames that need a transform from base_frame, non-empty, default these six
require_rtk_fixed: true        # GPS not in RTK fixed FAILs (false: WARNs), true | false, default true
navigation_ns: /navigation     # where the navigation node's parameters are (its path_file is checked with control::loadPath), non-empty, default /navigation
pose_topic: /odometry/global   # nav_msgs/Odometry of base_link in map: distance to the path start when the path has no lat/lon, non-empty, default /odometry/global
max_start_distance: 3.0        # the rover farther than this from the path's first point FAILs [m], 0.1..1000, default 3
recording_dir: ~/.ros/cotton_rover/runs  # where the run is recorded (nearest existing parent checked), non-empty, default ~/.ros/cotton_rover/runs
min_free_space: 2.0            # free space needed there (less FAILs, less than twice WARNs) [GB], 0..10000, default 2
min_year: 2024                 # a system clock before this year FAILs (the Jetson has no RTC battery by default) [year], 2000..2100, default 2024
max_clock_offset: 2.0          # system clock vs the GPS time of gps/time_reference; more FAILs [s], 0.01..3600, default 2
