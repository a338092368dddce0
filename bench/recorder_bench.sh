#!/usr/bin/env bash
# The recorder's benchmark (prints figures; not a test). recorder/BENCHMARK.md has the results
# and the method.
#   bench/recorder_bench.sh [BUILD_DIR] [OUT_DIR]
# 1. Zero-loss throughput: wmr-record (its defaults: zstd, 1 MiB chunks, 1 s flushes) against
#    wmr_recorder_flood publishing SensorSamples on loopback, stepping the rate up for the
#    lockstep (RELIABLE, KEEP_ALL, window 512) and the real-time (BEST_EFFORT; the recorder's
#    reader wmr_sensor_recorder_reader) QoS until the recorder loses a message
#    (received/written < published, or a loss counter > 0). At every rate the same step with a
#    bare subscriber (wmr_recorder_flood bare: the recorder's reader profile, take and count,
#    nothing else) right after the recorder's: what DDS itself delivers without loss, the
#    ceiling for any recorder, under the same load. Each step: a fresh sink, then ~1 s of
#    samples (at most 60000). Bounded: ~90 s (WMR_BENCH_FLOOD_BUDGET_S).
# 2. The limit: the same payload bytes written to a file on the same disk, no DDS, no encoding;
#    and the recorder's own path without DDS (serialize, queue, MCAP writer, zstd/lz4/none).
# 3. The recorder's CPU share during a 20 s real-time paper session (wmr-hil run), from
#    /proc/<pid>/stat utime+stime over its wall time.
# Domains WMR_BENCH_DOMAIN (default 195) and +1. Loopback only (the shipped profiles).
set -euo pipefail
SRC=$(cd "$(dirname "$0")/.." && pwd)
BUILD=$(cd "${1:-${WMR_BUILD_DIR:-$SRC/build}}" && pwd)
OUT=${2:-$(mktemp -d /tmp/wmr-recorder-bench.XXXXXX)}
mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)
DOMAIN=${WMR_BENCH_DOMAIN:-195}
RECORD=$BUILD/recorder/wmr-record
FLOOD=$BUILD/bench/recorder_bench/wmr_recorder_flood
HIL=$BUILD/launcher/wmr-hil
for exe in "$RECORD" "$FLOOD" "$HIL"; do
  [[ -x $exe ]] || { echo "recorder_bench: $exe not built" >&2; exit 2; }
done
FLOOD_BUDGET_S=${WMR_BENCH_FLOOD_BUDGET_S:-90}
STEP_S=1
MAX_STEP_COUNT=60000

echo "machine: $(nproc) CPUs, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //'),"\
     "kernel $(uname -r)"
echo "output folder: $OUT ($(df -hT "$OUT" | awk 'NR==2 {print $2 " on " $1}'))"
echo

# One step: a fresh recorder (or bare subscriber), the flood, then SIGTERM. Prints one line;
# exit 1 if anything lost.
flood_step() {  # pacing rate(0 = as fast as possible) [sink: recorder | bare]
  local pacing=$1 rate=$2 sink=${3:-recorder} count
  if [[ $rate == 0 ]]; then count=$MAX_STEP_COUNT; else count=$(( rate * STEP_S )); fi
  (( count > MAX_STEP_COUNT )) && count=$MAX_STEP_COUNT
  rm -f "$OUT/flood.mcap" "$OUT/flood.json"
  if [[ $sink == bare ]]; then
    "$FLOOD" bare --domain "$DOMAIN" --pacing "$pacing" >"$OUT/flood-bare.json" \
      2>"$OUT/flood-record.log" &
  else
    "$RECORD" --domain "$DOMAIN" --pacing "$pacing" --topics wmr/sensor --out "$OUT/flood.mcap" \
      --stats-file "$OUT/flood.json" 2>"$OUT/flood-record.log" &
  fi
  local rec=$!
  local pub
  if ! pub=$(timeout 30 "$FLOOD" flood --domain "$DOMAIN" --pacing "$pacing" --rate "$rate" \
               --count "$count" --settle "${WMR_BENCH_SETTLE_S:-0.5}" 2>"$OUT/flood-pub.log"); then
    kill -TERM "$rec" 2>/dev/null || true
    wait "$rec" || true
    echo "  $pacing rate $rate: the publisher failed: $(tail -2 "$OUT/flood-pub.log")"
    return 1
  fi
  sleep 0.5  # best effort: nothing left in flight; reliable: acknowledged already
  kill -TERM "$rec"
  wait "$rec" || { echo "  $sink failed: $(tail -2 "$OUT/flood-record.log")"; return 1; }
  if [[ $sink == bare ]]; then
    python3 - "$OUT/flood-bare.json" "$OUT/flood.json" <<'PY'
import json, sys
b = json.load(open(sys.argv[1]))
# The recorder's stats names, so one judge reads both.
json.dump({f"wmr/sensor.{k}": str(v) for k, v in b.items()} |
          {"wmr/sensor.written": str(b["received"]), "queue.high_water": "-"},
          open(sys.argv[2], "w"))
PY
    : >"$OUT/flood.mcap"
  fi
  python3 - "$pub" "$OUT/flood.json" "$OUT/flood.mcap" "$OUT/steps.jsonl" "$sink" \
    "$BUILD/recorder/wmr-export" <<'PY'
import json, os, subprocess, sys
load1 = float(open("/proc/loadavg").read().split()[0])
pub = json.loads(sys.argv[1])
st = json.load(open(sys.argv[2]))
sink = sys.argv[5]
g = lambda k: int(st.get(f"wmr/sensor.{k}", "0"))
lost = {k: g(k) for k in ("dds_samples_lost", "dds_samples_rejected", "queue_overflows",
                          "seq_gaps", "seq_backwards")}
written = g("written")
# Samples the recorder's counters cannot see: published, never received, and not counted by DDS
# as lost (sent before the reader matched, or still in flight when it stopped). Counted here, so
# a shortfall is never reported as an empty loss.
lost["never_seen"] = max(0, pub["published"] - g("received") - lost["dds_samples_lost"]
                         - lost["dds_samples_rejected"])
# Of those, the leading run (seqs below the first one the sink got): published before the sink's
# reader matched the writer (the publisher only knows its own side of the match), or lost before
# the first sample; not a throughput figure, so shown apart and not judged. The sink's first seq:
# the bare subscriber says it, the recorder's file has it.
before_match = 0
if lost["never_seen"] > 0 and g("received") > 0:
    first = int(st.get("wmr/sensor.first_seq", "-1"))
    if sink == "recorder":
        csv = subprocess.run([sys.argv[6], sys.argv[3], "--topic", "wmr/sensor"],
                             capture_output=True, text=True).stdout.splitlines()
        first = int(csv[1].split(",")[csv[0].split(",").index("seq")]) if len(csv) > 1 else -1
    before_match = max(0, min(first, lost["never_seen"]))
    lost["never_seen"] -= before_match
lost["received_not_written"] = max(0, g("received") - written)
clean = (written == g("received") == pub["published"] - before_match
         and not any(lost.values()))
rate = pub["rate_msg_s"]
mb_s = rate * pub["payload_bytes"] / 1e6
file_mb = os.path.getsize(sys.argv[3]) / 1e6
target = "max" if pub["target_rate_msg_s"] == 0 else f"{pub['target_rate_msg_s']:.0f}"
print(f"  {sink:8s} {pub['pacing']:8s} target {target:>6s}/s: published {pub['published']:6d} in "
      f"{pub['elapsed_s']:.2f} s = {rate:8.0f} msg/s {mb_s:6.2f} MB/s; recorded {written:6d}; "
      f"{'no loss' if clean else 'LOSS ' + json.dumps({k: v for k, v in lost.items() if v})}; "
      + (f"first {before_match} seqs before the match (not judged); " if before_match else "") +
      f"file {file_mb:.2f} MB, queue high water {st.get('queue.high_water')}; load {load1:.1f}")
with open(sys.argv[4], "a") as f:
    f.write(json.dumps({"sink": sink, "pacing": pub["pacing"], "target": pub["target_rate_msg_s"],
                        "rate_msg_s": rate, "mb_s": mb_s, "published": pub["published"],
                        "written": written, "clean": clean, "lost": lost,
                        "before_match": before_match,
                        "payload_bytes": pub["payload_bytes"], "load1": load1}) + "\n")
# Clean but the publisher fell short of its target (flow control, or a saturated host): a
# higher target would measure the same, so the stepping stops (exit 2).
saturated = pub["target_rate_msg_s"] == 0 or rate < 0.8 * pub["target_rate_msg_s"]
sys.exit(1 if not clean else 2 if saturated else 0)
PY
}

echo "1. zero-loss recording throughput, wmr/sensor (SensorSample), ${STEP_S} s per step"
echo "   (load average at the start: $(cut -d' ' -f1-3 /proc/loadavg))"
rm -f "$OUT/steps.jsonl"
start=$SECONDS
# Recorder and bare subscriber alternate at every rate (the recorder, then the bare subscriber
# at the same target), each stepping up until its first loss (or until the publisher cannot
# reach the target), so both see the machine in nearly the same state. Each QoS has half of the
# budget.
for pacing in ${WMR_BENCH_PACINGS:-lockstep realtime}; do
  pacing_start=$SECONDS
  active="recorder bare"
  for rate in 2000 5000 7000 10000 14000 20000 28000 35000 50000 0; do
    if (( SECONDS - pacing_start > FLOOD_BUDGET_S / 2 )); then
      echo "  ($pacing: its $(( FLOOD_BUDGET_S / 2 )) s of the time budget spent)"
      break
    fi
    still=""
    for sink in $active; do
      flood_step "$pacing" "$rate" "$sink" && still="$still $sink"  # else lost, or saturated
    done
    active=$still
    [[ -z $active ]] && break
  done
done
echo "  ($(( SECONDS - start )) s; load average at the end: $(cut -d' ' -f1-3 /proc/loadavg))"
python3 - "$OUT/steps.jsonl" <<'PY'
import json, sys
steps = [json.loads(l) for l in open(sys.argv[1])]
for pacing in ("lockstep", "realtime"):
    best = {}
    for sink in ("recorder", "bare"):
        mine = [s for s in steps if s["pacing"] == pacing and s.get("sink") == sink]
        clean = [s for s in mine if s["clean"]]
        lossy = [s for s in mine if not s["clean"]]
        if not clean:
            print(f"  {pacing} {sink}: no step without loss")
            continue
        b = max(clean, key=lambda s: s["rate_msg_s"])
        best[sink] = b["rate_msg_s"]
        print(f"  {pacing} {sink}: highest rate with zero loss {b['rate_msg_s']:.0f} msg/s = "
              f"{b['mb_s']:.2f} MB/s of payload ({b['payload_bytes']} B per message, load "
              f"{b['load1']:.1f})"
              + (f"; first loss at {lossy[0]['rate_msg_s']:.0f} msg/s (load "
                 f"{lossy[0]['load1']:.1f})" if lossy else
                 "; no step lost anything (the publisher or the steps ran out: a lower bound)"))
    if "recorder" in best and "bare" in best:
        print(f"  {pacing}: recorder / bare subscriber = {best['recorder'] / best['bare']:.2f} "
              "(goal >= 0.8)")
PY
echo

echo "2. the limit: the same payload bytes to the same disk, no DDS, no encoding"
"$FLOOD" disk --out "$OUT/disk.bin" --count 1000000 >"$OUT/disk.json"
python3 - "$OUT/disk.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
print(f"  {d['messages']} payloads of {d['payload_bytes']} B = {d['bytes'] / 1e6:.0f} MB in "
      f"{d['elapsed_s']:.2f} s: {d['mb_s']:.0f} MB/s = {d['rate_msg_s']:.0f} msg/s "
      "(1 MiB write() calls, fdatasync every second and at the end)")
PY
rm -f "$OUT/disk.bin" "$OUT/flood.mcap"
echo "   the recorder's path after DDS (wmr_recorder_flood pipeline): SerializeCdr -> BoundedQueue"
echo "   -> writer thread -> MCAP (1 MiB chunks, fdatasync per chunk and every second) -> disk"
for mode in "zstd" "lz4" "none" "zstd --no-queue"; do
  # shellcheck disable=SC2086  # $mode is the compression and maybe a flag
  "$FLOOD" pipeline --out "$OUT/pipeline.mcap" --count 1000000 --compression $mode \
    >"$OUT/pipeline.json"
  python3 - "$OUT/pipeline.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
what = "serialize + queue + writer" if d["queue"] else "MCAP writer alone"
print(f"  {d['compression']:4s} {what:27s}: {d['messages']} messages in {d['elapsed_s']:.2f} s = "
      f"{d['rate_msg_s']:9.0f} msg/s, file {d['file_bytes'] / 1e6:.1f} MB; load "
      f"{float(open('/proc/loadavg').read().split()[0]):.1f}")
PY
done
rm -f "$OUT/pipeline.mcap"
echo

echo "3. CPU share during a 20 s real-time session (sessions/paper-controllable-sat-realtime.yaml)"
"$HIL" run "$SRC/sessions/paper-controllable-sat-realtime.yaml" --out "$OUT/rt" --duration 20 \
  --domain $(( DOMAIN + 1 )) --quiet 2>"$OUT/rt.log" &
hil=$!
python3 - "$hil" <<'PY'
import os, sys, time
hil = sys.argv[1]
tck = os.sysconf("SC_CLK_TCK")
def stat(pid):
    with open(f"/proc/{pid}/stat") as f:
        s = f.read()
    comm = s[s.index("(") + 1:s.rindex(")")]
    rest = s[s.rindex(")") + 2:].split()
    # fields 4 (ppid), 14 (utime), 15 (stime), 22 (starttime), counted from 1
    return comm, rest[1], int(rest[11]) + int(rest[12]), int(rest[19])
def uptime():
    with open("/proc/uptime") as f:
        return float(f.read().split()[0])
last = {}   # comm -> (cpu ticks, wall s since start) at the latest sample
first = {}  # comm -> the first sample 2 s or more after the process started
while os.path.exists(f"/proc/{hil}"):
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            comm, ppid, cpu, start = stat(pid)
        except (OSError, ValueError, IndexError):
            continue
        if ppid != hil or comm not in ("wmr-record", "wmr-plant", "wmr-controller"):
            continue
        wall = uptime() - start / tck
        last[comm] = (cpu / tck, wall)
        if wall >= 2.0 and comm not in first:
            first[comm] = (cpu / tck, wall)
    time.sleep(0.1)
for comm in ("wmr-record", "wmr-plant", "wmr-controller"):
    if comm not in last:
        print(f"  {comm}: not seen")
        continue
    cpu, wall = last[comm]
    line = f"  {comm:15s} {cpu:6.2f} s CPU in {wall:5.1f} s = {100 * cpu / wall:5.1f} % of one core"
    if comm in first and last[comm][1] > first[comm][1] + 1:
        c0, w0 = first[comm]
        line += f"; steady (from 2 s on) {100 * (cpu - c0) / (wall - w0):5.1f} %"
    print(line)
PY
wait "$hil" || echo "  wmr-hil run exit $?: $(tail -3 "$OUT/rt.log")"
ls -l "$OUT/rt/"*.mcap 2>/dev/null | awk '{print "  recording: " $5 " bytes, " $9}'
