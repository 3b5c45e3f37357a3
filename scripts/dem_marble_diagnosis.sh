#!/usr/bin/env bash
# The seed paper's step 4 automated (issue 12): the granulated marble with the paper's residual
# grain-boundary friction phi_b = 35 deg, its boundary strengths (sigma_b, c_b) refitted in every
# model, against data/lab/wombeyan_granulated.csv (tension, UCS, 4 of its confinements); the
# boundary mechanisms of the catalogue as candidates (roughness, apparent friction, damage).
#   scripts/dem_marble_diagnosis.sh [SIZE_MM] [EFFECTS]   (default 6x15 and three effects; measured:
#   5x12 with roughness and friction, 43 min on 2 cores; 6x15 with three is about twice that)
# Runs are kept in runs/dem_marble_diagnosis/ (a rerun resumes); the report -> reports/dem_diagnosis/marble/.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
size=${1:-6x15}
effects=${2:-boundary_roughness,boundary_friction,boundary_damage}
runs=runs/dem_marble_diagnosis
out=reports/dem_diagnosis/marble
mkdir -p "$out" "$runs"
start=$(date +%s)
build/gbmlab diagnose --model dem-gbm --material data/dem/marble_granulated.toml --set smooth_joint.phi_b_deg=35 \
  --measured data/lab/wombeyan_granulated.csv --effects "$effects" --size-mm "$size" --seeds 2 --max-confinements 4 \
  --out "$runs" --force 2> "$runs.log" > /dev/null
cp "$runs"/diagnosis.{md,json,png} "$runs"/disagreement.csv "$runs"/diagnosis.gp "$out/"
echo "gbmlab dem marble diagnosis: $size mm, $effects, $(( $(date +%s) - start )) s -> $out/"
