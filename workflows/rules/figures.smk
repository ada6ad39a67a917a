# Figures fig2-fig12 of docs/design.md §5.7: fig2 regime map, fig3 z_COM(t), fig4 snapshots, fig5
# scaled frequency, fig6 near-wall temperature, fig7 T_hi/T_lo of each wall design, fig8 Hopf fit,
# fig9 engagement share, fig10 kymograph, fig11 bifurcation diagram, fig12 animation; PNG and PDF
# (fig12 also a GIF), each with its provenance in its own metadata. Every rule runs
# workflows/scripts/figures.py, which hands it to the module of the rule's name,
# chutewave_workflow/figs/<rule>.py; those and every module they import are inputs, so that
# editing any code a figure runs rebuilds that figure.
FIGCFG = config["figures"]
FIG_CONFIGS = [R + "/study.yaml", R + "/analysis.yaml"]


def fig_code(name):
    """The code a figure rule runs: figures.py, the figure's module chutewave_workflow/figs/<name>.py
    and every workflow module either imports, directly or not (codedeps.py)."""
    return codedeps.code_closure("figures.py", codedeps.module_file(f"chutewave_workflow.figs.{name}"))


def fig_params(name):
    """Parameters every figure rule shares: provenance and the command that rebuilds it."""
    cfg = " ".join(f"--configfile {c}" for c in CONFIGFILES)
    return dict(
        study=STUDY,
        dpi=FIGCFG["dpi"],
        configfiles=CONFIGFILES,
        command=f"snakemake --cores 1 {cfg} --force {FIG}/{name}.png",
    )


# Every figure's choice of wall designs and runs (cwflow.figure_choice, figchoice.py), made once: the
# designs in grid order, and each figure's wall choice, which may be a bare pair code (design_of).
FIGS = cwflow.figure_choice(CHECKED_STUDY)


# fig2: regime map, wall configuration x phi; regimes.csv says which runs ended unsettled (ringed).
rule fig2_regime_map:
    input:
        code=fig_code("fig2_regime_map"),
        frequencies=R + "/tables/frequencies.csv",
        regimes=R + "/tables/regimes.csv",
        configs=FIG_CONFIGS,
    output:
        png=FIG + "/fig2_regime_map.png",
        pdf=FIG + "/fig2_regime_map.pdf",
    log:
        R + "/logs/fig2_regime_map.log",
    params:
        **fig_params("fig2_regime_map"),
        walls=FIGS.walls,
        labels=FIGS.labels,
        phis=FIGS.phis,
    script:
        "../scripts/figures.py"


# fig3: z_COM(t) of one run per wall configuration: its oscillating run (oscillatory, else
# decaying) at the phi nearest figures.fig3_phi, or the run nearest fig3_phi when none
# oscillates. The choice reads metrics.json, so fig3 takes every completed run of each
# configuration (an unresolved run has no series to show; fig4 and fig6 leave them out too).
rule fig3_zcom:
    input:
        code=fig_code("fig3_zcom"),
        h5=lambda w: run_files("run.h5", completed_runs(FIGS.fig3_runs)),
        metrics=lambda w: run_files("metrics.json", completed_runs(FIGS.fig3_runs)),
        configs=FIG_CONFIGS,
    output:
        png=FIG + "/fig3_zcom.png",
        pdf=FIG + "/fig3_zcom.pdf",
    log:
        R + "/logs/fig3_zcom.log",
    params:
        **fig_params("fig3_zcom"),
        runs=lambda w: [list(r) for r in completed_runs_on_disk(FIGS.fig3_runs)],
        walls=FIGS.fig3_walls,
        target=FIGCFG["fig3_phi"],
    script:
        "../scripts/figures.py"


# fig4: snapshots of figures.fig4_walls at the phi nearest figures.fig4_phi, at the paper's
# times, scaled to the run's t_end when the run is shorter than them (overrides may lengthen it).
rule fig4_snapshots:
    input:
        code=fig_code("fig4_snapshots"),
        h5=lambda w: run_files("run.h5", completed_runs(FIGS.fig4_runs)),
        configs=FIG_CONFIGS,
    output:
        png=FIG + "/fig4_snapshots.png",
        pdf=FIG + "/fig4_snapshots.pdf",
    log:
        R + "/logs/fig4_snapshots.log",
    params:
        **fig_params("fig4_snapshots"),
        walls=FIGS.fig4_walls,
        times=FIGS.fig4_times,
    script:
        "../scripts/figures.py"


# fig5: scaled frequency f sqrt(d/g) against phi (spread over seeds).
rule fig5_scaled_frequency:
    input:
        code=fig_code("fig5_scaled_frequency"),
        regimes=R + "/tables/regimes.csv",
        frequencies=R + "/tables/frequencies.csv",
        configs=FIG_CONFIGS,
    output:
        png=FIG + "/fig5_scaled_frequency.png",
        pdf=FIG + "/fig5_scaled_frequency.pdf",
    log:
        R + "/logs/fig5_scaled_frequency.log",
    params:
        **fig_params("fig5_scaled_frequency"),
        walls=FIGS.fig5_walls,
    script:
        "../scripts/figures.py"


# fig6: near-wall granular temperature against t: every seed of figures.fig6_walls at the phi
# nearest figures.fig6_phi, or of each of a list of them (one panel each: the FR-X pair of every
# bumpy reading).
rule fig6_wall_temperature:
    input:
        code=fig_code("fig6_wall_temperature"),
        h5=lambda w: run_files("run.h5", completed_runs(FIGS.fig6_runs)),
        metrics=lambda w: run_files("metrics.json", completed_runs(FIGS.fig6_runs)),
        configs=FIG_CONFIGS,
    output:
        png=FIG + "/fig6_wall_temperature.png",
        pdf=FIG + "/fig6_wall_temperature.pdf",
    log:
        R + "/logs/fig6_wall_temperature.log",
    params:
        **fig_params("fig6_wall_temperature"),
        walls=FIGS.fig6_walls,
        seeds=lambda w: [s for _, _, s in completed_runs_on_disk(FIGS.fig6_runs)],
        run_walls=lambda w: [x for x, _, _ in completed_runs_on_disk(FIGS.fig6_runs)],
    script:
        "../scripts/figures.py"


# fig7: near-wall temperature ratio T_hi/T_lo of each wall design (tables/wall_design.csv)
# against each wall parameter the grid varies, with the line T_hi/T_lo = 1.
rule fig7_wall_ratio:
    input:
        code=fig_code("fig7_wall_ratio"),
        wall_design=R + "/tables/wall_design.csv",
        configs=FIG_CONFIGS,
    output:
        png=FIG + "/fig7_wall_ratio.png",
        pdf=FIG + "/fig7_wall_ratio.pdf",
    log:
        R + "/logs/fig7_wall_ratio.log",
    params:
        **fig_params("fig7_wall_ratio"),
        d=config["run"]["particles"]["diameter"],
    script:
        "../scripts/figures.py"


# fig8: ref. [7]'s Hopf bifurcation: A² of the oscillating FR-FR and BS-BS runs against phi and
# the fit A² = b (phi_cr - phi) over the band's upper branch (workflows/chutewave_workflow/hopf.py).
rule fig8_hopf:
    input:
        code=fig_code("fig8_hopf"),
        regimes=R + "/tables/regimes.csv",
        configs=FIG_CONFIGS,
    output:
        png=FIG + "/fig8_hopf.png",
        pdf=FIG + "/fig8_hopf.pdf",
    log:
        R + "/logs/fig8_hopf.log",
    params:
        **fig_params("fig8_hopf"),
    script:
        "../scripts/figures.py"


# fig9: share of seeds the walls engage (any regime but accelerated and jammed) against phi per
# wall configuration, with its 95 % Wilson interval (tables/frequencies.csv, shares.py).
rule fig9_engagement:
    input:
        code=fig_code("fig9_engagement"),
        frequencies=R + "/tables/frequencies.csv",
        configs=FIG_CONFIGS,
    output:
        png=FIG + "/fig9_engagement.png",
        pdf=FIG + "/fig9_engagement.pdf",
    log:
        R + "/logs/fig9_engagement.log",
    params:
        **fig_params("fig9_engagement"),
        walls=FIGS.walls,
        labels=FIGS.labels,
    script:
        "../scripts/figures.py"


# fig10: kymograph of phi(z, t) and v_y(z, t) across the gap, with z_COM(t), of the oscillating run
# fig3 shows (/profiles_window where the run records it: output.profile_window).
rule fig10_kymograph:
    input:
        code=fig_code("fig10_kymograph"),
        h5=lambda w: run_files("run.h5", completed_runs(FIGS.fig3_runs)),
        metrics=lambda w: run_files("metrics.json", completed_runs(FIGS.fig3_runs)),
        configs=FIG_CONFIGS,
    output:
        png=FIG + "/fig10_kymograph.png",
        pdf=FIG + "/fig10_kymograph.pdf",
    log:
        R + "/logs/fig10_kymograph.log",
    params:
        **fig_params("fig10_kymograph"),
        runs=lambda w: [list(r) for r in completed_runs_on_disk(FIGS.fig3_runs)],
        walls=FIGS.fig3_walls,
        target=FIGCFG["fig3_phi"],
    script:
        "../scripts/figures.py"


# fig11: the bifurcation diagram (issue 21, item 4): amplitude/d and f sqrt(d/g) against phi per wall
# pair, the cold-release runs as points, each branch as a line with arrows in the order followed
# (tables/branches.csv) and its phi_cr (tables/branch_summary.csv); cold release only without branches.
rule fig11_bifurcation:
    input:
        code=fig_code("fig11_bifurcation"),
        regimes=R + "/tables/regimes.csv",
        branches=BRANCH_TABLES[:1],
        summary=BRANCH_TABLES[1:],
        configs=FIG_CONFIGS,
    output:
        png=FIG + "/fig11_bifurcation.png",
        pdf=FIG + "/fig11_bifurcation.pdf",
    log:
        R + "/logs/fig11_bifurcation.log",
    params:
        **fig_params("fig11_bifurcation"),
        d=config["run"]["particles"]["diameter"],
    script:
        "../scripts/figures.py"


# fig12: an animation (GIF) of a cross-section of the snapshots of fig10's run (the oscillating run
# fig3 shows) over at least two periods of its wave, particles coloured by speed, and its still (one
# period as a strip of frames); a placeholder, and a one-frame GIF, that say why where there is none.
rule fig12_animation:
    input:
        code=fig_code("fig12_animation"),
        h5=lambda w: run_files("run.h5", completed_runs(FIGS.fig3_runs)),
        metrics=lambda w: run_files("metrics.json", completed_runs(FIGS.fig3_runs)),
        configs=FIG_CONFIGS,
    output:
        png=FIG + "/fig12_animation.png",
        pdf=FIG + "/fig12_animation.pdf",
        gif=FIG + "/fig12_animation.gif",
    log:
        R + "/logs/fig12_animation.log",
    params:
        **fig_params("fig12_animation"),
        runs=lambda w: [list(r) for r in completed_runs_on_disk(FIGS.fig3_runs)],
        walls=FIGS.fig3_walls,
        target=FIGCFG["fig3_phi"],
    script:
        "../scripts/figures.py"
