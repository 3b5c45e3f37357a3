#!/usr/bin/env bash
# The README's second command (and CI's): set up, build, run the whole test suite; then the same
# code built with the address and undefined-behaviour sanitizers (build-asan/) runs every test but
# the long ones, and replays the fuzz corpus. Any failure or sanitizer finding fails the command.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
scripts/setup.sh
jobs=$(nproc 2>/dev/null || echo 2)
ctest --test-dir build --output-on-failure -j "$jobs"

echo "gbmlab test: the sanitizer build (build-asan/)"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGBMLAB_SANITIZE=ON -DGBMLAB_BENCH=OFF > /dev/null
cmake --build build-asan -j "$jobs" > /dev/null
# The long physics and end-to-end runs are left to the plain build above (3-10x slower here).
slow='lattice: relaxed|hidden effects are named|keeps the power of its own test|suite|mpirun|killed|adaptive loading|servo holds|golden: a small|deterministic for a seed|start-up fluctuation|Zigong|synthetic recovery|heating damage|hidden-effect trials on tiny|nested in it'
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build-asan --output-on-failure -j "$jobs" -E "$slow"
