#!/usr/bin/env bash
# The seed paper's step 4 automated (issue 12): the granulated marble calibrated on UCS and sigma_t
# with the paper's residual grain-boundary friction phi_b = 35 deg (reports/calibration/granulated_35deg/,
# shipped as data/dem/marble_granulated_calibrated.toml) against data/lab/wombeyan_granulated.csv.
#   scripts/dem_marble_diagnosis.sh [SIZE_MM] [EFFECTS]   (default 10x25, the calibration's size and
#   seeds, and boundary_roughness,boundary_friction; its boundary cohesion c_b refitted in every
#   model; tension, UCS, 4 of its confinements: 20 DEM points x 2 seeds x 6 tests, ~1 h on 2 cores,
#   and the material as given on 8 scatter seeds, ~15 min more)
#   scripts/dem_marble_diagnosis.sh closure [SIZE_MM] [LEVELS]   the boundaries the heating opened
#   (boundary_closure: open share, aperture, friction) against the paper's boundary_friction, with
#   sigma_b and c_b refitted (open boundaries carry no tension), on LEVELS of the file's 11
#   confinements (default all; at least 5: rows for the closure model's 5 parameters): 26 DEM points
#   x 2 seeds x (2 + LEVELS) tests, ~1 h on 2 cores at 5 levels, ~2 h at 11 (a rerun with more
#   levels runs only the new levels' tests)
#   scripts/dem_marble_diagnosis.sh closure-lab-sd PERCENT [SIZE_MM]   the same on all levels with
#   every lab row given sigma1_sd_MPa = PERCENT % of its strength (scripts/lab_with_sd.py; an
#   assumed scatter, not data: what the diagnosis says when the lab's own scatter replaces the
#   virtual specimen's), on the closure runs (kept: minutes) -> ..._closure_lab_sdPERCENT/
# Runs are kept in runs/dem_marble_SIZE[_closure]/ (a rerun resumes); the report, with the crack
# pictures of the base and the final model and their data -> reports/dem_diagnosis/marble_SIZE[_closure[_LEVELS_levels]]/.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
measured=data/lab/wombeyan_granulated.csv
lab_sd=
if [[ ${1:-} == closure-lab-sd ]]; then
  lab_sd=${2:?closure-lab-sd needs a PERCENT}
  set -- closure "${3:-10x25}" 11
fi
if [[ ${1:-} == closure ]]; then
  size=${2:-10x25}
  effects=boundary_closure,boundary_friction
  free=(--free smooth_joint.sigma_b_Pa=1e4:1e6 --free smooth_joint.c_b_Pa=2e6:4e7)
  levels=${3:-11}
  name=marble_${size}_closure
  report=$name
  [ "$levels" = 11 ] || report=${name}_${levels}_levels
else
  size=${1:-10x25}
  effects=${2:-boundary_roughness,boundary_friction}
  free=(--free smooth_joint.c_b_Pa=2e6:4e7)
  levels=4
  name=marble_$size
  report=$name
fi
runs=runs/dem_$name
[ -z "$lab_sd" ] || report=${name}_lab_sd$lab_sd
out=reports/dem_diagnosis/$report
mkdir -p "$out" "$(dirname "$runs")"
if [ -n "$lab_sd" ]; then
  measured=$out/measured.csv
  python3 scripts/lab_with_sd.py data/lab/wombeyan_granulated.csv "$lab_sd" "$measured"
fi
start=$(date +%s)
build/gbmlab diagnose --model dem-gbm --material reports/calibration/granulated_35deg/calibrated.toml \
  "${free[@]}" --measured "$measured" --effects "$effects" \
  --size-mm "$size" --seeds 2 --max-confinements "$levels" --out "$runs" --force 2> "$runs.log" > /dev/null
cp "$runs"/diagnosis.{md,json,png,gp} "$runs"/disagreement.csv "$runs"/cracks{.gp,_base.png,_final.png,_base.dat,_final.dat,_base_grains.dat,_final_grains.dat} "$out/"
echo "gbmlab dem marble diagnosis: $size mm, $effects, $(( $(date +%s) - start )) s -> $out/"
