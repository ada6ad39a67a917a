"""The sources each binary is built from: the inputs of its build rule (workflows/rules/build.smk),
so that a change to any file a binary compiles or includes rebuilds it, and its fingerprint check
then says whether the numbers moved (issue 29). chute links engine/analysis's classifier library
(its settle test judges windows with the classifier chute-analyze uses: issue 35, item 5), so
chute's inputs are the whole engine but the files only chute-analyze compiles; chute-analyze's
are engine/analysis and engine/common."""

import os
import re

TOP = ("CMakeLists.txt", "engine/CMakeLists.txt")
EXTENSIONS = (".cpp", ".hpp", ".h", ".cc", ".txt", ".cmake")
# The analysis targets chute does not link: their own .cpp files are chute-analyze's alone.
ANALYZE_ONLY_TARGETS = ("chutewave_analysis", "chute-analyze")


def sources(top: str) -> list[str]:
    """Source files under top (C++ and CMake), skipping hidden folders and editor files."""
    out = []
    for d, subdirs, files in os.walk(top):
        subdirs[:] = sorted(s for s in subdirs if not s.startswith("."))
        out += [os.path.join(d, f) for f in sorted(files) if f.endswith(EXTENSIONS)]
    return out


def target_sources(cmakelists: str, target: str) -> list[str]:
    """The .cpp files an add_library or add_executable of `target` names, relative to its folder."""
    text = open(cmakelists).read()
    m = re.search(rf"add_(?:library|executable)\(\s*{re.escape(target)}\b([^)]*)\)", text)
    if not m:
        raise ValueError(f"{cmakelists}: no add_library or add_executable of {target}")
    return [w for w in m.group(1).split() if w.endswith(".cpp")]


def chute_sources(root: str = "") -> list[str]:
    analysis = os.path.join(root, "engine", "analysis")
    only = {os.path.join(analysis, f) for t in ANALYZE_ONLY_TARGETS
            for f in target_sources(os.path.join(analysis, "CMakeLists.txt"), t)}
    engine = [f for f in sources(os.path.join(root, "engine")) if f not in only]
    return sorted(set(_top(root) + engine))


def analyze_sources(root: str = "") -> list[str]:
    return sorted(set(_top(root) + sources(os.path.join(root, "engine", "analysis"))
                      + sources(os.path.join(root, "engine", "common"))))


def _top(root: str) -> list[str]:
    return [os.path.normpath(os.path.join(root, f)) for f in TOP]
