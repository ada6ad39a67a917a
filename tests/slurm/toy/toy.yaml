phi: [0.20, 0.35]
seeds: [1, 2]
t_end: 2.0          # 2000 steps of the toy
slow_runs: []       # phi/seed of runs that sleep each step, so a test can interrupt them
slow_sleep: 0.005   # s a step in those runs (10 s a run)
checkpoint_delay: 2.0 # s between SIGTERM and the checkpoint (the batch script must wait)
