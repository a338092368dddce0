#!/usr/bin/env bash
# Configures and builds the release tree in build/ (warnings as errors). Extra arguments go to
# the configure step.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/ccache.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DWMR_WERROR=ON \
  "${wmr_ccache_args[@]}" "$@"
cmake --build build -j2
