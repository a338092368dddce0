#!/usr/bin/env bash
# bench/run-all.sh's step for the firmware in the loop: bench/firmware_bench.py BUILD [SECONDS].
exec python3 "$(dirname "$0")/firmware_bench.py" "$@"
