"""Independent check of a run.h5 (and the run.xdmf beside it) with h5py: every name, shape and
type of docs/design.md §3. Used by output_test (ctest) and reusable on any run: exits 1 listing what is
wrong.

usage: check_run_h5.py RUN.h5 [--rows S] [--windows P] [--bins B] [--snapshots K]
                              [--particles N] [--sha256 HEX]
The initial_* attributes of a run started from a file (issue 21) are optional, all or none.
"""
import argparse
import hashlib
import json
import os
import sys
import xml.etree.ElementTree as ET

import h5py
import meshio
import numpy as np

STRING_ATTRS = ["format", "engine_version", "git_commit", "created", "host", "config_yaml",
                "config_sha256", "wall_lo", "wall_hi"]
INT_ATTRS = ["threads", "seed", "n_particles"]
FLOAT_ATTRS = ["phi_actual", "dt", "d", "g"]
SERIES_1D = ["t", "ke", "temperature", "temperature_lo", "temperature_hi", "max_overlap"]
SERIES_3 = ["com", "vel", "wall_force_lo", "wall_force_hi"]


def check(path, rows=None, windows=None, bins=None, snapshots=None, particles=None, sha=None):
    errors = []

    def expect(cond, msg):
        if not cond:
            errors.append(msg)

    with h5py.File(path, "r") as f:
        a = f.attrs
        for name in STRING_ATTRS:
            expect(name in a and isinstance(a[name], str), f"root attribute {name} missing or not str")
        for name in INT_ATTRS:
            expect(name in a and np.issubdtype(np.asarray(a[name]).dtype, np.integer),
                   f"root attribute {name} missing or not an integer")
        for name in FLOAT_ATTRS:
            expect(name in a and np.asarray(a[name]).dtype == np.float64 and np.asarray(a[name]).shape == (),
                   f"root attribute {name} missing or not a float64 scalar")
        expect("box" in a and np.asarray(a["box"]).shape == (3,), "root attribute box not [3]")
        if errors:
            return errors
        expect(a["format"] == "chutewave-run/1", f"format is {a['format']!r}")
        want = hashlib.sha256(a["config_yaml"].encode("utf-8")).hexdigest()
        expect(a["config_sha256"] == want, "config_sha256 is not sha256(config_yaml)")
        if sha:
            expect(a["config_sha256"] == sha, "config_sha256 differs from the C++ sha256_hex")
        for side in ("lo", "hi"):
            label = a[f"wall_{side}"]
            if f"wall_{side}_params" not in a:  # optional (written by chute run, not by every writer)
                expect(label in ("flat-rough", "bumpy-smooth"), f"wall_{side} {label!r} without wall_{side}_params")
                continue
            params = json.loads(a[f"wall_{side}_params"])
            expect(isinstance(params, dict), f"wall_{side}_params is not a JSON object")
            if not isinstance(params, dict):
                continue
            expect(params.get("label") == label, f"wall_{side}_params label {params.get('label')!r} != {label!r}")
            expect(params.get("geometry") in ("flat", "bumpy"), f"wall_{side}_params geometry {params.get('geometry')!r}")
            expect(isinstance(params.get("friction"), (int, float)) and params["friction"] >= 0,
                   f"wall_{side}_params friction {params.get('friction')!r}")
            if label in ("flat-rough", "bumpy-smooth"):
                expect(params["geometry"] == label.split("-")[0], f"wall_{side} {label!r} has geometry {params['geometry']!r}")
            if params.get("geometry") == "bumpy":
                expect(params.get("spacing", 0) >= params.get("diameter", 1) and params.get("nx", 0) >= 2
                       and params.get("ny", 0) >= 2 and 0 < params.get("coverage", 0) < 1,
                       f"wall_{side}_params lattice numbers {params!r}")
            # the layer the run used, rows (x, y, z, d): optional (written by chute run since issue 22)
            name = f"walls/{side}_spheres"
            if params.get("geometry") == "bumpy" and name in f:
                w = f[name]
                z = 0.0 if side == "lo" else float(a["box"][2])
                expect(w.ndim == 2 and w.shape[1] == 4 and w.dtype == np.float64 and w.shape[0] >= 2,
                       f"/{name} has shape {w.shape} {w.dtype}, expected (n >= 2, 4) float64")
                if w.ndim == 2 and w.shape[1] == 4:
                    expect(bool(np.all(w[:, 2] == z)) and bool(np.all(w[:, 3] > 0)),
                           f"/{name}: every sphere must lie in the wall plane z = {z} with a positive diameter")
                    if "spheres" in params:
                        expect(w.shape[0] == params["spheres"], f"/{name} has {w.shape[0]} rows, wall_{side}_params spheres {params['spheres']}")
            elif params.get("geometry") == "flat":
                expect(name not in f, f"/{name} written for a flat wall")
        expect(len(a["created"]) == 20 and a["created"].endswith("Z"), f"created {a['created']!r}")
        errors += check_initial_state(a)

        s = f["series"]
        n_rows = s["t"].shape[0]
        if rows is not None:
            expect(n_rows == rows, f"/series/t has {n_rows} rows, expected {rows}")
        for name in SERIES_1D:
            expect(name in s and s[name].shape == (n_rows,) and s[name].dtype == np.float64,
                   f"/series/{name} missing or not float64 [{n_rows}]")
        for name in SERIES_3:
            expect(name in s and s[name].shape == (n_rows, 3) and s[name].dtype == np.float64,
                   f"/series/{name} missing or not float64 [{n_rows},3]")
        expect("contacts" in s and s["contacts"].shape == (n_rows,) and s["contacts"].dtype == np.int64,
               "/series/contacts missing or not int64")

        p = f["profiles"]
        n_edges = p["z_edges"].shape[0]
        n_bins = n_edges - 1
        if bins is not None:
            expect(n_bins == bins, f"/profiles/z_edges implies {n_bins} bins, expected {bins}")
        n_win = p["t"].shape[0]
        if windows is not None:
            expect(n_win == windows, f"/profiles/t has {n_win} windows, expected {windows}")
        for name in ["phi", "vy", "temperature"]:
            expect(name in p and p[name].shape == (n_win, n_bins), f"/profiles/{name} not [{n_win},{n_bins}]")
        if n_edges > 1:
            expect(bool(np.all(np.diff(p["z_edges"][()]) > 0)), "/profiles/z_edges not increasing")

        snaps = f["snapshots"]
        keys = sorted(snaps.keys(), key=int)
        expect(keys == [str(k) for k in range(len(keys))], f"/snapshots groups are {keys}, expected 0..K-1")
        if snapshots is not None:
            expect(len(keys) == snapshots, f"{len(keys)} snapshots, expected {snapshots}")
        for k in keys:
            g = snaps[k]
            n = g["radius"].shape[0]
            if particles is not None:
                expect(n == particles, f"/snapshots/{k} has {n} particles, expected {particles}")
            expect("t" in g.attrs, f"/snapshots/{k} has no attribute t")
            for name in ["position", "velocity", "omega"]:
                expect(g[name].shape == (n, 3) and g[name].dtype == np.float64, f"/snapshots/{k}/{name} not [{n},3]")

        errors += check_xdmf(path, f, keys)
    return errors


def check_initial_state(a):
    """The record of a state from a file (issue 21): optional, and all or nothing."""
    names = ["initial_file", "initial_sha256", "initial_state"]
    present = [n for n in names + ["initial_time"] if n in a]
    if not present:
        return []
    errors = [f"root attribute {n} missing beside {present}" for n in names if n not in a]
    if errors:
        return errors
    for n in names:
        if not isinstance(a[n], str):
            errors.append(f"root attribute {n} is not str")
    if errors:
        return errors
    try:
        j = json.loads(a["initial_state"])
    except ValueError as e:
        return [f"initial_state is not JSON: {e}"]
    if not isinstance(j, dict):
        return ["initial_state is not a JSON object"]
    sha = a["initial_sha256"]
    if len(sha) != 64 or any(c not in "0123456789abcdef" for c in sha):
        errors.append(f"initial_sha256 {sha!r} is not a SHA-256 in hex")
    if j.get("sha256") != sha or j.get("file") != a["initial_file"]:
        errors.append("initial_state's sha256/file differ from initial_sha256/initial_file")
    if j.get("kind") not in ("run", "checkpoint", "csv"):
        errors.append(f"initial_state kind {j.get('kind')!r}")
    ops = j.get("operations")
    if not isinstance(ops, list) or any(o.get("op") not in ("replicate", "thin", "perturb") for o in ops):
        errors.append(f"initial_state operations {ops!r}")
    if "initial_time" in a:
        t = np.asarray(a["initial_time"])
        if t.dtype != np.float64 or t.shape != () or float(t) != j.get("t"):
            errors.append(f"initial_time {a['initial_time']!r} is not a float64 equal to initial_state t")
    elif j.get("t") is not None:
        errors.append("initial_time missing although initial_state has a time")
    return errors


def check_xdmf(path, f, keys):
    errors = []
    xdmf = os.path.splitext(path)[0] + ".xdmf"
    if not os.path.exists(xdmf):
        return [f"{xdmf} missing"]
    root = ET.parse(xdmf).getroot()
    if root.tag != "Xdmf" or root.get("Version") != "3.0":
        errors.append("root element is not <Xdmf Version=\"3.0\">")
    coll = root.find("Domain/Grid")
    if coll is None or coll.get("CollectionType") != "Temporal":
        return errors + ["no temporal collection grid"]
    grids = coll.findall("Grid")
    if len(grids) != len(keys):
        errors.append(f"{len(grids)} grids in xdmf, {len(keys)} snapshots in the file")
    for grid, k in zip(grids, keys):
        snap = f["snapshots"][k]
        t = float(grid.find("Time").get("Value"))
        if t != float(snap.attrs["t"]):
            errors.append(f"grid {k}: Time {t} != snapshot t {snap.attrs['t']}")
        topo = grid.find("Topology")
        if topo.get("TopologyType") != "Polyvertex" or int(topo.get("NumberOfElements")) != snap["radius"].shape[0]:
            errors.append(f"grid {k}: Topology is not a Polyvertex of N points")
        names = {att.get("Name") for att in grid.findall("Attribute")}
        if not {"radius", "velocity"} <= names:
            errors.append(f"grid {k}: attributes {names} lack radius/velocity")
        if snap["radius"].shape[0] > 0:
            conn = grid.find("Topology/DataItem")
            if conn is None or conn.text.strip().split(":")[-1] != "/xdmf/vertices":
                errors.append(f"grid {k}: Polyvertex topology lacks the /xdmf/vertices list")
        for item in grid.iter("DataItem"):
            file_name, _, dataset = item.text.strip().partition(":")
            target = os.path.join(os.path.dirname(xdmf), file_name)
            if os.path.abspath(target) != os.path.abspath(path):
                errors.append(f"grid {k}: DataItem names {file_name}, not the run file")
                continue
            dims = tuple(int(x) for x in item.get("Dimensions").split())
            if dataset not in f or f[dataset].shape != dims:
                errors.append(f"grid {k}: {dataset} missing or not of Dimensions {dims}")
    if not errors and keys and f["snapshots"][keys[0]]["radius"].shape[0] > 0:
        errors += check_with_meshio(xdmf, f, keys)
    return errors


def check_with_meshio(xdmf, f, keys):
    """An independent XDMF reader (meshio's) must see N vertices and, at every time, the
    radius/velocity/omega of the matching snapshot."""
    errors = []
    try:
        with meshio.xdmf.TimeSeriesReader(xdmf) as reader:
            points, cells = reader.read_points_cells()
            n = f["snapshots"][keys[0]]["radius"].shape[0]
            if points.shape != (n, 3) or [c.type for c in cells] != ["vertex"] or len(cells[0].data) != n:
                errors.append(f"meshio sees points {points.shape} and cells "
                              f"{[(c.type, len(c.data)) for c in cells]}, expected {n} vertices")
            if reader.num_steps != len(keys):
                errors.append(f"meshio sees {reader.num_steps} time steps, expected {len(keys)}")
            for k in range(reader.num_steps):
                t, point_data, _ = reader.read_data(k)
                snap = f["snapshots"][keys[k]]
                if t != float(snap.attrs["t"]):
                    errors.append(f"meshio step {k}: t = {t}, snapshot t = {snap.attrs['t']}")
                for name in ("radius", "velocity", "omega"):
                    if name not in point_data or not np.array_equal(point_data[name], snap[name][()]):
                        errors.append(f"meshio step {k}: point data {name} differs from /snapshots/{keys[k]}")
    except Exception as e:  # any parse failure of the XDMF is a finding
        errors.append(f"meshio cannot read {xdmf}: {type(e).__name__}: {e}")
    return errors


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("path")
    for opt in ["rows", "windows", "bins", "snapshots", "particles"]:
        ap.add_argument("--" + opt, type=int)
    ap.add_argument("--sha256")
    args = ap.parse_args()
    errs = check(args.path, args.rows, args.windows, args.bins, args.snapshots, args.particles, args.sha256)
    for e in errs:
        print("run.h5 check:", e)
    sys.exit(1 if errs else 0)
