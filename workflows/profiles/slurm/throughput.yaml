# The engine's throughput, for estimate.py (wall time and memory of a simulate job).
# Measured with `estimate.py measure --chute build-bench/bin/chute --box 0.05 --phi 0.20 0.35
# 0.50 0.58 0.62` (the paper's 50 mm box, packings released at rest, 1000 vs 5000 steps of
# 1 us, CPU time) on the shared 2-core development VM, nothing else of ours running (GNU 12.2,
# -O3), chute 0.1.0 of git 3780b6c. Re-measure on your own nodes.
measured_on: "2-core Debian 12 VM, shared, chute 0.1.0 (3780b6c), 2026-12-15"
# particle-steps per second on one core, by solid fraction (denser: more contacts a step).
# Above the last point estimate.py extrapolates.
particle_steps_per_core_second:
  0.20: 8.92e7
  0.35: 6.01e7
  0.50: 3.50e7
  0.58: 1.53e7
  0.62: 4.53e6
# OpenMP parallel efficiency by thread count. 2 threads: 1.72-1.87x one thread in bench/
# (docs/benchmarks.md, 3780b6c, the shared VM), i.e. 0.86-0.94; 0.9 here. 8 and 16 are NOT
# measured (the development machine has 2 cores): assumptions to replace with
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
