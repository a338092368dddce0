#!/usr/bin/env bash
# Builds everything and runs every test once, then 20 back-to-back lockstep sessions (the stress
# check, no retry), then builds the unit tests alone under AddressSanitizer and
# UndefinedBehaviorSanitizer and runs them (the fuzz corpora replayed among them), then fuzzes
# each libFuzzer target for 30 s (scripts/fuzz.sh: the board link decoder, the scenario and
# session readers, the MCAP reader with what the tools do with a recording).
# Run scripts/install-deps.sh first on a fresh machine (it installs clang and libclang-rt-dev).
#
# Retries: none for deterministic tests (lockstep, replay, export, recording, MCAP checks, units):
# a retry would turn a one-in-eight fault into a green run. Tests labelled `realtime` run wall-clock
# sessions on a machine with ~20 ms host stalls; one that fails is rerun once, by name, and the
# rerun is printed with its reason. A realtime test that fails twice fails CI.
set -euo pipefail
cd "$(dirname "$0")/.."
# install-deps.sh installs every tool the tests use: here a test that would skip fails instead.
export WMR_NO_SKIP=1

bash scripts/build.sh
ctest --test-dir build --output-on-failure --no-tests=error --timeout 300 -L unit

status=0
ctest --test-dir build --output-on-failure --no-tests=error --timeout 300 -LE unit || status=$?
if [ "$status" -ne 0 ]; then
  failed_log=build/Testing/Temporary/LastTestsFailed.log
  mapfile -t failed < <(cut -d: -f2 "$failed_log")
  mapfile -t realtime < <(ctest --test-dir build -N -L realtime | sed -n 's/^ *Test *#[0-9]*: //p')
  failing=()
  for t in "${failed[@]}"; do
    if printf '%s\n' "${realtime[@]}" | grep -qxF "$t"; then
      echo "RETRY $t: labelled realtime (wall-clock session; a host stall can trip its threshold): rerunning once"
      ctest --test-dir build --output-on-failure --no-tests=error --timeout 300 -R "^${t}\$" || {
        echo "FAILED twice: $t"
        failing+=("$t")
      }
    else
      echo "FAILED (deterministic, never retried): $t"
      failing+=("$t")
    fi
  done
  if [ "${#failing[@]}" -ne 0 ]; then
    echo "tests failed: ${failing[*]}"
    exit 1
  fi
fi

# 20 lockstep paper sessions with the recorder on, back to back, each on a fresh domain; the first
# fault (a stall, a process alive 1 s after its last cycle, an incomplete recording) fails CI.
python3 bench/stress_sessions.py 20 --fail-fast --out build/stress

source scripts/ccache.sh
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DWMR_SANITIZE=ON \
  -DWMR_WERROR=ON -DWMR_BUILD_BENCHMARKS=OFF "${wmr_ccache_args[@]}"
cmake --build build-asan -j2 --target wmr_unit_tests
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure --no-tests=error --timeout 600 -L unit

# libFuzzer, 30 s per target (tools/fuzz/README.md). fuzz.sh exits 1 on a crash, hang, leak,
# sanitizer report or a target that was not built, and 2 without clang or the libFuzzer runtime;
# install-deps.sh installs both, so any non-zero exit fails the run.
bash scripts/fuzz.sh 30
