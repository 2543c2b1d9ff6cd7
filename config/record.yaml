# scripts/record_run (launch/include/record.launch): what one run records with rosbag record.
# Read by record_run itself (not the parameter server) and copied into every run's config/.
# Every key: meaning [unit], range, default.  docs/record.md explains the run directory;
# the topic set is the contract shared with the replay and the report tools.
buffsize_mb: 1024                  # rosbag record's message queue; full-rate images need room while a split closes [MB], 0 (= unlimited)..65536, default 1024
chunksize_kb: 768                  # uncompressed chunk written (and lz4-compressed) at a time: at most this is lost besides the open split [KB], 16..65536, default 768
min_free_space: "1G"               # rosbag record stops writing when the disk has less free space (warns below 5x), rosbag size text (k, M, G), default 1G
repeat_latched: true               # repeat latched messages (/tf_static, /navigation/path, /harvest/structure) at the start of every split, so each split stands alone, true|false, default true
tcpnodelay: true                   # subscribe with TCP_NODELAY (small messages are not batched by the kernel), true|false, default true
topics:                            # recorded in every run, at full rate; list of topic names, non-empty
  - /imu_link1/data
  - /imu_link2/data
  - /wheel_odom
  - /gps/fix
  - /drive/status
  - /drive/command
  - /manipulator/status
  - /manipulator/command
  - /odometry/local
  - /odometry/global
  - /odometry/gps
  - /gps/filtered
  - /localization/model_parameters
  - /navigation/status
  - /navigation/command
  - /navigation/cross_track_error
  - /navigation/path
  - /harvest/state
  - /harvest/events
  - /harvest/structure
  - /bolls/detections
  - /diagnostics
  - /tf
  - /tf_static
  - /camera/left/camera_info
  - /camera/right/camera_info
  - /rosout_agg
images_throttled:                  # added with images:=throttled (default): scripts/image_throttle's stereo pairs at image_rate; list of topic names
  - /camera/left/image_throttled
  - /camera/right/image_throttled
images_full:                       # added with images:=full: every camera frame (about 55 MB/s for two 1280x720 bgr8 streams at 10 Hz before lz4); list of topic names
  - /camera/left/image_raw
  - /camera/right/image_raw
simulator:                         # added when the run has a scenario (sim.launch, demo.launch): the simulator's truth; list of topic names
  - /ground_truth/odom
  - /ground_truth/bolls
