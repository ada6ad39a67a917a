# About 2300 particles on 2 threads: above the engine's 2000-particle threshold, so that the
# threaded step (team barrier, thread blocks) runs, against a bumpy-rough and a flat-rough wall.
seed: 8
box: {lx: 0.03, ly: 0.03, lz: 0.024}
particles: {diameter: 0.002, polydispersity: 0.1, density: 2500, release_speed: 0.01, phi: 0.45}
contact: {kappa_n: 1570000.0, kappa_t: 2060000.0, gamma_n: 0.285, gamma_t: 0.326, mu: 0.5}
bumpy: {diameter: 0.002, spacing: 0.002}
gravity: [0.0, -9.81, 0.0]
time: {dt: 2.0e-06, t_end: 0.002}
output:
  sample_every: 5.0e-4
  profile_bins: 6
  profile_every: 0.001
  snapshots: [0.0, 0.002]
  checkpoint_every: 60
  wall_layer: 0.004
walls:
  lo: flat-rough
  hi: {geometry: bumpy, friction: 0.5, spacing: 0.0025}
