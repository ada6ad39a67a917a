# From fr-fr's final state (a run file): replicated 2 x 1, thinned and perturbed (every particles.initial operation).
seed: 6
box: {lx: 0.024, ly: 0.012, lz: 0.012}
contact: {kappa_n: 1570000.0, kappa_t: 2060000.0, gamma_n: 0.285, gamma_t: 0.326, mu: 0.5}
bumpy: {diameter: 0.002, spacing: 0.002}
gravity: [0.0, -9.81, 0.0]
time: {dt: 2.0e-06, t_end: 0.02}
output:
  sample_every: 1.0e-3
  profile_bins: 6
  profile_every: 0.01
  profile_window: [0.01, 0.02]
  profile_window_every: 0.002
  snapshots: [0.0, 0.02]
  checkpoint_every: 60
  wall_layer: 0.004
particles:
  diameter: 0.002
  polydispersity: 0.1
  density: 2500
  initial: {file: fr-fr.h5, replicate: [2, 1], phi: 0.40, perturb: 0.05}
walls: {lo: flat-rough, hi: flat-rough}
