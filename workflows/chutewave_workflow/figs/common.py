"""What the figures share: one colour and label per regime, the placeholder of an empty panel,
and readers of a run's series and snapshots (run.h5) and of its analysis window (metrics.json)."""


import matplotlib

matplotlib.use("Agg")
import numpy as np  # noqa: E402

from chutewave_workflow import cwflow  # noqa: E402

REGIME_COLOURS = {
    "accelerated": "#d62728",
    "oscillatory": "#1f77b4",
    "steady": "#2ca02c",
    "jammed": "#7f7f7f",
    "decaying": "#ff7f0e",
    "unresolved": "#000000",
}
REGIME_LABELS = {
    "accelerated": "accelerated",
    "oscillatory": "sustained oscillation",
    "steady": "steady, fully developed",
    "jammed": "no flow (jammed)",
    "decaying": "decaying oscillation",
    "unresolved": "unresolved (numerical guard)",
}


def read_series(h5: str, names=("t", "com", "vel", "temperature_lo", "temperature_hi")) -> dict:
    import h5py

    with h5py.File(h5, "r") as f:
        out = {n: np.asarray(f["series"][n]) for n in names if n in f["series"]}
        out["attrs"] = cwflow.h5_root_attrs(h5)
    return out


def read_snapshots(h5: str) -> list[dict]:
    import h5py

    snaps = []
    with h5py.File(h5, "r") as f:
        if "snapshots" not in f:
            return snaps
        for key in sorted(f["snapshots"], key=lambda k: int(k) if k.isdigit() else k):
            g = f["snapshots"][key]
            snaps.append({"t": float(g.attrs["t"]), "position": np.asarray(g["position"]),
                          "velocity": np.asarray(g["velocity"]), "radius": np.asarray(g["radius"])})
    return snaps


def analysis_start(metrics: dict):
    """Start of the analysis window from metrics.json, if recorded."""
    w = metrics.get("window")
    if isinstance(w, dict):
        for key in ("t_start", "start", "t0", "begin"):
            if key in w:
                return float(w[key])
    if isinstance(w, (list, tuple)) and len(w) == 2:
        return float(w[0])
    for key in ("window_start", "t_start", "skip"):
        if key in metrics:
            return float(metrics[key])
    return None


def placeholder(ax, text):
    """An empty panel that says why it is empty."""
    ax.text(0.5, 0.5, text, ha="center", va="center", transform=ax.transAxes, wrap=True)
    ax.set_xticks([])
    ax.set_yticks([])
