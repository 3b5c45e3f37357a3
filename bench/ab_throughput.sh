#!/usr/bin/env bash
# Before/after throughput of two bench binaries, alternated on the same specimens so that the
# machine's drift hits both alike; medians of REPS rounds.
#   bench/ab_throughput.sh BENCH_A BENCH_B [REPS] [OUT_CSV] [WORK_DIR]
# The specimens are bench/run_dem_throughput.sh's (WORK_DIR/esys/runs/s{2k,10k,40k}.geo; run it once first).
set -euo pipefail
a=$1 b=$2 reps=${3:-5} out=${4:-/tmp/ab.csv} work=${5:-/tmp/gbmlab_bench}
cd "$work/esys"
: > "$out"
for rep in $(seq "$reps"); do
  for g in s2k s10k s40k; do
    "$a" "runs/$g.geo" --steps 2000 --threads 1,2 | tail -2 | sed "s/^/A,/" >> "$out"
    "$b" "runs/$g.geo" --steps 2000 --threads 1,2 | tail -2 | sed "s/^/B,/" >> "$out"
  done
done
python3 - "$out" <<'PY'
import sys, statistics as st
d = {}
for line in open(sys.argv[1]):
    r = line.strip().split(',')
    d.setdefault((r[1].split('/')[-1], r[7], r[0]), []).append(float(r[10]))
for g in ['s2k.geo', 's10k.geo', 's40k.geo']:
    for t in ['1', '2']:
        a, b = st.median(d[(g, t, 'A')]), st.median(d[(g, t, 'B')])
        print(f"{g} threads {t}: A {a / 1e6:.1f} M  B {b / 1e6:.1f} M  B/A {b / a:.2f}")
PY
