# Smoke study: every rule of the DAG on a tiny system, in well under 3 minutes on 2 cores.
# Not physics: 12 mm box (about 6 d across), 0.25 s of flow, which is still free fall.
study: smoke
description: >
  Smoke test of the whole workflow: three wall configurations, three solid fractions, two seeds
  in a 12 mm box for 0.25 s, and a parametric bumpy-rough hi wall (FR-BR) at one solid fraction.
  The study exercises the DAG, not the physics.
# BR: a parametric wall (issue 17), so that every smoke run exercises a mapping wall end to end
wall_kinds:
  FR: flat-rough
  BS: bumpy-smooth
  BR: {geometry: bumpy, friction: 0.5, spacing: 0.0025}
grid:
  # two sub-grids (the study is their union): every pair at every phi, and FR-BR at phi 0.35
  # only (two runs more, not six); FR-FR at 0.35 is listed by both and runs once
  - walls: [FR-FR, BS-BS, FR-BS]
    phi: [0.25, 0.35, 0.45]
    seeds: [1, 2]
  - walls: [FR-BR, FR-FR]
    phi: [0.35]
    seeds: [1, 2]
# a continuation branch (issue 21): FR-FR seed 1's final state at 0.45 thinned to 0.40, then that
# link's to 0.35 (the workflow's branch rules end to end, not physics: the flow is still in free fall)
branches:
  # its links end when they have settled (issue 28): two 0.08 s windows that agree, from 0.16 s
  # to 0.32 s (a window must hold the 80 samples the classifier needs)
  - {walls: FR-FR, seeds: [1], from: 0.45, phi: [0.40, 0.35],
     run: {time: {t_end: 0.16, settle: {window: 0.08, max: 0.32}}}}
threads: 1
run:
  box: {lx: 0.012, ly: 0.012, lz: 0.012}
  time: {dt: 2.0e-6, t_end: 0.25}
  output:
    sample_every: 1.0e-3
    profile_bins: 6
    profile_every: 0.05
    # instantaneous profiles every 2 ms over the last 0.1 s: fig10's kymograph path end to end
    profile_window: [0.15, 0.25]
    profile_window_every: 0.002
    # fig4's paper times 0, 20, 35, 45, 50, 60 s scaled by t_end / 400 s, then every 5 ms over the
    # last 0.1 s: fig12's animation path (frames of a 20 Hz wave over 2 periods; the smoke flow is in
    # free fall, so the study's fig12 is its placeholder and the e2e test animates these snapshots)
    snapshots: [0.0, 0.0125, 0.021875, 0.028125, 0.03125, 0.0375,
                0.15, 0.155, 0.16, 0.165, 0.17, 0.175, 0.18, 0.185, 0.19, 0.195,
                0.2, 0.205, 0.21, 0.215, 0.22, 0.225, 0.23, 0.235, 0.24, 0.245, 0.25]
    checkpoint_every: 60
analysis:
  skip: 0.05
  # the wave's amplitude and frequency block by block: 20 ms blocks (20 samples), ten in 0.2 s
  block: 0.02
