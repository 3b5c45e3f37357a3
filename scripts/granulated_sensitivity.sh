#!/usr/bin/env bash
# Why the granulated UCS differs from the paper's: the conventions, one at a time (about 30 min on
# 2 cores). Granulated UCS on one 10 x 25 mm specimen with one material key changed per run, then
# the one that matters (grains in equal areas, not equal numbers) on the full-size Table 3
# (3 seeds, intact and granulated, tension and UCS) -> reports/dem_marble/grains_by_area/.
# Runs go to RUNS_DIR (default runs/sensitivity); suites keep finished tests on a rerun.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
scripts/setup.sh
runs=${1:-runs/sensitivity}
gbmlab=build/gbmlab
granulated=data/dem/marble_granulated.toml

ucs() {  # ucs NAME SPECIMEN [--set KEY=VALUE]
  local name=$1 specimen=$2
  shift 2
  [ -e "$runs/$name/summary.json" ] ||
    $gbmlab dem test --material $granulated "$@" --test ucs --specimen "$specimen" --out "$runs/$name" --no-plot > /dev/null
  echo "$name: $(grep -o '"sigma1_MPa": [0-9.]*' "$runs/$name/summary.json")"
}
[ -e "$runs/spec/specimen.json" ] ||
  $gbmlab dem specimen --material $granulated --size-mm 10x25 --seed 1 --out "$runs/spec" --no-plot > /dev/null
[ -e "$runs/spec_area/specimen.json" ] ||
  $gbmlab dem specimen --material $granulated --set 'grains.split="area"' --size-mm 10x25 --seed 1 \
    --out "$runs/spec_area" --no-plot > /dev/null
ucs base "$runs/spec"
ucs pfc5 "$runs/spec" --set 'contacts.stiffness_convention="pfc5"'
ucs bond_shear_constant "$runs/spec" --set 'smooth_joint.bond_shear="constant"'
for phi in 65 55 35; do ucs "phi_b_$phi" "$runs/spec" --set "smooth_joint.phi_b_deg=$phi"; done
ucs split_area "$runs/spec_area" --set 'grains.split="area"'

$gbmlab dem suite --material data/dem/marble_intact.toml --set 'grains.split="area"' --sigma3-MPa 0 --tension \
  --seeds 3 --out "$runs/area/intact" --force
for seed in 1 2 3; do  # the same specimens: genesis and grains do not read the smooth-joint keys
  mkdir -p "$runs/area/granulated/seed$seed"
  [ -e "$runs/area/granulated/seed$seed/specimen" ] || cp -r "$runs/area/intact/seed$seed/specimen" "$runs/area/granulated/seed$seed/"
done
$gbmlab dem suite --material $granulated --set 'grains.split="area"' --sigma3-MPa 0 --tension --seeds 3 \
  --out "$runs/area/granulated" --force
$gbmlab dem compare --intact "$runs/area/intact" --granulated "$runs/area/granulated" \
  --out reports/dem_marble/grains_by_area --force
