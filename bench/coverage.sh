#!/usr/bin/env bash
# bench/coverage.sh: line coverage of the engine's physics folders by the fingerprint's reference
# set (workflows/fingerprint/chute, issue 29). Builds chute with gcc --coverage in build-coverage/
# (apart from build/), runs the reference set through workflows/scripts/fingerprint.py, and prints
# gcovr's line coverage of engine/contact, walls, integrator, particles (the state), setup (packings
# and initial states, once part of particles/) and neighbor.
#   bash bench/coverage.sh            # needs gcovr (workflows/setup-debian.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
dir=build-coverage
jobs=${JOBS:-2}
command -v gcovr > /dev/null || { echo "coverage.sh: gcovr not found; run bash workflows/setup-debian.sh" >&2; exit 2; }
# -O0 so that every line maps to code; the reference set's numbers are not the Release build's,
# which does not matter here: only which lines run is measured.
mkdir -p "$dir"
log=$dir/coverage-build.log
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS="--coverage -O0" \
  -DCMAKE_EXE_LINKER_FLAGS=--coverage > "$log" 2>&1 || { cat "$log" >&2; exit 1; }
cmake --build "$dir" --target chute -j "$jobs" >> "$log" 2>&1 || { tail -40 "$log" >&2; exit 1; }
find "$dir" -name '*.gcda' -delete
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
/usr/bin/python3 workflows/scripts/fingerprint.py chute "$dir/bin/chute" --set workflows/fingerprint/chute \
  --out "$scratch/fingerprint.json" --check "$scratch/check.json"
printf '%-20s %8s %8s %8s\n' folder lines covered percent
for f in contact walls integrator particles setup neighbor; do
  gcovr -r . --object-directory "$dir" --exclude-directories "$dir/CMakeFiles" --filter "engine/$f/" --json-summary "$scratch/$f.json" > /dev/null
  /usr/bin/python3 -c "import json,sys; s=json.load(open(sys.argv[1])); print(f\"{'engine/'+sys.argv[2]:<20} {s['line_total']:8d} {s['line_covered']:8d} {s['line_percent']:7.1f}%\")" \
    "$scratch/$f.json" "$f"
done
if [ "${1:-}" = "--uncovered" ]; then
  gcovr -r . --object-directory "$dir" --exclude-directories "$dir/CMakeFiles" \
    --filter 'engine/(contact|walls|integrator|particles|setup|neighbor)/'
fi
