"""Provenance inside a figure's own files: save_figure writes PNG and PDF atomically with a
record (JSON: git commit, the configs and inputs with their sha256, the engine that made the
runs) in PNG tEXt chunks and PDF info entries `Provenance`, and `Command` (the one command
that rebuilds it); read_png_text and read_pdf_info read them back (report, tests)."""


import json
import os
import re
import warnings

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from chutewave_workflow import cwflow  # noqa: E402


def figure_provenance(name: str, study: str, inputs, configs, command: str, extra: dict | None = None) -> dict:
    rec = {
        "figure": name,
        "study": study,
        "git": cwflow.git_info(),
        "inputs": [cwflow.file_record(p) for p in inputs],
        "configs": [cwflow.file_record(p) for p in configs],
        "command": command,
        "created": cwflow.now_iso(),
        "environment": cwflow.environment(),
        "matplotlib": matplotlib.__version__,
    }
    engines = {}
    for p in inputs:
        prov = os.path.join(os.path.dirname(p), "provenance.json")
        if p.endswith("run.h5") and os.path.exists(prov):
            with open(prov) as f:
                e = json.load(f)["engine"]
            engines[e.get("git_commit") or "unknown"] = {k: e.get(k) for k in ("engine_version", "git_commit", "compiler", "flags")}
    if engines:
        rec["engines"] = list(engines.values())
    if extra:
        rec.update(extra)
    return rec


def save_figure(fig, png: str, pdf: str, prov: dict) -> None:
    """Writes PNG and PDF atomically with the provenance record in each file's metadata."""
    text = json.dumps(prov, sort_keys=True, separators=(",", ":"), ensure_ascii=True)
    commit = prov["git"]["commit"]
    title = f"chutewave {prov['study']} {prov['figure']}"
    with cwflow.atomic_path(png) as tmp:
        fig.savefig(tmp, format="png", dpi=prov.get("dpi", 150),
                    metadata={"Title": title, "Software": f"matplotlib {matplotlib.__version__}",
                              "Source": f"git {commit}", "Provenance": text, "Command": prov["command"]})
    with cwflow.atomic_path(pdf) as tmp, warnings.catch_warnings():
        # Provenance and Command are custom info keys: valid PDF, but matplotlib warns about them.
        warnings.simplefilter("ignore")
        fig.savefig(tmp, format="pdf",
                    metadata={"Title": title, "Subject": prov["figure"], "Keywords": f"git {commit}",
                              "Creator": "chutewave workflow", "Provenance": text, "Command": prov["command"]})
    plt.close(fig)


def read_png_text(path) -> dict:
    """tEXt chunks of a PNG (the provenance written by save_figure)."""
    import struct
    import zlib

    out = {}
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(f"{path}: not a PNG file")
    pos = 8
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + length]
        if kind == b"tEXt":
            key, _, value = body.partition(b"\0")
            out[key.decode("latin-1")] = value.decode("latin-1")
        elif kind == b"zTXt":
            key, _, rest = body.partition(b"\0")
            out[key.decode("latin-1")] = zlib.decompress(rest[1:]).decode("latin-1")
        elif kind == b"iTXt":
            key, _, rest = body.partition(b"\0")
            flag, _method = rest[0], rest[1]
            _lang, _, rest = rest[2:].partition(b"\0")
            _tkey, _, txt = rest.partition(b"\0")
            out[key.decode("latin-1")] = (zlib.decompress(txt) if flag else txt).decode("utf-8")
        pos += 12 + length
    return out


_ESC = {b"n": b"\n", b"r": b"\r", b"t": b"\t", b"b": b"\b", b"f": b"\f", b"(": b"(", b")": b")", b"\\": b"\\"}


def read_pdf_info(path) -> dict:
    """Literal-string entries of a PDF's info dictionary (as matplotlib writes them: uncompressed)."""
    with open(path, "rb") as f:
        data = f.read()
    m = re.search(rb"/Info\s+(\d+)\s+0\s+R", data)
    if not m:
        raise ValueError(f"{path}: no /Info dictionary")
    obj = re.search(rb"\n" + m.group(1) + rb"\s+0\s+obj\s*<<", data)
    if not obj:
        raise ValueError(f"{path}: info object {m.group(1).decode()} not found")
    pos, out = obj.end(), {}
    while True:
        km = re.compile(rb"\s*/(\w+)\s*").match(data, pos)
        if not km:
            break
        key, pos = km.group(1).decode(), km.end()
        if data[pos:pos + 1] != b"(":
            vm = re.compile(rb"[^/>]*").match(data, pos)  # a name, date or other non-string value
            out[key], pos = vm.group(0).decode("latin-1").strip(), vm.end()
            continue
        pos += 1
        depth, buf = 1, bytearray()
        while True:
            c = data[pos:pos + 1]
            if c == b"\\":
                nxt = data[pos + 1:pos + 2]
                if nxt in _ESC:
                    buf += _ESC[nxt]
                    pos += 2
                elif nxt.isdigit():
                    om = re.compile(rb"[0-7]{1,3}").match(data, pos + 1)
                    buf.append(int(om.group(0), 8))
                    pos = om.end()
                else:
                    pos += 2
                continue
            if c == b"(":
                depth += 1
            elif c == b")":
                depth -= 1
                if depth == 0:
                    pos += 1
                    break
            buf += c
            pos += 1
        out[key] = buf.decode("latin-1")
    return out
