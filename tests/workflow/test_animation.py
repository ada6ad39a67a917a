"""fig12 (issue 23, item 3): the animation of a cross-section of the oscillating run's snapshots over
at least two periods: which particles the section holds, which snapshots become frames, the GIF
with its frames and provenance, and the placeholders that say why there is no animation."""

from __future__ import annotations

import json

import h5py
import numpy as np
import pytest
from conftest import write_metrics, write_run_h5

from chutewave_workflow.figs import fig12_animation as a12
from chutewave_workflow.figs import provenance

BOX = (0.012, 0.012, 0.012)
D = 0.002


def _snapshots(h5, times, n=60, seed=3):
    """Replaces the run's snapshots: n particles, a third of them at x = 0.5 mm (outside the slab
    |x - Lx/2| < 2 mm), the rest at x = Lx/2 +- 1.5 mm, moving at v_y = -2 m/s plus a known v_z."""
    rng = np.random.default_rng(seed)
    with h5py.File(h5, "a") as f:
        del f["snapshots"]
        sn = f.create_group("snapshots")
        for k, t in enumerate(times):
            g = sn.create_group(str(k))
            g.attrs["t"] = float(t)
            pos = rng.uniform(0, 1, (n, 3)) * np.array(BOX)
            pos[: n // 3, 0] = 0.0005
            pos[n // 3:, 0] = BOX[0] / 2 + rng.uniform(-0.0015, 0.0015, n - n // 3)
            vel = np.zeros((n, 3))
            vel[:, 1] = -2.0
            vel[:, 2] = np.linspace(0.0, 1.0, n)
            g["position"], g["velocity"] = pos, vel
            g["omega"] = np.zeros((n, 3))
            g["radius"] = np.full(n, D / 2)


# sparse early snapshots, then every 25 ms from 0.55 s to 1.0 s: 19 frames over 2.25 periods of 5 Hz
DENSE = np.round(np.arange(0.55, 1.0 + 1e-9, 0.025), 6)
TIMES = [0.0, 0.25, 0.5, *DENSE]


def _run(tmp_path, regime="oscillatory", f_hz=5.0, times=TIMES, phi=0.50):
    d = tmp_path / f"results/u/runs/FR-FR/phi{phi:.2f}/seed1"
    h5 = write_run_h5(d / "run.h5", walls="FR-FR", phi=phi, t_end=1.0, freq=5.0, box=BOX)
    _snapshots(h5, times)
    write_metrics(d / "metrics.json", "FR-FR", phi, 1, regime, f_hz)
    return ("FR-FR", str(h5), str(d / "metrics.json"))


def test_cross_section_holds_the_particles_of_the_slab_across_x():
    pos = np.array([[0.006, 0.0, 0.0], [0.0079, 0.0, 0.0], [0.0081, 0.0, 0.0], [0.0005, 0.0, 0.0],
                    [0.006 + 0.012, 0.0, 0.0], [-0.0045, 0.0, 0.0]])
    assert a12.slab_width(BOX, D) == pytest.approx(0.006), "min(Lx/2, 4 d)"
    assert a12.slab_width((0.05, 0.05, 0.05), D) == pytest.approx(0.008)
    # |x - 6 mm| < 3 mm, x folded into the periodic box (18 mm is 6 mm; -4.5 mm is 7.5 mm)
    assert a12.cross_section(pos, BOX, D).tolist() == [True, True, True, False, True, True]
    assert a12.cross_section(pos, (0.02, 0.012, 0.012), D).tolist() == [False, True, True, False, False, False]


def test_frames_are_the_last_stretch_of_snapshots_that_covers_two_periods():
    idx, why = a12.animation_frames(TIMES, 0.2)
    assert why == "" and idx == list(range(3, 3 + 19)), idx
    # a snapshot missing in the middle leaves two stretches of 0.875 and 1.125 periods: none is enough
    holed = [t for t in TIMES if abs(t - 0.75) > 1e-9]
    idx, why = a12.animation_frames(holed, 0.2)
    assert idx == [] and "(the longest covers 1.1)" in why and "every 33 ms or less over 0.4 s" in why, why
    # unsorted times: indices into the given order
    idx, _ = a12.animation_frames(list(reversed(TIMES)), 0.2)
    assert idx == list(range(18, -1, -1))
    # every 1 ms over 2 s at a period of 0.2 s: thinned to every 16 ms (12 a period), the last 90 kept
    t = np.arange(0, 2001) * 1e-3
    idx, _ = a12.animation_frames(t, 0.2)
    assert len(idx) == a12.MAX_FRAMES and idx[-1] == 2000 and set(np.diff(idx)) == {16}


def test_comoving_shift_and_solid_fraction():
    t = np.linspace(0, 1, 1001)
    assert a12.comoving_shift(t, np.full_like(t, -2.0), [0.25, 0.5, 0.75]) == pytest.approx([0.0, -0.5, -1.0])
    z, phi = a12.solid_fraction(np.array([[0, 0, 0.001], [0, 0, 0.0011], [0, 0, 0.011]]), np.full(3, D / 2), BOX, 6)
    v = 4 / 3 * np.pi * (D / 2) ** 3 / (0.012 * 0.012 * 0.002)
    assert z == pytest.approx(np.arange(1, 12, 2) * 1e-3) and phi == pytest.approx([2 * v, 0, 0, 0, 0, v])


def test_animation_of_the_oscillating_run_is_a_gif_of_its_frames_with_provenance(tmp_path):
    choice = _run(tmp_path)
    png, pdf, gif = (str(tmp_path / f"fig12_animation.{e}") for e in ("png", "pdf", "gif"))
    prov = provenance.figure_provenance("fig12_animation", "u", [choice[1]], [], "snakemake --force x", extra={"dpi": 50})
    drawn = a12.fig12_animation(choice, png, pdf, gif, prov)
    assert drawn["frames"] == 19 and drawn["t_first"] == pytest.approx(0.55) and drawn["periods"] == pytest.approx(2.25)
    g = a12.read_gif(gif)
    assert g["frames"] == 19 and g["duration_ms"] == a12.FRAME_MS
    assert g["provenance"]["runs"] == [["FR-FR", "0.50", 1]] and g["provenance"]["animation"]["frames"] == 19
    assert g["provenance"]["inputs"][0]["sha256"] == provenance.cwflow.sha256_file(choice[1])
    still = json.loads(provenance.read_png_text(png)["Provenance"])
    assert still["animation"] == g["provenance"]["animation"] and still["runs"] == [["FR-FR", "0.50", 1]]
    assert json.loads(provenance.read_pdf_info(pdf)["Provenance"])["figure"] == "fig12_animation"


def test_animation_colours_follow_the_known_speeds(tmp_path, monkeypatch):
    """Every GIF frame and the still colour each section particle by its |v| = sqrt(2^2 + v_z^2)
    (_snapshots: v_y = -2 m/s, v_z = 0 to 1 m/s by index), on one viridis scale from the 2nd to
    the 98th percentile of the section's speeds."""
    from matplotlib import cm
    from matplotlib.collections import EllipseCollection

    choice = _run(tmp_path)
    drawn = []

    def sections(fig):
        for ax in fig.axes:
            for c in ax.collections:
                if isinstance(c, EllipseCollection):  # drawn: its face colours are mapped from its array
                    drawn.append({"speed": np.ma.getdata(c.get_array()).copy(), "colours": c.get_facecolors().copy(),
                                  "y_z": c.get_offsets().copy()})

    real_image, real_save = a12._image, a12.save_figure

    def image(fig):
        frame = real_image(fig)
        sections(fig)
        return frame

    def save(fig, png, pdf, prov):
        real_save(fig, png, pdf, prov)
        sections(fig)

    monkeypatch.setattr(a12, "_image", image)
    monkeypatch.setattr(a12, "save_figure", save)
    png, pdf, gif = (str(tmp_path / f"fig12_animation.{e}") for e in ("png", "pdf", "gif"))
    a12.fig12_animation(choice, png, pdf, gif, {"command": "", "study": "u", "figure": "fig12_animation",
                                               "git": {"commit": "0"}})
    n = 60
    in_section = np.arange(n // 3, n)  # x = Lx/2 +- 1.5 mm; the third at x = 0.5 mm is outside the slab
    speed = np.hypot(2.0, np.linspace(0.0, 1.0, n))[in_section]
    lo, hi = np.percentile(np.tile(speed, 19), [2, 98])
    expected = cm.viridis(np.clip((speed - lo) / (hi - lo), 0.0, 1.0))
    # 19 GIF frames, then the still's strip: the frames of the first period (8, 25 ms apart over 200 ms)
    assert len(drawn) == 19 + 8, len(drawn)
    with h5py.File(choice[1], "r") as f:
        z = [f[f"snapshots/{k}/position"][()][in_section, 2] for k in range(3, 3 + 19)]
    for k, frame in enumerate(drawn):
        np.testing.assert_allclose(frame["speed"], speed, rtol=1e-12, err_msg=f"frame {k}: |v| drawn")
        np.testing.assert_allclose(frame["colours"], expected, atol=1e-12, err_msg=f"frame {k}: colours")
        np.testing.assert_allclose(frame["y_z"][:, 1], z[k if k < 19 else k - 19] / D, rtol=1e-12)
    # the slowest particle of the section at the bottom of the scale, the fastest (v_z = 1 m/s) at its top
    assert tuple(drawn[0]["colours"][0]) == cm.viridis(0.0) and tuple(drawn[0]["colours"][-1]) == cm.viridis(1.0)


@pytest.mark.parametrize("regime, f_hz, times, says", [
    ("accelerated", 5.0, TIMES, "no run of fig3's wall configurations oscillates in this study (FR-FR φ̄ 0.501, the "
                                "run fig3 shows first, is accelerated): no wave to animate"),
    ("oscillatory", None, TIMES, "FR-FR φ̄ 0.501 is oscillatory but has no measured frequency"),
    ("decaying", 5.0, [0.0, 0.25, 0.5, 1.0], "FR-FR φ̄ 0.501 (decaying, 5 Hz): its snapshots (4) have no stretch at most "
                                             "33.3 ms apart (6 a period of 200 ms) that covers 2 periods"),
])
def test_without_a_wave_to_animate_the_gif_is_one_frame_that_says_why(tmp_path, regime, f_hz, times, says):
    choice = _run(tmp_path, regime, f_hz, times)
    png, pdf, gif = (str(tmp_path / f"x.{e}") for e in ("png", "pdf", "gif"))
    a12.fig12_animation(choice, png, pdf, gif, {"command": "", "study": "u", "figure": "fig12_animation", "git": {"commit": "0"}})
    g = a12.read_gif(gif)
    assert g["frames"] == 1 and g["provenance"]["runs"] == []
    assert g["provenance"]["animation"]["placeholder"].startswith(says), g["provenance"]["animation"]["placeholder"]
    a12.fig12_animation(None, png, pdf, gif, {"command": "", "study": "u", "figure": "fig12_animation", "git": {"commit": "0"}})
    assert a12.read_gif(gif)["provenance"]["animation"]["placeholder"] == (
        "this study has no run of fig3's wall configurations: no wave to animate")


def test_report_entry_embeds_the_animation_beside_its_still(tmp_path):
    import base64

    from chutewave_workflow import report

    choice = _run(tmp_path)
    png, pdf, gif = (str(tmp_path / f"fig12_animation.{e}") for e in ("png", "pdf", "gif"))
    prov = provenance.figure_provenance("fig12_animation", "u", [choice[1]], [], "c", extra={"dpi": 50})
    a12.fig12_animation(choice, png, pdf, gif, prov)
    entry = report._figure_entry(png, pdf, None, [], gif)
    anim = entry["animation"]
    assert anim["frames"] == 19 and anim["duration_ms"] == a12.FRAME_MS and anim["href"] == "figures/fig12_animation.gif"
    assert base64.b64decode(anim["data"])[:6] == b"GIF89a" and anim["file"]["sha256"] == provenance.cwflow.sha256_file(gif)
    assert report._figure_entry(png, pdf, None, [])["animation"] is None
