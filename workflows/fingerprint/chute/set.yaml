# The engine's reference set (workflows/scripts/fingerprint.py, docs/engine.md "Fingerprint"):
# tiny runs, in this order, that together reach every code path a study can reach. The SHA-256
# of their numbers is the engine fingerprint every simulation depends on. A run's output is
# <config stem>.h5 (from-file.yaml reads fr-fr.h5), or with `resume` <stem>.resumed.h5: that
# run is stopped by SIGTERM once it has started, resumed from its checkpoint, and must equal the
# uninterrupted run of the same config on another thread count.
runs:
  - {config: fr-fr.yaml, threads: 1}
  - {config: bs-bs.yaml, threads: 2}
  - {config: square-hex.yaml, threads: 1}
  - {config: random-flat.yaml, threads: 2}
  - {config: hex-nearest.yaml, threads: 1}
  - {config: from-file.yaml, threads: 2}
  - {config: dense-threads.yaml, threads: 2}
  - {config: square-hex.yaml, threads: 2, resume: true}
  - {config: settle.yaml, threads: 1}
