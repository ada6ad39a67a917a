"""The paper's claims, each evaluated from a study's tables (never typed in): for every claim the
paper's statement, what this study measured, and a verdict.

Verdicts (docs/design.md §5.7):
- "supported", "partly supported", "contradicted": what the data decide;
- "undecided": the data are there but do not decide the claim, and the finding says what would
  (more seeds in the cells it names, or the unsettled runs it names settled);
- "not testable": the data the claim is about are absent (the grid lacks the wall configurations
  or the regimes the claim is about).

Settled runs and decided regimes. A run made with a settle rule (time.settle) records `settled`
("true" or "false"); a run made without one has "" (or no column) and is judged at its fixed
t_end, as a settled run is. Since issue 35 a run's regime is the best estimate, `decided` when
every criterion on its path is decided from the 95 % intervals (`open` names the others). A
verdict that rests on a run that may not decide (verdicts.blocking: its regime undecided, or,
for a table made before issue 35, the run unsettled) is undecided, and the finding names it.
Every claim says how many runs it rests on (`n_runs`), how many of them settled (`n_settled`),
how many did not (`n_unsettled`) and how many have an undecided regime (`n_undecided`).

Verdicts from intervals (issue 35, verdicts.trend_claim, faster_claim): where the tables carry
the estimates' standard errors, frequency-decreases (the weighted slope of f sqrt(d/g) against
phi per symmetric pair, with its 95 % interval), fr-faster (the pairs' frequency difference at
each common phi) and bs-hotter (the near-wall temperatures' intervals) are decided only where
every way the open items could fall gives the same verdict; the finding says what would decide
them. Each claim carries `deciding` (the number that decides it, for the report's one-line
table) and `evidence` (a small table of what it rests on).

regime-order, by cold release, is decided cell by cell. A cell (walls label x phi) is a set of
seeds, each a Bernoulli trial (shares.py); its majority regime counts by its class in the paper's
order (ORDER_RANK: oscillatory and decaying are one class). The cell's majority is decided when
the 95 % Wilson interval (shares.wilson) of k/n lies wholly above 0.5, where n is the cell's
classified seeds and k those of them in the majority's class that settled (or ran without a
settle rule): an unsettled seed counts against the decision. Unanimous seeds decide from 4 up
(n / (n + 1.96²) > 0.5); one seed never does ([0.21, 1]). The verdict of the decided cells alone
is the claim's verdict when the majorities of all cells give the same one; otherwise the claim is
undecided, naming the cells that are not decided with their seed counts and intervals.

regime-order on the branches (protocol "branch") reads each branch's states in the order followed
(its source, the grid run it starts from, then its links, up to a link with no final state): the
class of consecutive states must not fall as phi rises. A branch state is one realisation
followed from its neighbour, no coin flip between seeds; a state counts toward a decided verdict
when it settled or ran without a settle rule. The verdict of those states alone is the claim's
verdict when all states give the same one; otherwise it is undecided, naming the unsettled links.

Every claim says which protocol its verdict uses (`protocol`): "cold release" for the grid runs,
each released from a random packing (the paper's protocol), or "branch" for the links of the
study's continuation branches (branches.py), each started from the developed state of its
neighbour in phi. regime-order, bs-wider, frequency-decreases and fr-faster are evaluated on both
where the study has branches; on a branch a link waves when its wave is sustained (`oscillatory`)
and it lies on the wave branch, before the branch falls into free fall or stops
(branch_summary.edge).

The claims are about wall classes (FR-FR, BS-BS, FR-BS: the engine's classes of the two walls, the
wall_class column of regimes.csv), not about the codes a study gives its walls: each claim reads
the walls label that `Walls` picks for its class."""

from chutewave_workflow.claims.branches import (bumpy_wider_branches, flat_rough_faster_branches,
                                                frequency_decreases_branches, regime_order_branches)
from chutewave_workflow.claims.cold_release import (_cells, asymmetric_decays, bumpy_hotter, bumpy_wider,  # noqa: F401
                                                    flat_rough_faster, frequency_decreases, hopf_onset, regime_order,
                                                    symmetric_sustained)
from chutewave_workflow.claims.verdicts import DECIDED, ORDER_RANK, blocking, seed_share, settled_state, settled_text  # noqa: F401
from chutewave_workflow.tables import BUMPY, FLAT, MIXED, Walls  # noqa: F401 - readings.py and the tests build Walls here


def evaluate(runs: list[dict], freq: list[dict], branch_rows: list[dict] | None = None) -> list[dict]:
    """All claims, from the rows of tables/regimes.csv and tables/frequencies.csv, and where the
    study has branches (branch_rows: tables/branches.csv) regime-order, bs-wider,
    frequency-decreases and fr-faster evaluated on them too, each after its cold-release verdict."""
    walls = Walls(runs)
    out = [regime_order(runs, walls), bumpy_wider(freq, walls, runs), symmetric_sustained(runs, walls),
           asymmetric_decays(runs, walls=walls), frequency_decreases(freq, walls, runs), flat_rough_faster(freq, walls, runs),
           bumpy_hotter(runs, walls=walls), hopf_onset(runs, freq, walls)]
    if branch_rows is None:
        return out
    on_branches = {"regime-order": regime_order_branches(branch_rows, runs),
                   "bs-wider": bumpy_wider_branches(branch_rows, runs),
                   "frequency-decreases": frequency_decreases_branches(branch_rows, runs),
                   "fr-faster": flat_rough_faster_branches(branch_rows, runs)}
    return [x for c in out for x in ([c, on_branches[c["id"]]] if c["id"] in on_branches else [c])]
