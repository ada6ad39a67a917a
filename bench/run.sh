#!/usr/bin/env bash
# Engine throughput benchmark (issue 7), side by side with LIGGGHTS; docs/benchmarks.md.
# Arguments go to bench/run.py (--help lists them).
set -euo pipefail
cd "$(dirname "$0")/.."
exec /usr/bin/python3 bench/run.py "$@"
