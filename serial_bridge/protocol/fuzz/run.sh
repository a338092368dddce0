#!/usr/bin/env bash
# Fuzzes the board link decoder with libFuzzer for a bounded time.
#
#   serial_bridge/protocol/fuzz/run.sh [seconds]     (default 60)
#
# Configures its own clang build dir (WMR_FUZZ_BUILD_DIR, default <repo>/build-serial-fuzz)
# with -fsanitize=fuzzer,address,undefined, starts from the committed seed corpus, and keeps
# what it finds in <build>/fuzz-corpus. Exit codes: 0 no crash, 1 crash or sanitizer report
# (the input is saved in <build>/fuzz-artifacts/), 2 clang or libFuzzer is not installed.
set -euo pipefail

seconds="${1:-60}"
if ! [[ "${seconds}" =~ ^[0-9]+$ ]] || [ "${seconds}" -lt 1 ]; then
  echo "run.sh: the time bound must be a positive number of seconds, got '${seconds}'" >&2
  exit 64
fi

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "${here}/../../.." && pwd)"
cc="${CC_FUZZ:-clang}"
cxx="${CXX_FUZZ:-clang++}"

if ! command -v "${cc}" >/dev/null 2>&1 || ! command -v "${cxx}" >/dev/null 2>&1; then
  echo "run.sh: ${cxx} not found. libFuzzer needs clang: install the Debian packages" \
       "'clang' and 'libclang-rt-dev' (scripts/install-deps.sh). Not fuzzing." >&2
  exit 2
fi
probe_dir="$(mktemp -d)"
trap 'rm -rf "${probe_dir}"' EXIT
printf 'extern "C" int LLVMFuzzerTestOneInput(const unsigned char*, unsigned long) { return 0; }\n' \
  > "${probe_dir}/probe.cpp"
if ! "${cxx}" -fsanitize=fuzzer,address,undefined "${probe_dir}/probe.cpp" \
       -o "${probe_dir}/probe" >/dev/null 2>&1; then
  echo "run.sh: ${cxx} cannot link -fsanitize=fuzzer: the libFuzzer runtime is missing" \
       "(Debian package 'libclang-rt-dev'). Not fuzzing." >&2
  exit 2
fi

build="${WMR_FUZZ_BUILD_DIR:-${repo}/build-serial-fuzz}"
source "${repo}/scripts/ccache.sh"
cmake -S "${repo}" -B "${build}" -G Ninja "${wmr_ccache_args[@]}" \
  -DCMAKE_C_COMPILER="${cc}" -DCMAKE_CXX_COMPILER="${cxx}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DWMR_COMPONENTS="services;controller;serial_bridge" -DWMR_FUZZ=ON -DBUILD_TESTING=OFF \
  -DWMR_BUILD_BENCHMARKS=OFF -DWMR_BUILD_DDS=OFF >/dev/null
cmake --build "${build}" -j2 --target wmr_serial_decoder_fuzz

fuzzer="${build}/serial_bridge/protocol/wmr_serial_decoder_fuzz"
corpus="${build}/fuzz-corpus"
artifacts="${build}/fuzz-artifacts"
mkdir -p "${corpus}" "${artifacts}"

echo "run.sh: fuzzing for ${seconds} s; new inputs go to ${corpus}"
# New inputs land in the first corpus directory; the committed seeds are read only.
set +e
"${fuzzer}" -max_total_time="${seconds}" -max_len=512 -timeout=10 -rss_limit_mb=2048 \
  -print_final_stats=1 -artifact_prefix="${artifacts}/" "${corpus}" "${here}/corpus"
status=$?
set -e
if [ "${status}" -ne 0 ]; then
  echo "run.sh: the fuzzer failed (exit ${status}); reproducer in ${artifacts}/" >&2
  exit 1
fi
echo "run.sh: no crash in ${seconds} s"
