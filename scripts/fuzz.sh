#!/usr/bin/env bash
# Fuzzes every libFuzzer target of wmr-hil for a bounded time each (tools/fuzz/README.md).
#
#   scripts/fuzz.sh [SECONDS] [TARGET...]      (default: 30 s each; targets: all five)
#
# Targets: serial_decoder (the board link decoder), scenario (the scenario reader and --set),
# session (the session reader), recording (the MCAP reader and what the tools do with a file),
# mcap_repair (wmr-mcap's doctor, recover and info).
# Configures its own clang build (WMR_FUZZ_BUILD_DIR, default <repo>/build-fuzz) with
# -DWMR_FUZZ=ON (-fsanitize=fuzzer,address,undefined on every wmr-hil library), builds the
# targets, then runs each from its committed seeds; what it finds is kept in
# <build>/fuzz-corpus/<target>/. Every run is bounded: -max_total_time, -timeout (one input),
# -rss_limit_mb and -malloc_limit_mb (the target's, or 512), leaks detected.
# Exit codes: 0 no finding; 1 a crash, hang, leak, sanitizer report or failed check (the
# reproducer is in <build>/fuzz-artifacts/<target>/), a target that was not built, or a run that
# ended without its final statistics; 2 clang or the libFuzzer runtime is not installed.
set -euo pipefail

seconds="${1:-30}"
if ! [[ "${seconds}" =~ ^[0-9]+$ ]] || [ "${seconds}" -lt 1 ]; then
  echo "fuzz.sh: the time bound must be a positive number of seconds, got '${seconds}'" >&2
  exit 64
fi
shift $(($# > 0 ? 1 : 0))
all_targets=(serial_decoder scenario session recording mcap_repair)
targets=("$@")
if [ "${#targets[@]}" -eq 0 ]; then targets=("${all_targets[@]}"); fi

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cc="${CC_FUZZ:-clang}"
cxx="${CXX_FUZZ:-clang++}"

if ! command -v "${cc}" >/dev/null 2>&1 || ! command -v "${cxx}" >/dev/null 2>&1; then
  echo "fuzz.sh: ${cxx} not found. libFuzzer needs clang: install the Debian packages" \
       "'clang' and 'libclang-rt-dev' (scripts/install-deps.sh). Not fuzzing." >&2
  exit 2
fi
probe_dir="$(mktemp -d)"
trap 'rm -rf "${probe_dir}"' EXIT
printf 'extern "C" int LLVMFuzzerTestOneInput(const unsigned char*, unsigned long) { return 0; }\n' \
  > "${probe_dir}/probe.cpp"
if ! "${cxx}" -fsanitize=fuzzer,address,undefined "${probe_dir}/probe.cpp" \
       -o "${probe_dir}/probe" >/dev/null 2>&1; then
  echo "fuzz.sh: ${cxx} cannot link -fsanitize=fuzzer: the libFuzzer runtime is missing" \
       "(Debian package 'libclang-rt-dev'). Not fuzzing." >&2
  exit 2
fi

build="${WMR_FUZZ_BUILD_DIR:-${repo}/build-fuzz}"
source "${repo}/scripts/ccache.sh"
t0=${SECONDS}
cmake -S "${repo}" -B "${build}" -G Ninja "${wmr_ccache_args[@]}" \
  -DCMAKE_C_COMPILER="${cc}" -DCMAKE_CXX_COMPILER="${cxx}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DWMR_COMPONENTS="services;plant_server;controller;idl;scenario;serial_bridge;recorder;launcher" \
  -DWMR_FUZZ=ON -DBUILD_TESTING=OFF -DWMR_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "${build}" -j2 --target wmr_fuzz_targets
build_seconds=$((SECONDS - t0))

# A target's file (cmake/Fuzz.cmake): "executable PATH", "corpus DIR"..., "option FLAG"...
failed=()
summary=()
for name in "${targets[@]}"; do
  spec="${build}/fuzz/${name}.target"
  if [ ! -f "${spec}" ]; then
    echo "fuzz.sh: no fuzz target '${name}' in ${build} (known: ${all_targets[*]})" >&2
    failed+=("${name} (not built)")
    continue
  fi
  exe=""
  seeds=()
  options=()
  while read -r kind value; do
    case "${kind}" in
      executable) exe="${value}" ;;
      corpus) seeds+=("${value}") ;;
      option) options+=("${value}") ;;
    esac
  done < "${spec}"
  if [ ! -x "${exe}" ]; then
    echo "fuzz.sh: ${name}: the executable '${exe}' was not built" >&2
    failed+=("${name} (not built)")
    continue
  fi
  if ! printf '%s\n' "${options[@]}" | grep -q '^-malloc_limit_mb='; then
    options+=(-malloc_limit_mb=512)
  fi
  corpus="${build}/fuzz-corpus/${name}"
  artifacts="${build}/fuzz-artifacts/${name}"
  log="${build}/fuzz-logs/${name}.log"
  mkdir -p "${corpus}" "${artifacts}" "$(dirname "${log}")"
  echo "fuzz.sh: ${name}: ${seconds} s from ${seeds[*]}; new inputs go to ${corpus}"
  # New inputs land in the first corpus folder; the committed seeds are only read.
  set +e
  ASAN_OPTIONS="detect_leaks=1:${ASAN_OPTIONS:-}" "${exe}" -max_total_time="${seconds}" \
    -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="${artifacts}/" \
    "${options[@]}" "${corpus}" "${seeds[@]}" > "${log}" 2>&1
  status=$?
  set -e
  # The last status line: "#N DONE cov: C ft: F corp: K/S exec/s: E rss: R" (or "pulse").
  last="$(grep -E '^#[0-9]+' "${log}" | tail -n 1 || true)"
  execs="$(sed -n 's/^stat::number_of_executed_units: *//p' "${log}")"
  rate="$(sed -n 's/^stat::average_exec_per_sec: *//p' "${log}")"
  cov="$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<< "${last}")"
  ft="$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<< "${last}")"
  corp="$(sed -n 's/.* corp: \([0-9]*\/[0-9]*[a-zA-Z]*\).*/\1/p' <<< "${last}")"
  summary+=("$(printf '%-15s %10s %8s %7s %7s %12s' "${name}" "${execs:--}" "${rate:--}" \
    "${cov:--}" "${ft:--}" "${corp:--}")")
  if [ "${status}" -ne 0 ]; then
    tail -n 60 "${log}" >&2
    echo "fuzz.sh: ${name}: the fuzzer failed (exit ${status}); reproducer in ${artifacts}/," \
         "log ${log}" >&2
    failed+=("${name}")
  elif [ -z "${execs}" ]; then
    tail -n 20 "${log}" >&2
    echo "fuzz.sh: ${name}: the run ended without its final statistics; log ${log}" >&2
    failed+=("${name} (no statistics)")
  fi
done

echo "fuzz.sh: build ${build_seconds} s, then ${seconds} s per target"
printf '%-15s %10s %8s %7s %7s %12s\n' target execs exec/s cov ft corpus
printf '%s\n' "${summary[@]}"
if [ "${#failed[@]}" -ne 0 ]; then
  echo "fuzz.sh: FAILED: ${failed[*]}" >&2
  exit 1
fi
echo "fuzz.sh: no finding in ${#targets[@]} targets"
