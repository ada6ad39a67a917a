# The engine's throughput, for estimate.py (wall time and memory of a simulate job).
# Measured with `estimate.py measure --chute build/bin/chute --phi 0.20 0.35 0.50 0.58`
# (25 mm box, FR-BS walls, 1000 vs 5000 steps of 1 us, 1 thread, CPU time) on the 2-core
# development VM (GNU 12.2, -O3), chute 0.1.0 of git f3ecd6c. Re-measure on your own nodes.
measured_on: "2-core Debian 12 VM, chute 0.1.0 (f3ecd6c), 2026-12-15"
# particle-steps per second on one core, by solid fraction (denser: more contacts a step).
# Above 0.58 (not reachable in the 25 mm box) estimate.py extrapolates: 0.62 -> 4.9e6.
particle_steps_per_core_second:
  0.20: 1.98e7
  0.35: 1.66e7
  0.50: 1.05e7
  0.58: 6.75e6
# OpenMP parallel efficiency by thread count. NOT measured here (2 cores shared with other
# work make wall-time scaling meaningless): an assumption to replace with
# `estimate.py measure --threads 1 8 16` run alone on a compute node.
parallel_efficiency:
  1: 1.0
  2: 0.9
  8: 0.75
  16: 0.65
# Start-up: a fixed part, and packing, which grows with N: the densest are slowest (a 50 mm
# box packed to phi 0.617, N = 18298, in ~240 CPU s: 0.013 s a particle).
overhead_s: 10
packing_s_per_particle: 0.015
safety_factor: 2.0        # the time limit asked for, over the estimate
min_minutes: 5            # never ask for less: a slow file system or a busy node should not kill a tiny run
memory:                   # a run keeps its record in memory until it writes run.h5
  base_mb: 200
  per_particle_kb: 4
  per_series_row_b: 200   # 17 doubles a /series row, with room
  min_mb: 1000
