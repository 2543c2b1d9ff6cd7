# operator_markers node: the operator's rviz view beside the path (launch/operator.launch,
# docs/operator.md), struct cotton_rover::operator_view::OperatorMarkersParams
# (include/cotton_rover/operator_view/markers.h).  Every key: description [unit], range, default.
pose_topic: /odometry/global  # nav_msgs/Odometry of base_link in map: the driven track, non-empty, default /odometry/global
track_spacing: 0.10           # a track point at most every this far [m], 0.01..10, default 0.1
max_track_points: 20000       # track points kept, the oldest dropped (2 km at 0.1 m), 2..1000000, default 20000
max_jump: 5.0                 # a pose this far from the last point restarts the track (new datum, localisation reset) [m], 0.1..1000, default 5
rate: 2.0                     # markers published on operator/markers [Hz], 0.1..50, default 2
text_height: 0.35             # letter height of the harvest state text [m], 0.01..5, default 0.35
boll_diameter: 0.08           # sphere per detected boll [m], 0.01..1, default 0.08
