# demo_harvest node: watch the harvest of the picking row and print the paper's picking table and
# its navigation table from the simulator's ground truth.  Loaded into the node's private
# namespace; ~scenario (the scenario file) is set by demo.launch; the workspace and retries come
# from the harvest node's parameters (/harvest/...), the path from the navigation node's.
timeout: 1500.0               # give up after this much sim time [s], 10..36000, default 900
mrr_reachable_target: 0.99    # lowest acceptable MRR over the bolls inside the workspace (issue 8) [1], 0..1, default 0.99
asr_ceiling_target: 0.95      # lowest acceptable ASR as a fraction of the end-effector model's ceiling [1], 0..1, default 0.95
seconds_per_boll_target: 2.0  # highest acceptable harvest time per picked boll (issue 8) [s], 0.1..100, default 2.0
navigation:
  timeout: 900.0              # (unused by the harvest demo: see timeout) [s], 10..36000, default 900
  row_mean_target: 0.05       # mean absolute path error on the row [m], 0.001..5, default 0.05
  max_target: 0.25            # maximum absolute path error [m], 0.001..10, default 0.25
  acquire_heading: 1.0        # heading tolerance when first finding the closest path point [rad], 0.1..3.2, default 1.0
  settle_time: 3.0            # (unused by the harvest demo: the harvest node starts itself) [s], 0..60, default 3
