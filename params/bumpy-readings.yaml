# Bumpy-wall readings (issue 22, item 3): the paper's bumpy-smooth wall read five ways, each run
# as BS-BS over phi 0.44-0.60 and as FR-BS at 0.35 for 60 s, with FR-FR as the reference, in the
# default study's thin chute (10 x 20 mm, the paper's 50 mm wall gap, dt 4 us).
# 60 runs of 4 s (phi 0.44-0.60 in steps of 0.04), 10 of 60 s (FR-X at 0.35) and 10 branch
# links of 3 s; cost: README.md ("The studies"), findings: docs/studies.md and docs/walls.md ("The readings study").
study: bumpy-readings
description: >
  The paper's bumpy-smooth wall read five ways (docs/walls.md): BS, a hexagonal close packing
  with rows along x (across the flow) stretched to fit the box, as today; BY, the same lattice
  with its close-packed rows along y (the flow), fitted by the nearest count; BC, rows along x
  compressed to fit (neighbours overlap by 3 %); BQ, a square lattice; BD, a disordered dense
  monolayer of spheres as polydisperse as the particles (82 % coverage, a new layer for each
  seed). Each is run as BS-BS over phi 0.44 to 0.60 in steps of 0.04 (4 s) and FR-BS at 0.35
  (60 s), with FR-FR over the same phi as the reference; seeds 1 and 2; the 10 x 20 mm thin
  chute with the paper's 50 mm wall gap, dt = 4 us, released cold. Each reading's symmetric pair
  is also followed down from its jammed state at 0.60 (0.56, 0.52; seed 1, each link until its
  regime is decided, 8 to 20 s). A cold release is judged at 4 s over its span after the
  transient, and a packing decided jammed stops earlier.
wall_kinds:
  FR: flat-rough
  BS: bumpy-smooth
  BY: {geometry: bumpy, friction: 0, lattice: hex, rows: y, fit: nearest}
  BC: {geometry: bumpy, friction: 0, lattice: hex, fit: compress}
  BQ: {geometry: bumpy, friction: 0, lattice: square}
  BD: {geometry: bumpy, friction: 0, lattice: random}
grid:
  - walls: [FR-FR, BS-BS, BY-BY, BC-BC, BQ-BQ, BD-BD]
    # steps of 0.04: the range at about half the cost of steps of 0.02 (118 runs); the whole study
    # measured 1 h 54 min on 2 cores, AMD EPYC (README.md, docs/walls.md)
    phi: [0.44, 0.48, 0.52, 0.56, 0.60]
    seeds: [1, 2]
  - walls: [FR-BS, FR-BY, FR-BC, FR-BQ, FR-BD]
    phi: [0.35]
    seeds: [1, 2]
# Continuation (docs/branches.md): each reading's symmetric pair thinned from its jammed state
# at 0.60, where a bumpy wall holds the packing, to see whether any state of it holds a flow
# Links end when their regime is decided (issue 35), as the default study's do: checked every 2 s
# from 8 s to 20 s (docs/analysis.md, "Regimes decided with their confidence").
branches:
  - {walls: BS-BS, seeds: [1], from: 0.60, phi: [0.56, 0.52], run: &link {time: {t_end: 8.0, settle: {window: 2.0, max: 20.0}}, output: {snapshots: [0.0, 2.0, 4.0]}}}
  - {walls: BY-BY, seeds: [1], from: 0.60, phi: [0.56, 0.52], run: *link}
  - {walls: BC-BC, seeds: [1], from: 0.60, phi: [0.56, 0.52], run: *link}
  - {walls: BQ-BQ, seeds: [1], from: 0.60, phi: [0.56, 0.52], run: *link}
  - {walls: BD-BD, seeds: [1], from: 0.60, phi: [0.56, 0.52], run: *link}
threads: 1
run:
  box: {lx: 0.01, ly: 0.02, lz: 0.05}
  # judged at 4 s over its span after the transient; a packing decided jammed stops earlier
  time: {dt: 4.0e-6, t_end: 4.0, settle: {window: 1.0, max: 4.0}}
  output:
    sample_every: 1.0e-3
    profile_bins: 25
    profile_every: 0.2
    snapshots: [0.0, 2.0, 4.0]
    checkpoint_every: 300
overrides:
  # FR-BS at 0.35 for 60 s, past the paper's ~50 s decay (its figs. 4 and 6)
  - phi: 0.35
    run:
      time: {t_end: 60.0, settle: {max: 60.0}}
      output: {profile_every: 1.0, snapshots: [0.0, 20.0, 35.0, 45.0, 50.0, 60.0]}
analysis:
  # the span starts where the transient ends, found from <v_y>(t) (docs/analysis.md)
  skip: 0.0
figures:
  fig3_phi: 0.50
  # the FR-X pair of every reading at 0.35, one panel each
  fig6_walls: [FR-BS, FR-BY, FR-BC, FR-BQ, FR-BD]
