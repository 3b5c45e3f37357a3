#!/usr/bin/env bash
# The paper's Table 3 and failure envelopes from the virtual lab (about 100 min on 2 cores): the
# Table 1-2 micro-properties on the full 20 x 50 mm specimen, 3 seeds of intact marble (tension,
# UCS, biaxial 3.5-35 MPa) and of granulated marble (tension, UCS), one seed of granulated
# biaxial tests (3.5, 10, 35 MPa); then `gbmlab dem compare`, `hb fit` and `rockmass analyze` write
# reports/dem_marble/ (replaced). Runs go to RUNS_DIR (default runs/table3); every suite keeps
# its finished tests, so after an interruption the same command continues where it stopped.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
scripts/setup.sh
runs=${1:-runs/table3}
gbmlab=build/gbmlab
# The loading that made the committed reports/dem_marble/ (before adaptive loading was the default);
# drop it to rerun Table 3 with the default adaptive loading. The post-peak stop rule has been
# stricter since (5 records in a row), so a rerun can find a later peak where the old rule stopped early.
loading=(--loading fixed --platen-velocity-m-s 0.025)

$gbmlab dem suite --material data/dem/marble_intact.toml --sigma3-MPa 0,3.5,10,20,35 --tension --seeds 3 "${loading[@]}" \
  --out "$runs/intact" --force
# The granulated specimens are the intact ones: genesis and grains do not read the smooth-joint properties.
for seed in 1 2 3; do
  for dir in "$runs/granulated/seed$seed" "$runs/granulated_confined/seed$seed"; do
    [ "$seed" != 1 ] && [[ "$dir" == *confined* ]] && continue
    mkdir -p "$dir"
    [ -e "$dir/specimen" ] || cp -r "$runs/intact/seed$seed/specimen" "$dir/"
  done
done
$gbmlab dem suite --material data/dem/marble_granulated.toml --sigma3-MPa 0 --tension --seeds 3 "${loading[@]}" \
  --out "$runs/granulated" --force
for test in tension ucs; do
  [ -e "$runs/granulated_confined/seed1/$test" ] || cp -r "$runs/granulated/seed1/$test" "$runs/granulated_confined/seed1/"
done
$gbmlab dem suite --material data/dem/marble_granulated.toml --sigma3-MPa 0,3.5,10,35 --tension --seeds 1 "${loading[@]}" \
  --out "$runs/granulated_confined" --force
$gbmlab dem compare --intact "$runs/intact" --granulated "$runs/granulated" \
  --granulated-envelope "$runs/granulated_confined/triaxial.csv" --out reports/dem_marble --force
cp "$runs/intact/triaxial.csv" reports/dem_marble/triaxial_intact.csv
cp "$runs/granulated/triaxial.csv" reports/dem_marble/triaxial_granulated.csv
cp "$runs/granulated_confined/triaxial.csv" reports/dem_marble/triaxial_granulated_confined_seed1.csv
# The simulated tables are lab data to the rock-mass commands: the paper's Section-4 analysis,
# run on the virtual lab's intact and granulated marble.
$gbmlab hb fit reports/dem_marble/triaxial_intact.csv --tension exclude --json > reports/dem_marble/hb_fit_intact.json
$gbmlab rockmass analyze --intact reports/dem_marble/triaxial_intact.csv \
  --measured reports/dem_marble/triaxial_granulated_confined_seed1.csv --out reports/dem_marble/rockmass --force > /dev/null
echo "gbmlab table3: reports/dem_marble/ (table3.md, envelopes.png, crack pictures); runs in $runs/"
