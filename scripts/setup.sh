#!/usr/bin/env bash
# Installs the Debian packages gbmlab builds against (only those missing; with sudo when not
# root) and builds in Release into build/: everything, or only the CMake targets named.
#   scripts/setup.sh [TARGET...]      (run.sh: gbmlab; test.sh: everything)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

packages=(
  build-essential cmake pkg-config  # compiler and build
  libeigen3-dev libgsl-dev libceres-dev  # linear algebra, roots/minimisers, least squares
  libcgal-dev  # grain polygons (dem/)
  libboost-dev  # Boost.Math's noncentral F and chi-square (the trials' power; CGAL needs it too)
  libfmt-dev libcli11-dev nlohmann-json3-dev libtomlplusplus-dev  # text, CLI, JSON, TOML configs
  openmpi-bin libopenmpi-dev  # ensembles across machines (mpirun)
  doctest-dev  # tests
  gnuplot-nox python3  # plots; the main job's index (scripts/main_index.py)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "gbmlab setup: installing missing Debian packages: ${missing[*]}"
  sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${missing[@]}"
else
  echo "gbmlab setup: all Debian packages present"
fi

jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
if [ $# -gt 0 ]; then
  cmake --build build -j "$jobs" --target "$@"
else
  cmake --build build -j "$jobs"
fi
