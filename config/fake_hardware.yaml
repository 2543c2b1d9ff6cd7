# fake_hardware node (foundation stand-in for the drive controller and the rover).
# Loaded into the node's private namespace by launch/sim.launch.
update_rate: 100.0            # model update rate [Hz], 10..1000, default 100
status_rate: 50.0             # drive/status, joint_states, ground_truth/odom rate [Hz], 1..200, default 50
drive:
  geometry:
    front_length: 0.91        # front axle to articulation joint [m], 0.1..5, default 0.91 (paper Lf)
    rear_length: 0.91         # articulation joint to rear axle [m], 0.1..5, default 0.91 (paper Lf)
    max_articulation: 0.7854  # articulation limit [rad], 0.01..1.4, default 0.7854 (paper: 45 deg)
  articulation_rate: 0.17     # hydraulic swing rate while a relay is on [rad/s], 0.01..2, default 0.17 (estimate)
  articulation_hysteresis: 0.01  # relay dead zone around the target [rad], 0..0.2, default 0.01 (estimate)
  max_speed: 1.0              # ground speed at full swashplate and throttle [m/s], 0.05..5, default 1.0 (estimate)
  swashplate_deadband: 0.25   # no-flow band around centre, fraction of half travel, 0..0.9, default 0.25
                              # (paper: ~2.5 cm of the 10.16 cm servo travel = 0.49 of half travel on the
                              # real pump; this stand-in uses a milder value)
  speed_time_constant: 0.5    # first-order drive lag [s], 0.01..10, default 0.5 (estimate)
  wheel_circumference: 1.9151 # front wheel circumference [m], 0.1..10, default 1.9151 (paper)
  encoder_pulses: 1024        # encoder pulses per revolution (x4 quadrature counts), 1..100000, default 1024 (paper)
  command_timeout: 0.25       # watchdog: safe outputs after this long without a command [s], 0.01..5, default 0.25
