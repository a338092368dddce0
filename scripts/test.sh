#!/usr/bin/env bash
# Builds everything and runs every test, then builds the unit tests alone under AddressSanitizer
# and UndefinedBehaviorSanitizer and runs them, then fuzzes the board link decoder for 60 s.
# Run scripts/install-deps.sh first on a fresh machine (it installs clang and libclang-rt-dev).
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/build.sh
# Unit tests must pass at once. The cross-process tests run real-time DDS sessions on a machine
# with ~20 ms host stalls; a rare stall past a safety threshold fails one run, so each of them
# gets one retry, and a test that fails twice in a row fails CI.
ctest --test-dir build --output-on-failure --timeout 300 -L unit
ctest --test-dir build --output-on-failure --timeout 300 -LE unit --repeat until-pass:2

cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DWMR_SANITIZE=ON \
  -DWMR_WERROR=ON -DWMR_BUILD_BENCHMARKS=OFF
cmake --build build-asan -j2 --target wmr_unit_tests
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure --timeout 600 -L unit

# libFuzzer, bounded to 60 s. run.sh exits 1 on a crash or sanitizer report and 2 without clang
# or the libFuzzer runtime; install-deps.sh installs both, so any non-zero exit fails the run.
bash serial_bridge/protocol/fuzz/run.sh 60
