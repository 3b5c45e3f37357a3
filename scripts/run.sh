#!/usr/bin/env bash
# The README's first command: set up, build, and run the main job, the whole chain of the design
# card on the shipped Wombeyan marble:
#   1. the lab data: the Section-4 analysis (Figure 12) and the discrepancy diagnosis -> reports/marble/
#   2. the virtual lab: suites of intact and granulated marble (tension, UCS, biaxial 3.5/10/20 MPa),
#      adaptive loading, the tests side by side on the cores (the granulated marble on the intact
#      specimens: genesis and grains do not read the grain-boundary properties)
#   3. Hoek-Brown fits of the simulated envelopes; Table 3 and the envelopes beside the lab data
#   4. the Section-4 analysis (Figure 12) and the diagnosis of the simulated pair
#   5. OUT/README.md, an index of every figure and table
#
#   scripts/run.sh          quick: 10 x 25 mm specimens, one seed (~10 min on 2 cores with the build) -> reports/main/
#   scripts/run.sh --full   the paper's 20 x 50 mm specimens, 3 seeds -> reports/main_full/
#
# Runs are kept in runs/main[_full]/: after an interruption the same command continues where it
# stopped; the report folders are replaced.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
scripts/setup.sh gbmlab  # the CLI only; scripts/test.sh builds the rest

size=10x25 seeds=1 out=reports/main runs=runs/main label="quick (10 x 25 mm, 1 seed)"
if [ "${1:-}" = "--full" ]; then
  size=20x50 seeds=3 out=reports/main_full runs=runs/main_full label="full size (20 x 50 mm, 3 seeds)"
elif [ -n "${1:-}" ]; then
  echo "usage: scripts/run.sh [--full]" >&2
  exit 2
fi
gbmlab=build/gbmlab
start=$(date +%s)
stage() { echo "gbmlab run: [$(( $(date +%s) - start )) s] $*"; }

stage "1/5 the lab data: Figure 12 and the diagnosis -> reports/marble/"
[ -e reports/marble/summary.json ] && stage "    replacing the previous report in reports/marble/"
$gbmlab report --out reports/marble --force > /dev/null
$gbmlab diagnose --model hb-gsi --intact data/lab/wombeyan_intact.csv \
  --measured data/lab/wombeyan_granulated.csv --out reports/marble/diagnosis --force > /dev/null

stage "2/5 the virtual lab, $label -> $runs/"
suite=(--size-mm "$size" --seeds "$seeds" --sigma3-MPa 0,3.5,10,20 --tension --loading adaptive --platen-velocity-m-s 0.0125)
$gbmlab dem suite --material data/dem/marble_intact.toml "${suite[@]}" --out "$runs/intact" --force > /dev/null
for seed in $(seq 1 "$seeds"); do
  mkdir -p "$runs/granulated/seed$seed"
  [ -e "$runs/granulated/seed$seed/specimen" ] || cp -r "$runs/intact/seed$seed/specimen" "$runs/granulated/seed$seed/"
done
$gbmlab dem suite --material data/dem/marble_granulated.toml "${suite[@]}" --out "$runs/granulated" --force > /dev/null

stage "3/5 Hoek-Brown fits, Table 3 and the envelopes -> $out/"
mkdir -p "$out"
$gbmlab dem compare --intact "$runs/intact" --granulated "$runs/granulated" --out "$out/table3" --force > /dev/null
cp "$runs/intact/triaxial.csv" "$out/triaxial_intact.csv"
cp "$runs/granulated/triaxial.csv" "$out/triaxial_granulated.csv"
$gbmlab hb fit "$out/triaxial_intact.csv" --tension exclude --json > "$out/hb_fit_intact.json"

stage "4/5 Figure 12 and the diagnosis of the simulated pair -> $out/"
$gbmlab rockmass analyze --intact "$out/triaxial_intact.csv" --measured "$out/triaxial_granulated.csv" \
  --out "$out/figure12" --force > /dev/null
$gbmlab diagnose --model hb-gsi --intact "$out/triaxial_intact.csv" --measured "$out/triaxial_granulated.csv" \
  --out "$out/diagnosis" --force > /dev/null

stage "5/5 the index -> $out/README.md"
python3 scripts/main_index.py "$out" "$label" "$(( $(date +%s) - start ))"
stage "done: $out/README.md (and reports/marble/ for the lab data)"
