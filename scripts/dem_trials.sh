#!/usr/bin/env bash
# Hidden-effect trials of the DEM diagnosis (issue 12): "measured" files made by the DEM with one
# catalogue effect on at a value the workflow is not told (seeds 1001+, which the model never
# uses), TRIALS per effect plus TRIALS with none, then the whole workflow on each; REPLICATES
# specimens per row of a trial file, as a lab tests them; MODEL_SEEDS seeds per design point;
# MODEL_SEED_SETS independent sets of them, trial t fitted by the model on set (t - 1) mod SETS
# (with one set every trial shares one draw of the model's packings).
#   scripts/dem_trials.sh [TRIALS] [SIZE_MM] [REPLICATES] [MODEL_SEEDS] [MODEL_SEED_SETS] [BASE] [SIGMA3_MPA] [EFFECTS]
#                         [HIDDEN] [HIDDEN_FRACTION]
#   (default 5, 5x12, 1, 2, 1, as-given, 0,3,10,20; ~15 min on 2 cores, about 3 min per extra 5 trials x replicate,
#   the designs' 3-6 min per new model seed, ~1.5 min per set for its 8 scatter seeds; at 10x25
#   about 8 times that)
# Coarse particles (R_min 0.2 mm) and 0.8/1.6 mm grains keep a test at seconds. BASE as-given: the
# granulated marble's TOML (boundaries c_b 0.5 MPa) with phi_b = 35 deg, c_b refitted in 0.1-50 MPa;
# BASE calibrated: the paper's step 3, the granulated marble calibrated on E, sigma_t and UCS at
# phi_b = 35 deg (reports/calibration/granulated_35deg/, c_b 10.6 MPa), c_b refitted in 2-40 MPa.
# Runs are kept in runs/dem_trials/ (runs/dem_trials_calibrated_SIZE/ for the calibrated base or
# another size; a rerun resumes); the confusion matrix -> reports/dem_diagnosis/trials/
# (trials_REPLICATES_replicates/ with more than one, ..._MODEL_SEEDS_seeds/ with other than 2 model
# seeds, ..._MODEL_SEED_SETS_seed_sets/ with more than one set; trials_calibrated_SIZE_... for BASE
# calibrated or another size; ..._sigma3_0_3_10_20_35 for other levels of SIGMA3_MPA, 0 the UCS;
# ..._EFFECTS for effects other than the default catalogue's, hidden and tried, e.g.
# boundary_closure,boundary_friction,boundary_damage, with runs in runs/dem_trials..._EFFECTS/).
# HIDDEN (e.g. boundary_friction, or none) runs the files of those truths only, and HIDDEN_FRACTION
# (LO,HI or one value) puts their hidden values there on the way from absent to the far bound
# (default 0.4,0.9): ..._hidden_HIDDEN_at_HIDDEN_FRACTION, on the same runs.
# A rerun with more levels keeps every finished test and runs only the new levels' tests.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
trials=${1:-5}
size=${2:-5x12}
replicates=${3:-1}
model_seeds=${4:-2}
seed_sets=${5:-1}
base=${6:-as-given}
sigma3=${7:-0,3,10,20}
effects=${8:-}
hidden=${9:-}
hidden_fraction=${10:-}
case "$base" in
  as-given) material=data/dem/marble_granulated.toml; free=smooth_joint.c_b_Pa=1e5:5e7; tag= ;;
  calibrated) material=reports/calibration/granulated_35deg/calibrated.toml; free=smooth_joint.c_b_Pa=2e6:4e7
    tag=_calibrated ;;
  *) echo "scripts/dem_trials.sh: BASE is as-given or calibrated, not '$base'" >&2; exit 2 ;;
esac
[ "$size" = 5x12 ] || tag=${tag}_$size
effect_args=()
if [ -n "$effects" ]; then effect_args=(--effects "$effects"); tag=${tag}_${effects//,/_}; fi
runs=runs/dem_trials$tag
out=reports/dem_diagnosis/trials$tag
[ "$replicates" = 1 ] || out=${out}_${replicates}_replicates
[ "$model_seeds" = 2 ] || out=${out}_${model_seeds}_seeds
[ "$seed_sets" = 1 ] || out=${out}_${seed_sets}_seed_sets
[ "$sigma3" = 0,3,10,20 ] || out=${out}_sigma3_${sigma3//,/_}
hidden_args=()
if [ -n "$hidden" ]; then hidden_args+=(--hidden "$hidden"); out=${out}_hidden_${hidden//,/_}; fi
if [ -n "$hidden_fraction" ]; then hidden_args+=(--hidden-fraction "$hidden_fraction"); out=${out}_at_${hidden_fraction//,/_}; fi
# Every confined level of SIGMA3_MPA is simulated (the model's default is at most 4).
levels=$(tr ',' '\n' <<< "$sigma3" | awk '$1 + 0 != 0' | wc -l)
mkdir -p "$out" "$runs"
start=$(date +%s)
build/gbmlab diagnose-trials --model dem-gbm --material "$material" \
  --set smooth_joint.phi_b_deg=35 --set particles.R_min_m=0.2e-3 --set 'grains.diameters_m=[0.8e-3,1.6e-3]' \
  --free "$free" --size-mm "$size" --seeds "$trials" --model-seeds "$model_seeds" \
  --sigma3-MPa "$sigma3" --max-confinements "$levels" --replicates "$replicates" --model-seed-sets "$seed_sets" \
  "${effect_args[@]}" "${hidden_args[@]}" --out "$runs" --force 2> "$runs.log" > /dev/null
cp "$runs/confusion.md" "$runs/trials.csv" "$out/"
echo "gbmlab dem trials: $base base, $trials per effect, $size mm, $replicates per row, $model_seeds model seeds x $seed_sets set(s), sigma3 $sigma3 MPa, $(( $(date +%s) - start )) s -> $out/"
