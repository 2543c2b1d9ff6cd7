# path_recorder node: records the rover's pose while it is driven by hand and saves a path file.
# Loaded into the node's private namespace; struct cotton_rover::control::PathRecorderConfig
# (include/cotton_rover/control/path.h).  Every key: meaning [unit], range, default.
# docs/steering.md describes the path file format and the recorder.
min_spacing: 0.25                  # keep one pose per this distance [m], 0.02..5.0, default 0.25
max_jump: 5.0                      # reject a pose this far from the last kept one (localisation jump) [m], 0.1..100.0, default 5.0
curvature_window: 1.0              # half-chord of the local curvature estimate [m], 0.05..10.0, default 1.0
output_file: "recorded.path"       # path file written on ~save and at shutdown; relative paths are under the node's working directory (~/.ros under roslaunch), non-empty text, default recorded.path
pose_topic: "ground_truth/odom"    # nav_msgs/Odometry pose of base_link in map (ground_truth/odom until localisation runs, then /odometry/global), non-empty text, default ground_truth/odom
fix_topic: "/gps/fix"              # sensor_msgs/NavSatFix attached as lat/lon/alt, non-empty text, default /gps/fix
fix_timeout: 0.5                   # a fix older than this when a pose is kept is not attached [s], 0.01..10.0, default 0.5
frame_id: "map"                    # map frame of the poses (written as # frame:), non-empty text, default map
