#!/usr/bin/env bash
# Installs every Debian 12 package chutewave needs to build, test and run studies.
# Idempotent: packages already present are left as they are. Needs root (or sudo).
set -euo pipefail

packages=(
  # build
  build-essential cmake pkg-config clang-format
  # engine and analysis libraries
  libeigen3-dev libyaml-cpp-dev nlohmann-json3-dev libhdf5-dev hdf5-tools libfftw3-dev
  libgtest-dev libgmock-dev
  # workflow (Debian's /usr/bin/python3)
  snakemake python3-matplotlib python3-h5py python3-numpy python3-jinja2 python3-pytest python3-yaml
  python3-pil  # fig12's GIF animation (Pillow; ffmpeg for an MP4 would install 86 packages)
  python3-meshio  # independent XDMF reader for the run.xdmf check (tests/output/check_run_h5.py)
  python3-pymbar python3-emcee  # independent estimators for `chute-analyze estimate`'s cross-check
                                # (tests/analysis/test_estimators_crosscheck.py)
  python3-scipy python3-statsmodels  # bench/engagement_share.py's tests (Fisher, binomial) and
                                     # their cross-check (Wilson, Newcombe, McNemar)
  # cluster test and benchmark comparison
  slurm-wlm munge liggghts
  slurmdbd mariadb-server   # sacct in the cluster test: slurmdbd keeps accounting in MariaDB
  # misc used by tests
  git procps time
  gcovr  # bench/coverage.sh: line coverage of the engine by its reference set (docs/engine.md)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup-debian: all ${#packages[@]} packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "setup-debian: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
