# demo_navigation node: follow the paper-field path (the navigation node's parameters) and print
# the paper's Table 2 of the true path error.  Loaded into the node's private namespace.
timeout: 900.0             # give up after this much sim time [s], 10..36000, default 900
row_mean_target: 0.05      # issue 6 target: mean absolute error on the rows [m], 0.001..5, default 0.05
max_target: 0.25           # issue 6 target: overall maximum absolute error [m], 0.001..10, default 0.25
acquire_heading: 1.0       # heading tolerance when first finding the closest path point [rad], 0.1..3.2, default 1.0
settle_time: 3.0           # the steering pose must have flowed this long before FOLLOW (filters settle) [s], 0..60, default 3
