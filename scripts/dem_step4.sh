#!/usr/bin/env bash
# The seed paper's step 4 by hand at its size (issue 12): the granulated marble calibrated on UCS and
# sigma_t with phi_b = 35 deg (data/dem/marble_granulated_calibrated.toml) against the lab's confined
# rows, then with the paper's fix (phi_b = 75 deg), with it and the boundary cohesion lowered to
# bring the UCS back, and with Patton's law instead (phi_r 35 + i 40 deg, no shear-off, no wear);
# then the 75 deg in the bonded strength only or in the unbonded sliding only, and the 75 deg with
# half the boundaries left open by 2 um by the heating (smooth_joint.damage_fraction, aperture_m;
# no tension test: with its open boundaries it carries none and runs to the strain limit).
#   scripts/dem_step4.sh [SIZE_MM] [SEEDS]   (default 20x50, 3 seeds: 7 variants, 102 tests, ~2.5 h on 2 cores)
# Runs are kept in runs/step4_SIZE/VARIANT/ (a rerun resumes and rewrites its suite tables); the table -> reports/dem_diagnosis/step4_SIZE/.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
size=${1:-20x50}
seeds=${2:-3}
runs=runs/step4_$size
start=$(date +%s)
suite() {
  local variant=$1; shift
  build/gbmlab dem suite --material data/dem/marble_granulated_calibrated.toml --size-mm "$size" --seeds "$seeds" \
    --sigma3-MPa 0,3.5,10,35 --no-plot --force --out "$runs/$variant" "$@" 2> "$runs/$variant.log" > /dev/null
}
mkdir -p "$runs"
suite base --tension
suite friction75 --tension --set smooth_joint.phi_b_deg=75
suite friction75_cb3 --tension --set smooth_joint.phi_b_deg=75 --set smooth_joint.c_b_Pa=3e6
suite patton40 --tension --set smooth_joint.roughness.i_deg=40
suite bond75_mu35 --tension --set smooth_joint.phi_b_deg=75 --set smooth_joint.mu=0.7002075382
suite slide75 --tension --set smooth_joint.mu=3.7320508076
# --stop-strain-share 1: closing its open boundaries, one test (seed 2, 10 MPa) dipped 10 % at a
# deviator of 2.4 MPa and 7e-5 strain and the default 0.2 share stopped it there; a genuine peak is
# the same bits with any share (the share only sets how long the test goes on past it).
suite f75_open50_g2um --stop-strain-share 1 --set smooth_joint.phi_b_deg=75 --set smooth_joint.damage_fraction=0.5 \
  --set smooth_joint.aperture_m=2e-6
python3 scripts/dem_step4_table.py "$runs" data/lab/wombeyan_granulated.csv "reports/dem_diagnosis/step4_$size"
echo "gbmlab step 4 by hand: $size mm, $seeds seeds, $(( $(date +%s) - start )) s -> reports/dem_diagnosis/step4_$size/"
