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


# ---- weighted fits (issue 35): points with their standard errors -------------------------------------
Z95 = 1.959964
# Student's t, two-sided 95 % (0.975 quantile), 1..30 degrees of freedom
_T95 = [12.7062, 4.3027, 3.1824, 2.7764, 2.5706, 2.4469, 2.3646, 2.3060, 2.2622, 2.2281, 2.2010, 2.1788, 2.1604,
        2.1448, 2.1314, 2.1199, 2.1098, 2.1009, 2.0930, 2.0860, 2.0796, 2.0739, 2.0687, 2.0639, 2.0595, 2.0555,
        2.0518, 2.0484, 2.0452, 2.0423]


def t95(dof: int) -> float:
    """The 0.975 quantile of Student's t with dof degrees of freedom (beyond 30 the Cornish-Fisher
    expansion about the normal's, within 1e-4)."""
    if dof < 1:
        return math.inf
    if dof <= len(_T95):
        return _T95[dof - 1]
    z = Z95
    return z + (z ** 3 + z) / (4 * dof) + (5 * z ** 5 + 16 * z ** 3 + 3 * z) / (96 * dof ** 2)


def chi2_text(x) -> str:
    """chi^2/dof in a few characters ('< 0.01' for a fit that goes through its points)."""
    return "< 0.01" if x < 0.01 else f"{x:.2g}"


def weighted_line(x, y, s) -> dict | None:
    """Weighted least squares y = a + b x with the points' standard errors s (all > 0). The errors
    are taken as known: the covariance of (a, b) is (X^T W X)^-1, and where the points scatter more
    than their errors say (chi^2/dof > 1) it is scaled by chi^2/dof (the Birge ratio squared), and
    the 95 % intervals then use Student's t with n - 2 degrees of freedom instead of the normal's
    1.96 (`k95`). None for fewer than two distinct x. Returns a, b, cov, chi2, dof, chi2_dof,
    scaled (whether the errors were scaled), k95 and b_se."""
    x, y, s = (np.asarray(v, float) for v in (x, y, s))
    if len(set(x.tolist())) < 2 or not np.all(s > 0):
        return None
    w = 1.0 / s ** 2
    X = np.column_stack([np.ones_like(x), x])
    cov = np.linalg.inv(X.T @ (X * w[:, None]))
    a, b = cov @ (X.T @ (w * y))
    chi2 = float((w * (y - a - b * x) ** 2).sum())
    dof = len(x) - 2
    chi2_dof = chi2 / dof if dof > 0 else None
    scaled = chi2_dof is not None and chi2_dof > 1
    if scaled:
        cov = cov * chi2_dof
    return {"a": float(a), "b": float(b), "cov": cov, "chi2": chi2, "dof": dof, "chi2_dof": chi2_dof, "scaled": scaled,
            "k95": t95(dof) if scaled else Z95, "b_se": math.sqrt(float(cov[1, 1]))}


def weighted_fit(points) -> dict:
    """phi_cr from A^2 = b (phi_cr - phi) weighted by the amplitudes' standard errors (issue 35):
    points (phi, A, sigma_A, label), sigma(A^2) = 2 A sigma_A, over the upper branch (upper_branch:
    from the phi of largest mean amplitude upwards). Returns phi_cr, phi_cr_se (delta method on
    -a/b with the fit's covariance, scaled as weighted_line says), slope, chi2_dof, n and the
    points used; or phi_cr None and `why` (fewer than three solid fractions on the upper branch, an
    A^2 that does not change with phi)."""
    pts = [p for p in points if p[1] is not None and p[2] is not None and p[1] > 0 and p[2] > 0]
    phis = sorted({p[0] for p in pts})
    none = {"phi_cr": None, "phi_cr_se": None, "slope": None, "chi2_dof": None, "n": 0, "points": []}
    if len(phis) < 3:
        return {**none, "why": f"{len(phis)} solid fraction(s) with a wave amplitude and its error, the fit needs 3",
                "phis": phis}
    peak = set(p for p, _ in upper_branch([(p[0], p[1]) for p in pts]))
    branch = sorted((p for p in pts if p[0] in peak), key=lambda p: (p[0], str(p[3])))
    upper = sorted({p[0] for p in branch})
    if len(upper) < 3:
        return {**none, "why": f"the amplitude peaks at phi {upper[0]:.2f}, leaving {len(upper)} solid fraction(s) on the "
                               f"upper branch ({', '.join(f'{p:.2f}' for p in upper)}), the fit needs 3", "phis": upper}
    res = weighted_line([p[0] for p in branch], [p[1] ** 2 for p in branch], [2 * p[1] * p[2] for p in branch])
    if res is None or res["b"] == 0:
        return {**none, "why": "A² does not change with phi on the upper branch", "phis": upper}
    a, b = res["a"], res["b"]
    g = np.array([-1.0 / b, a / (b * b)])
    var = float(g @ res["cov"] @ g)
    return {"phi_cr": -a / b, "phi_cr_se": math.sqrt(var) if var >= 0 else None, "slope": b, "chi2_dof": res["chi2_dof"],
            "scaled": res["scaled"], "n": len(branch), "points": branch, "phis": upper, "why": None}
