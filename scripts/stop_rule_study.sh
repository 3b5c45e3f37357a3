#!/usr/bin/env bash
# The post-peak stop rule's study (reports/stop_rule/): both marbles at 10 x 25 mm, seeds 1-3,
# tension, UCS, biaxial 3.5 and 35 MPa with the default adaptive loading (about 35 min on 2 cores),
# then the rule before (stop_strain_share 0) replayed on the same records. A rerun keeps the
# finished tests. RUNS_DIR: $1 (default runs/stop_study).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
runs=${1:-runs/stop_study}
for material in intact granulated; do
  build/gbmlab dem suite --material "data/dem/marble_$material.toml" --size-mm 10x25 --sigma3-MPa 0,3.5,35 --tension \
    --seeds 3 --no-plot --out "$runs/$material"
done
scripts/stop_rule_replay.py "$runs/intact" "$runs/granulated" > reports/stop_rule/replay.csv
