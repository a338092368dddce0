#!/usr/bin/env bash
# The whole benchmark suite in one command; builds nothing. Writes bench/RESULTS.md (figures, how
# each was measured, the machine and its load before and after, the baselines of the same run,
# ratios, and the issue's targets met/missed) and keeps the raw outputs next to it in OUT_DIR.
#
#   bench/run-all.sh [BUILD_DIR] [OUT_DIR]     (default build/, a fresh /tmp/wmr-bench.XXXXXX)
#
# Needs in BUILD_DIR: bench/wmr_core_bench, bench/wmr_codec_bench, bench/wmr_dds_pingpong,
# latency/wmr-latency, latency/wmr-latency-bare-dds, launcher/wmr-hil and what it starts
# (wmr-plant, wmr-controller, wmr-record); recorder_bench.sh / serial_bench.sh run if present.
# DDS domains: 61-63 (session_bench.sh), 150-151 (qos_ablation.sh), 100-112 (wmr-latency --quick, ddsperf included), 113-116 (--security off,on), 191 (loop budget),
# 140-141 (serial_bench.sh), 228 (firmware_bench.py), 195-196 (recorder_bench.sh), 197 (sigkill_loss.py), 198 (soak.py), 89 (fleet_scale.py). Loopback only (the shipped profiles).
# Takes ~5 minutes. WMR_SERIAL_BENCH_SECONDS (default 10) bounds serial_bench.sh's two runs.
set -uo pipefail
SRC=$(cd "$(dirname "$0")/.." && pwd)
BUILD=$(cd "${1:-$SRC/build}" && pwd) || { echo "no build dir ${1:-build}" >&2; exit 2; }
OUT=${2:-$(mktemp -d /tmp/wmr-bench.XXXXXX)}
mkdir -p "$OUT" && OUT=$(cd "$OUT" && pwd)
cd "$SRC"

for exe in bench/wmr_core_bench bench/wmr_codec_bench latency/wmr-latency launcher/wmr-hil; do
  [[ -x "$BUILD/$exe" ]] || { echo "missing $BUILD/$exe: build it first (this script builds nothing)" >&2; exit 2; }
done

step() {  # step NAME CMD...: runs CMD, its output to OUT/NAME.log, its exit code to OUT/NAME.rc
  local name=$1; shift
  echo "== $name: $*" | tee -a "$OUT/run.log"
  local t0=$(date +%s.%N)
  "$@" >"$OUT/$name.log" 2>&1
  local rc=$?
  echo "$rc" >"$OUT/$name.rc"
  echo "$(date +%s.%N) - $t0" | bc >"$OUT/$name.seconds"
  echo "   exit $rc, $(cat "$OUT/$name.seconds") s, log $OUT/$name.log" | tee -a "$OUT/run.log"
}

cut -d' ' -f1-3 /proc/loadavg >"$OUT/loadavg_before"
date -u +%Y-%m-%dT%H:%M:%SZ >"$OUT/started"
git -C "$SRC" rev-parse --short HEAD >"$OUT/commit" 2>/dev/null || echo unknown >"$OUT/commit"
# Whether the tree had changes the commit does not hold (the figures are then not the commit's).
if [[ -n "$(git -C "$SRC" status --porcelain --untracked-files=no 2>/dev/null)" ]]; then
  echo dirty >"$OUT/tree"
else
  echo clean >"$OUT/tree"
fi
uptime >"$OUT/uptime_before"
ps -eo pcpu,comm --sort=-pcpu | head -8 >"$OUT/top_before"

step core_bench "$BUILD/bench/wmr_core_bench" --benchmark_format=console \
  --benchmark_out="$OUT/core_bench.json" --benchmark_out_format=json
step codec_bench "$BUILD/bench/wmr_codec_bench" --benchmark_format=console \
  --benchmark_out="$OUT/codec_bench.json" --benchmark_out_format=json
step wakeup "$BUILD/latency/wmr-latency" wakeup --seconds 10 --period-ms 10 --json "$OUT/wakeup.json"
step latency_quick "$BUILD/latency/wmr-latency" --quick --baselines --json "$OUT/latency_quick.json" \
  --plot "$OUT/latency_quick.png" --domain 100 --log-level warn
# Twice more, back to back: one run's p50 moves by tens of µs on this VM; RESULTS.md judges each
# target on the median of the three runs and shows their range.
for k in 2 3; do
  step "latency_quick_$k" "$BUILD/latency/wmr-latency" --quick --baselines \
    --json "$OUT/latency_quick_$k.json" --domain 100 --log-level warn
done
# What DDS Security costs per round trip: each configuration without and with it, side by side
# (a PKI of its own in OUT; docs/SECURITY.md). Domains 113-116.
step security_pki bash scripts/make-pki.sh "$OUT/pki" --components latency,controller
step latency_security "$BUILD/latency/wmr-latency" --security off,on --pki "$OUT/pki" \
  --reliability best_effort,reliable --payload sensor --json "$OUT/latency_security.json" \
  --domain 113 --log-level warn
# What the shipped deadline and liveliness policies cost per round trip (3 runs per variant).
step qos_ablation bash bench/qos_ablation.sh "$BUILD" 3 3000
step session_bench bash bench/session_bench.sh "$BUILD"
# The whole lockstep run with the recorder on and off against the bare round trips, 3 runs.
step lockstep_speed python3 bench/lockstep_speed.py "$BUILD" --runs 3 --json "$OUT/lockstep_speed.json"
# What a SIGKILL of the recorder loses, over 5 kills at random times (a wall-clock figure).
WMR_BUILD_DIR="$BUILD" step sigkill_loss python3 bench/sigkill_loss.py 5
# The one-hour soak (real time, recorder and serial bridge on the emulated board), when asked:
# WMR_SOAK_S=3600 bench/run-all.sh.
if [[ -n ${WMR_SOAK_S:-} ]]; then
  WMR_BUILD_DIR="$BUILD" step soak python3 bench/soak.py --duration "$WMR_SOAK_S" --every 60
fi
# In-process runs: the whole wmr-sim process against wmr-sweep runs per second (no DDS).
step sweep_bench python3 bench/sweep_bench.py "$BUILD" --runs 15
# A fleet's cost against N = 1..32 robots in both fleet modes, real time and lockstep (issue 14;
# DDS domain 89), with its figures against N.
step fleet_scale python3 bench/fleet_scale.py --build "$BUILD" --csv "$OUT/fleet_scale.csv" \
  --plot "$OUT/fleet_scale.png"
step budget_session "$BUILD/launcher/wmr-hil" run sessions/paper-controllable-sat-realtime.yaml \
  --out "$OUT/budget_session" --duration 10 --domain 191 --quiet
step budget "$BUILD/latency/wmr-latency" budget \
  "$OUT/budget_session/paper-controllable-sat-realtime.mcap" --json "$OUT/budget.json" \
  --plot "$OUT/budget.png"
# The other teams' benchmarks, when they and their executables are there (this script builds
# nothing: a missing executable is reported as skipped in RESULTS.md).
optional() {  # optional NAME SCRIPT EXE... -- ARGS...
  local name=$1 script=$2; shift 2
  local missing=()
  while [[ $1 != -- ]]; do [[ -x "$BUILD/$1" ]] || missing+=("$1"); shift; done
  shift
  [[ -f $script ]] || return 0
  if ((${#missing[@]})); then
    echo "skipped: not built in $BUILD: ${missing[*]}" >"$OUT/$name.log"
    echo skipped >"$OUT/$name.rc"; echo 0 >"$OUT/$name.seconds"
    echo "== $name: skipped, not built: ${missing[*]}" | tee -a "$OUT/run.log"
    return 0
  fi
  step "$name" bash "$script" "$@"
}
optional recorder_bench bench/recorder_bench.sh bench/recorder_bench/wmr_recorder_flood \
  recorder/wmr-record launcher/wmr-hil -- "$BUILD" "$OUT/recorder_bench"
optional serial_bench bench/serial_bench.sh serial_bridge/wmr-board-sim \
  serial_bridge/wmr-serial-bridge launcher/wmr-hil -- "$BUILD" "${WMR_SERIAL_BENCH_SECONDS:-10}"
# The PIC firmware in gpsim (firmware/README.md; DDS domain 228).
optional firmware_bench bench/firmware_bench.sh firmware/wmr-board-gpsim \
  firmware/libwmr_gpsim_link.so launcher/wmr-hil -- "$BUILD" 10

cut -d' ' -f1-3 /proc/loadavg >"$OUT/loadavg_after"
ps -eo pcpu,comm --sort=-pcpu | head -8 >"$OUT/top_after"
date -u +%Y-%m-%dT%H:%M:%SZ >"$OUT/finished"
python3 "$SRC/bench/results_md.py" "$OUT" "$SRC/bench/RESULTS.md"
echo "wrote $SRC/bench/RESULTS.md (raw outputs in $OUT)"
