# time.settle (issues 28, 35): a cold release between flat-rough and bumpy-smooth walls, classified
# every 40 ms by the analysis classifier over its span after the transient; it goes past t_end
# until its regime is decided, so the settle rule, the classifier it calls and the stop step are
# all fingerprinted.
seed: 1
box: {lx: 0.012, ly: 0.012, lz: 0.012}
particles: {diameter: 0.002, polydispersity: 0.1, density: 2500, release_speed: 0.01, phi: 0.45}
contact: {kappa_n: 1570000.0, kappa_t: 2060000.0, gamma_n: 0.285, gamma_t: 0.326, mu: 0.5}
gravity: [0.0, -9.81, 0.0]
time: {dt: 2.0e-06, t_end: 0.08, settle: {window: 0.04, max: 0.4}}
output:
  sample_every: 5.0e-4
  profile_bins: 6
  profile_every: 0.01
  snapshots: [0.0, 0.08, 0.4]
  checkpoint_every: 60
  wall_layer: 0.004
walls: {lo: flat-rough, hi: bumpy-smooth}
analysis: {accel_slope: 0.05, block: 0.02}
