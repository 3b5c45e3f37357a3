#!/usr/bin/env bash
# Boundaries the heating left open (issue 12): the calibrated granulated marble
# (data/dem/marble_granulated_calibrated.toml) with half its grain boundaries unbonded
# (smooth_joint.damage_fraction), closed or open by an aperture (smooth_joint.aperture_m), with a
# higher c_b to bring the UCS back, and with the paper's higher friction; and PFC's large-strain
# joints. Small specimens, 2 seeds.
#   scripts/dem_opening_probe.sh [SIZE_MM] [SEEDS]   (default 10x25, 2 seeds: 11 variants x 10 tests, ~30 min on 2 cores)
# Runs are kept in runs/opening_SIZE/VARIANT/ (a rerun resumes); the table -> reports/dem_diagnosis/opening_SIZE/.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
size=${1:-10x25}
seeds=${2:-2}
runs=runs/opening_$size
start=$(date +%s)
suite() {
  local variant=$1; shift
  build/gbmlab dem suite --material data/dem/marble_granulated_calibrated.toml --size-mm "$size" --seeds "$seeds" \
    --sigma3-MPa 0,3.5,10,35 --tension --no-plot --force --out "$runs/$variant" "$@" 2> "$runs/$variant.log" > /dev/null
}
open50=(--set smooth_joint.damage_fraction=0.5)
mkdir -p "$runs"
suite base
suite dmg50 "${open50[@]}"
suite dmg50_g2um "${open50[@]}" --set smooth_joint.aperture_m=2e-6
suite dmg50_g8um "${open50[@]}" --set smooth_joint.aperture_m=8e-6
suite dmg50_g2um_cb25 "${open50[@]}" --set smooth_joint.aperture_m=2e-6 --set smooth_joint.c_b_Pa=25e6
suite dmg50_g2um_cb50 "${open50[@]}" --set smooth_joint.aperture_m=2e-6 --set smooth_joint.c_b_Pa=50e6
suite f75 --set smooth_joint.phi_b_deg=75
suite f55_dmg50_g2um --set smooth_joint.phi_b_deg=55 "${open50[@]}" --set smooth_joint.aperture_m=2e-6
suite f75_dmg50_g2um --set smooth_joint.phi_b_deg=75 "${open50[@]}" --set smooth_joint.aperture_m=2e-6
# PFC's large-strain smooth joints: an open unbonded boundary is deleted, its particles meet again as
# ordinary contacts (is this why the paper's PFC2D model had a UCS of 21.9 MPa at 75 deg?)
suite large --set smooth_joint.large_strain=true
suite f75_large --set smooth_joint.phi_b_deg=75 --set smooth_joint.large_strain=true
python3 scripts/dem_step4_table.py "$runs" data/lab/wombeyan_granulated.csv "reports/dem_diagnosis/opening_$size"
echo "gbmlab open boundaries: $size mm, $seeds seeds, $(( $(date +%s) - start )) s -> reports/dem_diagnosis/opening_$size/"
