"""reclassify.py: the weight share from wall forces, and its refusal of missing files."""

import numpy as np
import pytest

import reclassify


def test_weight_share_is_one_minus_the_acceleration_in_g():
    # A flow gaining speed at 0.1 g: M a = M g - F_walls, so the walls push up with 0.9 M g and
    # the particles push the walls down (-y) with as much, split unevenly between lo and hi.
    m, g = 0.013, 9.81
    t = np.arange(0.0, 4.0005, 1e-3)
    rng = np.random.default_rng(4)
    carried = 0.9 * m * g * (1.0 + 0.3 * rng.standard_normal(t.size))
    fy_lo, fy_hi = -0.7 * carried, -0.3 * carried
    w = reclassify.weight_share(t, fy_lo, fy_hi, m, g, 2.0, 4.0)
    assert w == pytest.approx(0.9, abs=0.02), "walls carry 90 % of the weight"
    # Only the window counts: no wall force before 2 s changes nothing after it.
    fy_lo[t < 2.0] = 0.0
    assert reclassify.weight_share(t, fy_lo, fy_hi, m, g, 2.0, 4.0) == pytest.approx(w)
    assert reclassify.weight_share(t, 0 * t, 0 * t, m, g, 2.0, 4.0) == 0.0, "free fall"


def test_weight_share_of_an_empty_window_is_an_error():
    t = np.arange(0.0, 1.0, 1e-3)
    with pytest.raises(ValueError, match="no samples between 2 and 3 s"):
        reclassify.weight_share(t, 0 * t, 0 * t, 1.0, 9.81, 2.0, 3.0)


def test_missing_files_exit_2_naming_them(tmp_path, capsys):
    cfg = tmp_path / "an.yaml"
    cfg.write_text("analysis: {skip: 2.0}\n")
    rc = reclassify.main(["--old", str(tmp_path / "old"), "--new", str(tmp_path / "new"),
                          "--config", str(cfg), str(tmp_path / "run.h5")])
    assert rc == 2
    assert f"--old {tmp_path / 'old'}: file not found" in capsys.readouterr().err


def test_table_marks_only_the_runs_whose_regime_changed():
    base = {"walls": "FR-FR", "phi": 0.52, "old_value": 0.289, "new_value": 0.015,
            "one_minus_w": -0.014, "vy_mean": -11.3, "vy_range": 1.2, "f_sqrt": 0.263, "amp_d": 0.38}
    rows = [dict(base, seed=4, old="accelerated", new="decaying"),
            dict(base, seed=2, old="oscillatory", new="oscillatory", f_sqrt=None)]
    lines = reclassify.table(rows).splitlines()
    assert len(lines) == 4
    assert lines[2].startswith("| FR-FR | 0.52 | 4 | accelerated | decaying **(changed)** | 0.289 | 0.015 |")
    assert "changed" not in lines[3] and "| — |" in lines[3], "no peak prints a dash"
