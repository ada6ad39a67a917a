# The paper's study (Waves in granular flows down a vertical chute): 50 mm box, phi 0.20..0.62,
# FR-FR, BS-BS and FR-BS, three seeds, 400 s. Meant for a cluster (README: Cluster (SLURM)).
study: paper
description: >
  The paper's grid: 50 mm x 50 mm x 50 mm chute, 2 mm spheres with 10 % polydispersity,
  solid fractions 0.20 to 0.62 in steps of 0.03, walls FR-FR, BS-BS and FR-BS, three seeds
  each, 400 s of flow at dt = 1 us.
grid:
  walls: [FR-FR, BS-BS, FR-BS]
  phi: [0.20, 0.23, 0.26, 0.29, 0.32, 0.35, 0.38, 0.41, 0.44, 0.47, 0.50, 0.53, 0.56, 0.59, 0.62]
  seeds: [1, 2, 3]
  # chute validate: with both walls bumpy-smooth the wall spheres take room from the box and
  # the packing of seed 1 jams at phi = 0.616, short of 0.62 (FR-BS reaches 0.62)
  exclude:
    - {walls: BS-BS, phi: 0.62}
threads: 8
run:
  box: {lx: 0.05, ly: 0.05, lz: 0.05}
  time: {dt: 1.0e-6, t_end: 400.0}
  output:
    sample_every: 1.0e-3
    profile_bins: 25
    profile_every: 1.0
    # the paper's fig4 times and the end
    snapshots: [0.0, 20.0, 35.0, 45.0, 50.0, 60.0, 100.0, 200.0, 300.0, 400.0]
    checkpoint_every: 600
analysis:
  # Start the analysis after the free-fall transient but well before ~50 s, when the paper's
  # FR-BS waves die away: a later window could not see them decay.
  skip: 10.0
