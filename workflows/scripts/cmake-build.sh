#!/usr/bin/env bash
# cmake-build.sh TARGET OUTPUT JOBS: configure build/ once (Release), build one target.
# Both build rules share build/; flock keeps two CMake builds from running in it at once.
set -euo pipefail
target=$1 out=$2 jobs=$3
mkdir -p build
exec 9>build/.cmake-build.lock
flock 9
if [ ! -f build/CMakeCache.txt ]; then
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
fi
cmake --build build --target "$target" -j "$jobs"
# The binary's time stamp is what Snakemake compares with its sources: make it the build's.
touch "$out"
