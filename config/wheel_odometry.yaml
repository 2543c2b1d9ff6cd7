# wheel_odometry node: drive/status (encoder ticks, articulation) -> /wheel_odom.
# Loaded into the node's private namespace.
geometry:
  front_length: 0.91          # front axle to articulation joint [m], 0.1..5, default 0.91 (paper Lf)
  rear_length: 0.91           # articulation joint to rear axle [m], 0.1..5, default 0.91 (paper Lf)
  max_articulation: 0.7854    # articulation limit [rad], 0.01..1.4, default 0.7854 (paper: 45 deg)
wheel_circumference: 1.9151   # front wheel circumference [m], 0.1..10, default 1.9151 (paper)
ticks_per_revolution: 4096    # encoder counts per wheel revolution (x4 quadrature of 1024 pulses), 1..1e6, default 4096
track: 1.82                   # distance between the front wheels [m], 0.1..5, default 1.82 (2.12 m width - 0.30 m tyre)
yaw_rate_source: articulation # "articulation" (kinematics from the angle sensor) or "differential" (wheel difference), default articulation
max_interval: 0.5             # a longer gap between statuses restarts the odometry [s], 0.01..10, default 0.5
speed_variance: 0.0025        # reported variance of vx [(m/s)^2], 1e-8..10, default 0.0025
yaw_rate_variance: 0.0025     # reported variance of the yaw rate [(rad/s)^2], 1e-8..10, default 0.0025
