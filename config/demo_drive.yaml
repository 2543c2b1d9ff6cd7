# demo_drive node: the foundation demo (drive straight, hold an articulation on a circle, go
# silent and check the watchdog).  Loaded into the node's private namespace by launch/demo.launch.
geometry:
  front_length: 0.91          # front axle to articulation joint [m], 0.1..5, default 0.91 (paper Lf)
  rear_length: 0.91           # articulation joint to rear axle [m], 0.1..5, default 0.91 (paper Lf)
  max_articulation: 0.7854    # articulation limit [rad], 0.01..1.4, default 0.7854 (paper: 45 deg)
straight_distance: 3.0        # straight leg before turning [m], 0.1..100, default 3.0
articulation: 0.349           # articulation held on the circle [rad], 0.02..0.785, default 0.349 (20 deg)
arc_angle: 1.57               # heading change driven on the circle [rad], 0.2..6.3, default 1.57
swashplate: 0.8               # swashplate command, fraction of travel, 0.3..1, default 0.8
throttle: 1.0                 # throttle command, fraction, 0.1..1, default 1.0
watchdog_limit: 0.3           # drive outputs must be safe this soon after commands stop [s], 0.05..2, default 0.3
status_period: 0.05           # drive status period (20 Hz): a safe state shows up to this late [s], 0..1, default 0.05
timeout: 60.0                 # demo fails after this long [s], 5..3600, default 60
wheel_circumference: 1.9151   # front wheel circumference [m], 0.1..10, default 1.9151 (paper)
encoder_pulses: 1024          # encoder pulses per revolution, 1..100000, default 1024 (paper)
