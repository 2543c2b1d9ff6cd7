# field_sim node: how the simulator runs.  The scenario (field, rover, sensors) is a separate
# file in config/scenarios/; launch files pass its absolute path as ~scenario.
scenario: paper_field.yaml    # scenario file; launch files override it with an absolute path
realtime_factor: 1.0          # sim seconds per wall second, 0..1000; 0 = as fast as possible; default 1
publish_period: 0.005         # sim time between /clock ticks and output drains [s], 0.0005..0.1, default 0.005
clock_offset: 100.0           # ROS time at the simulation's start [s], 1..1e9, default 100 (ROS treats 0 as unset)
truth_rate: 50.0              # ground_truth/odom and joint_states rate [Hz], 1..1000, default 50
boll_truth_rate: 1.0          # ground_truth/bolls (every boll's fate) rate [Hz], 0.01..100, default 1
publish_camera: true          # publish camera/{left,right}/image_raw and camera_info, default true
imu1_topic: /imu_link1/data   # IMU 1 topic (paper), default /imu_link1/data
imu2_topic: /imu_link2/data   # IMU 2 topic (paper), default /imu_link2/data
gps_topic: /gps/fix           # RTK-GPS topic (paper), default /gps/fix
