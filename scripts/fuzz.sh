#!/usr/bin/env bash
# Fuzzing of the input readers with libFuzzer (clang, Debian's libfuzzer-14-dev), address and
# undefined-behaviour sanitizers on: the CSV reader, lab-data validation, the TOML material reader
# with --set overrides, the JSON scene reader. Each harness runs SECONDS (default 600) from its
# committed corpus (fuzz/corpus/<harness>/); new interesting inputs are added to a scratch copy,
# crashes land in build-fuzz/crashes/<harness>/. Findings: fix the bug, commit the crashing input
# to fuzz/corpus/<harness>/ (the CI replays every corpus file under the sanitizers).
#   scripts/fuzz.sh [SECONDS] [HARNESS...]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
seconds=${1:-600}
shift || true
harnesses=("${@:-csv lab_data material scene}")
read -r -a harnesses <<< "${harnesses[*]}"
command -v clang++ > /dev/null || { echo "fuzz: clang++ not found (apt-get install clang libfuzzer-14-dev)" >&2; exit 1; }
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DGBMLAB_FUZZ=ON \
  -DGBMLAB_SANITIZE=ON -DGBMLAB_TESTS=OFF -DGBMLAB_BENCH=OFF > /dev/null
cmake --build build-fuzz -j "$(nproc)" --target $(printf 'gbmlab_fuzz_%s ' "${harnesses[@]}") > /dev/null
mkdir -p build-fuzz/results
for h in "${harnesses[@]}"; do
  work=build-fuzz/corpus/$h crashes=build-fuzz/crashes/$h
  mkdir -p "$work" "$crashes"
  cp -n fuzz/corpus/$h/* "$work/" 2>/dev/null || true
  echo "fuzz: $h for $seconds s"
  build-fuzz/fuzz/gbmlab_fuzz_$h "$work" -max_total_time="$seconds" -max_len=8192 -timeout=20 -rss_limit_mb=4096 \
    -artifact_prefix="$crashes/" -print_final_stats=1 > "build-fuzz/results/$h.log" 2>&1 || true
  grep -E "stat::number_of_executed_units|stat::peak_rss_mb|ERROR|SUMMARY" "build-fuzz/results/$h.log" | sed "s/^/  $h: /"
  echo "  $h: crashes: $(ls "$crashes" | wc -l)"
done
