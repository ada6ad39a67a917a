# The engine's throughput, for estimate.py (wall time and memory of a simulate job).
# PROVISIONAL until measured with bench/ and `chute` on this machine (see README, Cluster).
measured_on: "provisional"
# particle-steps per second on one core, by solid fraction (more contacts when denser)
particle_steps_per_core_second:
  0.20: 2.0e6
  0.62: 1.0e6
# OpenMP parallel efficiency by thread count
parallel_efficiency:
  1: 1.0
  2: 0.9
overhead_s: 20            # start-up, packing, writing run.h5
safety_factor: 2.0        # the time limit asked for, over the estimate
memory:
  base_mb: 200
  per_particle_kb: 4
  per_series_row_b: 200
  min_mb: 1000
