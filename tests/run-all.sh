#!/usr/bin/env bash
# Runs every test: installs the Debian packages, builds (Release, warnings on), runs the
# C++ suites with CTest, then with pytest under Debian's /usr/bin/python3 the workflow, robustness
# and cluster suites and the benchmark's own checks (among them: /series unchanged since before
# optimisation).
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top"
bash workflows/setup-debian.sh
jobs=$(nproc)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >build-configure.log 2>&1 || { cat build-configure.log; exit 1; }
cmake --build build -j"$jobs"
echo "== C++ tests (ctest) =="
ctest --test-dir build --output-on-failure -j"$jobs"
echo "== workflow, robustness, cluster and benchmark tests (pytest) =="
/usr/bin/python3 -m pytest -q tests bench "$@"
