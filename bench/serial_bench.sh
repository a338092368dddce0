#!/usr/bin/env bash
# The serial bridge's cost per 10 ms cycle (robot role): added latency over the wire time of its
# frames, and its CPU share at 100 Hz. Prints figures; not a test. serial_bridge/BENCHMARK.md.
#
#   bench/serial_bench.sh [build-dir] [seconds]      (default build, 30 s)
#
# Two real-time runs of the same controller (wmr-controller, wheel-speed output) through wmr-hil:
#   HIL  sessions/hil-robot-emulated.yaml: report --pty--> bridge --DDS--> controller --DDS-->
#        bridge --pty--> board. wmr-board-sim stamps each SENSOR_REPORT written and the SETPOINT
#        answering it read (report_to_setpoint_us in its stats).
#   SIL  the same session with plant: {kind: sim} (the one-entry swap): wmr-plant stamps each
#        wmr/sensor written and the wmr/command answering it received (loop_latency_us).
# The bridge's added latency = HIL loop - SIL loop (same DDS hops and controller; the HIL loop
# adds the two pty hops, the bridge's decode, encode and its thread hand-off). A pty moves bytes
# at memory speed (no baud timing), so the wire time at 115200 baud is computed, not measured:
# (23 B SENSOR_REPORT + 17 B SETPOINT) x 86.806 us = 3.47 ms per cycle (PROTOCOL.md section 5).
# CPU share: utime + stime of the bridge from /proc/<pid>/stat over the wall time between two
# readings 10 s apart (at most half the run) in the middle of the run.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "${here}/.." && pwd)"
build="$(cd "${1:-${repo}/build}" && pwd)"
seconds="${2:-30}"
hil="${build}/launcher/wmr-hil"
[ -x "${hil}" ] || { echo "serial_bench.sh: ${hil} not built" >&2; exit 2; }
out="$(mktemp -d /tmp/wmr-serial-bench.XXXXXX)"
trap 'rm -rf "${out}"' EXIT

cat > "${out}/sil.yaml" <<YAML
base: ${repo}/sessions/hil-robot-emulated.yaml
name: sil
components:
  plant: {kind: sim}
YAML

# HIL run in the background, so that the bridge's /proc/<pid>/stat can be read while it runs.
"${hil}" run "${repo}/sessions/hil-robot-emulated.yaml" --out "${out}/hil" --domain 140 \
  --duration "${seconds}" 2> "${out}/hil.err" &
launcher=$!
pid=""
for _ in $(seq 1 200); do
  pid="$(sed -n 's/.*started plant\.bridge (pid \([0-9]*\)).*/\1/p' "${out}/hil.err" | head -1)"
  [ -n "${pid}" ] && break
  sleep 0.1
done
[ -n "${pid}" ] || { echo "serial_bench.sh: the bridge did not start" >&2; cat "${out}/hil.err" >&2; exit 1; }
cpu() {  # utime + stime [ticks] and the wall clock [s]
  python3 - "$1" <<'PY'
import sys, time
f = open(f"/proc/{sys.argv[1]}/stat").read()
fields = f[f.rindex(")") + 2:].split()
print(int(fields[11]) + int(fields[12]), time.monotonic())
PY
}
# The CPU window: 10 s (at most half the run) centred in the run, so both readings see the bridge.
window="$(python3 -c "print(min(10.0, ${seconds} / 2))")"
sleep "$(python3 -c "print(max(1.0, (${seconds} - ${window}) / 2))")"
read -r t0 w0 < <(cpu "${pid}")
sleep "${window}"
read -r t1 w1 < <(cpu "${pid}")
wait "${launcher}" || { echo "serial_bench.sh: the HIL run failed" >&2; tail "${out}/hil.err" >&2; exit 1; }
"${hil}" run "${out}/sil.yaml" --out "${out}/sil" --domain 141 --duration "${seconds}" --quiet

python3 - "${out}" "${t0}" "${w0}" "${t1}" "${w1}" "$(getconf CLK_TCK)" <<'PY'
import json, sys
out, t0, w0, t1, w1, hz = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4]), float(sys.argv[5]), int(sys.argv[6])
hil = json.load(open(f"{out}/hil/summary.json"))["processes"]
sil = json.load(open(f"{out}/sil/summary.json"))["processes"]
board = hil["plant.board"]["stats"]["report_to_setpoint_us"]
bridge = hil["plant.bridge"]["stats"]["report_to_setpoint_us"]
plant = sil["plant"]["stats"]["loop_latency_us"]
wire_ms = (23 + 17) * 86.806e-3
print(f"samples: HIL {board['samples']} cycles, SIL {plant['samples']} cycles")
print(f"{'':48s}{'p50':>9s}{'p99':>9s}  [ms]")
row = lambda name, a, b: print(f"{name:48s}{a:9.3f}{b:9.3f}")
row("HIL loop, seen by the board (pty)", board["p50"] / 1e3, board["p99"] / 1e3)
row("  of which inside the bridge (rx -> SETPOINT tx)", bridge["p50"] / 1e3, bridge["p99"] / 1e3)
row("SIL loop, seen by wmr-plant", plant["p50"] / 1e3, plant["p99"] / 1e3)
row("bridge's added latency (HIL - SIL)", (board["p50"] - plant["p50"]) / 1e3,
    (board["p99"] - plant["p99"]) / 1e3)
row("wire time at 115200 baud (computed)", wire_ms, wire_ms)
row("added latency + wire time", (board["p50"] - plant["p50"]) / 1e3 + wire_ms,
    (board["p99"] - plant["p99"]) / 1e3 + wire_ms)
share = (t1 - t0) / hz / (w1 - w0)
print(f"bridge CPU share at 100 Hz: {100 * share:.2f} % of one core "
      f"({t1 - t0} ticks of 1/{hz} s in {w1 - w0:.1f} s wall; {1e3 * share * 0.01:.3f} ms per cycle)")
PY
