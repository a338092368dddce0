#!/usr/bin/env bash
# Builds everything and runs every test, then runs the unit tests again under AddressSanitizer
# and UndefinedBehaviorSanitizer. Run scripts/install-deps.sh first on a fresh machine.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/build.sh
ctest --test-dir build --output-on-failure --timeout 300

cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DWMR_SANITIZE=ON \
  -DWMR_WERROR=ON -DWMR_BUILD_BENCHMARKS=OFF
cmake --build build-asan -j2
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure --timeout 600 -L unit
