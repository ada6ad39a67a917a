"""Continuation branches (issue 21, item 2): a branch follows the developed state of one grid run
down in solid fraction. `branches: [{walls: FR-FR, seeds: [1, 2], from: 0.54, phi: [0.52, 0.50]}]`
makes, per seed, links at phi 0.52 and 0.50: the first starts from the final state of the grid run
(walls, from, seed), thinned at random to 0.52; every later link from the final state of the
link before it. Links are ordinary runs (same analysis and provenance) in their own directories,
results/<study>/branches/<walls>/from<from>/seed<seed>/phi<phi>/.

A link's run settings are the study's run: with every overrides entry that matches its walls,
its own (target) phi and its seed merged in, as for a grid run at that phi, and last the branch's
own optional run: (e.g. a shorter t_end: a link starts from a developed state); particles.phi is
replaced by particles.initial {file: the source's run.h5, relative to the link's directory, phi:
the target}. A link whose source is unresolved (the engine's numerical guard stopped it: it has
no final state) cannot run: the branch ends there, and the links after it are listed as
not run."""


import copy
import json
import os

from chutewave_workflow import cwflow
from chutewave_workflow import tables

BRANCH_KEYS = ("walls", "seeds", "from", "phi")
# run: settings for this branch's links, merged over the study's and its overrides; perturb: random
# velocities (m/s, particles.initial.perturb) added to each link's initial state, one value for every
# link or a list with one per phi (0: none), e.g. to test whether the branch's wave survives a kick
OPTIONAL_KEYS = ("run", "perturb")
NOT_RUN = "not run"


def _phi2(x) -> str:
    return f"{float(x):.2f}"


def check_branches(study) -> None:
    """Every branches entry of a study (a cwflow.Study, or a config checked into one) names its
    four keys with valid values; `from` must be a grid run of that walls label for every seed; the
    links' phi must fall below `from` and below each other (thinning can only remove particles).
    cwflow.StudyError names the entry, the key and what is valid."""
    study = cwflow.as_study(study)
    config = study.config
    runs = set(study.runs)
    labels = sorted({w for w, _, _ in runs})
    seen = set()
    for i, b in enumerate(config.get("branches", [])):
        where = f"branches[{i}]"
        if not isinstance(b, dict):
            raise cwflow.StudyError(f"{where}: must be a mapping of {', '.join(BRANCH_KEYS)}, not {b!r}")
        for k in b:
            if k not in BRANCH_KEYS + OPTIONAL_KEYS:
                raise cwflow.StudyError(f"{where}.{k}: not a branch key (valid: {', '.join(BRANCH_KEYS + OPTIONAL_KEYS)})")
        if "run" in b:
            if not isinstance(b["run"], dict) or not b["run"]:
                raise cwflow.StudyError(f"{where}.run: must be a non-empty mapping of run settings, not {b['run']!r}")
            cwflow.check_run_keys(f"{where}.run", b["run"], config["run"])
        for k in BRANCH_KEYS:
            if k not in b:
                raise cwflow.StudyError(f"{where}: {k} is required (keys: {', '.join(BRANCH_KEYS)})")
        if "perturb" in b:
            _perturbs(where, b)
        walls = b["walls"]
        if walls not in labels:
            raise cwflow.StudyError(f"{where}.walls: {walls!r} is not a walls label of the grid's runs (valid: {', '.join(labels)})")
        seeds, phis = b["seeds"], b["phi"]
        if not isinstance(seeds, list) or not seeds or not all(isinstance(s, int) and not isinstance(s, bool) for s in seeds):
            raise cwflow.StudyError(f"{where}.seeds: must be a non-empty list of whole numbers, not {seeds!r}")
        if not isinstance(phis, list) or not phis or not all(isinstance(p, (int, float)) and not isinstance(p, bool) for p in phis):
            raise cwflow.StudyError(f"{where}.phi: must be a non-empty list of solid fractions, not {phis!r}")
        src = b["from"]
        if isinstance(src, bool) or not isinstance(src, (int, float)):
            raise cwflow.StudyError(f"{where}.from: must be a solid fraction of the grid, not {src!r}")
        grid_phis = sorted({p for w, p, _ in runs if w == walls}, key=float)
        for s in seeds:
            if (walls, _phi2(src), int(s)) not in runs:
                raise cwflow.StudyError(
                    f"{where}.from: {walls} phi {_phi2(src)} seed {s} is not a run of the grid (the branch starts from its "
                    f"final state; {walls} runs at phi {', '.join(grid_phis)}, seeds "
                    f"{', '.join(str(x) for x in sorted({x for w, p, x in runs if w == walls and p == _phi2(src)})) or 'none at that phi'})")
            if (walls, _phi2(src), int(s)) in seen:
                raise cwflow.StudyError(f"{where}: {walls} from {_phi2(src)} seed {s} is already a branch of an earlier entry")
            seen.add((walls, _phi2(src), int(s)))
        prev = float(src)
        for p in phis:
            if not 0 < float(p) < prev or _phi2(p) == _phi2(prev):
                raise cwflow.StudyError(
                    f"{where}.phi: {p} must lie below {'from' if prev == float(src) else 'the link before it'} ({_phi2(prev)}) "
                    "at 2 decimals: a link thins its source's state, which can only remove particles")
            prev = float(p)


def _perturbs(where: str, b: dict) -> list[float]:
    """The branch's perturb as one value per link, checked: m/s >= 0, a number or a list as long as phi."""
    p, phis = b.get("perturb", 0.0), b["phi"]
    values = p if isinstance(p, list) else [p] * len(phis)
    if isinstance(p, list) and len(p) != len(phis):
        raise cwflow.StudyError(f"{where}.perturb: a list needs one value per phi ({len(phis)}), not {len(p)}")
    for v in values:
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not v >= 0:
            raise cwflow.StudyError(f"{where}.perturb: {v!r} is not a speed >= 0 (m/s; a number, or a list with one per phi)")
    return [float(v) for v in values]


def branch_links(study) -> list[dict]:
    """Every link of every branch in config order: walls, src (from, 2 decimals), seed, phi (2
    decimals), index (0 = the first link), dir, and source_dir (the grid run or the link before)."""
    study = cwflow.as_study(study)
    check_branches(study)
    config, name = study.config, study.name
    out = []
    for i, b in enumerate(config.get("branches", [])):
        perturbs = _perturbs(f"branches[{i}]", b)
        for s in b["seeds"]:
            base = f"results/{name}/branches/{b['walls']}/from{_phi2(b['from'])}/seed{int(s)}"
            source = cwflow.run_dir(name, b["walls"], b["from"], s)
            for k, p in enumerate(b["phi"]):
                d = f"{base}/phi{_phi2(p)}"
                out.append({"walls": b["walls"], "src": _phi2(b["from"]), "seed": int(s), "phi": _phi2(p), "index": k,
                            "dir": d, "source_dir": source, "run": b.get("run", {}),
                            **({"perturb": perturbs[k]} if perturbs[k] else {})})
                source = d
    return out


def source_runs(study) -> list[tuple[str, str, int]]:
    """The branches' sources (the grid runs their first links start from) as (walls, phi with 2
    decimals, seed), sorted."""
    return sorted({(link["walls"], link["src"], link["seed"]) for link in branch_links(study) if link["index"] == 0})


def source_walls_pattern(study) -> str:
    """A regex for the `walls` wildcard of a grid run's path that matches the run directories of
    the branches' sources only (cwflow.runs_walls_pattern). Empty without branches."""
    return cwflow.runs_walls_pattern(source_runs(study))


def chains(study) -> list[list[dict]]:
    """The links grouped by branch (walls, from, seed), each in the order it is followed."""
    out: dict[tuple, list] = {}
    for link in branch_links(study):
        out.setdefault((link["walls"], link["src"], link["seed"]), []).append(link)
    return list(out.values())


def find_link(study, walls: str, src: str, seed, phi: str) -> dict:
    for link in branch_links(study):
        if (link["walls"], link["src"], link["seed"], link["phi"]) == (walls, _phi2(src), int(seed), _phi2(phi)):
            return link
    raise cwflow.StudyError(f"branch link walls={walls} from={src} seed={seed} phi={phi} is not in the study's branches")


def make_link_config(study, link: dict) -> dict:
    """The config.yaml of one link: the run config of a grid run at the link's walls, phi and seed
    (so overrides that match it apply), with particles.phi replaced by particles.initial."""
    run = cwflow.as_study(study).run_config(link["walls"], float(link["phi"]), link["seed"])
    if link.get("run"):
        run = cwflow.merge(run, link["run"])
    particles = copy.deepcopy(run["particles"])
    particles.pop("phi", None)
    # release_speed sets the velocities of a fresh packing; a link keeps its source's velocities
    particles.pop("release_speed", None)
    particles["initial"] = {"file": os.path.relpath(f"{link['source_dir']}/run.h5", link["dir"]),
                            "phi": round(float(link["phi"]), 2)}
    if link.get("perturb"):  # absent when 0, so that a branch without perturb keeps its configs
        particles["initial"]["perturb"] = float(link["perturb"])
    run["particles"] = particles
    # the branch's own run: may add or change time.settle
    return cwflow.with_analysis(run, cwflow.as_study(study).config.get("analysis", {}))


# ---- records and tables ---------------------------------------------------------------------
BRANCH_COLUMNS = ["walls", "from", "seed", "link", "phi", "source", "regime", "frequency_hz", "scaled_frequency",
                  "amplitude_d", "mean_vy_final", "accel_g", "temperature_lo_final", "temperature_hi_final", "t_stop_s", "place", "t_end_s", "settled"]
# the regime's confidence and each quantity's 95 % interval (issue 35, tables.estimate_cells)
BRANCH_COLUMNS += tables.estimate_columns(BRANCH_COLUMNS, "branches")


def chain_record(links: list[dict], results: list[str]) -> dict:
    """chain.json of one branch: per link its directory, source, and record (metrics.json or
    unresolved.json, read here); the links after an unresolved one are `not run`."""
    out = []
    for k, link in enumerate(links):
        entry = {k2: link[k2] for k2 in ("walls", "src", "seed", "phi", "index", "dir", "source_dir")}
        with open(results[k]) as f:
            rec = json.load(f)
        entry["record_file"] = cwflow.file_record(results[k])
        # a link that could not start has only its outcome.json: no regime, no metrics
        entry["record"] = rec if "regime" in rec and rec.get("outcome") != "not-run" else {}
        entry["regime"] = entry["record"].get("regime", NOT_RUN)
        out.append(entry)
    return {"format": "chutewave-branch/1", "links": out}


def study_dir(link_dir: str) -> str:
    """results/<study> of a link directory, results/<study>/branches/<walls>/from<f>/seed<s>/phi<p>."""
    head, sep, _ = link_dir.rpartition("/branches/")
    if not sep:
        raise ValueError(f"{link_dir} is not a branch link directory (results/<study>/branches/...)")
    return head


def branch_rows(chain_files: list[str], d: float) -> list[dict]:
    rows = []
    for cf in chain_files:
        with open(cf) as f:
            chain = json.load(f)
        for link in chain["links"]:
            m = link.get("record", {})
            amp = m.get("amplitude_m")
            est = tables.estimate_cells(m, "branches", d)
            rows.append({
                **est,  # the columns after the existing ones; those the table had keep their source below
                "walls": link["walls"], "from": link["src"], "seed": link["seed"], "link": link["index"] + 1,
                "phi": link["phi"], "source": os.path.relpath(link["source_dir"], study_dir(link["dir"])),
                "regime": link["regime"], **tables.settle_cells(m),
                "frequency_hz": m.get("frequency_hz"), "scaled_frequency": m.get("scaled_frequency"),
                "amplitude_d": float(amp) / d if amp is not None else None, "mean_vy_final": m.get("mean_vy_final"),
                # the mean acceleration the accelerated criterion judged (its estimate over the
                # analysed span; format 1: -slope_vy_accel / g), in units of g: 1 is free fall, 0 a
                # flow whose walls carry its weight
                "accel_g": est["accel_g"], "temperature_lo_final": m.get("temperature_lo_final"), "temperature_hi_final": m.get("temperature_hi_final"),
                "t_stop_s": m.get("t_stop_s"), "place": m.get("place"),
            })
    return rows


def branches_table(chain_files: list[str], out: str, d: float) -> list[dict]:
    rows = branch_rows(chain_files, d)
    cwflow.write_text_atomic(out, tables.to_csv(rows, BRANCH_COLUMNS))
    return rows
