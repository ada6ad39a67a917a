# Quick study (the default): the paper's wall gap, its three wall configurations and its phi
# range in a thin chute, by cold release (33 runs) and by continuation (4 branches, 22 links), at
# dt = 4 us (the largest step the dt study supports with margin: docs/engine.md, "The time step").
# Every run ends when its answer is decided (time.settle; docs/analysis.md, "Regimes decided with
# their confidence", gives the rule and the measured correlation times its lengths come from).
# docs/reductions.md gives the evidence for the thin chute (onset of wall contact, the wave
# against lx, ly, dt and LIGGGHTS) and what it cannot show; README.md gives the measured cost,
# docs/studies.md the regimes found.
study: quick
description: >
  The paper's 50 mm wall gap in a thin chute: 10 mm (5 d) across in x and 20 mm (10 d) along
  the flow, both periodic, instead of 50 x 50 mm. Walls FR-FR, BS-BS and FR-BS; solid fractions
  0.20 to 0.62 with steps of 0.02 from 0.48 to 0.62, seed 1, released cold (0.01 m/s random
  velocities) as the paper's text says; 4 s of flow at dt = 4 us (60 s for FR-BS at 0.35, the
  paper's decay time) instead of 400 s at 1 us, judged over its span after the transient, each
  criterion an estimate with its interval (a packing decided jammed stops at once). Continuation branches, two seeds each, follow FR-FR
  down from its steady flow at 0.56 in steps of 0.01 to 0.50 and of 0.02 below, and BS-BS down
  from its jammed state at 0.60 in steps of 0.02, each link starting from the developed state of
  the one before and running until its regime is decided (8 to 20 s).
grid:
  # Three sub-grids; the study is their union (`/usr/bin/python3 workflows/scripts/cwflow.py plan` prints it).
  # The cold release, the paper's own protocol: seed 1 everywhere for the symmetric walls
  - walls: [FR-FR, BS-BS]
    phi: [0.20, 0.30, 0.35, 0.40, 0.45, 0.48, 0.50, 0.52, 0.54, 0.56, 0.58, 0.60, 0.62]
    seeds: [1]
    # a random packing with bumpy-smooth walls reaches 0.6175 in this box (chute validate)
    exclude: [{walls: BS-BS, phi: 0.62}]
  # FR-BS: one seed, the paper's figure-2 solid fractions
  - walls: [FR-BS]
    phi: [0.20, 0.35, 0.45, 0.50, 0.54, 0.60]
    seeds: [1]
  # a second seed for the branches' sources (below): FR-FR's densest flowing state (steady for
  # both seeds in the 57-run study) and BS-BS's densest state (jammed); the branches replace the
  # extra seeds of the band's coin-flip cells, where a cold release engages by chance
  - walls: [FR-FR]
    phi: [0.56]
    seeds: [2]
  - walls: [BS-BS]
    phi: [0.60]
    seeds: [2]
# Continuation (issue 21; docs/branches.md): each link thins the developed state of the one
# before and runs until its regime is decided (issue 35): checked every 2 s from 8 s on, at most
# 20 s. The band's held waves wander: <v_y> by 1.3 m/s with a correlation time of 1 s, its
# residuals about their line 0.4 s (FR-FR 0.50, docs/analysis.md), so the mean acceleration's
# interval (Sokal's window of 5 tau, 2 s) has 3 degrees of freedom at about 20 s. A branch follows
# one branch of states down in phi until it falls into free fall. FR-FR steps by 0.01 from its
# source to the band's middle (0.50), so that the Hopf fit has points on the upper branch, then 0.02.
branches:
  - walls: FR-FR
    seeds: [1, 2]
    from: 0.56
    phi: [0.55, 0.54, 0.53, 0.52, 0.51, 0.50, 0.48, 0.46, 0.44]
    # output: a link's own times (inside its shortest run, 4 s), the profile window its first
    # settle window after the transient
    run: &link
      time:
        t_end: 8.0
        settle: {window: 2.0, max: 20.0}
      output: {profile_window: [2.0, 4.0], snapshots: [0.0, 2.0, 4.0]}
  # BS-BS never holds a cold-released flow at this wall gap: follow it down from jammed (two
  # links: a branch that lets go into free fall needs no more; one that holds is extended by
  # appending a phi, which runs one new simulation)
  - walls: BS-BS
    seeds: [1, 2]
    from: 0.60
    phi: [0.58, 0.56]
    run: *link
threads: 1
run:
  box: {lx: 0.01, ly: 0.02, lz: 0.05}
  # a cold release is judged at 4 s over its span after the transient, decided or not (max =
  # t_end); a packing decided jammed at an earlier check (every 1 s) stops there
  time: {dt: 4.0e-6, t_end: 4.0, settle: {window: 1.0, max: 4.0}}
  output:
    sample_every: 1.0e-3
    profile_bins: 25
    profile_every: 0.2
    # The wave is 17-21.5 Hz (period 47-59 ms): instantaneous profiles every 4 ms (12-15 a period;
    # 5 ms would give 9.3 at 21.5 Hz) over the last second, 17-21 periods, for fig10's kymograph
    profile_window: [3.0, 4.0]
    profile_window_every: 0.004
    # fig4's paper times 0, 20, 35, 45, 50, 60 s scaled by t_end / 400 s, then every 5 ms over the
    # last 0.15 s for fig12's animation: 2.6-3.2 periods at 9-12 frames a period (31 snapshots,
    # about 0.1 MB each at 1300 particles)
    snapshots: [0.0, 0.2, 0.35, 0.45, 0.5, 0.6, 2.0,
                3.85, 3.855, 3.86, 3.865, 3.87, 3.875, 3.88, 3.885, 3.89, 3.895,
                3.9, 3.905, 3.91, 3.915, 3.92, 3.925, 3.93, 3.935, 3.94, 3.945,
                3.95, 3.955, 3.96, 3.965, 3.97, 3.975, 3.98, 3.985, 3.99, 3.995,
                4.0]
    checkpoint_every: 300
overrides:
  # the paper's FR-BS decay takes about 50 s (its figs. 4 and 6): this run lasts past it, and
  # fig4 then shows the paper's own times
  - walls: FR-BS
    phi: 0.35
    run:
      time: {t_end: 60.0, settle: {max: 60.0}}
      # its own profile window (the study's 3-4 s lies inside its 60 s, but says nothing of the
      # decay): 45-50 s, the end of the paper's decay, about 100 periods of a 20 Hz wave
      output: {profile_every: 1.0, snapshots: [0.0, 20.0, 35.0, 45.0, 50.0, 60.0], profile_window: [45.0, 50.0]}
analysis:
  # the span starts where the transient ends, found from <v_y>(t) itself (a cold-released packing
  # engages the walls after 0.5-1.8 s when it does, docs/reductions.md); no fixed skip, so that a
  # link, which starts from a developed state, keeps its whole record
  skip: 0.0
figures:
  fig3_phi: 0.50
