#!/usr/bin/env bash
# The seed paper's step 4 automated (issue 12): the granulated marble calibrated on UCS and sigma_t
# with the paper's residual grain-boundary friction phi_b = 35 deg (reports/calibration/granulated_35deg/,
# shipped as data/dem/marble_granulated_calibrated.toml), its boundary cohesion c_b refitted in every
# model, against data/lab/wombeyan_granulated.csv (tension, UCS, 4 of its confinements); candidates:
# the rough-boundary law and the paper's apparent friction.
#   scripts/dem_marble_diagnosis.sh [SIZE_MM] [EFFECTS]   (default 10x25, the calibration's size and
#   seeds, and boundary_roughness,boundary_friction: 20 DEM points x 2 seeds x 6 tests, ~1 h on 2 cores,
#   and the material as given on 8 scatter seeds, ~15 min more)
# Runs are kept in runs/dem_marble_SIZE/ (a rerun resumes); the report, with the crack pictures of
# the base and the final model and their data -> reports/dem_diagnosis/marble_SIZE/.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
size=${1:-10x25}
effects=${2:-boundary_roughness,boundary_friction}
runs=runs/dem_marble_$size
out=reports/dem_diagnosis/marble_$size
mkdir -p "$out" "$(dirname "$runs")"
start=$(date +%s)
build/gbmlab diagnose --model dem-gbm --material reports/calibration/granulated_35deg/calibrated.toml \
  --free smooth_joint.c_b_Pa=2e6:4e7 --measured data/lab/wombeyan_granulated.csv --effects "$effects" \
  --size-mm "$size" --seeds 2 --max-confinements 4 --out "$runs" --force 2> "$runs.log" > /dev/null
cp "$runs"/diagnosis.{md,json,png,gp} "$runs"/disagreement.csv "$runs"/cracks{.gp,_base.png,_final.png,_base.dat,_final.dat,_base_grains.dat,_final_grains.dat} "$out/"
echo "gbmlab dem marble diagnosis: $size mm, $effects, $(( $(date +%s) - start )) s -> $out/"
