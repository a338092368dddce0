#!/usr/bin/env bash
# What the shipped endpoint QoS costs per round trip: the BEST_EFFORT sensor -> command ping-pong
# of wmr-latency (listener dispatch, afap, with its bare Fast DDS baseline on the same profiles)
# on config/dds/loopback.xml as shipped and on three variants written from it here: without the
# <deadline> policies (15 ms), without the <liveliness> policies (AUTOMATIC, lease 100 ms), and
# without both. Each variant runs REPS times, interleaved, and the table gives the median p50 and
# p99 over the runs with their range. Prints figures; not a test. Loopback only (the variants
# keep the participant profile untouched).
#
#   bench/qos_ablation.sh [BUILD_DIR] [REPS] [COUNT]      (default build, 3, 3000)
set -euo pipefail
src="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$(cd "${1:-${src}/build}" && pwd)"
reps="${2:-3}"
count="${3:-3000}"
lat="${build}/latency/wmr-latency"
[ -x "${lat}" ] || { echo "qos_ablation.sh: ${lat} not built" >&2; exit 2; }
out="$(mktemp -d /tmp/wmr-qos-ablation.XXXXXX)"
trap 'rm -rf "${out}"' EXIT

python3 - "${src}/config/dds/loopback.xml" "${out}" <<'PY'
import re, sys
shipped, out = open(sys.argv[1]).read(), sys.argv[2]
drop = lambda s, tag: re.sub(rf"<{tag}>.*?</{tag}>", "", s, flags=re.S)
variants = {"shipped": shipped, "no_deadline": drop(shipped, "deadline"),
            "no_liveliness": drop(shipped, "liveliness"),
            "neither": drop(drop(shipped, "deadline"), "liveliness")}
for name, text in variants.items():
    open(f"{out}/{name}.xml", "w").write(text)
PY

echo "machine: $(nproc) CPUs, $(sed -n 's/^model name\s*: //p' /proc/cpuinfo | head -1), kernel $(uname -r)"
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
for rep in $(seq "${reps}"); do
  for v in shipped no_deadline no_liveliness neither; do
    "${lat}" --profiles "${out}/${v}.xml" --reliability best_effort --payload sensor \
      --count "${count}" --baselines --domain 150 --log-level warn \
      --json "${out}/${v}_${rep}.json" > "${out}/${v}_${rep}.log" 2>&1 ||
      echo "  ${v} run ${rep}: wmr-latency exit $? (see its JSON)"
  done
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"

python3 - "${out}" "${reps}" "${count}" <<'PY'
import json, statistics, sys
out, reps, count = sys.argv[1], int(sys.argv[2]), sys.argv[3]
print(f"BEST_EFFORT SensorSample -> Command RTT [us], listener, afap, {count} round trips per run, "
      f"median over {reps} runs (min-max); cpu = % of one core, ping/echo, median")
print(f"{'endpoint QoS':15s} {'kind':13s} {'p50':>22s} {'p99':>22s} {'cpu':>9s}")
def cell(xs):
    return f"{statistics.median(xs):6.1f} ({min(xs):6.1f}-{max(xs):6.1f})" if xs else "-"
for v in ["shipped", "no_deadline", "no_liveliness", "neither"]:
    for kind in ["wmr", "bare_fastdds"]:
        p50, p99, cp, ce = [], [], [], []
        for rep in range(1, reps + 1):
            try:
                d = json.load(open(f"{out}/{v}_{rep}.json"))
            except (OSError, ValueError):
                continue
            for c in d["configurations"]:
                if c.get("kind") == kind and "error" not in c:
                    p50.append(c["rtt_us"]["p50"]); p99.append(c["rtt_us"]["p99"])
                    cp.append(c["cpu"]["ping"]["percent_of_one_core"])
                    ce.append(c["cpu"]["echo"]["percent_of_one_core"])
        cpu = f"{statistics.median(cp):.0f}/{statistics.median(ce):.0f}" if cp else "-"
        print(f"{v:15s} {kind:13s} {cell(p50):>22s} {cell(p99):>22s} {cpu:>9s}")
PY
