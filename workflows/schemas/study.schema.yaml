$schema: "http://json-schema.org/draft-07/schema#"
title: chutewave study config (params/<study>.yaml)
description: >
  One study: a grid of wall configurations x solid fractions x seeds, the run settings every
  run shares (docs/design.md §2), the analysis thresholds (read by chute-analyze) and figure choices.
  Every default lives here; the workflow's scripts hold none. Snakemake fills the defaults
  when it validates the config (snakemake.utils.validate, set_default=True).
type: object
additionalProperties: false
required: [study, grid]
properties:
  study:
    type: string
    pattern: "^[A-Za-z0-9_-]+$"
    description: name of the study; outputs go to results/<study>/ and reports/<study>/
  description:
    type: string
    default: ""
    description: one paragraph shown at the top of the report
  grid:
    type: [object, array]
    minItems: 1
    items: {$ref: "#/definitions/subgrid"}
    if: {type: object}
    then: {$ref: "#/definitions/subgrid"}
    description: >
      the study's runs: one grid (a mapping, see definitions.subgrid), or a list of sub-grids,
      each a mapping of its own walls, phi, seeds, wall axes and exclude; the study is their
      union, and a run listed by two sub-grids runs once. A sub-grid's exclude leaves out runs
      of that sub-grid only; overrides match runs of the union. `cwflow plan` prints the
      union as a table walls x phi with the seeds of each cell
  wall_kinds:
    type: object
    propertyNames: {pattern: "^[A-Z]+$"}
    additionalProperties:
      oneOf:
        - type: string
          description: "a named wall of the engine: flat-rough (= {geometry: flat, friction: run.contact.mu}) or bumpy-smooth (= {geometry: bumpy, friction: 0, diameter: run.bumpy.diameter, spacing: run.bumpy.spacing, lattice: hex})"
        - type: object
          description: >
            a parametric wall; diameter, spacing and lattice are for bumpy walls only. The keys,
            values, ranges and defaults are the engine's wall grammar (`chute walls --json`,
            workflows/schemas/wall_grammar.json); tests/workflow/test_wall_grammar.py fails when
            this mapping disagrees with it
          additionalProperties: false
          required: [geometry, friction]
          properties:
            geometry: {enum: [flat, bumpy], description: "flat plane or a layer of fixed spheres centred in the wall plane"}
            friction: {type: number, minimum: 0, description: "wall friction coefficient mu_w; 0 = smooth (normal force only)"}
            diameter: {type: number, exclusiveMinimum: 0, description: "wall sphere diameter d_w, m (bumpy; default run.bumpy.diameter)"}
            spacing: {type: number, exclusiveMinimum: 0, description: "wall sphere centre spacing a, m, before stretching to the box (bumpy; default run.bumpy.spacing; a < d_w is refused)"}
            lattice: {enum: [hex, square, random], description: "wall sphere layer (bumpy; default hex): hex or square lattice, or random (a disordered dense monolayer, docs/walls.md)"}
            rows: {enum: [x, y], description: "hex: close-packed rows along x (across the flow, default) or y (along it)"}
            fit: {enum: [stretch, compress, nearest], description: "hex, square: how the lattice is made periodic in the box: spacing stretched (default), compressed (neighbours may overlap), or whichever changes it less"}
            polydispersity: {type: number, minimum: 0, exclusiveMaximum: 1, description: "random: wall sphere diameters uniform in [d_w(1-p), d_w(1+p)] (default run.particles.polydispersity)"}
            target_coverage: {type: number, exclusiveMinimum: 0, maximum: 0.85, description: "random: fraction of the wall plane under the spheres' equators (default: the engine's, `chute walls --json`)"}
            seed: {type: integer, minimum: 0, description: "random: the layer's seed (default the run's seed, so each seed is another layer)"}
    default: {FR: flat-rough, BS: bumpy-smooth}
    description: >
      wall code used in grid.walls -> the wall it stands for (walls.lo / walls.hi of the run's
      config): a named kind or a mapping, e.g. BR: {geometry: bumpy, friction: 0.5, spacing: 0.0025}
  threads:
    type: integer
    minimum: 1
    default: 1
    description: OpenMP threads per simulate job (results are bit-identical across thread counts, docs/engine.md Determinism)
  run:
    type: object
    additionalProperties: false
    default: {}
    description: run settings merged into every run's config.yaml (docs/design.md §2); seed, walls and particles.phi come from the grid
    properties:
      box:
        type: object
        additionalProperties: false
        default: {}
        properties:
          lx: {type: number, exclusiveMinimum: 0, default: 0.05, description: "periodic lateral extent, m"}
          ly: {type: number, exclusiveMinimum: 0, default: 0.05, description: "periodic flow-direction extent, m"}
          lz: {type: number, exclusiveMinimum: 0, default: 0.05, description: "wall-to-wall distance, m"}
      particles:
        type: object
        additionalProperties: false
        default: {}
        properties:
          diameter: {type: number, exclusiveMinimum: 0, default: 0.002, description: "nominal diameter d, m"}
          polydispersity: {type: number, minimum: 0, exclusiveMaximum: 1, default: 0.10, description: "diameters uniform in [d(1-p), d(1+p)], all positive (the engine's range, workflows/schemas/wall_grammar.json: inherited)"}
          density: {type: number, exclusiveMinimum: 0, default: 2500, description: "kg/m^3"}
          release_speed: {type: number, minimum: 0, default: 0.01, description: "scale of the random initial velocities, m/s"}
      contact:
        type: object
        additionalProperties: false
        default: {}
        description: contact law constants (paper table 1)
        properties:
          kappa_n: {type: number, exclusiveMinimum: 0, default: 1.57e+6, description: "N/m^(3/2)"}
          kappa_t: {type: number, minimum: 0, default: 2.06e+6, description: "N/m^(3/2)"}
          gamma_n: {type: number, minimum: 0, default: 0.285, description: "N s/m^(5/4)"}
          gamma_t: {type: number, minimum: 0, default: 0.326, description: "N s/m^(5/4)"}
          mu: {type: number, minimum: 0, default: 0.5, description: "Coulomb friction coefficient"}
      bumpy:
        type: object
        additionalProperties: false
        default: {}
        description: wall spheres of bumpy-smooth walls, and the defaults of every bumpy wall mapping (always hex)
        properties:
          diameter: {type: number, exclusiveMinimum: 0, default: 0.002, description: "m"}
          spacing: {type: number, exclusiveMinimum: 0, default: 0.002, description: "centre spacing a before stretching to the box, m"}
      gravity:
        type: array
        items: {type: number}
        minItems: 3
        maxItems: 3
        default: [0.0, -9.81, 0.0]
        description: "m/s^2; the flow direction is -y"
      time:
        type: object
        additionalProperties: false
        default: {}
        properties:
          dt: {type: number, exclusiveMinimum: 0, default: 1.0e-6, description: "time step, s (the engine refuses dt > t_c(1 m/s)/10)"}
          t_end: {type: number, exclusiveMinimum: 0, default: 1.0, description: "simulated time, s; with settle, the shortest run T_min (a packing jammed for two windows stops earlier)"}
          settle:
            type: object
            additionalProperties: false
            required: [window, max]
            description: >
              the run ends when its state has settled (docs/engine.md, "Settling"; issue 35): from t_end on it
              checks every window seconds whether the classifier's regime under the study's analysis: thresholds
              is decided (every criterion on its path decided from the 95 % intervals) and, for a wave, whether
              its amplitude and frequency are known to a relative half-width of precision; a decided jammed
              packing stops at once, even before t_end; at max it stops unsettled. The run's config.yaml then
              carries the study's analysis: section.
            properties:
              window: {type: number, exclusiveMinimum: 0, description: "s, how often the run checks whether it has settled (a whole number of samples)"}
              max: {type: number, exclusiveMinimum: 0, description: "s, the longest run T_max: t_end plus a whole number of windows"}
              precision: {type: number, exclusiveMinimum: 0, default: 0.1, description: "the largest relative half-width (95 % interval / value) of a wave's amplitude and frequency for the run to settle"}
      output:
        type: object
        additionalProperties: false
        default: {}
        properties:
          sample_every: {type: number, exclusiveMinimum: 0, default: 1.0e-3, description: "s between /series rows"}
          wall_layer: {type: number, exclusiveMinimum: 0, default: 0.004, description: "m, near-wall slab for temperature_lo/hi"}
          profile_bins: {type: integer, minimum: 1, default: 25}
          profile_every: {type: number, exclusiveMinimum: 0, default: 0.1, description: "s, profile averaging window"}
          profile_window:
            type: array
            minItems: 2
            maxItems: 2
            items: {type: number, minimum: 0}
            description: "[t0, t1], s: instantaneous profiles every profile_window_every inside it (/profiles_window), fine enough for a wave's kymograph; none when absent"
          profile_window_every: {type: number, exclusiveMinimum: 0, description: "s, interval of the profiles inside profile_window (the engine's default 1 ms)"}
          snapshots:
            type: array
            items: {type: number, minimum: 0}
            default: [0.0, 0.5, 1.0]
            description: "times (s) of /snapshots; fig4 shows the ones nearest its scaled times"
          checkpoint_every: {type: number, exclusiveMinimum: 0, default: 300, description: "s of wall-clock time between checkpoints"}
  branches:
    type: array
    default: []
    description: >
      continuation branches (issue 21; docs/branches.md), e.g. {walls: FR-FR, seeds: [1, 2], from:
      0.54, phi: [0.52, 0.50, 0.48]}: per seed, the first link starts from the final state of the
      grid run (walls, from, seed), thinned at random to its phi, and every later link from the
      final state of the link before it; each phi below the one before. Links run with the run
      settings of a grid run at their walls, phi and seed (overrides apply) in
      results/<study>/branches/<walls>/from<from>/seed<seed>/phi<phi>/. The workflow checks the
      keys (walls, seeds, from, phi) and names the valid ones
    items:
      type: object
      required: [walls, seeds, from, phi]
      properties:
        walls: {type: string, description: "a walls label of the grid's runs"}
        seeds: {type: array, minItems: 1, uniqueItems: true, items: {type: integer, minimum: 0}}
        from: {type: number, description: "the grid phi whose runs (walls, from, seed) the branch starts from"}
        phi: {type: array, minItems: 1, uniqueItems: true, items: {type: number, exclusiveMinimum: 0}, description: "the links' solid fractions, in the order followed, each below the one before"}
        run: {type: object, minProperties: 1, description: "run settings for this branch's links only (e.g. time: {t_end: 2}), merged over the study's run and its overrides"}
        perturb: {description: "m/s: random velocities added to each link's initial state (particles.initial.perturb); a number for every link or a list with one per phi, 0 for none", oneOf: [{type: number, minimum: 0}, {type: array, items: {type: number, minimum: 0}}]}
  overrides:
    type: array
    default: []
    description: >
      run settings that differ for some runs, e.g. {walls: FR-BS, phi: 0.35, run: {time: {t_end: 60}}}:
      walls, phi and seed match runs as in grid.exclude (a missing key matches every value), and
      run is merged into the run section for the runs it matches, entries in file order. Only
      run settings can change (the workflow names a key that is not one); the run's
      config.yaml records the result, so an override reruns exactly the runs it reaches.
    items:
      type: object
      additionalProperties: false
      required: [run]
      properties:
        walls: {type: string}
        phi: {type: number}
        seed: {type: integer}
        run: {type: object, minProperties: 1}
  analysis:
    type: object
    default: {}
    additionalProperties: false
    description: >
      thresholds of chute-analyze, written to results/<study>/analysis.yaml and passed with
      --config. Their defaults live in chute-analyze itself (engine/analysis/analysis_config.hpp,
      docs/analysis.md), so that the tool alone gives the same answer; every value used is
      recorded in each run's metrics.json.
    properties:
      skip: {type: number, minimum: 0, description: "s from the first sample, the earliest start of the analysed span (default 0): the span runs from the later of skip and the transient's end t_eq (found from <v_y>(t)) to the end of the run"}
      window: {enum: [hann, blackman, rectangular], description: "window function of the spectrum"}
      pad_factor: {type: integer, minimum: 1, description: "zero padding: FFT length >= pad_factor x samples"}
      accel_slope: {type: number, minimum: 0, description: "accelerated if -d<v_y>/dt over the acceleration window > accel_slope g, i.e. the walls carry less than 1 - accel_slope of the weight"}
      jammed_speed: {type: number, minimum: 0, description: "jammed if |<v_y>| over the final window < jammed_speed sqrt(g d)"}
      min_prominence: {type: number, minimum: 1, description: "peak power / median power around it for a clear peak"}
      oscillation_amplitude: {type: number, minimum: 0, description: "z_COM amplitude, in d, for a clear oscillation"}
      decay_ratio: {type: number, minimum: 0, description: "last-window amplitude / largest earlier one for a sustained oscillation"}
      block: {type: number, exclusiveMinimum: 0, description: "s, the fixed blocks of the analysed span in which the wave's amplitude and frequency are measured (default 1.0)"}
      min_n_eff: {type: number, exclusiveMinimum: 0, description: "the fewest effective independent samples an estimate needs to decide a criterion (default 50)"}
      min_blocks: {type: integer, minimum: 2, description: "the fewest blocks the wave's estimates need to decide a criterion (default 5)"}
  figures:
    type: object
    additionalProperties: false
    default: {}
    properties:
      dpi: {type: integer, minimum: 50, default: 150, description: "PNG resolution"}
      fig3_phi: {type: number, default: 0.35, description: "fig3 shows z_COM(t) of each wall configuration: its oscillating run (oscillatory, else decaying) at the phi nearest this, else its run nearest this"}
      fig4_walls: {type: string, default: FR-BS, description: "wall configuration of the fig4 snapshots: a walls label, or a pair code of grid.walls (its first wall design)"}
      fig4_phi: {type: number, default: 0.35, description: "solid fraction of the fig4 snapshots (nearest grid phi)"}
      fig4_times_paper:
        type: array
        items: {type: number, minimum: 0}
        default: [0, 20, 35, 45, 50, 60]
        description: "snapshot times of the paper's fig4 (s), scaled by t_end / paper_t_end"
      paper_t_end: {type: number, exclusiveMinimum: 0, default: 400, description: "the paper's simulated time, s"}
      fig5_walls:
        type: array
        items: {type: string}
        default: [FR-FR, BS-BS]
        description: "wall configurations of the scaled-frequency plot: walls labels, or pair codes (their first wall design)"
      fig6_walls:
        default: FR-BS
        description: "wall configuration of the near-wall temperature plot: a walls label, or a pair code (its first wall design); or a list of them, one panel each"
        oneOf:
          - {type: string}
          - {type: array, items: {type: string}, minItems: 1}
      fig6_phi: {type: number, default: 0.35, description: "solid fraction of fig6 (nearest grid phi)"}
definitions:
  subgrid:
    type: object
    additionalProperties: false
    required: [walls, phi, seeds]
    description: >
      one grid (or sub-grid): its runs are every combination walls x wall axes x phi x seeds,
      less its exclude entries. A wall axis is a key
      wall_lo.<key> or wall_hi.<key> (key one of geometry, friction, diameter, spacing, lattice:
      the keys of a wall mapping, see wall_kinds) holding a list of values; each value overrides
      that key of the lo or hi wall of every grid.walls pair (a named wall becomes its
      equivalent mapping first). A run's walls label, its directory under runs/, is the pair
      code plus one segment _<side>.<key><value> per axis (numbers as %g; sides lo then hi,
      keys in the order above), e.g. FR-BS_hi.friction0.5_hi.spacing0.003
    patternProperties:
      # any wall_* key reaches the workflow's own check (cwflow.check_axes), which names what
      # is wrong with a bad side or key; the valid ones are typed here
      "^wall_": {type: array, minItems: 1, uniqueItems: true}
      "^wall_(lo|hi)\\.geometry$": {items: {enum: [flat, bumpy]}, description: "wall geometry: flat plane or a layer of fixed spheres"}
      "^wall_(lo|hi)\\.friction$": {items: {type: number, minimum: 0}, description: "wall friction coefficient mu_w (0 = smooth: normal force only)"}
      "^wall_(lo|hi)\\.diameter$": {items: {type: number, exclusiveMinimum: 0}, description: "wall sphere diameter d_w, m (bumpy walls)"}
      "^wall_(lo|hi)\\.spacing$": {items: {type: number, exclusiveMinimum: 0}, description: "wall sphere centre spacing a, m (bumpy walls; a < d_w is refused)"}
      "^wall_(lo|hi)\\.lattice$": {items: {enum: [hex, square, random]}, description: "wall sphere layer (bumpy walls)"}
      "^wall_(lo|hi)\\.rows$": {items: {enum: [x, y]}, description: "hex rows along x or y (bumpy hex walls)"}
      "^wall_(lo|hi)\\.fit$": {items: {enum: [stretch, compress, nearest]}, description: "fit of a lattice to the box (bumpy hex and square walls)"}
    properties:
      walls:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: string, pattern: "^[A-Z]+-[A-Z]+$"}
        description: wall configurations as LO-HI codes of wall_kinds, e.g. FR-BS = lo flat-rough, hi bumpy-smooth
      phi:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0.0, maximum: 0.64}
        description: target mean solid fractions; run directories are named phi<value with 2 decimals>
      seeds:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: integer, minimum: 0}
        description: seeds of the random packing and initial velocities
      exclude:
        type: array
        default: []
        description: >
          combinations left out of the grid, e.g. {walls: BS-BS, phi: 0.62} where the spheres of
          bumpy-smooth walls leave too little room for that solid fraction (chute validate says
          which phi a packing reaches); a missing key matches every value. walls matches the pair
          code of grid.walls; a wall axis key (e.g. wall_hi.spacing: 0.002) matches that axis
          value, so that {wall_hi.spacing: 0.002, wall_hi.diameter: 0.003} leaves out a design
          whose wall spheres would overlap
        items:
          type: object
          additionalProperties: false
          minProperties: 1
          patternProperties:
            "^wall_": {type: [string, number]}
          properties:
            walls: {type: string}
            phi: {type: number}
            seed: {type: integer}
