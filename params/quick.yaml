# Quick study (the default): the paper's three wall configurations over its phi range in a
# reduced chute, sized to finish in about an hour on 2 cores. Reductions against the paper:
# see README.md, "The three studies".
study: quick
description: >
  Reduced version of the paper's study: 20 mm chute, 7 solid fractions from 0.20 to 0.62,
  walls FR-FR, BS-BS and FR-BS, one seed, 4 s of flow.
grid:
  walls: [FR-FR, BS-BS, FR-BS]
  phi: [0.20, 0.27, 0.35, 0.42, 0.49, 0.56, 0.62]
  seeds: [1]
threads: 1
run:
  box: {lx: 0.02, ly: 0.02, lz: 0.02}
  time: {dt: 2.0e-6, t_end: 4.0}
  output:
    sample_every: 1.0e-3
    profile_bins: 10
    profile_every: 0.1
    # fig4's paper times 0, 20, 35, 45, 50, 60 s scaled by t_end / 400 s, and the end
    snapshots: [0.0, 0.2, 0.35, 0.45, 0.5, 0.6, 4.0]
    checkpoint_every: 300
analysis:
  skip: 1.0
