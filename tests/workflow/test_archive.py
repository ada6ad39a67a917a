"""The archive (archive.py) of a synthetic two-run study: an RO-Crate, SHA256SUMS that coreutils
verifies, and a tarball of the same directory."""

from __future__ import annotations

import os
import subprocess
import tarfile

from studies import _mini_study

from chutewave_workflow import archive


def test_archive_is_an_ro_crate_with_checksums_and_a_tarball(in_tmp):
    s = _mini_study(in_tmp)
    html = in_tmp / "reports/unit/index.html"
    html.parent.mkdir(parents=True)
    html.write_text("<html>report</html>")
    crate = archive.archive("reports/unit/ro-crate-metadata.json", "reports/unit/SHA256SUMS", "reports/unit.tar.gz",
                            study_cfg=s["cfg"], report_html=str(html), study_yaml="results/unit/study.yaml",
                            analysis_yaml="results/unit/analysis.yaml", configfiles=["params/unit.yaml"], tables=s["tables"],
                            figures=s["figures"], runs=s["runs"], run_configs=s["run_configs"], provenance=s["provenance"],
                            metrics=s["metrics"], chute="/bin/true", analyze="/bin/true")
    graph = {e["@id"]: e for e in crate["@graph"]}
    assert crate["@context"] == "https://w3id.org/ro/crate/1.1/context"
    assert graph["ro-crate-metadata.json"]["conformsTo"]["@id"] == "https://w3id.org/ro/crate/1.1"
    assert graph["./"]["@type"] == "Dataset"
    assert graph["#chute"]["@type"] == "SoftwareApplication"
    sims = [e for e in crate["@graph"] if e["@type"] == "CreateAction" and e["instrument"]["@id"] == "#chute"]
    assert len(sims) == len(s["runs"])
    for a in sims:
        assert a["startTime"] == "2026-12-15T00:00:00Z" and a["endTime"] == "2026-12-15T00:00:07Z"
        assert all(o["@id"] in graph for o in a["object"] + a["result"]), "action refers to an undescribed entity"
    for part in graph["./"]["hasPart"]:
        assert os.path.exists(os.path.join("reports/unit", part["@id"])), f"hasPart {part['@id']} is not in the crate"
    # SHA256SUMS verifies with coreutils, and the tarball holds the same directory
    res = subprocess.run(["sha256sum", "-c", "--quiet", "SHA256SUMS"], cwd="reports/unit", capture_output=True, text=True)
    assert res.returncode == 0, res.stdout + res.stderr
    sums = open("reports/unit/SHA256SUMS").read().splitlines()
    assert any(line.endswith("  runs/FR-BS/phi0.35/seed2/provenance.json") for line in sums)
    assert any(line.endswith("  figures/fig2_regime_map.pdf") for line in sums)
    with tarfile.open("reports/unit.tar.gz") as tar:
        names = set(tar.getnames())
    for line in sums:
        assert "unit/" + line.split("  ", 1)[1] in names
    assert {"unit/SHA256SUMS", "unit/ro-crate-metadata.json", "unit/index.html"} <= names
