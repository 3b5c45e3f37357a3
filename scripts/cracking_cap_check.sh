#!/usr/bin/env bash
# The adaptive loading with a cracking cap (--cracking-factor 2: at most 0.025 m/s once the
# specimen has cracked) on the specimens of scripts/adaptive_check.sh (10 x 25 mm, seeds 1-3, both
# materials, tension, UCS, biaxial 3.5 and 35 MPa), against the fixed 0.0125 m/s and the uncapped
# adaptive peaks that script committed in reports/adaptive_loading/comparison.csv.
#   scripts/cracking_cap_check.sh [OUT]     (default runs/adaptive_check)
# Writes OUT/<material>_capped/ suites and reports/adaptive_loading/cracking_cap.{csv,md}.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
out=${1:-runs/adaptive_check}
for material in intact granulated; do
  build/gbmlab dem suite --material data/dem/marble_$material.toml --size-mm 10x25 --sigma3-MPa 0,3.5,35 \
    --tension --seeds 3 --loading adaptive --cracking-factor 2 --platen-velocity-m-s 0.0125 --no-plot \
    --out "$out/${material}_capped" --force > /dev/null
done
python3 scripts/cracking_cap_compare.py "$out" reports/adaptive_loading
