"""Ref. [7]'s Hopf bifurcation (issue 16): near the upper edge of the oscillatory band the
oscillation is born (or dies) at a critical solid fraction phi_cr, and a supercritical Hopf
bifurcation makes its amplitude grow as sqrt(phi_cr - phi) below it, so A^2 is linear in phi and
vanishes at phi_cr.

fit() takes the oscillating runs of one wall configuration (phi, amplitude, scaled frequency, one
row per seed) and fits A^2 = b (phi_cr - phi) by least squares over the upper branch of the band:
the solid fractions from the one of largest mean amplitude up to the band's edge. It returns
phi_cr with its standard error (from the fit's covariance, by the delta method for the ratio
-a/b of the line A^2 = a + b phi) and the scaled frequency at onset (a line through the same
points, evaluated at phi_cr). Fewer than three solid fractions on the branch give no fit."""


import math

import numpy as np

from chutewave_workflow.tables import OSCILLATING as OSC


def upper_branch(points):
    """The (phi, A) points from the phi of largest mean amplitude upwards, sorted by phi."""
    phis = sorted({p for p, _ in points})
    mean = {p: float(np.mean([a for q, a in points if q == p])) for p in phis}
    peak = max(phis, key=lambda p: (mean[p], -p))
    return [(p, a) for p, a in sorted(points) if p >= peak]


def line_fit(x, y):
    """Least squares y = a + b x; returns a, b and their covariance matrix (residual variance
    with n - 2 degrees of freedom), and R^2."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    X = np.column_stack([np.ones_like(x), x])
    coef, *_ = np.linalg.lstsq(X, y, rcond=None)
    resid = y - X @ coef
    dof = len(x) - 2
    s2 = float(resid @ resid) / dof if dof > 0 else float("nan")
    cov = s2 * np.linalg.inv(X.T @ X)
    ss_tot = float(((y - y.mean()) ** 2).sum())
    r2 = 1.0 - float(resid @ resid) / ss_tot if ss_tot > 0 else float("nan")
    return float(coef[0]), float(coef[1]), cov, r2


def fit(rows):
    """rows: dicts with phi, amplitude_m, scaled_frequency (oscillating runs of one wall pair).
    Returns None when fewer than three solid fractions lie on the upper branch, else a dict with
    phi_cr, phi_cr_se, slope (of A^2 in m^2 per unit phi), r2, f_onset, the points used and n."""
    pts = [(float(r["phi"]), float(r["amplitude_m"])) for r in rows
           if r.get("amplitude_m") not in (None, "") and float(r["amplitude_m"]) > 0]
    if len({p for p, _ in pts}) < 3:
        return None
    branch = upper_branch(pts)
    if len({p for p, _ in branch}) < 3:
        return None
    x = [p for p, _ in branch]
    y = [a * a for _, a in branch]
    a, b, cov, r2 = line_fit(x, y)
    if b == 0:
        return None
    phi_cr = -a / b
    # Delta method for -a/b: gradient (-1/b, a/b^2).
    g = np.array([-1.0 / b, a / (b * b)])
    var = float(g @ cov @ g)
    out = {"phi_cr": phi_cr, "phi_cr_se": math.sqrt(var) if var >= 0 else float("nan"), "slope": b, "r2": r2,
           "n": len(branch), "points": branch, "f_onset": None}
    fpts = [(float(r["phi"]), float(r["scaled_frequency"])) for r in rows
            if r.get("scaled_frequency") not in (None, "") and float(r["phi"]) >= min(x)]
    if len({p for p, _ in fpts}) >= 2:
        fa, fb, _, _ = line_fit([p for p, _ in fpts], [f for _, f in fpts])
        out["f_onset"] = fa + fb * phi_cr
    return out


def claim_verdict(result, last_oscillating, first_after):
    """Whether the amplitude grows as sqrt(phi_cr - phi): "supported" when A^2 falls toward the
    edge (slope < 0), the line explains most of the scatter (R^2 >= 0.8) and phi_cr lies within
    two standard errors of the gap between the band's last oscillating phi and the first phi above
    it that does not oscillate (or above the last one, when the grid ends in the band);
    "contradicted" when A^2 does not fall toward the edge; otherwise "partly supported"."""
    if result["slope"] >= 0:
        return "contradicted"
    lo = last_oscillating - 2 * result["phi_cr_se"]
    hi = (first_after if first_after is not None else math.inf) + 2 * result["phi_cr_se"]
    inside = lo <= result["phi_cr"] <= hi
    return "supported" if inside and result["r2"] >= 0.8 else "partly supported"
