"""Which runs a figure draws, said in its caption (issue 23, item 5). A figure module records
the runs in its provenance record (`note_runs`: [walls, phi, seed] each, or "all" for a figure
of the whole study's tables); the report turns them into words with `runs_text`: walls, phi,
seeds and the protocol that made the initial state."""


import re

from chutewave_workflow import cwflow

_RUN_DIR = re.compile(r"/runs/(" + cwflow.WALLS_LABEL_PATTERN + r")/phi([0-9]+\.[0-9]{2})/seed([0-9]+)/[^/]+$")


def run_of_path(path) -> list | None:
    """[walls, phi, seed] of a file in a run directory (results/<study>/runs/<walls>/phi<x>/seed<n>/...)."""
    m = _RUN_DIR.search(str(path))
    return [m.group(1), m.group(2), int(m.group(3))] if m else None


def note_runs(prov: dict, runs) -> dict:
    """Records the runs a figure draws in its provenance record: 'all', or (walls, phi, seed) each."""
    prov["runs"] = "all" if runs == "all" else [[str(w), f"{float(p):.2f}", int(s)] for w, p, s in runs]
    return prov


def note_links(prov: dict, links) -> dict:
    """Records the continuation-branch links a figure draws (walls, from, seed, phi each): they are
    not grid runs, and their protocol is the branch's, not a cold release."""
    prov["links"] = [[str(w), f"{float(src):.2f}", int(s), f"{float(p):.2f}"] for w, src, s, p in links]
    return prov


def links_text(links) -> str:
    """The branch links of a figure in words: per branch its walls, start, seed and phi in the
    order followed, and the protocol."""
    if not links:
        return ""
    chains: dict[tuple, list] = {}
    for w, src, s, p in links:
        chains.setdefault((w, src, int(s)), []).append(p)
    parts = [f"{w} from φ̄ {src} seed {s} through φ̄ {', '.join(ps)}" for (w, src, s), ps in chains.items()]
    return (f"Branch links ({len(links)}): " + "; ".join(parts) + "; protocol: continuation (each link starts from the "
            "final state of the run before it, the first from the grid run at its start, thinned at random to its φ̄).")


def protocol(study_cfg: dict, walls: str, phi, seed) -> str:
    """How a run's initial state was made: a cold release of a random packing (the paper's) or a
    given initial state."""
    particles = cwflow.run_settings(study_cfg, walls, phi, seed).get("particles", {})
    if particles.get("initial"):
        return f"initial state {particles['initial']}"
    return f"cold release (random packing, random velocities of {float(particles.get('release_speed', 0.0)):g} m/s)"


def _phis(ps) -> str:
    ps = sorted({float(p) for p in ps})
    return f"φ̄ {ps[0]:.2f}" if len(ps) == 1 else (f"φ̄ {', '.join(f'{p:.2f}' for p in ps)}" if len(ps) <= 3
                                                   else f"φ̄ {ps[0]:.2f}–{ps[-1]:.2f} ({len(ps)} values)")


def _seeds(ss) -> str:
    ss = sorted(set(ss))
    return f"seed{'s' if len(ss) > 1 else ''} {cwflow.seeds_text(ss)}"


def runs_text(runs, study_cfg: dict, all_runs) -> str:
    """The runs of a figure in words, e.g. 'FR-FR φ̄ 0.50 seed 1; protocol: cold release (...)'.
    `all_runs` are the study's runs, for a figure that records 'all'."""
    if runs is None:
        return ""
    if runs == "all":
        runs = [list(r) for r in all_runs]
        head = f"all {len(runs)} runs of the study: "
    else:
        head = f"{len(runs)} run{'s' if len(runs) != 1 else ''}: " if len(runs) != 1 else ""
    if not runs:
        return "no run."
    by_walls: dict[str, list] = {}
    for w, p, s in runs:
        by_walls.setdefault(w, []).append((p, int(s)))
    parts = []
    for w, ps in by_walls.items():
        if len(ps) <= 3:
            parts.append(f"{w} " + ", ".join(f"φ̄ {float(p):.2f} seed {s}" for p, s in ps))
        else:
            parts.append(f"{w} {_phis(p for p, _ in ps)}, {_seeds(s for _, s in ps)}")
    protocols = sorted({protocol(study_cfg, w, p, s) for w, p, s in runs})
    return head + "; ".join(parts) + "; protocol: " + " or ".join(protocols) + "."
