"""The workflow for real: Debian's Snakemake 7.21 runs the smoke study in a copy of this
repository (built from scratch there), then the incremental-rerun cases of issue 4 are checked
against the jobs Snakemake reports. The tests of this module build on each other and run in
file order; the copy lives in a temporary directory, so the working tree is never touched."""

from __future__ import annotations

import json
import os
import re
import shutil
import signal
import subprocess
import time

import pytest
import yaml
from conftest import REPO

from chutewave_workflow import aggregate
from chutewave_workflow import cwflow
from chutewave_workflow.figs import provenance

SNAKEMAKE = "/usr/bin/snakemake"
SMOKE = "params/smoke.yaml"
N_RUNS = 3 * 3 * 2 + 2  # smoke sub-grids: walls x phi x seeds, and FR-BR (a parametric hi wall) at one phi x seeds
FIGURE_NAMES = ("fig2_regime_map", "fig3_zcom", "fig4_snapshots", "fig5_scaled_frequency", "fig6_wall_temperature",
                "fig7_wall_ratio", "fig8_hopf", "fig9_engagement",
                "fig10_kymograph", "fig11_bifurcation", "fig12_animation")
BRANCH = "results/smoke/branches/FR-FR/from0.45/seed1"  # smoke's branch: FR-FR seed 1 from 0.45 down

pytestmark = pytest.mark.e2e


def copy_repo(dst):
    """A clone of HEAD with the working tree's tracked and untracked (not ignored) files laid
    over it, so that what is tested is what is in the tree now."""
    subprocess.run(["git", "clone", "-q", "--no-hardlinks", str(REPO), str(dst)], check=True)
    files = subprocess.run(["git", "-C", str(REPO), "ls-files", "-z", "-co", "--exclude-standard"],
                           capture_output=True, check=True).stdout.decode().split("\0")
    for f in filter(None, files):
        src = REPO / f
        if src.is_file():
            (dst / f).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dst / f)


def snakemake(repo, *args, timeout=1800):
    """Runs Snakemake in its own process group, so that a timeout stops its jobs too."""
    t0 = time.monotonic()
    proc = subprocess.Popen([SNAKEMAKE, "--cores", "2", *args], cwd=repo, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        out, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGTERM)  # Snakemake cancels its jobs; chute checkpoints
        try:
            out, err = proc.communicate(timeout=60)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            out, err = proc.communicate()
        raise AssertionError(f"snakemake {' '.join(args)} ran past {timeout} s:\n{(out + err)[-4000:]}")
    res = subprocess.CompletedProcess(proc.args, proc.returncode, out, err)
    res.wall = time.monotonic() - t0
    res.text = out + err
    return res


def job_counts(text: str) -> dict:
    """Jobs per rule that Snakemake ran (or, with -n, planned): the header of each job's block
    ('rule X:', 'checkpoint X:', 'localrule X:'). The 'Job stats' table it prints first is not
    enough: the jobs after a checkpoint (simulate) join the DAG only once it has run.
    A branch's source (or a grid run longer than the study's) is simulated by simulate_first
    (simulate's job at a higher priority, workflows/rules/simulate.smk): counted as simulate."""
    out = {}
    for rule in re.findall(r"^(?:local)?(?:rule|checkpoint) (\w+):$", text, re.M):
        rule = GRID_SIMULATE.get(rule, rule)
        out[rule] = out.get(rule, 0) + 1
    return out


# Rules that simulate a grid run, by the name the tests count them under.
GRID_SIMULATE = {"simulate_first": "simulate"}


def planned_outputs(text: str, rule: str) -> list[str]:
    """Outputs of every job of `rule` in Snakemake's job listing (for simulate, also of
    simulate_first)."""
    names = "|".join([rule] + [k for k, v in GRID_SIMULATE.items() if v == rule])
    return re.findall(rf"^(?:local)?(?:rule|checkpoint) (?:{names}):\n(?:    .*\n)*?    output: (\S+?)(?:,|\n)", text, re.M)


def edit_yaml(path, fn):
    cfg = yaml.safe_load(open(path))
    fn(cfg)
    with open(path, "w") as f:
        yaml.safe_dump(cfg, f, sort_keys=False)


@pytest.fixture(scope="module")
def smoke(tmp_path_factory):
    repo = tmp_path_factory.mktemp("wf") / "chutewave"
    copy_repo(repo)
    res = snakemake(repo, "--configfile", SMOKE, timeout=3600)  # builds chute and chute-analyze from scratch
    print(f"\nsmoke study, first run (build included): {res.wall:.1f} s wall on 2 cores")
    assert res.returncode == 0, f"smoke study failed:\n{res.text[-6000:]}"
    return {"repo": repo, "first": res}


def test_smoke_study_makes_every_table_figure_and_the_report(smoke):
    repo, res = smoke["repo"], smoke["first"]
    jobs = job_counts(res.text)
    for rule in ("simulate", "spectrum", "classify", "provenance", "run_config"):
        assert jobs.get(rule) == N_RUNS, f"{rule}: {jobs.get(rule)} jobs, expected {N_RUNS}"
    for rule in ("build_chute", "build_chute_analyze", "fingerprint_chute", "fingerprint_analyze", "aggregate",
                 "report", "archive", *FIGURE_NAMES):
        assert jobs.get(rule) == 1, f"{rule}: {jobs.get(rule)} jobs, expected 1"
    r = repo / "results/smoke"
    rows = list(__import__("csv").DictReader(open(r / "tables/regimes.csv")))
    assert len(rows) == N_RUNS
    regimes = {"accelerated", "jammed", "oscillatory", "decaying", "steady"}
    for row in rows:
        assert row["regime"] in regimes, row
        # N as docs/design.md §2 defines it: the packing reaches phi within a particle's volume of the target
        n, phi, lx = int(row["n_particles"]), float(row["phi"]), 0.012
        v_mean = (3.14159265 / 6) * 0.002 ** 3 * (1 + 0.1 ** 2)  # <d^3> of the uniform diameter law
        assert abs(float(row["phi_actual"]) - phi) < 2 * v_mean / lx ** 3, row
        assert abs(n - phi * lx ** 3 / v_mean) < 0.1 * n, row
    freq = list(__import__("csv").DictReader(open(r / "tables/frequencies.csv")))
    assert len(freq) == 10
    # per cell the seeds of each regime and the engaged share inside its Wilson interval (shares.py)
    for row in freq:
        n = sum(int(row[f"n_{g}"]) for g in regimes)
        assert n == int(row["n_runs"]) and int(row["n_engaged"]) == sum(int(row[f"n_{g}"]) for g in ("oscillatory", "decaying", "steady"))
        assert float(row["engaged_low"]) <= float(row["engaged_share"]) == int(row["n_engaged"]) / n <= float(row["engaged_high"]), row
    # each figure carries its provenance; the recorded sha256 of its inputs match the files
    commit = cwflow.git_info(repo)["commit"]
    for name in FIGURE_NAMES:
        for meta in (provenance.read_png_text(r / f"figures/{name}.png"), provenance.read_pdf_info(r / f"figures/{name}.pdf")):
            prov = json.loads(meta["Provenance"])
            assert prov["figure"] == name and prov["git"]["commit"] == commit
            assert meta["Command"] == f"snakemake --cores 1 --configfile {SMOKE} --force results/smoke/figures/{name}.png"
            assert prov["inputs"] and {c["path"] for c in prov["configs"]} >= {SMOKE, "results/smoke/study.yaml", "results/smoke/analysis.yaml"}
            for rec in prov["inputs"] + prov["configs"]:
                assert rec["sha256"] == cwflow.sha256_file(repo / rec["path"]), f"{name}: stale sha256 of {rec['path']}"
    # every run's provenance holds the hash of its run.h5
    for w, p, s in cwflow.grid_runs(yaml.safe_load(open(repo / "results/smoke/study.yaml"))):
        d = repo / cwflow.run_dir("smoke", w, p, s)
        prov = json.load(open(d / "provenance.json"))
        assert prov["outputs"][0]["sha256"] == cwflow.sha256_file(d / "run.h5")
        assert prov["config"]["file"]["sha256"] == cwflow.sha256_file(d / "config.yaml")
        assert prov["engine"]["compiler"] and prov["engine"]["git_commit"] and prov["wall_time_s"] > 0
        # issue 29: the engine fingerprint the run was made under, beside the commit
        assert prov["engine"]["fingerprint"] == json.load(open(repo / "results/fingerprints/chute.json"))["sha256"]
    html = (repo / "reports/smoke/index.html").read_text()
    assert html.count('src="data:image/png;base64,') == len(FIGURE_NAMES) + 1, "report must embed the regime map and every figure"
    assert html.count('<td class="r-') >= N_RUNS
    assert '<h2 id="readings">' in html and "<td><code>BR</code></td>" in html, "report must show the bumpy readings (BS, BR)"
    assert "  tables/readings.csv" in (repo / "reports/smoke/SHA256SUMS").read_text()
    res = subprocess.run(["sha256sum", "-c", "--quiet", "SHA256SUMS"], cwd=repo / "reports/smoke", capture_output=True, text=True)
    assert res.returncode == 0, res.stdout + res.stderr
    assert (repo / "reports/smoke.tar.gz").stat().st_size > 10000


def test_animation_is_built_by_the_dag_embedded_in_the_report_and_archived(smoke, tmp_path):
    """Issue 23, item 3: fig12's GIF is the animation of the oscillating run fig3 and fig10 show, or,
    where the study has none (the smoke flow is in free fall), a one-frame placeholder saying why;
    either way with the still's provenance, embedded in the report and in the archive. Then the
    real smoke run FR-FR 0.45 seed 1, taken as a 25 Hz wave, is animated from its snapshots every
    5 ms over 0.15-0.25 s (params/smoke.yaml): 21 frames."""
    from chutewave_workflow.figs import common
    from chutewave_workflow.figs import fig12_animation as a12
    from chutewave_workflow.figs.fig3_zcom import fig3_choice

    repo = smoke["repo"]
    r = repo / "results/smoke"
    gif = a12.read_gif(r / "figures/fig12_animation.gif")
    still = json.loads(provenance.read_png_text(r / "figures/fig12_animation.png")["Provenance"])
    assert gif["provenance"] == still, "the GIF carries the still's provenance record"
    rows = list(__import__("csv").DictReader(open(r / "tables/regimes.csv")))
    study = yaml.safe_load(open(r / "study.yaml"))
    dirs = [(w, p, s, repo / cwflow.run_dir("smoke", w, p, s)) for w, p, s in cwflow.grid_runs(study)]
    runs = [(w, p, s, str(d / "run.h5"), str(d / "metrics.json")) for w, p, s, d in dirs if (d / "metrics.json").exists()]
    walls = list(dict.fromkeys(w for w, _, _ in cwflow.grid_runs(study)))
    oscillating = [row for row in rows if row["regime"] in ("oscillatory", "decaying")]
    if not oscillating:
        assert gif["frames"] == 1 and still["runs"] == []
        assert still["animation"]["placeholder"].startswith("no run of fig3's wall configurations oscillates in this study ("), still
    else:  # the run fig10 shows: frames where its snapshots cover two periods, else the placeholder says so
        from chutewave_workflow.figs.fig10_kymograph import kymograph_choice

        w, h5, mfile = kymograph_choice(fig3_choice(runs, walls, study["figures"]["fig3_phi"]))
        m = json.load(open(mfile))
        times = [snap["t"] for snap in common.read_snapshots(h5)]
        idx, why = a12.animation_frames(times, 1.0 / m["frequency_hz"]) if m.get("frequency_hz") else ([], "no frequency")
        assert gif["frames"] == max(1, len(idx)), (gif["frames"], idx, why)
    html = (repo / "reports/smoke/index.html").read_text()
    assert html.count('src="data:image/gif;base64,') == 1 and 'href="figures/fig12_animation.gif"' in html
    assert any(line.endswith("  figures/fig12_animation.gif") for line in (repo / "reports/smoke/SHA256SUMS").read_text().splitlines())
    # the engine's own snapshots, animated: the smoke run as if it waved at 25 Hz (period 40 ms)
    run = repo / cwflow.run_dir("smoke", "FR-FR", 0.45, 1)
    (tmp_path / "metrics.json").write_text(json.dumps({**json.load(open(run / "metrics.json")), "regime": "oscillatory", "frequency_hz": 25.0}))
    out = [str(tmp_path / f"a.{e}") for e in ("png", "pdf", "gif")]
    drawn = a12.fig12_animation(("FR-FR", str(run / "run.h5"), str(tmp_path / "metrics.json")), *out,
                                {"command": "", "study": "smoke", "figure": "fig12_animation", "git": {"commit": "0"}})
    assert drawn["frames"] == 21 and abs(drawn["t_first"] - 0.15) < 1e-9 and abs(drawn["t_last"] - 0.25) < 1e-9, drawn
    assert a12.read_gif(out[2])["frames"] == 21


def test_rerun_does_nothing(smoke):
    res = snakemake(smoke["repo"], "--configfile", SMOKE)
    assert res.returncode == 0, res.text[-3000:]
    assert "Nothing to be done" in res.text, f"a second run did work:\n{res.text[-3000:]}"


def _run_files(repo):
    """Every run.h5 of the smoke tree (grid runs and branch links): path -> (mtime_ns, sha256)."""
    files = sorted((repo / "results/smoke").glob("**/run.h5"))
    assert len(files) == N_RUNS + 2, f"{len(files)} run.h5 files, expected {N_RUNS} grid runs and 2 branch links"
    return {str(f.relative_to(repo)): (f.stat().st_mtime_ns, cwflow.sha256_file(f)) for f in files}


def _edit(path, old, new):
    text = path.read_text()
    assert text.count(old) == 1, f"{path}: {old!r} occurs {text.count(old)} times, expected once"
    path.write_text(text.replace(old, new))


# Issue 29: reruns follow what the engine computes. The Coulomb limit and the square lattice's
# sphere radius, as written in the engine; a change to either must change the fingerprint.
COULOMB = ("const double fmax = p.mu * fn;", "const double fmax = 0.999 * p.mu * fn;")
SQUARE_SPHERE = ("  lat.radius = 0.5 * spec.diameter;",
                 "  lat.radius = (spec.lattice == WallLattice::square ? 0.4995 : 0.5) * spec.diameter;")
# A change only chute-analyze compiles (metrics.json's text of the regime rule): chute, which links
# the classifier library but not metrics.cpp, neither rebuilds nor reruns a simulation.
REGIME_RULE = ('m["regime_rule"] =\n', 'm["regime_rule"] = "(edited by the e2e test) "\n')


def test_comment_in_engine_source_rebuilds_chute_and_reruns_no_simulation(smoke):
    """A comment added to an engine source rebuilds chute, whose fingerprint is unchanged: no
    simulation, provenance or analysis job runs, and every run.h5 keeps its bytes and time stamp."""
    repo = smoke["repo"]
    before, fp = _run_files(repo), repo / "results/fingerprints/chute.json"
    fp_mtime = fp.stat().st_mtime_ns
    with open(repo / "engine/walls/flat_wall.cpp", "a") as f:
        f.write("// a comment added by tests/workflow/test_workflow_e2e.py\n")
    res = snakemake(repo, "--configfile", SMOKE)
    assert res.returncode == 0, res.text[-3000:]
    jobs = job_counts(res.text)
    assert jobs.get("build_chute") == 1 and jobs.get("fingerprint_chute") == 1, jobs
    for rule in ("simulate", "branch_simulate", "provenance", "branch_provenance", "spectrum", "classify", "aggregate"):
        assert rule not in jobs, f"{rule} ran after a comment change: {jobs}"
    assert _run_files(repo) == before, "a run.h5 was rewritten after a comment change"
    assert fp.stat().st_mtime_ns == fp_mtime, "the fingerprint file was rewritten although the numbers are the same"
    check = json.load(open(repo / "build/fingerprint/chute.check.json"))
    assert check["changed"] is False and check["fingerprint"] == json.load(open(fp))["sha256"], check
    print(f"\ncomment change: {res.wall:.1f} s wall (rebuild, fingerprint {check['seconds']} s, report)")
    again = snakemake(repo, "--configfile", SMOKE)
    assert again.returncode == 0 and "Nothing to be done" in again.text, again.text[-3000:]


def _fingerprint_and_plan(repo):
    """Rebuilds chute and checks its fingerprint (--until), then the plan of the whole study."""
    res = snakemake(repo, "--configfile", SMOKE, "--until", "fingerprint_chute")
    assert res.returncode == 0, res.text[-3000:]
    plan = snakemake(repo, "--configfile", SMOKE, "-n")
    assert plan.returncode == 0, plan.text[-3000:]
    return json.load(open(repo / "results/fingerprints/chute.json"))["sha256"], plan


def test_physics_changes_rerun_every_simulation(smoke, tmp_path):
    """The Coulomb limit scaled by 0.999 (every contact law call), then instead a change that only
    the square lattice reaches (its spheres 0.1 % smaller; no smoke run has a square lattice, the
    reference set does): each changes the
    fingerprint, and Snakemake then plans every simulation and branch link again. Undone at the
    end, the fingerprint is the original one again."""
    repo = smoke["repo"]
    fp = repo / "results/fingerprints/chute.json"
    original = json.load(open(fp))["sha256"]
    shutil.copy2(fp, tmp_path / "chute.json")  # bytes and time stamp, to restore the tree after
    law, wall = repo / "engine/contact/contact_law.hpp", repo / "engine/walls/bumpy_wall.cpp"
    seen = {original}
    for change in ("coulomb", "square lattice"):
        if change == "coulomb":
            _edit(law, *COULOMB)
        else:
            _edit(law, *reversed(COULOMB))
            _edit(wall, *SQUARE_SPHERE)
        sha, plan = _fingerprint_and_plan(repo)
        assert sha not in seen, f"{change}: the fingerprint did not change"
        seen.add(sha)
        planned = job_counts(plan.text)
        assert planned.get("simulate") == N_RUNS and planned.get("branch_simulate") == 2, f"{change}: {planned}"
    _edit(wall, *reversed(SQUARE_SPHERE))
    sha, _ = _fingerprint_and_plan(repo)
    assert sha == original, "undoing both changes did not give the original fingerprint back"
    # no simulation ran under the changed engines: put back the fingerprint file as it was
    shutil.copy2(tmp_path / "chute.json", fp)
    plan = snakemake(repo, "--configfile", SMOKE, "-n")
    assert plan.returncode == 0 and "simulate" not in job_counts(plan.text), plan.text[-3000:]


def test_analysis_change_reruns_every_analysis_job_and_no_simulation(smoke):
    """metrics.json's regime rule reworded: chute-analyze's fingerprint changes and every spectrum
    and classify job runs again, no simulation; undone, they run once more."""
    repo = smoke["repo"]
    before = _run_files(repo)
    src = repo / "engine/analysis/metrics.cpp"
    for step in ("change", "undo"):
        _edit(src, *(REGIME_RULE if step == "change" else reversed(REGIME_RULE)))
        res = snakemake(repo, "--configfile", SMOKE)
        assert res.returncode == 0, res.text[-3000:]
        jobs = job_counts(res.text)
        assert jobs.get("build_chute_analyze") == 1 and jobs.get("fingerprint_analyze") == 1, jobs
        assert jobs.get("spectrum") == N_RUNS and jobs.get("branch_spectrum") == 2, f"{step}: {jobs}"
        assert jobs.get("classify") == N_RUNS and jobs.get("branch_classify") == 2, f"{step}: {jobs}"
        assert "simulate" not in jobs and "build_chute" not in jobs, f"{step}: {jobs}"
    assert _run_files(repo) == before


def test_threshold_change_reruns_analysis_and_no_simulation(smoke):
    repo = smoke["repo"]
    edit_yaml(repo / SMOKE, lambda c: c["analysis"].update(min_prominence=25.0))
    res = snakemake(repo, "--configfile", SMOKE)
    assert res.returncode == 0, res.text[-3000:]
    jobs = job_counts(res.text)
    assert jobs.get("classify") == N_RUNS and jobs.get("aggregate") == 1 and jobs.get("report") == 1, jobs
    for fig in ("fig2_regime_map", "fig3_zcom", "fig5_scaled_frequency", "fig6_wall_temperature", "fig7_wall_ratio",
                "fig8_hopf"):
        assert jobs.get(fig) == 1, f"{fig} not rerun: {jobs}"
    for rule in ("simulate", "run_config", "build_chute", "build_chute_analyze", "provenance"):
        assert rule not in jobs, f"{rule} rerun after a threshold change: {jobs}"
    metrics = json.load(open(repo / cwflow.run_dir("smoke", "FR-FR", 0.25, 1) / "metrics.json"))
    assert metrics["thresholds"]["min_prominence"] == 25.0


def test_changing_analysis_source_rebuilds_the_binaries_that_link_it(smoke):
    """A change to analysis code (here a comment appended to a source file: Snakemake 7.21
    compares the checksum of inputs under 100 kB, so a bare `touch` is not a change) rebuilds the
    binaries that compile it: a file only chute-analyze compiles rebuilds chute-analyze alone; the
    classifier, which chute links for its settle test, rebuilds both (issue 35, item 5). Their
    fingerprints are unchanged, so no simulation and no analysis job runs (issue 29)."""
    repo = smoke["repo"]
    for name, rebuilt in (("cli.cpp", {"build_chute_analyze"}), ("classify.cpp", {"build_chute", "build_chute_analyze"})):
        chute_mtime = os.path.getmtime(repo / "build/bin/chute")
        with open(repo / "engine/analysis" / name, "a") as f:
            f.write("// changed by tests/workflow/test_workflow_e2e.py\n")
        res = snakemake(repo, "--configfile", SMOKE)
        assert res.returncode == 0, res.text[-3000:]
        jobs = job_counts(res.text)
        assert {r for r in ("build_chute", "build_chute_analyze") if jobs.get(r) == 1} == rebuilt, (name, jobs)
        checks = {"build_chute": "fingerprint_chute", "build_chute_analyze": "fingerprint_analyze"}
        assert all(jobs.get(checks[r]) == 1 for r in rebuilt), (name, jobs)
        for rule in ("simulate", "branch_simulate", "spectrum", "classify", "branch_spectrum", "branch_classify"):
            assert rule not in jobs, f"changing {name} reran {rule}: {jobs}"
        assert (os.path.getmtime(repo / "build/bin/chute") == chute_mtime) == ("build_chute" not in rebuilt), \
            f"changing {name}: chute was {'relinked' if 'build_chute' not in rebuilt else 'not rebuilt'}"


def test_adding_a_phi_runs_only_the_new_simulations(smoke):
    repo = smoke["repo"]
    edit_yaml(repo / SMOKE, lambda c: c["grid"][0]["phi"].append(0.30))  # the first sub-grid's
    plan = snakemake(repo, "--configfile", SMOKE, "-n")
    assert plan.returncode == 0, plan.text[-3000:]
    assert "study smoke: 26 runs, the union of 2 sub-grids" in plan.text, "snakemake -n prints the plan table"
    assert re.search(r"^FR-BR +\. +\. +1,2 +\. +2$", plan.text, re.M), plan.text[:1500]
    new = sorted(planned_outputs(plan.text, "simulate"))
    # FR-BR's sub-grid lists 0.35 only: the new phi runs for the first sub-grid's pairs
    pairs = ("FR-FR", "BS-BS", "FR-BS")
    assert new == sorted(f"results/smoke/runs/{w}/phi0.30/seed{s}/outcome.json" for w in pairs for s in (1, 2)), new
    res = snakemake(repo, "--configfile", SMOKE)
    assert res.returncode == 0, res.text[-3000:]
    jobs = job_counts(res.text)
    assert jobs.get("simulate") == 6 and jobs.get("classify") == 6 and "build_chute" not in jobs, jobs
    rows = list(__import__("csv").DictReader(open(repo / "results/smoke/tables/regimes.csv")))
    assert len(rows) == N_RUNS + 6


def test_parametric_wall_reaches_the_engine_and_the_records(smoke):
    """FR-BR of the smoke study: a wall_kinds mapping, through run config, run.h5 and metrics.json
    to the tables."""
    repo = smoke["repo"]
    run = repo / cwflow.run_dir("smoke", "FR-BR", 0.35, 1)
    assert yaml.safe_load(open(run / "config.yaml"))["walls"] == {
        "lo": "flat-rough", "hi": {"geometry": "bumpy", "friction": 0.5, "spacing": 0.0025}}
    hi = json.loads(cwflow.h5_root_attrs(run / "run.h5")["wall_hi_params"])
    assert (hi["geometry"], hi["friction"], hi["diameter"], hi["spacing"], hi["lattice"]) == ("bumpy", 0.5, 0.002, 0.0025, "hex")
    import h5py

    with h5py.File(run / "run.h5", "r") as f:  # the layer itself (issue 22): hi only, nx ny rows (x, y, z, d)
        assert "walls/lo_spheres" not in f and f["walls/hi_spheres"].shape == (hi["nx"] * hi["ny"], 4)
    assert json.load(open(run / "metrics.json"))["walls"] == "FR-BR"
    rows = [r for r in __import__("csv").DictReader(open(repo / "results/smoke/tables/regimes.csv"))
            if r["walls"] == "FR-BR" and r["phi"] == "0.35"]  # the test before adds phi 0.30
    assert len(rows) == 2 and rows[0]["wall_hi"] == "bumpy a=1.25d d_w=1d μ=0.5 hex" and rows[0]["wall_class"] == "FR-BR"
    assert float(rows[0]["hi_ax_m"]) >= 0.0025  # the engine stretches a to fit the periodic box, never shrinks it
    design = {r["walls"]: r for r in __import__("csv").DictReader(open(repo / "results/smoke/tables/wall_design.csv"))}
    assert set(design) == {"FR-FR", "BS-BS", "FR-BS", "FR-BR"}
    # the bumpy-wall readings (issue 22): BS and the parametric BR, each with FR-X at 0.35 and its verdicts
    readings = {r["reading"]: r for r in __import__("csv").DictReader(open(repo / "results/smoke/tables/readings.csv"))}
    assert list(readings) == ["BS", "BR"], readings
    assert readings["BR"]["wall"] == "geometry bumpy, friction 0.5, spacing 0.0025" and readings["BR"]["sym_runs"] == "0"
    assert readings["BR"]["asym_phi"] == "0.35" and sum(int(v) for v in
                                                        aggregate.parse_regime_counts(readings["BR"]["asym_regimes"]).values()) == 2
    assert readings["BR"]["verdict_bs_wider"] == "not testable"  # no BR-BR in the grid
    assert all(r[f"verdict_{c}"] for r in readings.values() for c in ("bs_wider", "fr_faster", "bs_hotter", "asymmetric_decays"))


# the branch tables alone: the reruns are the links' (the first test checks the report and archive)
BRANCH_TARGETS = ("results/smoke/tables/branches.csv", "results/smoke/tables/branch_summary.csv")


def _branch_rows(repo, study="smoke"):
    return list(__import__("csv").DictReader(open(repo / f"results/{study}/tables/branches.csv")))


def test_branch_runs_and_its_links_are_in_the_tables_the_report_and_the_archive(smoke):
    """Issue 21, items 2 and 4: smoke's branch (FR-FR seed 1, from 0.45 to 0.40 and 0.35) ran in the
    first run: two link simulations from their sources' final states, one row per link with its
    regime in tables/branches.csv, phi_min and phi_cr in tables/branch_summary.csv, fig11, the
    report's branch section and the archive."""
    repo, jobs = smoke["repo"], job_counts(smoke["first"].text)
    for rule in ("branch_simulate", "branch_config", "branch_classify", "branch_provenance"):
        assert jobs.get(rule) == 2, f"{rule}: {jobs.get(rule)} jobs, expected 2 (the branch's links)"
    assert jobs.get("branches_table") == jobs.get("branch_summary") == jobs.get("fig11_bifurcation") == 1, jobs
    rows = _branch_rows(repo)
    assert [(r["walls"], r["from"], r["seed"], r["link"], r["phi"]) for r in rows] == [
        ("FR-FR", "0.45", "1", "1", "0.40"), ("FR-FR", "0.45", "1", "2", "0.35")]
    assert [r["source"] for r in rows] == ["runs/FR-FR/phi0.45/seed1", "branches/FR-FR/from0.45/seed1/phi0.40"]
    regimes = {"accelerated", "jammed", "oscillatory", "decaying", "steady"}
    assert all(r["regime"] in regimes and r["mean_vy_final"] != "" for r in rows), rows
    # the links run with time.settle (issues 28, 35): each ends at a check between t_end and
    # settle.max, its record in metrics.json and the tables; the grid runs have no settle rule
    for r in rows:
        m = json.load(open(repo / "results/smoke" / f"branches/FR-FR/from0.45/seed1/phi{r['phi']}/metrics.json"))
        with __import__("h5py").File(repo / BRANCH / f"phi{r['phi']}/run.h5") as f:
            t_last = float(f["series/t"][-1])
        assert r["settled"] in ("true", "false") and r["settled"] == str(m["settled"]).lower(), (r, m["settled"])
        assert float(r["t_end_s"]) == pytest.approx(m["t_end_s"]) == pytest.approx(t_last)
        assert min(abs(m["t_end_s"] - b) for b in (0.16, 0.24, 0.32)) < 1e-9, m["t_end_s"]
        assert m["settle"]["rule"] == {"t_min_s": 0.16, "check_every_s": 0.08, "t_max_s": 0.32, "precision": 0.1}
        assert len(m["settle"]["checks"]) == round(m["t_end_s"] / 0.08), m["settle"]["checks"]
        last = m["settle"]["checks"][-1]
        assert (last["regime"], last["decided"]) == (m["regime"], m["decided"]), "the run's answer is its last check's"
        assert m["settled"] == (m["decided"] and last["precise"]) and m["settle"]["open"] == last["open"]
        # analysed over its whole span after the transient, no earlier than analysis.skip
        assert m["span"]["t_start"] == pytest.approx(m["t_eq_s"]) and m["t_eq_s"] >= 0.05 - 1e-9
        assert m["format"] == "chutewave-metrics/2", m["format"]
        assert m["settle"]["checks"] and m["settle"]["checks"][-1]["t_s"] == pytest.approx(m["t_end_s"]), m["settle"]
        assert r["decided"] == str(m["decided"]).lower() and r["open"] == " ".join(m["open"]), (r, m["decided"], m["open"])
        config = yaml.safe_load(open(repo / BRANCH / f"phi{r['phi']}/config.yaml"))
        study_analysis = yaml.safe_load(open(repo / "results/smoke/analysis.yaml"))["analysis"]
        assert config["analysis"] == study_analysis and config["time"]["settle"] == {"window": 0.08, "max": 0.32}
    grid = list(__import__("csv").DictReader(open(repo / "results/smoke/tables/regimes.csv")))
    assert {g["settled"] for g in grid} == {""} and all(float(g["t_end_s"]) == pytest.approx(0.25) for g in grid)
    # each link started from its source's final state: the source's run.h5 by hash, thinned to fewer particles
    n = []
    for src, link in ((repo / "results/smoke/runs/FR-FR/phi0.45/seed1", repo / BRANCH / "phi0.40"),
                      (repo / BRANCH / "phi0.40", repo / BRANCH / "phi0.35")):
        assert json.load(open(link / "outcome.json"))["source"]["sha256"] == cwflow.sha256_file(src / "run.h5")
        n.append((int(cwflow.h5_root_attrs(src / "run.h5")["n_particles"]), int(cwflow.h5_root_attrs(link / "run.h5")["n_particles"])))
    assert all(after < before for before, after in n) and n[0][1] == n[1][0], n
    summary = list(__import__("csv").DictReader(open(repo / "results/smoke/tables/branch_summary.csv")))
    assert len(summary) == 1 and summary[0]["n_links"] == "2" and summary[0]["phi_min_note"], summary
    assert summary[0]["phi_cr"] == "" and summary[0]["phi_cr_note"].startswith("not determined"), summary
    html = (repo / "reports/smoke/index.html").read_text()
    assert 'id="branches"' in html and summary[0]["phi_min_note"] in html
    assert '<td><a href="#claim-fr-faster-branch">fr-faster</a></td><td>branch</td>' in html
    assert "No BS-BS branch in this study (its branches: FR-FR from 0.45 seed 1)." in html
    sums = (repo / "reports/smoke/SHA256SUMS").read_text()
    assert "  tables/branches.csv\n" in sums and "  tables/branch_summary.csv\n" in sums


def test_appending_a_phi_to_a_branch_runs_one_new_simulation(smoke):
    repo = smoke["repo"]
    edit_yaml(repo / SMOKE, lambda c: c["branches"][0]["phi"].append(0.30))
    plan = snakemake(repo, "--configfile", SMOKE, "-n")
    assert plan.returncode == 0, plan.text[-3000:]
    assert planned_outputs(plan.text, "branch_simulate") == [f"{BRANCH}/phi0.30/outcome.json"], plan.text[-3000:]
    res = snakemake(repo, *BRANCH_TARGETS, "--configfile", SMOKE)  # --configfile takes every word after it
    assert res.returncode == 0, res.text[-3000:]
    jobs = job_counts(res.text)
    assert jobs.get("branch_simulate") == 1 and "simulate" not in jobs and jobs.get("branches_table") == 1, jobs
    assert [(r["link"], r["phi"]) for r in _branch_rows(repo)] == [("1", "0.40"), ("2", "0.35"), ("3", "0.30")]


def test_changing_the_first_link_reruns_the_links_after_it(smoke):
    repo = smoke["repo"]
    before = {p: cwflow.sha256_file(repo / BRANCH / f"phi{p}/run.h5") for p in ("0.35", "0.30")}
    edit_yaml(repo / SMOKE, lambda c: c["branches"][0]["phi"].__setitem__(0, 0.42))
    res = snakemake(repo, *BRANCH_TARGETS, "--configfile", SMOKE)  # --configfile takes every word after it
    assert res.returncode == 0, res.text[-3000:]
    jobs = job_counts(res.text)
    assert jobs.get("branch_simulate") == 3 and "simulate" not in jobs, f"the new first link and the two after it: {jobs}"
    assert [(r["phi"], r["source"]) for r in _branch_rows(repo)] == [
        ("0.42", "runs/FR-FR/phi0.45/seed1"), ("0.35", "branches/FR-FR/from0.45/seed1/phi0.42"),
        ("0.30", "branches/FR-FR/from0.45/seed1/phi0.35")]
    assert yaml.safe_load(open(repo / BRANCH / "phi0.35/config.yaml"))["particles"]["initial"]["file"] == "../phi0.42/run.h5"
    after = {p: cwflow.sha256_file(repo / BRANCH / f"phi{p}/run.h5") for p in before}
    assert all(after[p] != before[p] for p in before), "a link after the changed one kept its old state"


def test_an_unresolved_link_ends_its_branch_and_the_links_after_it_are_not_run(smoke):
    """Issue 21, item 6 on a branch: the second link's initial state is kicked with random velocities
    of 60 m/s (perturb), which trips the engine's overlap guard; the third link has no state to
    start from. The study completes."""
    repo = smoke["repo"]
    cfg = yaml.safe_load(open(repo / SMOKE))
    cfg["study"] = "smoke-branch-stop"
    cfg["grid"] = {"walls": ["FR-FR"], "phi": [0.35], "seeds": [1]}
    cfg.pop("wall_kinds", None)
    cfg["run"]["time"]["t_end"] = 0.15  # the analysis needs 80 samples after its 0.05 s skip
    cfg["run"]["output"]["snapshots"] = [0.0, 0.15]
    for k in ("profile_window", "profile_window_every"):
        cfg["run"]["output"].pop(k, None)
    cfg["branches"] = [{"walls": "FR-FR", "seeds": [1], "from": 0.35, "phi": [0.30, 0.25, 0.20], "perturb": [0, 60.0, 0]}]
    cfg["figures"] = {"fig4_walls": "FR-FR", "fig6_walls": "FR-FR"}
    with open(repo / "params/smoke-branch-stop.yaml", "w") as f:
        yaml.safe_dump(cfg, f)
    res = snakemake(repo, "--configfile", "params/smoke-branch-stop.yaml")
    assert res.returncode == 0, f"an unresolved link failed the study:\n{res.text[-4000:]}"
    jobs = job_counts(res.text)
    assert jobs.get("simulate") == 1 and jobs.get("branch_simulate") == 3 and jobs.get("branch_classify") == 1, jobs
    assert jobs.get("branch_unresolved") == 1, jobs
    link = repo / "results/smoke-branch-stop/branches/FR-FR/from0.35/seed1"
    assert yaml.safe_load(open(link / "phi0.25/config.yaml"))["particles"]["initial"] == {"file": "../phi0.30/run.h5", "phi": 0.25, "perturb": 60.0}
    assert json.load(open(link / "phi0.25/outcome.json"))["outcome"] == "unresolved"
    assert not (link / "phi0.25/run.h5").exists() and not (link / "phi0.20/run.h5").exists()
    stop = json.load(open(link / "phi0.20/outcome.json"))
    assert stop["outcome"] == "not-run" and "phi0.25 is unresolved" in stop["reason"], stop
    rows = _branch_rows(repo, "smoke-branch-stop")
    assert [r["regime"] for r in rows][1:] == ["unresolved", "not run"] and rows[0]["regime"] not in ("unresolved", "not run")
    u = json.load(open(link / "phi0.25/unresolved.json"))
    assert float(rows[1]["t_stop_s"]) == u["t_stop_s"] and rows[1]["place"] == u["place"] and rows[2]["t_stop_s"] == ""
    summary = list(__import__("csv").DictReader(open(repo / "results/smoke-branch-stop/tables/branch_summary.csv")))
    # the smoke flow is still in free fall, so the branch has fallen at its first link unless that one holds
    assert summary[0]["n_links"] == "3" and summary[0]["end"] == (
        "free fall" if rows[0]["regime"] == "accelerated" else "unresolved"), summary
    html = (repo / "reports/smoke-branch-stop/index.html").read_text()
    assert html.count('<td class="r-not-run">not run</td>') == 1 and html.count('<td class="r-unresolved">unresolved</td>') == 1
    res = snakemake(repo, "--configfile", "params/smoke-branch-stop.yaml")
    assert res.returncode == 0 and "Nothing to be done" in res.text, f"a second run did work:\n{res.text[-3000:]}"


def test_adding_a_wall_axis_value_runs_only_the_new_simulations(smoke):
    """A study with a wall axis (wall_hi.spacing): one value first, then a second one, which
    must add its own simulations only."""
    repo = smoke["repo"]
    cfg = yaml.safe_load(open(repo / SMOKE))
    cfg["study"] = "smoke-walls"
    cfg["grid"] = {"walls": ["FR-BS"], "phi": [0.35], "seeds": [1], "wall_hi.spacing": [0.002]}
    cfg.pop("branches", None)  # smoke's branch starts from an FR-FR run this grid does not have
    cfg["figures"] = {"fig5_walls": ["FR-BS"]}
    path = repo / "params/smoke-walls.yaml"
    with open(path, "w") as f:
        yaml.safe_dump(cfg, f, sort_keys=False)
    res = snakemake(repo, "--configfile", "params/smoke-walls.yaml")
    assert res.returncode == 0, res.text[-3000:]
    assert job_counts(res.text).get("simulate") == 1
    edit_yaml(path, lambda c: c["grid"]["wall_hi.spacing"].append(0.003))
    plan = snakemake(repo, "--configfile", "params/smoke-walls.yaml", "-n")
    assert plan.returncode == 0, plan.text[-3000:]
    assert planned_outputs(plan.text, "simulate") == ["results/smoke-walls/runs/FR-BS_hi.spacing0.003/phi0.35/seed1/outcome.json"]
    res = snakemake(repo, "--configfile", "params/smoke-walls.yaml")
    assert res.returncode == 0, res.text[-3000:]
    jobs = job_counts(res.text)
    assert jobs.get("simulate") == 1 and jobs.get("run_config") == 1 and jobs.get("fig7_wall_ratio") == 1, jobs
    run = repo / "results/smoke-walls/runs/FR-BS_hi.spacing0.003/phi0.35/seed1"
    assert yaml.safe_load(open(run / "config.yaml"))["walls"]["hi"] == {
        "geometry": "bumpy", "friction": 0.0, "diameter": 0.002, "spacing": 0.003, "lattice": "hex"}
    assert json.loads(cwflow.h5_root_attrs(run / "run.h5")["wall_hi_params"])["spacing"] == 0.003
    rows = list(__import__("csv").DictReader(open(repo / "results/smoke-walls/tables/wall_design.csv")))
    assert [r["walls"] for r in rows] == ["FR-BS_hi.spacing0.002", "FR-BS_hi.spacing0.003"]
    assert [r["hi_spacing_m"] for r in rows] == ["0.002", "0.003"]
    html = (repo / "reports/smoke-walls/index.html").read_text()
    assert "At φ̄ = 0.35 (2 wall designs)" in html and "bumpy a=1.5d d_w=1d μ=0 hex" in html


def _one_run_study(repo, name, seeds, **particles):
    """A study of FR-FR at phi 0.25 with the smoke study's run settings and `particles` merged in
    for seed 2 (an override), written to params/<name>.yaml."""
    cfg = yaml.safe_load(open(repo / SMOKE))
    cfg["study"] = name
    cfg["grid"] = {"walls": ["FR-FR"], "phi": [0.25], "seeds": seeds}
    cfg.pop("wall_kinds", None)
    cfg.pop("branches", None)
    cfg["overrides"] = [{"seed": 2, "run": {"particles": particles}}] if particles else []
    cfg["figures"] = {"fig4_walls": "FR-FR", "fig6_walls": "FR-FR"}
    with open(repo / f"params/{name}.yaml", "w") as f:
        yaml.safe_dump(cfg, f)
    return f"params/{name}.yaml"


def test_overlap_guard_stop_is_an_unresolved_run_and_the_study_completes(smoke):
    """Issue 21, item 6: seed 2 released at 60 m/s overlaps beyond the engine's bound within a few
    steps (chute exit code 4); seed 1 runs normally. The study completes; seed 2 is `unresolved`
    with the engine's time, overlap and place in its unresolved.json, the tables and the report,
    and it has no run.h5."""
    repo = smoke["repo"]
    cfg = _one_run_study(repo, "smoke-unresolved", [1, 2], release_speed=60.0)
    res = snakemake(repo, "--configfile", cfg)
    assert res.returncode == 0, f"an unresolved run failed the study:\n{res.text[-4000:]}"
    assert "run walls=FR-FR phi=0.25 seed=2 is unresolved (chute exit code 4" in res.text, res.text[-4000:]
    jobs = job_counts(res.text)
    assert jobs.get("simulate") == 2 and jobs.get("unresolved") == 1 and jobs.get("classify") == 1, jobs
    run = repo / "results/smoke-unresolved/runs/FR-FR/phi0.25/seed2"
    assert not (run / "run.h5").exists(), "an unresolved run left run.h5 behind"
    assert not [p.name for p in run.iterdir() if ".h5" in p.name and not p.name.endswith(".checkpoint.h5")]
    assert not (run / "metrics.json").exists()
    u = json.load(open(run / "unresolved.json"))
    assert u["regime"] == "unresolved" and u["failure"] == "overlap" and u["step"] >= 1
    # the engine's own numbers: the time is a whole number of 2 us steps, the overlap past the 0.3 d bound
    assert u["t_stop_s"] == pytest.approx(2e-6 * u["step"]) and u["overlap_d"] > u["bound_d"] == 0.3, u
    assert 0 <= u["z_m"] <= 0.012 and u["place"].startswith(f"particle {u['particle']} against "), u
    assert "numerical failure" in (run / "simulate.log").read_text()
    prov = json.load(open(run / "provenance.json"))
    assert prov["outcome"] == "unresolved" and prov["outputs"][0]["path"].endswith("outcome.json")
    rows = {r["seed"]: r for r in __import__("csv").DictReader(open(repo / "results/smoke-unresolved/tables/regimes.csv"))}
    assert rows["1"]["regime"] != "unresolved" and rows["1"]["t_stop_s"] == ""
    assert rows["2"]["regime"] == "unresolved" and float(rows["2"]["t_stop_s"]) == u["t_stop_s"]
    assert float(rows["2"]["overlap_d"]) == u["overlap_d"] and rows["2"]["place"] == u["place"]
    freq = list(__import__("csv").DictReader(open(repo / "results/smoke-unresolved/tables/frequencies.csv")))
    assert len(freq) == 1 and "unresolved:1" in freq[0]["regime_counts"], freq
    html = (repo / "reports/smoke-unresolved/index.html").read_text()
    assert 'id="unresolved"' in html and u["place"] in html and html.count('class="r-unresolved"') == 1
    res = snakemake(repo, "--configfile", cfg)
    assert res.returncode == 0 and "Nothing to be done" in res.text, f"a second run did work:\n{res.text[-3000:]}"


def test_failing_simulation_leaves_no_run_file_and_is_named(smoke):
    """Any failing exit code but 4 still fails the job: a time step the engine refuses (exit 2)."""
    repo = smoke["repo"]
    cfg = yaml.safe_load(open(repo / SMOKE))
    cfg["study"] = "smoke-fail"
    cfg["grid"] = {"walls": ["FR-FR"], "phi": [0.25], "seeds": [7]}
    cfg.pop("wall_kinds", None)
    cfg.pop("branches", None)
    cfg["run"]["time"]["dt"] = 1.0e-4  # above t_c(1 m/s)/10: chute refuses it with exit code 2
    with open(repo / "params/smoke-fail.yaml", "w") as f:
        yaml.safe_dump(cfg, f)
    res = snakemake(repo, "--configfile", "params/smoke-fail.yaml")
    assert res.returncode != 0, "the workflow succeeded although its only simulation must fail"
    assert "Error in rule simulate" in res.text
    assert "simulate FAILED for run walls=FR-FR phi=0.25 seed=7: chute exit code 2" in res.text, res.text[-4000:]
    run = repo / "results/smoke-fail/runs/FR-FR/phi0.25/seed7"
    assert not (run / "run.h5").exists(), "a failed simulation left run.h5 behind"
    assert not (run / "outcome.json").exists(), "a failed simulation left an outcome behind"
    leftovers = [p.name for p in run.iterdir() if ".h5" in p.name and not p.name.endswith(".checkpoint.h5")]
    assert not leftovers, f"partial HDF5 files left behind: {leftovers}"
    assert "time.dt" in (run / "simulate.log").read_text()


def test_paper_study_plans_exactly_the_paper_grid():
    """`snakemake -n --configfile params/paper.yaml` in the repository itself (a dry run writes
    nothing but Snakemake's own .snakemake/ bookkeeping)."""
    cfg = yaml.safe_load(open(REPO / "params/paper.yaml"))
    g = cfg["grid"]
    assert g["walls"] == ["FR-FR", "BS-BS", "FR-BS"]
    assert min(g["phi"]) == 0.20 and max(g["phi"]) == 0.62 and len(g["seeds"]) >= 2
    assert cfg["run"]["box"] == {"lx": 0.05, "ly": 0.05, "lz": 0.05} and cfg["run"]["time"]["t_end"] == 400.0
    res = subprocess.run([SNAKEMAKE, "-n", "--configfile", "params/paper.yaml"], cwd=REPO, capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    text = res.stdout + res.stderr
    planned = set(planned_outputs(text, "simulate"))
    from snakemake.utils import validate

    validate(cfg, str(REPO / "workflows/schemas/study.schema.yaml"))
    grid = cwflow.grid_runs(cfg)  # walls x phi x seeds less grid.exclude
    assert len(grid) == len(g["walls"]) * len(g["phi"]) * len(g["seeds"]) - sum(
        len(g["seeds"]) if "seed" not in x else 1 for x in g.get("exclude", []))
    expect = {f"results/paper/runs/{w}/phi{p}/seed{s}/outcome.json" for w, p, s in grid}
    # on a machine where runs exist already, only missing ones are planned: count those too
    done = {f for f in expect if (REPO / f).exists()}
    assert planned | done == expect and not planned & done, f"planned {len(planned)} simulations, grid has {len(expect)}"
    assert job_counts(text).get("simulate", 0) == len(expect) - len(done)
