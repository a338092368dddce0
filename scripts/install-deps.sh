#!/usr/bin/env bash
# Installs the Debian bookworm packages wmr-hil needs to build, test and run.
# Idempotent: apt-get skips what is already installed. Must run as root.
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake ninja-build pkg-config clang-format git
  # compiler cache (scripts/ccache.sh): a machine that built wmr-hil before rebuilds a clean clone fast
  ccache
  # functional core
  libeigen3-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # DDS (Fast DDS 2.9, Fast-CDR, IDL compiler with its Java runtime)
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  # DDS Security: the PKI script (openssl) and the check of its files (libcrypto)
  openssl libssl-dev
  # peer comparison in wmr-latency --baselines: Cyclone DDS's ddsperf (loopback-only config)
  cyclonedds-tools
  # serial link, recorder compression
  libboost-dev libboost-system-dev libzstd-dev liblz4-dev
  # figures
  gnuplot-nox
  # process tools used by the integration tests
  procps iproute2 python3
  # stacks of a process that outlives its work (bench/stress_sessions.py)
  gdb
  # libFuzzer for the board link decoder (serial_bridge/protocol/fuzz/run.sh, in scripts/test.sh)
  clang libclang-rt-dev
  # firmware in the loop (firmware/): the PIC assembler, the simulator and its module headers
  gputils gpsim gpsim-dev libglib2.0-dev
)

if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps.sh: must run as root (it calls apt-get)" >&2
  exit 1
fi

export DEBIAN_FRONTEND=noninteractive
apt-get update
apt-get install -y --no-install-recommends "${packages[@]}"

# Node.js and npm run the independent MCAP reader of the recorder tests (npm packages pinned in
# tests/mcap-js). Debian's nodejs and npm are used when no Node.js is there; a machine that already
# has one (e.g. NodeSource's nodejs, which bundles npm and conflicts with Debian's npm package)
# keeps it.
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  apt-get install -y --no-install-recommends nodejs npm
fi

# UDP socket buffers: the fleet profile (config/dds/loopback-fleet.xml) asks for 4 MiB, and Linux
# silently caps a socket's buffer at net.core.{r,w}mem_max (212 992 bytes on a stock kernel), where
# a fleet's recorder socket overflowed (launcher/README.md "Several robots"). Raised here, never
# lowered; where the kernel refuses (a container without the right), said and left as it is.
for key in net.core.rmem_max net.core.wmem_max; do
  current=$(sysctl -n "$key" 2>/dev/null || echo 0)
  if [ "$current" -lt 4194304 ]; then
    if sysctl -q -w "$key=4194304" 2>/dev/null; then
      echo "install-deps.sh: $key raised from $current to 4194304 (the fleet profile's buffers)"
    else
      echo "install-deps.sh: warning: could not raise $key from $current: a fleet's 4 MiB socket" \
        "buffers will be capped there (launcher/README.md \"Several robots\")" >&2
    fi
  fi
done
