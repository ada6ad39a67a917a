# Cold release between flat-rough walls (flat, friction > 0): the paper's FR-FR.
seed: 1
box: {lx: 0.012, ly: 0.012, lz: 0.012}
particles: {diameter: 0.002, polydispersity: 0.1, density: 2500, release_speed: 0.01, phi: 0.45}
contact: {kappa_n: 1570000.0, kappa_t: 2060000.0, gamma_n: 0.285, gamma_t: 0.326, mu: 0.5}
bumpy: {diameter: 0.002, spacing: 0.002}
gravity: [0.0, -9.81, 0.0]
time: {dt: 2.0e-06, t_end: 0.03}
output:
  sample_every: 1.0e-3
  profile_bins: 6
  profile_every: 0.01
  profile_window: [0.02, 0.03]
  profile_window_every: 0.002
  snapshots: [0.0, 0.01, 0.03]
  checkpoint_every: 60
  wall_layer: 0.004
walls: {lo: flat-rough, hi: flat-rough}
