#!/usr/bin/env bash
# The paper's Table 3 and failure envelopes from the virtual lab: the Table 1-2 micro-properties
# on the full 20 x 50 mm specimen, 3 seeds of intact marble (tension, UCS, biaxial 3.5-35 MPa) and
# of granulated marble (tension, UCS), one seed of granulated biaxial tests (3.5, 10, 35 MPa);
# then `gbmlab dem compare`, `hb fit` and `rockmass analyze` write the report folder (replaced),
# with timing.md: every phase's and every test's wall time. After the geneses the intact and the
# granulated suites run side by side, one test at a time each.
#
#   scripts/table3.sh [RUNS_DIR]            adaptive loading, capped at 0.025 m/s once cracked -> reports/dem_marble_adaptive/
#   LOADING=uncapped scripts/table3.sh [DIR]  the lab's default adaptive loading (no cap) -> reports/dem_marble_uncapped/
#   LOADING=fast scripts/table3.sh [DIR]    uncapped, and the timestep at 1.2 x its critical estimate -> reports/dem_marble_fast/
#   LOADING=fixed scripts/table3.sh [DIR]   platens at 0.025 m/s, as reports/dem_marble/ was made
#   LOADING=slow scripts/table3.sh [DIR]    the reference: compression at a fixed 0.0125 m/s, tension
#                                           quasi-static (the lab's default) -> reports/dem_marble_slow/
#
# Runs go to RUNS_DIR (default runs/table3, runs/table3_uncapped, _fast, _fixed, _slow); every suite keeps its finished
# tests, so after an interruption the same command continues where it stopped.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
scripts/setup.sh
gbmlab=build/gbmlab
tension=(--tension)
case "${LOADING:-adaptive}" in
  # The cracking cap: intact peaks closer to the slow fixed rate (bench/RESULTS.md).
  adaptive) loading=(--cracking-factor 2); runs=${1:-runs/table3}; report=reports/dem_marble_adaptive ;;
  # Screening speeds: fewer steps for peaks ~1-3 % high (bench/RESULTS.md, the cap and dt sections).
  uncapped) loading=(); runs=${1:-runs/table3_uncapped}; report=reports/dem_marble_uncapped ;;
  fast) loading=(--dt-safety 1.2); runs=${1:-runs/table3_fast}; report=reports/dem_marble_fast ;;
  # The loading that made the committed reports/dem_marble/ (before adaptive loading was the
  # default). The post-peak stop rule has been stricter since (5 records in a row, and 20 % of the
  # peak strain past it), so a rerun can find a later peak where the old rule stopped early.
  fixed) loading=(--loading fixed --platen-velocity-m-s 0.025); runs=${1:-runs/table3_fixed}; report=reports/dem_marble ;;
  # The slow fixed rate every loading is held to. A tension test at 0.0125 m/s peaks within 0.6
  # (granulated) to 11 (intact) wave transits, so its tension tests run on their own at the lab's
  # default, which reruns them at the speed of 60 transits (bench/RESULTS.md).
  slow) loading=(--loading fixed --platen-velocity-m-s 0.0125); tension=(); runs=${1:-runs/table3_slow}; report=reports/dem_marble_slow ;;
  *) echo "table3.sh: LOADING must be adaptive, uncapped, fast, fixed or slow" >&2; exit 2 ;;
esac
mkdir -p "$runs"
phases="$runs/phases.tsv"
: > "$phases"
phase() {  # phase NAME COMMAND...: runs it and notes its wall time and its start (s from the script's)
  local name=$1 t0=$SECONDS
  shift
  "$@"
  printf '%s\t%s\t%s\n' "$name" $((SECONDS - t0)) "$t0" >> "$phases"
}
# tests MATERIAL SIGMA3_LIST SEEDS OUT: a suite, its tension tests with it (the slow table: before
# it, one by one at the lab's default loading; each kept once finished, as the suite keeps its own).
tests() {
  local material=$1 sigma3=$2 seeds=$3 out=$4 seed
  for seed in $(seq "$seeds"); do
    [ ${#tension[@]} = 0 ] && [ ! -e "$out/seed$seed/tension/summary.json" ] || continue
    $gbmlab dem test --material "$material" --specimen "$out/seed$seed/specimen" --test tension --threads 1 \
      --out "$out/seed$seed/tension" --force > /dev/null
  done
  $gbmlab dem suite "${loading[@]}" --jobs 1 --force --material "$material" --sigma3-MPa "$sigma3" "${tension[@]}" \
    --seeds "$seeds" --out "$out"
}

# Genesis first, two seeds at a time. The granulated specimens are the intact ones: genesis and
# grains do not read the smooth-joint properties.
genesis() {
  local dir="$runs/intact/seed$1/specimen"
  [ -e "$dir/specimen.json" ] ||
    $gbmlab dem specimen --material data/dem/marble_intact.toml --seed "$1" --threads 1 --no-plot --out "$dir" --force > /dev/null
}
geneses() {
  genesis 1 & local one=$!
  genesis 2
  wait $one
  genesis 3
}
phase "genesis, seeds 1-3" geneses

# Then two streams side by side, a test at a time each, so that neither suite's last tests leave a
# core idle for long: the intact suite, and the granulated ones.
intact() {
  phase "intact: tension, UCS, biaxial 3.5-35 MPa, 3 seeds" tests data/dem/marble_intact.toml 0,3.5,10,20,35 3 "$runs/intact"
}
granulated() {
  for seed in 1 2 3; do
    for dir in "$runs/granulated/seed$seed" "$runs/granulated_confined/seed$seed"; do
      [ "$seed" != 1 ] && [[ "$dir" == *confined* ]] && continue
      mkdir -p "$dir"
      [ -e "$dir/specimen" ] || cp -r "$runs/intact/seed$seed/specimen" "$dir/"
    done
  done
  # The confined suite first (its seed-1 tension and UCS are the 3-seed suite's), so the two
  # streams end closer together.
  phase "granulated: tension, UCS, biaxial 3.5, 10, 35 MPa, seed 1" \
    tests data/dem/marble_granulated.toml 0,3.5,10,35 1 "$runs/granulated_confined"
  for test in tension ucs; do
    [ -e "$runs/granulated/seed1/$test" ] || [ ! -e "$runs/granulated_confined/seed1/$test" ] || cp -r "$runs/granulated_confined/seed1/$test" "$runs/granulated/seed1/"
  done
  phase "granulated: tension, UCS, seeds 2-3" \
    tests data/dem/marble_granulated.toml 0 3 "$runs/granulated"
}
{ intact 2>&1 | sed -u 's/^/[intact] /'; } &
intact_pid=$!
{ granulated 2>&1 | sed -u 's/^/[granulated] /'; } &
granulated_pid=$!
status=0
wait $intact_pid || status=$?
wait $granulated_pid || status=$?
[ $status = 0 ] || { echo "table3.sh: a suite failed (exit $status); rerun the same command to continue" >&2; exit $status; }
$gbmlab dem compare --intact "$runs/intact" --granulated "$runs/granulated" \
  --granulated-envelope "$runs/granulated_confined/triaxial.csv" --out "$report" --force
cp "$runs/intact/triaxial.csv" "$report"/triaxial_intact.csv
cp "$runs/granulated/triaxial.csv" "$report"/triaxial_granulated.csv
cp "$runs/granulated_confined/triaxial.csv" "$report"/triaxial_granulated_confined_seed1.csv
# The simulated tables are lab data to the rock-mass commands: the paper's Section-4 analysis,
# run on the virtual lab's intact and granulated marble.
$gbmlab hb fit "$report"/triaxial_intact.csv --tension exclude --json > "$report"/hb_fit_intact.json
$gbmlab rockmass analyze --intact "$report"/triaxial_intact.csv \
  --measured "$report"/triaxial_granulated_confined_seed1.csv --out "$report"/rockmass --force > /dev/null
scripts/lab_timing.py "$phases" "$runs/intact" "$runs/granulated" "$runs/granulated_confined" > "$report/timing.md"
echo "gbmlab table3: $report/ (table3.md, envelopes.png, crack pictures, timing.md); runs in $runs/"
