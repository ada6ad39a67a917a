#!/usr/bin/env bash
# Runs every test: installs the Debian packages, builds (Release, warnings on), runs the
# C++ suites with CTest, then with pytest under Debian's /usr/bin/python3 the workflow, robustness
# and cluster suites and the benchmark's own checks (among them: /series unchanged since before
# optimisation).
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top"
bash workflows/setup-debian.sh
# PyTables (python3-tables), a common companion of h5py that users have, though nothing here needs it:
# the suite runs beside it, because its top-level module `tables` once stood in for the workflow's
# (issue 34; tests/workflow/test_namespace.py). The main command's setup does not install it.
if ! dpkg-query -W -f='${Status}' python3-tables 2>/dev/null | grep -q "install ok installed"; then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get install -y -qq --no-install-recommends python3-tables ||
    { $SUDO apt-get update -qq && $SUDO apt-get install -y -qq --no-install-recommends python3-tables; }
fi
jobs=$(nproc)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >build-configure.log 2>&1 || { cat build-configure.log; exit 1; }
cmake --build build -j"$jobs"
echo "== C++ tests (ctest) =="
ctest --test-dir build --output-on-failure -j"$jobs"
echo "== workflow, robustness, cluster and benchmark tests (pytest) =="
/usr/bin/python3 -m pytest -q tests bench "$@"
