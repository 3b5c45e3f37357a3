#!/usr/bin/env bash
# The seed paper's step 4 by hand (issue 12): the granulated marble calibrated on UCS and sigma_t with
# phi_b = 35 deg (data/dem/marble_granulated_calibrated.toml) against the lab's confined rows, and
# variants of its grain boundaries, in three sets:
#   step4    (default 20x50 mm, 3 seeds: 7 variants, 102 tests, ~2.5 h on 2 cores) the paper's fix
#            (phi_b = 75 deg), with it and the boundary cohesion lowered to bring the UCS back,
#            Patton's law instead (phi_r 35 + i 40 deg, no shear-off, no wear), the 75 deg in the
#            bonded strength only or in the unbonded sliding only, and the 75 deg with half the
#            boundaries left open by 2 um by the heating (smooth_joint.damage_fraction, aperture_m;
#            no tension test: with its open boundaries it carries none and runs to the strain limit);
#   opening  (default 10x25 mm, 2 seeds: 11 variants, 110 tests, ~30 min) half the boundaries
#            unbonded, closed or open by 2 or 8 um, with a higher c_b, with phi_b 55 or 75 deg, and
#            PFC's large-strain joints at 35 and 75 deg.
#   soft     (default 10x25 mm, 2 seeds: 9 variants, 90 tests, ~50 min) the boundaries at the
#            paper's softness: stiffness factor 0.015 with c_b 13 MPa holds UCS and sigma_t at E ~9 GPa
#            (the paper's GBM: 0.023 x inherited, E 8.5 GPa; reports/calibration/README.md), at phi_b
#            35 and 75 deg, with c_b lowered, at the factor 0.05 between, and with the grains' particle
#            friction at 0.25 and the paper's 0.5 (the grains not held: what caps the confined rows?).
#            The base is the step4 or opening set's runs of the same size when they are there (the
#            same material and specimens).
#   closure  (default 10x25 mm, 2 seeds: 5 variants, no tension test, ~10 min) the paper's 75 deg with
#            boundaries the heating left open by less than the opening set's 2 um (0.25-1 um), on half
#            or 80 % of them. These boundaries' kn is ~8e13 Pa/m, so a 2 um gap closes only at a joint
#            stress of ~160 MPa, and the opening set's open boundaries stayed open in its confined
#            tests; 0.25-1 um close at ~20-80 MPa, within the confined tests' stresses.
#   closure_walls, closure_membrane (default 20x50 mm, 2 seeds: 2 variants each, ~25 min each) the
#            closure set's choice at full size, sigma_b raised to hold sigma_t (open boundaries carry
#            none): between walls 80 and 75 % open by 1 um; under the membrane
#            (marble_granulated_calibrated_membrane.toml, --confinement membrane) half and 80 %. Their
#            base and 75 deg rows are kept in the reports' rows.csv (from the step4 runs and
#            reports/dem_diagnosis/step4_membrane_20x50/, the same specimens).
#   dilation (default 10x25 mm, 2 seeds: 6 variants, ~10 min) the smooth joint's dilation angle psi
#            with the sliding friction held at 35 deg (PFC's sj_da, shared/specs/rough-joint.md section 5:
#            roughness as interlock, which gains strength only where the dilation is resisted), at
#            psi 10, 20 and 40 deg, and at 40 deg with half or 80 % of the boundaries unbonded from the start.
# VARIANTS (comma-separated, optional) runs only those; a set run without its base takes the base
# rows of the step4 report of the same size.
#   scripts/dem_step4.sh [SET] [SIZE_MM] [SEEDS] [VARIANTS]
# GBMLAB names the binary (default build/gbmlab; a copy lets build/ be rebuilt during a long set).
# Runs are kept in runs/SET_SIZE/VARIANT/ (a rerun resumes and rewrites its suite tables); the table
# -> reports/dem_diagnosis/SET_SIZE/.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
set_name=${1:-step4}
case $set_name in
  step4) size=${2:-20x50}; seeds=${3:-3} ;;
  closure_walls|closure_membrane) size=${2:-20x50}; seeds=${3:-2} ;;
  opening|soft|dilation|closure) size=${2:-10x25}; seeds=${3:-2} ;;
  *) echo "scripts/dem_step4.sh: the set must be step4, opening, soft, dilation, closure, closure_walls or closure_membrane, got '$set_name'" >&2; exit 2 ;;
esac
runs=runs/${set_name}_$size
start=$(date +%s)
only=${4:-}
suite() {
  local variant=$1; shift
  [ -z "$only" ] || [[ ",$only," == *",$variant,"* ]] || return 0
  "${GBMLAB:-build/gbmlab}" dem suite --material "$material" --size-mm "$size" --seeds "$seeds" \
    --sigma3-MPa 0,3.5,10,35 --no-plot --force --out "$runs/$variant" "$@" 2> "$runs/$variant.log" > /dev/null
}
# The base of a set that has none of its own: another set's runs of the same size (the same material
# and specimens), else run here.
base_from() {
  for other in "$@"; do
    if [ ! -e "$runs/base" ] && [ -d "runs/${other}_$size/base" ]; then ln -s "$PWD/runs/${other}_$size/base" "$runs/base"; fi
  done
  [ -e "$runs/base" ] || suite base --tension
}
material=data/dem/marble_granulated_calibrated.toml
open50=(--set smooth_joint.damage_fraction=0.5)
open_at_75() {  # open_at_75 PERCENT SHARE GAP_UM SIGMA_B_PA [SUITE ARGS...]: 75 deg, SHARE of the boundaries open by GAP
  local percent=$1 share=$2 gap=$3 sigma_b=$4; shift 4
  suite "f75_dmg${percent}_g${gap}um_sb$((sigma_b / 1000))" --tension --set smooth_joint.phi_b_deg=75 \
    --set "smooth_joint.damage_fraction=$share" --set "smooth_joint.aperture_m=${gap}e-6" --set "smooth_joint.sigma_b_Pa=$sigma_b" "$@"
}
mkdir -p "$runs"
if [ "$set_name" = step4 ]; then
  suite base --tension
  suite friction75 --tension --set smooth_joint.phi_b_deg=75
  suite friction75_cb3 --tension --set smooth_joint.phi_b_deg=75 --set smooth_joint.c_b_Pa=3e6
  suite patton40 --tension --set smooth_joint.roughness.i_deg=40
  suite bond75_mu35 --tension --set smooth_joint.phi_b_deg=75 --set smooth_joint.mu=0.7002075382
  suite slide75 --tension --set smooth_joint.mu=3.7320508076
  # --stop-strain-share 1: closing its open boundaries, one test (seed 2, 10 MPa) dipped 10 % at a
  # deviator of 2.4 MPa and 7e-5 strain and the default 0.2 share stopped it there; a genuine peak is
  # the same bits with any share (the share only sets how long the test goes on past it).
  suite f75_open50_g2um --stop-strain-share 1 --set smooth_joint.phi_b_deg=75 "${open50[@]}" \
    --set smooth_joint.aperture_m=2e-6
elif [ "$set_name" = dilation ]; then
  base_from step4 opening soft
  for psi in 10 20 40; do suite "psi$psi" --tension --set "smooth_joint.psi_deg=$psi"; done
  # with boundaries unbonded from the start, more of them slide (and dilate) before the peak
  suite dmg50_psi40 --tension "${open50[@]}" --set smooth_joint.psi_deg=40
  suite dmg80_psi40 --tension --set smooth_joint.damage_fraction=0.8 --set smooth_joint.psi_deg=40
elif [ "$set_name" = closure ]; then
  base_from opening dilation
  for open in 50 80; do
    for gap in 0.25 0.5 1; do
      [ "$open" = 80 ] && [ "$gap" = 0.25 ] && continue
      suite "f75_dmg${open}_g${gap}um" --stop-strain-share 1 --set smooth_joint.phi_b_deg=75 \
        --set "smooth_joint.damage_fraction=0.$open" --set "smooth_joint.aperture_m=${gap}e-6"
    done
  done
elif [ "$set_name" = closure_walls ]; then
  open_at_75 80 0.8 1 165000
  open_at_75 75 0.75 1 165000
elif [ "$set_name" = closure_membrane ]; then
  material=data/dem/marble_granulated_calibrated_membrane.toml
  open_at_75 50 0.5 1 64000 --confinement membrane
  open_at_75 80 0.8 1 100000 --confinement membrane
  # larger gaps stay open at sigma3 = 3.5 MPa, where 1 um overshoots, and close at 35 MPa
  open_at_75 80 0.8 1.5 165000 --confinement membrane
elif [ "$set_name" = soft ]; then
  base_from step4 opening
  soft=(--set smooth_joint.stiffness_factor=0.015 --set smooth_joint.c_b_Pa=13e6)
  suite soft35 --tension "${soft[@]}"
  suite soft75 --tension "${soft[@]}" --set smooth_joint.phi_b_deg=75
  suite soft75_cb3 --tension "${soft[@]}" --set smooth_joint.phi_b_deg=75 --set smooth_joint.c_b_Pa=3e6
  # between the two: factor 0.05 (E ~21 GPa with UCS and sigma_t held at the base's c_b)
  suite mid35 --tension --set smooth_joint.stiffness_factor=0.05
  suite mid75 --tension --set smooth_joint.stiffness_factor=0.05 --set smooth_joint.phi_b_deg=75
  suite soft35_mu025 --tension "${soft[@]}" --set contacts.mu=0.25
  suite soft75_mu025 --tension "${soft[@]}" --set smooth_joint.phi_b_deg=75 --set contacts.mu=0.25
  suite soft35_mu05 --tension "${soft[@]}" --set contacts.mu=0.5
  suite soft75_mu05 --tension "${soft[@]}" --set smooth_joint.phi_b_deg=75 --set contacts.mu=0.5
else
  suite base --tension
  suite dmg50 --tension "${open50[@]}"
  suite dmg50_g2um --tension "${open50[@]}" --set smooth_joint.aperture_m=2e-6
  suite dmg50_g8um --tension "${open50[@]}" --set smooth_joint.aperture_m=8e-6
  suite dmg50_g2um_cb25 --tension "${open50[@]}" --set smooth_joint.aperture_m=2e-6 --set smooth_joint.c_b_Pa=25e6
  suite dmg50_g2um_cb50 --tension "${open50[@]}" --set smooth_joint.aperture_m=2e-6 --set smooth_joint.c_b_Pa=50e6
  suite f75 --tension --set smooth_joint.phi_b_deg=75
  suite f55_dmg50_g2um --tension --set smooth_joint.phi_b_deg=55 "${open50[@]}" --set smooth_joint.aperture_m=2e-6
  suite f75_dmg50_g2um --tension --set smooth_joint.phi_b_deg=75 "${open50[@]}" --set smooth_joint.aperture_m=2e-6
  # PFC's large-strain smooth joints: an open unbonded boundary is deleted, its particles meet again
  # as ordinary contacts (is this why the paper's PFC2D model had a UCS of 21.9 MPa at 75 deg?)
  suite large --tension --set smooth_joint.large_strain=true
  suite f75_large --tension --set smooth_joint.phi_b_deg=75 --set smooth_joint.large_strain=true
fi
python3 scripts/dem_step4_table.py "$runs" data/lab/wombeyan_granulated.csv "reports/dem_diagnosis/${set_name}_$size"
echo "gbmlab step 4 by hand, $set_name: $size mm, $seeds seeds, $(( $(date +%s) - start )) s -> reports/dem_diagnosis/${set_name}_$size/"
