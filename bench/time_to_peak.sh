#!/usr/bin/env bash
# Time to the UCS peak of the same packing, gbmlab against ESyS-Particle, in one run:
# shared/peers/esys/fulltest.sh's loading (platens closing by 2e-8 of the height per step,
# 500-step ramp, force read every 1000 steps, the run ends below 0.7 of the peak) on pack2d.py's
# packing, both cores each.
#   bench/time_to_peak.sh [GEO=s10k] [WORK_DIR=/tmp/gbmlab_bench]
#   C_IN=20 C_GB=6 STRENGTH=1 bench/time_to_peak.sh    (the defaults)
# The peer's bonds (BrittleBeam, cohesion C_IN inside grains and C_GB on boundaries [MPa]) as
# shipped (100/30) reach no peak within 0.8 % strain (shared/peers/RESULTS.md); at a fifth of that
# (20/6) the s2k packing peaks at 0.83 %. gbmlab keeps the bench's Table 1-2 strengths (times
# STRENGTH); E = 20 GPa in both. The laws differ (a BrittleBeam is not a parallel bond), so the
# peaks differ; what is compared is the wall time each code needs to reach its own peak, and its
# steps.
# Needs: build/gbmlab_dem_bench, esys-particle, python3-numpy, python3-scipy.
# Writes WORK_DIR/time_to_peak.csv (gbmlab) and WORK_DIR/esys/runs/full_GEO.out (ESyS's RESULT).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
geo=${1:-s10k}
work=${2:-/tmp/gbmlab_bench}
peers=$root/../shared/peers
mkdir -p "$work"
[ -d "$work/esys" ] || cp -r "$peers/esys" "$work/"
cd "$work/esys" && mkdir -p runs
case $geo in
  s2k) size=(10 25) ;;
  s10k) size=(20 50) ;;
  *) echo "time_to_peak.sh: GEO must be s2k or s10k" >&2; exit 2 ;;
esac
[ -f "runs/$geo.geo" ] || RELAX_ITERS=3000 BOND_TOL=0.02 /usr/bin/python3 pack2d.py "${size[@]}" 0.12 0.2 2.0 "runs/$geo.geo" 1 0.80

out=$work/time_to_peak.csv
/usr/bin/time -f "gbmlab wall %e s" "$root/build/gbmlab_dem_bench" "runs/$geo.geo" --to-peak --E-GPa 20 \
  --strength-factor "${STRENGTH:-1}" --threads 2 | tee "$out"

# fulltest.sh with the strengths passed through (it forwards a fixed list of variables to mpirun).
sed 's/-x MINSTEPS/-x MINSTEPS -x C_IN -x C_GB/' fulltest.sh > fulltest_strength.sh
chmod +x fulltest_strength.sh
/usr/bin/time -f "esys wall %e s" env C_IN="${C_IN:-20}" C_GB="${C_GB:-6}" MINSTEPS="${MINSTEPS:-100000}" \
  ./fulltest_strength.sh "$geo" 2 "${MAX_STEPS:-600000}"
# ESyS's peak: the largest mean platen force in its log and the step it came at; its wall time to
# the peak is its run time in proportion (the driver logs no clock).
python3 - "runs/full_$geo.csv" "runs/full_$geo.out" <<'EOF'
import csv, re, sys
rows = list(csv.DictReader(open(sys.argv[1])))
peak = max(rows, key=lambda r: float(r["stress_2d(F/W)"]))
result = next(l for l in open(sys.argv[2]) if l.startswith("RESULT"))
steps, run_s = int(re.search(r"steps=(\d+)", result).group(1)), float(re.search(r"run_s=([\d.]+)", result).group(1))
print(f"esys: peak at step {peak['step']} of {steps}, axial strain {float(peak['axial_strain']):.4g}, "
      f"F/W {float(peak['stress_2d(F/W)']):.4g} N/mm; {run_s:.0f} s in all, "
      f"~{run_s * int(peak['step']) / steps:.0f} s to the peak")
EOF
