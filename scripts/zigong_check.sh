#!/usr/bin/env bash
# The real-data check of the sigma2 effect: the Zigong sandstone (data/lab/zigong_sandstone.csv),
# its 21 conventional rows as the intact rock and its 20 true-triaxial rows as the measured data,
# then the conventional rows split in two halves, each diagnosed against the other.
# Writes reports/zigong/ (replaced).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
out=reports/zigong
mkdir -p "$out"
src=data/lab/zigong_sandstone.csv
split() {  # FILTER -> CSV on stdout (sigma3, sigma1, sigma2 of the rows whose `conventional` flag matches)
  grep '^#' "$src"
  echo "# split by scripts/zigong_check.sh: $1"
  echo "sigma3_MPa,sigma1_MPa,sigma2_MPa"
  grep -v '^#' "$src" | tail -n +2 | awk -F, -v want="$2" -v half="$3" '$4 == want { n++; if (half == 0 || n % 2 == half % 2) print $1 "," $2 "," $3 }'
}
split "conventional rows" 1 0 > "$out/conventional.csv"
split "true-triaxial rows" 0 0 > "$out/true_triaxial.csv"
split "conventional rows, odd" 1 1 > "$out/conventional_half_a.csv"
split "conventional rows, even" 1 2 > "$out/conventional_half_b.csv"
build/gbmlab hb fit "$src" --criterion zhang-zhu --json > "$out/hb_fit_zhang_zhu.json"
build/gbmlab hb fit "$src" --json > "$out/hb_fit_conventional.json"
build/gbmlab diagnose --intact "$out/conventional.csv" --measured "$out/true_triaxial.csv" --out "$out/diagnosis" --force > /dev/null
build/gbmlab diagnose --intact "$out/conventional_half_a.csv" --measured "$out/conventional_half_b.csv" --out "$out/halves_ab" --force > /dev/null
build/gbmlab diagnose --intact "$out/conventional_half_b.csv" --measured "$out/conventional_half_a.csv" --out "$out/halves_ba" --force > /dev/null
echo "gbmlab zigong: $out/ (diagnosis/, halves_ab/, halves_ba/, hb_fit_*.json)"
