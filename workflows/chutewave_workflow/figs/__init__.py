"""The study's figures, one module per figure, named as its rule in workflows/rules/figures.smk:

- fig2_regime_map: regime map, wall configuration x solid fraction (paper fig. 2b)
- fig3_zcom: z_COM(t) of one run per wall configuration (paper fig. 3)
- fig4_snapshots: snapshots of one run in the z-y plane (paper fig. 4)
- fig5_scaled_frequency: f sqrt(d/g) against solid fraction (paper fig. 5)
- fig6_wall_temperature: near-wall granular temperature against t (paper fig. 6)
- fig7_wall_ratio: the wall design's T_hi/T_lo against each wall parameter
- fig8_hopf: A² against solid fraction and the Hopf fit (ref. [7])
- fig11_bifurcation: the bifurcation diagram, cold-release runs and continuation branches against solid fraction
- fig12_animation: a GIF of a cross-section of the snapshots of fig10's run over two periods of its wave, and its still

common holds the regime colours, the empty-panel placeholder and the run.h5 readers;
settled the ring fig2 and fig11 draw on runs that ended unsettled and its caption sentence;
run_end when a run ended and which times a figure needs lie past that end (time.settle);
provenance writes each figure with its provenance in the files' metadata and reads it back.
Each figure module has a plain function that tests call and `from_snakemake(sm, png, pdf, prov)`,
which workflows/scripts/figures.py (the rules' script) calls for the rule of the same name."""
