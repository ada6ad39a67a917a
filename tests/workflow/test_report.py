"""The report (report.py) of a synthetic two-run study: self-contained, with its runs, claims and
provenance."""

from __future__ import annotations

from conftest import REPO
from studies import _mini_study

from chutewave_workflow import cwflow
from chutewave_workflow import report


def test_report_is_self_contained_and_shows_runs_claims_and_provenance(in_tmp):
    s = _mini_study(in_tmp)
    out = in_tmp / "reports/unit/index.html"
    ctx = report.build_report(str(REPO / "reports/index.html.j2"), out, study_cfg=s["cfg"], configfiles=["params/unit.yaml"],
                              study_yaml="results/unit/study.yaml", analysis_yaml="results/unit/analysis.yaml",
                              regimes_csv=s["tables"][0], frequencies_csv=s["tables"][1], figure_files=s["figures"],
                              provenance_files=s["provenance"], chute="/bin/true", analyze="/bin/true",
                              metrics_files=s["metrics"])
    html = out.read_text()
    assert html.count('src="data:image/png;base64,') == 3  # regime map on top + both figures
    import re

    remote = re.findall(r"""(?:src|href)\s*=\s*["']?(?!data:|#)[a-z]+:|url\(\s*["']?https?:""", html)
    assert not remote, f"report loads remote resources: {remote}"
    assert "<script" not in html and "<link" not in html
    for r in s["runs"]:
        assert f"<td>{r[0]}</td><td class=\"num\">{r[1]}</td>" in html
    assert html.count("<td class=\"r-decaying\">decaying</td>") == 1 and "oscillatory" in html
    # wall time per run (7.25 s in the synthetic run files) comes from provenance.json
    assert html.count('<td class="num">7.2</td></tr>') == 2 * len(s["runs"]), "per-run wall time missing"
    # the asymmetric claim is evaluated from the two runs: one decays, one does not
    asym = [c for c in ctx["claims"] if c["id"] == "asymmetric-decays"][0]
    assert asym["verdict"] == "partly supported" and asym["finding"] in html
    for p in [*s["tables"], *s["metrics"], "results/unit/analysis.yaml", "params/unit.yaml"]:
        assert cwflow.sha256_file(p) in html, f"sha256 of {p} missing from the report"
    assert "0123456789abcdef0123456789abcdef01234567" in html and "GNU-12.2.0" in html


def test_the_claims_table_has_one_short_line_per_verdict_linked_to_its_evidence(in_tmp):
    """Issue 35, item 5: the claims table reads at a glance, one line per verdict (claim, protocol,
    verdict, the number that decides it, runs); the finding and its numbers are in the evidence
    below, which each line links to."""
    import html as htmllib
    import re

    s = _mini_study(in_tmp)
    out = in_tmp / "index.html"
    ctx = report.build_report(str(REPO / "reports/index.html.j2"), out, study_cfg=s["cfg"], configfiles=[],
                              study_yaml="results/unit/study.yaml", analysis_yaml="results/unit/analysis.yaml",
                              regimes_csv=s["tables"][0], frequencies_csv=s["tables"][1], figure_files=s["figures"],
                              provenance_files=s["provenance"], chute="/bin/true", analyze="/bin/true",
                              metrics_files=s["metrics"])
    page = out.read_text()
    table = page[page.index('<table class="claims">'):]
    table = table[:table.index("</table>")]
    lines = [l for l in table.split("\n") if l.startswith("<tr class=")]
    assert len(lines) == len(ctx["claims"]) == table.count("<tr class=")
    for line, c in zip(lines, ctx["claims"]):
        cells = [htmllib.unescape(re.sub("<[^>]+>", "", x)) for x in re.findall(r"<td>(.*?)</td>", line)]
        assert cells == [c["id"], c["protocol"], c["verdict"], c["deciding"], c["runs_text"]], (cells, c)
        assert len(" ".join(cells)) <= 200, f"{c['id']}: a claims line of {len(' '.join(cells))} characters: {cells}"
        anchor = re.search(r'href="#([^"]+)"', line).group(1)
        assert anchor == c["anchor"] and page.count(f'id="{anchor}"') == 1
        # the finding is in the claim's evidence, not in its line
        ev = page[page.index(f'id="{anchor}"'):]
        assert c["finding"] in htmllib.unescape(ev[:ev.index("</div>")]) and c["finding"] not in htmllib.unescape(line)
    ids = [c["anchor"] for c in ctx["claims"]]
    assert len(ids) == len(set(ids))
