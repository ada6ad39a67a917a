"""`chute-analyze estimate` against Debian's pymbar 3.1 and emcee 3.1 on the same AR(1) series
(issue 35, item 1; docs/analysis.md, "Estimates with errors").

- emcee.autocorr.integrated_time(x, c=5) is the estimator `estimate` implements (the biased
  autocorrelation by FFT, Sokal's window M >= 5 tau(M)), so tau agrees to rounding (1e-9).
- pymbar.timeseries.statisticalInefficiency(x) is the same quantity, g = 1 + 2 sum rho(k), with
  another window (the sum stops where the autocorrelation first turns negative, with a 1 - k/n
  weight), so it agrees to the two windows' scatter: over 30 series of 50000 samples the ratio
  tau / g - 1 had a standard deviation of 1.6 % at phi = 0.5 and 3.8 % at phi = 0.9 (largest 3.7 %
  and 9.6 %); the tolerances are 4 standard deviations, 8 % and 15 %.
- pymbar.timeseries.detectEquilibration(x, fast=False, nskip=step) is Chodera's rule `estimate`
  implements, with pymbar's g and on the same grid of starts (nskip = estimate's step). Past the
  transient n_eff(t0) is flat to within the scatter of g, so the two maxima can sit apart: over 40
  series with a shifted first fifth the starts were equal in 32, one step apart in 5, and at most
  10 steps (10 % of the series) apart. What must agree is the choice by pymbar's own measure:
  pymbar's n_eff at `estimate`'s start is within 15 % of pymbar's maximum (lowest of the 40:
  0.895, 5th percentile 0.989), and neither start is before the true end (less one step).

The binary is $CHUTE_ANALYZE_BIN, else chute-analyze beside $CHUTE_BIN, else <repo>/build/bin/
(what tests/run-all.sh builds), as for the robustness suite's binaries (tests/robustness/).
"""

import json
import os
import subprocess
from pathlib import Path

import emcee
import numpy as np
import pytest
from pymbar import timeseries

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def analyze():
    chute = Path(os.environ.get("CHUTE_BIN", REPO / "build" / "bin" / "chute"))
    path = Path(os.environ.get("CHUTE_ANALYZE_BIN", chute.parent / "chute-analyze"))
    if not (path.is_file() and os.access(path, os.X_OK)):
        pytest.fail(f"chute-analyze not found at {path}: build it (bash tests/run-all.sh does) "
                    f"or point CHUTE_ANALYZE_BIN at it")
    return str(path)


def ar1(rng, phi, n):
    """x_i = phi x_(i-1) + e_i, e ~ N(0, 1), started stationary: tau = (1 + phi) / (1 - phi)."""
    e = rng.standard_normal(n)
    x = np.empty(n)
    x[0] = e[0] / np.sqrt(1.0 - phi * phi)
    for i in range(1, n):
        x[i] = phi * x[i - 1] + e[i]
    return x


def estimate(analyze, tmp_path, x, dt=1e-3):
    """The estimate command's JSON for series x (written as one text column, exactly)."""
    path = tmp_path / "series.txt"
    np.savetxt(path, x, fmt="%.17g", header="x")
    r = subprocess.run([analyze, "estimate", str(path), "--dt", str(dt)], capture_output=True,
                       text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


@pytest.mark.parametrize("phi, seed, g_tol", [(0.5, 351, 0.08), (0.9, 352, 0.15)])
def test_tau_agrees_with_emcee_and_pymbar(analyze, tmp_path, phi, seed, g_tol):
    x = ar1(np.random.default_rng(seed), phi, 50000)
    tau = estimate(analyze, tmp_path, x)["autocorrelation"]["tau"]
    tau_emcee = float(emcee.autocorr.integrated_time(x, c=5, quiet=True)[0])
    g = float(timeseries.statisticalInefficiency(x))
    print(f"phi {phi}: tau {tau:.6f}, emcee {tau_emcee:.6f}, pymbar g {g:.6f}, "
          f"true {(1 + phi) / (1 - phi):.6f}")
    assert tau == pytest.approx(tau_emcee, rel=1e-9)
    assert tau == pytest.approx(g, rel=g_tol)


def test_unknown_file_exits_2_naming_it(analyze, tmp_path):
    r = subprocess.run([analyze, "estimate", str(tmp_path / "none.txt"), "--dt", "1"],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2
    assert f"{tmp_path / 'none.txt'}: file not found" in r.stderr


@pytest.mark.parametrize("seed", [353, 354])
def test_equilibration_agrees_with_detect_equilibration(analyze, tmp_path, seed):
    # AR(1) of tau 9 whose first 4000 of 20000 samples are shifted by 3 standard deviations.
    n, end, phi = 20000, 4000, 0.8
    x = ar1(np.random.default_rng(seed), phi, n)
    x[:end] += 3.0 / np.sqrt(1.0 - phi * phi)
    eq = estimate(analyze, tmp_path, x)["equilibration"]
    t_pymbar, g, n_eff = timeseries.detectEquilibration(x, fast=False, nskip=eq["step"])
    start = eq["start"]
    # pymbar's n_eff of a start t0 (its own formula, (n - t0 + 1) / g).
    n_eff_at = (n - start + 1) / timeseries.statisticalInefficiency(x[start:])
    print(f"t_eq {start} (n_eff {eq['n_eff']:.1f}), pymbar {t_pymbar} (n_eff {n_eff:.1f}; "
          f"{n_eff_at:.1f} at {start}), true {end}, step {eq['step']}")
    assert eq["step"] == 200
    assert n_eff_at >= 0.85 * n_eff
    assert start >= end - eq["step"]
    assert int(t_pymbar) >= end - eq["step"]
