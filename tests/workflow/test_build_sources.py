"""The build rules' inputs follow what each binary links (issue 35, item 5): chute links the
classifier library of engine/analysis (its settle test judges windows with it), so a change there
rebuilds chute and its fingerprint check says whether any run moved; chute-analyze's own files
rebuild chute-analyze alone."""

import pytest

from conftest import REPO
from chutewave_workflow import build_sources


def test_chute_is_built_from_the_classifier_it_links_and_not_from_chute_analyze_alone():
    chute = set(build_sources.chute_sources(str(REPO)))
    analysis = REPO / "engine" / "analysis"
    classify = build_sources.target_sources(str(analysis / "CMakeLists.txt"), "chutewave_classify")
    assert {"classify.cpp", "spectrum.cpp", "analysis_config.cpp"} <= set(classify), classify
    assert {str(analysis / f) for f in classify} <= chute
    assert {str(analysis / f) for f in ("classify.hpp", "CMakeLists.txt")} <= chute
    for only in ("cli.cpp", "metrics.cpp", "run_series.cpp", "spectrum_file.cpp", "h5io.cpp", "chute_analyze.cpp"):
        assert str(analysis / only) not in chute, f"{only} is chute-analyze's alone"
    assert str(REPO / "engine" / "settle" / "settle.cpp") in chute and str(REPO / "CMakeLists.txt") in chute


def test_chute_analyze_is_built_from_analysis_and_common_only():
    analyze = set(build_sources.analyze_sources(str(REPO)))
    assert str(REPO / "engine" / "analysis" / "cli.cpp") in analyze
    assert str(REPO / "engine" / "common" / "sha256.cpp") in analyze
    assert not any("/engine/settle/" in f or "/engine/integrator/" in f for f in analyze)


def test_a_target_missing_from_its_cmakelists_is_an_error(tmp_path):
    (tmp_path / "CMakeLists.txt").write_text("add_library(other STATIC a.cpp)\n")
    with pytest.raises(ValueError, match="no add_library or add_executable of chutewave_classify"):
        build_sources.target_sources(str(tmp_path / "CMakeLists.txt"), "chutewave_classify")
