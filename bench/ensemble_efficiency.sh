#!/usr/bin/env bash
# Parallel efficiency of the ensemble runner: the same suite (intact marble, UCS and biaxial
# 10 MPa, seeds 1-2: four tests on the same specimens) run as one test at a time on 2 threads and
# as two tests at a time on 1 thread each. Prints both wall times, the ratio, and whether the two
# triaxial.csv files are identical (they must be: results do not depend on the thread count).
#   bench/ensemble_efficiency.sh [SIZE_MM] [WORK_DIR]     (default 10x25, /tmp/gbmlab_ensemble)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
size=${1:-10x25} work=${2:-/tmp/gbmlab_ensemble}
gbmlab=$root/build/gbmlab
suite=(--material "$root/data/dem/marble_intact.toml" --size-mm "$size" --sigma3-MPa 0,10 --seeds 2 --no-plot --force)
rm -rf "$work" && mkdir -p "$work"
# The specimens first (genesis is not what is timed), copied into both runs.
for seed in 1 2; do
  "$gbmlab" dem specimen --material "$root/data/dem/marble_intact.toml" --size-mm "$size" --seed "$seed" \
    --out "$work/specimen$seed" > /dev/null 2>&1
  for run in serial ensemble; do mkdir -p "$work/$run/seed$seed" && cp -r "$work/specimen$seed" "$work/$run/seed$seed/specimen"; done
done
t0=$(date +%s.%N)
"$gbmlab" dem suite "${suite[@]}" --jobs 1 --threads 2 --out "$work/serial" > /dev/null 2>&1
t1=$(date +%s.%N)
"$gbmlab" dem suite "${suite[@]}" --jobs 2 --threads 1 --out "$work/ensemble" > /dev/null 2>&1
t2=$(date +%s.%N)
python3 - "$t0" "$t1" "$t2" <<'PY'
import sys
t0, t1, t2 = map(float, sys.argv[1:])
serial, ens = t1 - t0, t2 - t1
print(f"1 test at a time, 2 threads: {serial:.1f} s; 2 tests at a time, 1 thread each: {ens:.1f} s; speed-up {serial / ens:.2f}")
PY
if cmp -s <(grep -v '^#' "$work/serial/triaxial.csv") <(grep -v '^#' "$work/ensemble/triaxial.csv"); then
  echo "triaxial.csv: identical"
else
  echo "triaxial.csv: DIFFERENT"; exit 1
fi
