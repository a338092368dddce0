#!/usr/bin/env bash
# Benchmark (prints figures; not a test): the lockstep 140 s paper session over DDS against the
# bare Fast DDS ping-pong round trips it is made of (same QoS, same transport, measured in the
# same run), and a real-time session's per-cycle loop latency and wake-up jitter.
# Usage: bench/session_bench.sh [BUILD_DIR]   (default build/)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"; kill $pong 2>/dev/null || true' EXIT
pong=

cat >"$tmp/lockstep.yaml" <<YAML
base: $PWD/sessions/paper-controllable-sat-lockstep.yaml
name: bench-lockstep
components:
  recorder: {enabled: false}
YAML
cat >"$tmp/realtime.yaml" <<YAML
base: $PWD/sessions/paper-controllable-sat-realtime.yaml
name: bench-realtime
components:
  recorder: {enabled: false}
YAML

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), kernel $(uname -r)"
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"

"$build/launcher/wmr-hil" run "$tmp/lockstep.yaml" --out "$tmp/ls" --domain 61 --quiet
"$build/bench/wmr_dds_pingpong" pong config/dds/loopback.xml 62 lockstep >/dev/null 2>&1 &
pong=$!
sleep 0.5
"$build/bench/wmr_dds_pingpong" ping config/dds/loopback.xml 62 14001 lockstep >"$tmp/bare.json"
kill $pong; pong=

"$build/launcher/wmr-hil" run "$tmp/realtime.yaml" --out "$tmp/rt" --domain 63 --duration 20 --quiet

python3 - "$tmp" <<'PY'
import json, sys
t = sys.argv[1]
plant = json.load(open(f"{t}/ls/plant.stats.json"))
summary = json.load(open(f"{t}/ls/summary.json"))
bare = json.load(open(f"{t}/bare.json"))
cycles = plant["cycles"]
loop_s = plant["run_wall_s"]
bare_s = bare["wall_s"] * cycles / bare["round_trips"]
print(f"lockstep 140 s session: {cycles} cycles in {loop_s:.2f} s of loop wall time "
      f"({140.0 / loop_s:.0f}x real time; launcher wall time incl. start-up "
      f"{summary['runner']['wall_time_s']:.2f} s)")
print(f"  per cycle: {loop_s / cycles * 1e6:.0f} us; loop latency p50 {plant['loop_latency_us']['p50']:.0f} us, "
      f"p99 {plant['loop_latency_us']['p99']:.0f} us")
print(f"bare Fast DDS ping-pong, same lockstep QoS: RTT p50 {bare['rtt_us']['p50']:.0f} us, "
      f"p99 {bare['rtt_us']['p99']:.0f} us, mean {bare['rtt_us']['mean']:.0f} us; "
      f"{cycles} round trips take {bare_s:.2f} s")
print(f"ratio session / bare round trips: {loop_s / bare_s:.2f} (goal <= 1.5)")
rt = json.load(open(f"{t}/rt/plant.stats.json"))
lat = rt["loop_latency_us"]
print(f"real-time 20 s session: {rt['cycles']} cycles, {rt['late_commands']} late, "
      f"{rt['safe_state_entries']} safe-state entries")
print(f"  sensor -> controller -> command received: p50 {lat['p50']:.0f} us, p99 {lat['p99']:.0f} us, "
      f"max {lat['max']:.0f} us ({lat['p50'] / 100:.1f} % / {lat['p99'] / 100:.1f} % of the 10 ms period)")
print(f"  loop wake-up lateness: p50 {rt['jitter_p50_us']:.0f} us, p99 {rt['jitter_p99_us']:.0f} us, "
      f"max {rt['jitter_max_us']:.0f} us; overruns {rt['overruns']}, skipped slots {rt['skipped_slots']}")
PY
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
