# Wall design study (issue 17): which bumpy hi wall agitates the flow as much as the flat-rough
# lo wall opposite it? The lo wall stays flat-rough; the hi wall's sphere spacing a, sphere
# diameter d_w and friction mu_w are grid axes (docs/configuring.md, "Vary a wall parameter"), and
# tables/wall_design.csv, fig7 and the report's "Wall designs" section compare the near-wall
# temperatures T_hi / T_lo of every design.
study: wall-design
description: >
  The paper's closing question: is there a wall that agitates the flow like its opposite? The
  paper finds that a bumpy-smooth wall heats the flow next to it to about 200 m²/s² while a
  flat-rough wall opposite it leaves it almost cold. Here the lo wall stays flat-rough and the hi
  wall is a layer of fixed spheres whose centre spacing a (1, 1.25, 1.5, 2 d), diameter d_w
  (0.5, 1, 1.5 d) and friction (0 or 0.5) are varied, leaving out the designs whose spheres would
  overlap (a < d_w): 20 designs, two seeds each. For each design the study reports the ratio of
  the final near-wall granular temperatures T_hi/T_lo over seeds, and names the design that comes
  closest to T_hi/T_lo = 1, or says that none does and which way the trend points.
grid:
  walls: [FR-BS]
  # phi 0.35, the paper's FR-BS case: in this 20 mm box the flow engages both walls within 2 s
  # and stays steady (v_y about -6 m/s), with T_hi/T_lo about 1.5 for the paper's bumpy-smooth
  # wall (docs/walls.md, "Choosing the geometry")
  phi: [0.35]
  seeds: [1, 2]
  # the hi wall's spheres, as multiples of d = 2 mm: a = 1, 1.25, 1.5, 2 d; d_w = 0.5, 1, 1.5 d
  wall_hi.spacing: [0.002, 0.0025, 0.003, 0.004]
  wall_hi.diameter: [0.001, 0.002, 0.003]
  wall_hi.friction: [0, 0.5]
  # a < d_w: the wall spheres would overlap (chute refuses such a wall)
  exclude:
    - {wall_hi.spacing: 0.002, wall_hi.diameter: 0.003}
    - {wall_hi.spacing: 0.0025, wall_hi.diameter: 0.003}
threads: 1
# A 20 mm chute (10 d wall to wall) instead of the paper's 50 mm, 6 s instead of 400 s: the
# flow is developed from about 2 s, and the near-wall temperatures are averaged over 2-6 s.
run:
  box: {lx: 0.02, ly: 0.02, lz: 0.02}
  time: {dt: 4.0e-6, t_end: 6.0}
  output:
    sample_every: 1.0e-3
    profile_bins: 10
    profile_every: 0.2
    # fig4's paper times 0, 20, 35, 45, 50, 60 s scaled by t_end / 400 s, then every second
    snapshots: [0.0, 0.3, 0.525, 0.675, 0.75, 0.9, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
    checkpoint_every: 300
analysis:
  # T_lo, T_hi and v_y are averaged over the whole developed span (from its transient's end, no
  # earlier than 2 s), each with its error
  skip: 2.0
figures:
  fig3_phi: 0.35
  fig4_phi: 0.35
  fig6_phi: 0.35
