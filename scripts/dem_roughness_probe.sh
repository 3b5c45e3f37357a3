#!/usr/bin/env bash
# Can the DEM diagnosis tell rough boundaries from a higher friction when the asperities shear
# inside the tested range? The hidden-effect trials hide only i (sigma_T never reached: Patton's
# sliding branch, an apparent friction). Here FILES lab-like files per kind, each row its own
# specimen (its own seed from 3001 on, tested once, as in a lab), REPLICATES per row:
#   none, friction (phi_b = 62 deg), rough_sheared (i = 30 deg, sigma_T = 20 MPa);
# each diagnosed with `gbmlab diagnose --model dem-gbm` on a trial run's designs (model seeds 1-2,
# c_b refitted), copied from its runs/ folder (scripts/dem_trials.sh must have run): BASE as-given,
# 5 x 12 mm, runs/dem_trials/; BASE calibrated, 10 x 25 mm, runs/dem_trials_calibrated_10x25/.
# Tables -> reports/dem_diagnosis/roughness_probe/ (roughness_probe_calibrated_10x25/).
#   scripts/dem_roughness_probe.sh [FILES] [REPLICATES] [BASE]   (default 5, 3, as-given: ~10 min
#   on 2 cores; calibrated ~2-3 times that)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
files=${1:-5}
replicates=${2:-3}
case "${3:-as-given}" in
  as-given) material=data/dem/marble_granulated.toml; free=smooth_joint.c_b_Pa=1e5:5e7; size=5x12; trials=runs/dem_trials; tag= ;;
  calibrated) material=reports/calibration/granulated_35deg/calibrated.toml; free=smooth_joint.c_b_Pa=2e6:4e7; size=10x25
    trials=runs/dem_trials_calibrated_10x25; tag=_calibrated_10x25 ;;
  *) echo "scripts/dem_roughness_probe.sh: BASE is as-given or calibrated, not '$3'" >&2; exit 2 ;;
esac
[ -d "$trials/runs/null" ] || { echo "scripts/dem_roughness_probe.sh: run scripts/dem_trials.sh (BASE ${3:-as-given}) first" >&2; exit 2; }
runs=runs/dem_roughness_probe$tag
out=reports/dem_diagnosis/roughness_probe$tag
mkdir -p "$runs" "$out"
[ -d "$runs/model" ] || cp -r "$trials" "$runs/model"
base=(--material "$material" --set smooth_joint.phi_b_deg=35 --set particles.R_min_m=0.2e-3
      --set 'grains.diameters_m=[0.8e-3,1.6e-3]')
declare -A hidden=([none]="" [friction]="--set smooth_joint.phi_b_deg=62"
                   [rough_sheared]="--set smooth_joint.roughness.i_deg=30 --set smooth_joint.roughness.sigma_T_Pa=2e7")
tests=("tension 0" "ucs 0" "biaxial 3" "biaxial 10" "biaxial 20")
echo "kind,file,named,ranking" > "$out/probe.csv"
seed=3000
for kind in none friction rough_sheared; do
  for f in $(seq 1 "$files"); do
    csv=$runs/${kind}_$f.csv
    echo "test,sigma3_MPa,sigma1_MPa" > "$csv.part"
    jobs=()
    for t in "${tests[@]}"; do
      read -r test s3 <<< "$t"
      for r in $(seq 1 "$replicates"); do
        seed=$((seed + 1))
        dir=$runs/${kind}_$f/${test}_${s3}MPa_r$r
        extra=()
        [ "$test" = biaxial ] && extra=(--sigma3-MPa "$s3")
        [ -f "$dir/summary.json" ] || build/gbmlab dem test "${base[@]}" ${hidden[$kind]} --size-mm "$size" --seed "$seed" \
          --test "$test" "${extra[@]}" --threads 1 --no-plot --force --out "$dir" > /dev/null 2>> "$runs.log" &
        jobs+=("$test $s3 $dir")
        [ "$(jobs -rp | wc -l)" -lt 2 ] || wait -n
      done
    done
    wait
    for j in "${jobs[@]}"; do
      read -r test s3 dir <<< "$j"
      python3 -c "
import json, sys
s = json.load(open('$dir/summary.json'))
t = '$test'
print('tension,%r,0' % -s['peak_strength_MPa'] if t == 'tension' else ('ucs,0,%r' % s['sigma1_MPa'] if t == 'ucs' else 'triaxial,$s3,%r' % s['sigma1_MPa']))
" >> "$csv.part"
    done
    mv "$csv.part" "$csv"
    rm -rf "$runs/model/runs/confirm_final"
    build/gbmlab diagnose --model dem-gbm "${base[@]}" --free "$free" --size-mm "$size" --measured "$csv" \
      --out "$runs/model" --force --no-plot --json 2>> "$runs.log" > "$runs/${kind}_$f.json"
    python3 -c "
import json
d = json.load(open('$runs/${kind}_$f.json'))
rank = ' '.join('%s:%.3g' % (r['effect'], r['p_value']) for r in d['rounds'][0]['ranking']) if d.get('rounds') else ''
print('$kind,$f,%s,%s' % (d['effect'] or 'none', rank))
" >> "$out/probe.csv"
    tail -1 "$out/probe.csv"
  done
done
