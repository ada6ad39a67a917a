"""The Hopf fit (workflows/chutewave_workflow/hopf.py) on synthetic bands with a known critical phi."""

import math
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "workflows"))
from chutewave_workflow import claims  # noqa: E402
from chutewave_workflow import hopf  # noqa: E402


def band(phi_cr, k, phis, seeds=2, noise=0.0, rise_below=None, f0=0.2, df=-0.5, rng=None):
    """Oscillating runs with A = sqrt(k (phi_cr - phi)) (times 1 + noise per seed), and on a lower
    branch below `rise_below` an amplitude that grows with phi (the band's lower edge)."""
    rng = rng or np.random.default_rng(1)
    rows = []
    for p in phis:
        for s in range(seeds):
            a = math.sqrt(k * (phi_cr - p))
            if rise_below is not None and p < rise_below:
                a = math.sqrt(k * (phi_cr - rise_below)) * (p - phis[0] + 0.01) / (rise_below - phis[0] + 0.01)
            a *= 1.0 + noise * rng.standard_normal()
            rows.append({"phi": p, "amplitude_m": a, "scaled_frequency": f0 + df * (p - 0.5), "seed": s, "regime": "oscillatory"})
    return rows


def test_exact_band_gives_its_critical_phi_and_onset_frequency():
    rows = band(0.53, 2e-5, [0.47, 0.48, 0.49, 0.50, 0.51, 0.52])
    r = hopf.fit(rows)
    assert r["phi_cr"] == pytest.approx(0.53, abs=1e-9)
    assert r["phi_cr_se"] == pytest.approx(0.0, abs=1e-9)
    assert r["slope"] == pytest.approx(-2e-5, rel=1e-9)
    assert r["f_onset"] == pytest.approx(0.2 - 0.5 * 0.03, abs=1e-9)
    assert hopf.claim_verdict(r, 0.52, 0.54) == "supported"


def test_noisy_band_recovers_phi_cr_within_its_uncertainty():
    rng = np.random.default_rng(7)
    rows = band(0.56, 3e-5, [0.47, 0.49, 0.51, 0.53, 0.55], seeds=3, noise=0.05, rng=rng)
    r = hopf.fit(rows)
    assert r["phi_cr_se"] > 0
    assert abs(r["phi_cr"] - 0.56) < 3 * r["phi_cr_se"] + 1e-3, r
    # The standard error is honest: over many noisy bands about 95 % fall within 2 se.
    hits = 0
    for i in range(200):
        rr = hopf.fit(band(0.56, 3e-5, [0.47, 0.49, 0.51, 0.53, 0.55], seeds=3, noise=0.05,
                           rng=np.random.default_rng(100 + i)))
        hits += abs(rr["phi_cr"] - 0.56) <= 2 * rr["phi_cr_se"]
    assert 0.85 <= hits / 200 <= 1.0, hits


def test_fit_uses_only_the_upper_branch():
    # Amplitude grows with phi up to 0.50, then falls to zero at 0.55: the fit sees 0.50..0.54.
    rows = band(0.55, 2e-5, [0.44, 0.46, 0.48, 0.50, 0.52, 0.54], rise_below=0.50)
    r = hopf.fit(rows)
    assert [p for p, _ in r["points"]][0] == 0.50
    assert r["phi_cr"] == pytest.approx(0.55, abs=1e-9)


def test_too_few_solid_fractions_give_no_fit():
    assert hopf.fit(band(0.53, 2e-5, [0.50, 0.52])) is None
    assert hopf.fit([]) is None


def test_amplitude_largest_at_the_edge_gives_no_fit():
    # A band whose amplitude grows up to its last phi: no upper branch to fit (the grid cannot
    # show a continuous decay to zero there).
    rows = [{"phi": p, "amplitude_m": 1e-3 * (1 + 10 * (p - 0.47)), "scaled_frequency": 0.2} for p in (0.47, 0.49, 0.51)]
    assert hopf.fit(rows) is None


def test_verdicts():
    fit = {"phi_cr": 0.53, "phi_cr_se": 0.004, "slope": -2e-5, "r2": 0.95}
    assert hopf.claim_verdict(fit, 0.52, 0.55) == "supported"
    assert hopf.claim_verdict(fit, 0.52, None) == "supported"
    assert hopf.claim_verdict({**fit, "r2": 0.5}, 0.52, 0.55) == "partly supported"
    assert hopf.claim_verdict({**fit, "phi_cr": 0.60}, 0.52, 0.55) == "partly supported", "phi_cr beyond the gap"
    assert hopf.claim_verdict({**fit, "phi_cr": 0.50}, 0.52, 0.55) == "partly supported", "phi_cr inside the band"
    assert hopf.claim_verdict({**fit, "slope": 1e-6}, 0.52, 0.55) == "contradicted"


def freq_rows(runs):
    out = {}
    for r in runs:
        out.setdefault((r["walls"], r["phi"]), []).append(r)
    return [{"walls": w, "phi": p, "regime": rs[0]["regime"]} for (w, p), rs in out.items()]


def test_claim_row_from_tables():
    runs = []
    for r in band(0.53, 2e-5, [0.47, 0.49, 0.51, 0.52]):
        runs.append({**{k: str(v) for k, v in r.items()}, "walls": "FR-FR", "phi": f"{r['phi']:.2f}"})
    runs += [{"walls": "FR-FR", "phi": "0.55", "seed": "0", "regime": "steady", "amplitude_m": "1e-6", "scaled_frequency": ""}]
    c = claims.hopf_onset(runs, freq_rows(runs))
    assert c["id"] == "hopf"
    assert c["verdict"] == "supported"
    assert "0.530" in c["finding"]
    none = claims.hopf_onset([], [])
    assert none["verdict"] == "not testable"


def test_fig8_draws_fit_and_placeholder(tmp_path):
    from chutewave_workflow import aggregate
    from chutewave_workflow.figs import provenance
    from chutewave_workflow.figs.fig8_hopf import fig8_hopf

    rows = []
    for r in band(0.53, 2e-5, [0.47, 0.49, 0.51, 0.52]):
        rows.append({"walls": "FR-FR", "phi": f"{r['phi']:.2f}", "seed": r["seed"], "regime": "oscillatory",
                     "amplitude_m": r["amplitude_m"], "scaled_frequency": r["scaled_frequency"]})
    cols = list(rows[0])
    (tmp_path / "regimes.csv").write_text(aggregate.to_csv(rows, cols))
    prov = provenance.figure_provenance("fig8_hopf", "unit", [str(tmp_path / "regimes.csv")], [],
                                     "snakemake --force fig8_hopf.png", extra={"dpi": 60})
    fig8_hopf(str(tmp_path / "regimes.csv"), str(tmp_path / "f.png"), str(tmp_path / "f.pdf"), prov)
    assert (tmp_path / "f.png").stat().st_size > 1000 and (tmp_path / "f.pdf").exists()
    (tmp_path / "none.csv").write_text(aggregate.to_csv([{**rows[0], "regime": "steady"}], cols))
    fig8_hopf(str(tmp_path / "none.csv"), str(tmp_path / "n.png"), str(tmp_path / "n.pdf"), prov)
    assert (tmp_path / "n.png").exists()
