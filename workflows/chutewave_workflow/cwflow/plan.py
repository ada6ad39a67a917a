"""The plan: which seeds run in which cell of a study, as `cwflow plan` prints it and a dry run
shows it; and loading a study config from its file as the Snakefile does."""

import sys
from pathlib import Path

from .errors import StudyError
from .grid import sub_grids
from .study import Study, as_study

SCHEMA = Path(__file__).resolve().parents[2] / "schemas" / "study.schema.yaml"


def seeds_text(seeds) -> str:
    """Seeds as a short list, runs of three or more consecutive seeds as a range: 1,2 or 1-5."""
    seeds, parts, i = sorted(int(s) for s in seeds), [], 0
    while i < len(seeds):
        j = i
        while j + 1 < len(seeds) and seeds[j + 1] == seeds[j] + 1:
            j += 1
        parts += [f"{seeds[i]}-{seeds[j]}"] if j - i >= 2 else [str(s) for s in seeds[i:j + 1]]
        i = j + 1
    return ",".join(parts)


def plan_table(study) -> str:
    """The study's runs (a Study, or a config checked into one) as a text table: one row per wall
    design, one column per phi, each cell the seeds that run there ('.' none); a cell marked * has
    runs whose settings overrides change."""
    study = as_study(study)
    config, runs = study.config, study.runs
    labels = list(dict.fromkeys(w for w, _, _ in runs))
    phis = sorted({p for _, p, _ in runs}, key=float)
    cells, marked = {}, set()
    for w, p, s in runs:
        cells.setdefault((w, p), []).append(s)
        if study.run_settings(w, p, s) != config["run"]:
            marked.add((w, p))
    text = {(w, p): (seeds_text(cells[(w, p)]) + ("*" if (w, p) in marked else "")) if (w, p) in cells else "."
            for w in labels for p in phis}
    head = ["walls \\ phi", *phis, "runs"]
    rows = [[w, *(text[(w, p)] for p in phis), str(sum(len(cells.get((w, p), [])) for p in phis))] for w in labels]
    widths = [max(len(r[k]) for r in [head, *rows]) for k in range(len(head))]
    line = lambda r: "  ".join(c.ljust(widths[0]) if k == 0 else c.rjust(widths[k]) for k, c in enumerate(r)).rstrip()
    n_sub = len(sub_grids(config["grid"]))
    out = [f"study {config['study']}: {len(runs)} runs" + (f", the union of {n_sub} sub-grids" if isinstance(config["grid"], list) else "")
           + "; each cell lists the seeds that run there ('.' none)", line(head), *(line(r) for r in rows)]
    if marked:
        out.append("* overrides change the run settings of some runs of that cell")
    out += branch_plan_lines(config)
    return "\n".join(out) + "\n"


def branch_plan_lines(config: dict) -> list[str]:
    """One line per branches entry: its walls, source, seeds and links in the order followed."""
    entries = config.get("branches", [])
    if not entries:
        return []
    n = sum(len(b["seeds"]) * len(b["phi"]) for b in entries)
    out = [f"branches: {len(entries)} entries, {n} links; each link starts from the final state of the one before"]
    for b in entries:
        time = b.get("run", {}).get("time", {})
        t_end, settle = time.get("t_end"), time.get("settle")
        length = (f" ({t_end:g} to {settle['max']:g} s a link, until its regime is decided, checked every {settle['window']:g} s)"
                  if t_end is not None and settle else f" ({t_end:g} s a link)" if t_end is not None else "")
        out.append(f"  {b['walls']} from {float(b['from']):.2f}, seeds {seeds_text(b['seeds'])}: "
                   + " > ".join(f"{float(p):.2f}" for p in b["phi"]) + length)
    return out


def load_study(path) -> dict:
    """A study config validated against the schema (defaults filled) and checked as the Snakefile
    does (load_checked_study keeps the Study); StudyError naming the file and key otherwise."""
    return load_checked_study(path).config


def load_checked_study(path) -> Study:
    """The Study of a config file: validated against the schema (defaults filled), then checked."""
    import yaml

    try:
        with open(path) as f:
            config = yaml.safe_load(f)
    except OSError as e:
        raise StudyError(f"{path}: cannot read the study config ({e.strerror})") from None
    from snakemake.exceptions import WorkflowError
    from snakemake.utils import validate

    try:
        validate(config, str(SCHEMA))
    except WorkflowError as e:
        raise StudyError(f"{path}: {e}") from None
    return Study(config)


def main(argv=None) -> int:
    import argparse

    ap = argparse.ArgumentParser(prog="cwflow", description="Workflow helpers of chutewave.")
    sub = ap.add_subparsers(dest="command", required=True)
    plan = sub.add_parser("plan", help="print the study's runs as a table walls x phi with the seeds of each cell")
    plan.add_argument("--configfile", default="params/quick.yaml", help="study config (default: %(default)s)")
    args = ap.parse_args(argv)
    try:
        print(plan_table(load_checked_study(args.configfile)), end="")
    except StudyError as e:
        print(f"cwflow plan: {e}", file=sys.stderr)
        return 2
    return 0

