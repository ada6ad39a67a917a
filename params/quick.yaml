# Quick study (the default): the paper's three wall configurations over its phi range in a
# reduced chute, sized for about an hour on 2 cores (README.md, "The studies": its
# reductions against the paper and how its cost was estimated).
study: quick
description: >
  Reduced version of the paper's study: a 20 mm chute (10 d across instead of 25 d), 7 solid
  fractions from 0.20 to 0.61, walls FR-FR, BS-BS and FR-BS, one seed, 8 s of flow at dt = 2 us
  instead of 400 s at 1 us.
grid:
  walls: [FR-FR, BS-BS, FR-BS]
  phi: [0.20, 0.27, 0.35, 0.42, 0.49, 0.56, 0.61]
  seeds: [1]
  # what a random packing reaches in a 20 mm box (engine/particles/packing.hpp): FR-FR 0.619,
  # FR-BS 0.595, BS-BS 0.570; the spheres of bumpy-smooth walls take room from the box
  exclude:
    - {walls: BS-BS, phi: 0.61}
    - {walls: FR-BS, phi: 0.61}
threads: 1
run:
  box: {lx: 0.02, ly: 0.02, lz: 0.02}
  time: {dt: 2.0e-6, t_end: 8.0}
  output:
    sample_every: 1.0e-3
    profile_bins: 10
    profile_every: 0.2
    # fig4's paper times 0, 20, 35, 45, 50, 60 s scaled by t_end / 400 s, then every 2 s
    snapshots: [0.0, 0.4, 0.7, 0.9, 1.0, 1.2, 2.0, 4.0, 6.0, 8.0]
    checkpoint_every: 300
analysis:
  skip: 2.0
