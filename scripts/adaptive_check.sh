#!/usr/bin/env bash
# Adaptive loading against the slow fixed rate (0.0125 m/s, the rate study's reference): both
# materials, tension, UCS and biaxial at 3.5 and 35 MPa, seeds 1-3, the same specimens.
#   scripts/adaptive_check.sh [SIZE_MM] [OUT]     (default 10x25, runs/adaptive_check)
# Writes OUT/<material>_<loading>/ suites and reports/adaptive_loading/comparison.{csv,md}.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
size=${1:-10x25}
out=${2:-runs/adaptive_check}
for material in intact granulated; do
  for loading in fixed adaptive; do
    build/gbmlab dem suite --material data/dem/marble_$material.toml --size-mm "$size" --sigma3-MPa 0,3.5,35 \
      --tension --seeds 3 --loading $loading --platen-velocity-m-s 0.0125 --no-plot \
      --out "$out/${material}_${loading}" --force > /dev/null
  done
done
python3 scripts/adaptive_compare.py "$out" "$size" reports/adaptive_loading
