#!/usr/bin/env bash
# Configures and builds the release tree in build/ (warnings as errors). Extra arguments go to
# the configure step.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DWMR_WERROR=ON "$@"
cmake --build build -j2
