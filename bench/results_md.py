#!/usr/bin/env python3
"""Writes bench/RESULTS.md from the raw outputs bench/run-all.sh left in OUT_DIR.
Usage: results_md.py OUT_DIR RESULTS.md"""

import json
import os
import platform
import re
import sys

OUT, DEST = sys.argv[1], sys.argv[2]


def read(name, default=""):
    try:
        with open(os.path.join(OUT, name)) as f:
            return f.read().strip()
    except OSError:
        return default


def load(name):
    try:
        with open(os.path.join(OUT, name)) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def rc(name):
    return read(name + ".rc", "not run")


def fmt(v, nd=1):
    if v is None:
        return "–"
    if isinstance(v, (int,)) or (isinstance(v, float) and v.is_integer() and abs(v) >= 100):
        return f"{v:.0f}"
    return f"{v:.{nd}f}"


def verdict(value, limit):
    if value is None:
        return "not measured"
    if value <= limit:
        return f"**met** ({fmt(limit - value)} µs under)"
    return f"**missed** by {fmt(value - limit)} µs ({value / limit:.1f}× the target)"


def cpu_model():
    with open("/proc/cpuinfo") as f:
        for line in f:
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    return platform.processor() or "unknown"


lines = []
w = lines.append
before, after = read("loadavg_before"), read("loadavg_after")
ncpu = os.cpu_count()
w("# Benchmark results (`bench/run-all.sh`)")
w("")
tree = read("tree") or "unknown"
tree_text = {"clean": "a clean tree: the figures are the commit's",
             "dirty": "a DIRTY tree: tracked files differed from the commit"}.get(tree, "tree state unknown")
w(f"Written by `bench/run-all.sh` from one run, {read('started')} → {read('finished')}, at "
  f"commit {read('commit')} ({tree_text}). Raw outputs were in `{OUT}`.")
w("")
w("## Machine and load")
w("")
w(f"- CPU: {cpu_model()}, {ncpu} cores (`nproc`); kernel {platform.release()}; "
  f"cpufreq governor: {read('/sys/devices/system/cpu/cpu0/cpufreq/scaling_governor') or 'not readable (VM)'}")
try:
    load1 = max(float(before.split()[0]), float(after.split()[0]))
except (IndexError, ValueError):
    load1 = None
if load1 is not None and load1 < 1.0:
    context = ("The machine was otherwise idle (1-minute load below 1 before and after). It is a "
               "virtual machine: an idle vCPU halts and waking it costs tens of µs, so an idle run "
               "is not necessarily the fastest one; the baselines of the same run share that "
               "cost, and the ratios against them are the figures to read.")
else:
    context = ("The machine is shared: other builds and tests ran on these "
               f"{ncpu} cores during the run, so every figure below includes their CPU "
               "contention. Absolute microseconds are pessimistic and move between runs; the "
               "baselines were measured in the same run, under the same load, and the ratios "
               "against them are the figures to read.")
w(f"- **Load average before: {before}; after: {after}** (1, 5, 15 min). {context}")
top = read("top_before")
if top:
    w("- Busiest processes at the start (`ps -eo pcpu,comm`): " +
      ", ".join(" ".join(l.split()[::-1]) for l in top.splitlines()[1:6]))
w("")

# ---- targets -----------------------------------------------------------------------------------
quick = load("latency_quick.json")
wake = load("wakeup.json")
confs = quick["configurations"] if quick else []


def rtt(c, k):
    return c.get("rtt_us", {}).get(k) if c else None


# The matrix runs REPEATS times in a row (latency_quick.json, latency_quick_2.json, ...): on this
# VM one run's p50 moves by tens of µs, so each target is judged on the median over the runs and
# the range is shown next to it.
runs = [r for r in [quick] + [load(f"latency_quick_{k}.json") for k in range(2, 10)] if r]


def entries_of(run):
    return {c["name"]: c for c in run["configurations"]}


def wmr_in(run, transport, rel):
    for c in run["configurations"]:
        if (c.get("kind") == "wmr" and c.get("transport") == transport
                and c.get("reliability") == rel and c.get("dispatch") == "listener"
                and c.get("payload") == "sensor" and c.get("mode") == "afap"
                and c.get("relays", 0) == 0 and c.get("echo", "wmr-latency") == "wmr-latency"
                and "error" not in c):
            return c
    return None


def wmr_entry(transport, rel):
    """The first run's entry of that configuration (None if it is missing or failed)."""
    return wmr_in(quick, transport, rel) if quick else None


def base_in(run, c, kind):
    name = (c or {}).get("vs_baselines", {}).get(kind)
    b = entries_of(run).get(name) if name else None
    return b if b and "error" not in b else None


def median(xs):
    xs = sorted(x for x in xs if x is not None)
    if not xs:
        return None
    n = len(xs)
    return xs[n // 2] if n % 2 else (xs[n // 2 - 1] + xs[n // 2]) / 2


def spread(xs):
    xs = [x for x in xs if x is not None]
    if not xs:
        return "–"
    m = median(xs)
    return f"{fmt(m)}" + (f" ({fmt(min(xs))}–{fmt(max(xs))})" if len(xs) > 1 else "")


def across(transport, rel, fn):
    """fn(run, wmr entry) for every run where the configuration ran without error."""
    out = []
    for run in runs:
        c = wmr_in(run, transport, rel)
        if c:
            out.append(fn(run, c))
    return out


w("## The issue's targets")
w("")
w("RTT = two-process DDS round trip of a `SensorSample` answered by a `Command` "
  "(`wmr-latency --quick`, listener dispatch, afap, 2000 round trips after 100 warm-up). "
  "\"bare\" = `wmr-latency-bare-dds`: the same XML profiles, topics and listener dispatch with "
  "no wmr-hil code, measured in the same invocation right after. \"raw UDP\" = the floor: one "
  "104-byte datagram each way between two processes on 127.0.0.1. "
  f"The matrix ran {len(runs)} time(s) back to back; each figure is the median over the runs, "
  "with the smallest and largest run in brackets, and the verdict is on the median.")
w("")
w("| target | transport | measured | bare (same runs) | raw UDP (same runs) | verdict |")
w("|---|---|---|---|---|---|")
if not runs:
    w(f"| RTT targets | – | wmr-latency --quick failed (exit {rc('latency_quick')}) | – | – | "
      "not measured |")
for transport in ["udp", "shm"]:
    for rel, p50_lim, p99_lim in [("best_effort", 40, 100), ("reliable", 80, 200)]:
        if not across(transport, rel, lambda run, c: c):
            continue
        label = "BEST_EFFORT" if rel == "best_effort" else "RELIABLE"
        for q, lim in (("p50", p50_lim), ("p99", p99_lim)):
            mine = across(transport, rel, lambda run, c: rtt(c, q))
            bare = across(transport, rel, lambda run, c: rtt(base_in(run, c, "bare_fastdds"), q))
            udp = across(transport, rel, lambda run, c: rtt(base_in(run, c, "raw_udp"), q))
            w(f"| {label} listener RTT {q} ≤ {lim} µs | {transport} | {spread(mine)} µs | "
              f"{spread(bare)} | {spread(udp)} | {verdict(median(mine), lim)} |")
for transport in ["udp", "shm"]:
    for rel in ["best_effort", "reliable"]:
        for q, lim, what in (("p50", 10, "framework overhead p50 ≤ 10 µs over bare"),
                             ("p99", 30, "framework p99 within 30 µs of bare")):
            def diff(run, c):
                b = base_in(run, c, "bare_fastdds")
                return rtt(c, q) - rtt(b, q) if b else None

            def ratio(run, c):
                b = base_in(run, c, "bare_fastdds")
                return rtt(c, q) / rtt(b, q) if b else None

            d = [x for x in across(transport, rel, diff) if x is not None]
            if not d:
                continue
            r = [x for x in across(transport, rel, ratio) if x is not None]
            w(f"| {what} ({rel}) | {transport} | {spread(d)} µs | ratio "
              f"{median(r):.2f} ({min(r):.2f}–{max(r):.2f}) | – | {verdict(median(d), lim)} |")
if wake:
    lat = wake["lateness_us"]
    w(f"| 10 ms wake-up lateness p50 ≤ 100 µs | – | {fmt(lat['p50'])} µs (p99 {fmt(lat['p99'])}, "
      f"max {fmt(lat['max'])}) | – | – (no lower floor measured: this is the kernel's timer) | "
      f"{verdict(lat['p50'], 100)} |")
    ov = wake["overrun_pct"]
    w(f"| 10 ms loop overruns ≤ 1 % | – | {wake['overruns']} of {wake['cycles']} cycles "
      f"({ov:.2f} %), {wake['skipped_slots']} slots skipped | – | – | "
      + ("**met**" if ov <= 1.0 else f"**missed** by {ov - 1.0:.2f} points") + " |")
else:
    w(f"| 10 ms wake-up | – | wmr-latency wakeup failed (exit {rc('wakeup')}) | – | – | "
      "not measured |")
# Issue 14's recorder item: wmr-record's zero-loss rate next to the bare subscriber's, same run
# (bench/recorder_bench.sh prints both and the ratio; recorder/BENCHMARK.md).
rec_log = read("recorder_bench.log")
rec_rate = re.search(r"realtime recorder: highest rate with zero loss (\d+) msg/s", rec_log)
bare_rate = re.search(r"realtime bare: highest rate with zero loss (\d+) msg/s", rec_log)
rec_ratio = re.search(r"realtime: recorder / bare subscriber = ([0-9.]+)", rec_log)
if rec_ratio:
    r = float(rec_ratio.group(1))
    w(f"| recorder zero-loss SensorSample rate ≥ 0.8 × bare subscriber (real-time QoS) | udp | "
      f"{rec_rate.group(1)} msg/s | {bare_rate.group(1)} msg/s (ratio {r:.2f}) | – | "
      + ("**met**" if r >= 0.8 else f"**missed** ({r:.2f} < 0.8)") + " |")
elif rec_log:
    w("| recorder zero-loss rate ≥ 0.8 × bare subscriber (real-time QoS) | udp | no ratio: a "
      "sink had no clean step (recorder_bench.log) | – | – | not measured |")
w("")
w("A negative overhead means wmr-hil's endpoint was faster than the bare one: the two differ "
  "run to run by more than the 10/30 µs targets in either direction (see the ranges), so a "
  "single met or missed overhead line is noise; the medians and the ratio ranges over all four "
  "configurations are the reading.")
def bare_sentence():
    """What this run says about the bare Fast DDS ping-pong against wmr-hil's, from the numbers."""
    parts = []
    for rel in ("best_effort", "reliable"):
        c = wmr_entry("udp", rel)
        b = base_in(quick, c, "bare_fastdds") if c else None
        if c is None or b is None or not rtt(c, "p50") or not rtt(b, "p50"):
            continue
        parts.append((rel, rtt(c, "p50"), rtt(b, "p50")))
    if not parts:
        return "No bare Fast DDS baseline was measured in this run."
    text = "The bare Fast DDS ping-pong (no wmr-hil code, same profiles) measured " + "; ".join(
        f"p50 {fmt(bp)} µs against wmr-hil's {fmt(wp)} µs ({rel})" for rel, wp, bp in parts) + "."
    if all(abs(wp - bp) <= 0.15 * bp for _, wp, bp in parts):
        text += (" wmr-hil's layer is within 15 % of it on every line, so the distance to the "
                 "targets is the middleware's and the QoS's, not this project's code.")
    else:
        text += (" On at least one line wmr-hil's layer differs from it by more than 15 %: that "
                 "part of the distance is this project's.")
    return text


udp_floor = None
for c in confs:
    if c.get("kind") == "raw_udp":
        udp_floor = rtt(c, "p50")
        break
if udp_floor:
    be = wmr_entry("udp", "best_effort")
    re_ = wmr_entry("udp", "reliable")
    w("")
    w(f"The absolute RTT targets against this run's floor: raw UDP p50 was {fmt(udp_floor)} µs, so "
      f"the BEST_EFFORT p50 target (40 µs) is {40 / udp_floor:.1f}× the floor and the RELIABLE one "
      f"(80 µs) {80 / udp_floor:.1f}×; the DDS round trips measured "
      f"{rtt(be, 'p50') / udp_floor:.1f}× (udp best_effort) and "
      f"{rtt(re_, 'p50') / udp_floor:.1f}× (udp reliable). " + bare_sentence() + " The section "
      "\"What the endpoint QoS costs\" below runs the same ping-pong without the 15 ms deadline "
      "and the liveliness lease, on the same machine in the same suite.")
w("")

# ---- wmr-latency quick table --------------------------------------------------------------------
w("## DDS round trip, all `--quick` configurations")
w("")
w(f"`wmr-latency --quick --baselines --json` (exit {rc('latency_quick')}, "
  f"{fmt(float(read('latency_quick.seconds', '0') or 0))} s). RTT in µs, nearest-rank "
  "percentiles, ping side's CLOCK_MONOTONIC; lost = sent − received.")
w("")
w("| configuration | kind | p50 | p90 | p99 | p99.9 | max | lost | p50 / raw UDP | p50 / bare |")
w("|---|---|---|---|---|---|---|---|---|---|")
for c in confs:
    vs = c.get("vs_baselines", {})
    u = c.get("rtt_us", {})
    w(f"| {c['name']} | {c['kind']} | {fmt(u.get('p50'))} | {fmt(u.get('p90'))} | "
      f"{fmt(u.get('p99'))} | {fmt(u.get('p99_9'))} | {fmt(u.get('max'))} | "
      f"{fmt(c.get('samples', {}).get('lost'))} | {fmt(vs.get('p50_over_raw_udp'), 2)} | "
      f"{fmt(vs.get('p50_over_bare_fastdds'), 2)} |")
w("")

# ---- wake-up ------------------------------------------------------------------------------------
w("## 10 ms loop wake-up jitter")
w("")
if wake:
    lat = wake["lateness_us"]
    w(f"`wmr-latency wakeup --seconds 10 --period-ms 10`: {wake['method']}. Timer slack: "
      f"{wake['timer_slack']}. {wake['cycles']} cycles; lateness µs: min {fmt(lat['min'])}, p50 "
      f"{fmt(lat['p50'])}, p90 {fmt(lat['p90'])}, p99 {fmt(lat['p99'])}, p99.9 "
      f"{fmt(lat['p99_9'])}, max {fmt(lat['max'])}; overruns {wake['overruns']} "
      f"({wake['overrun_pct']:.2f} %), skipped slots {wake['skipped_slots']}. Load average "
      f"before / after this step: {wake['machine'].get('loadavg', '?')} / {wake.get('loadavg_after', '?')}.")
else:
    w(f"not measured (exit {rc('wakeup')}); see wakeup.log")
w("")

# ---- loop budget --------------------------------------------------------------------------------
budget = load("budget.json")
HOPS = ["sensor_to_command", "sensor_to_state", "state_to_command", "command_to_applied",
        "sensor_to_applied", "slack_to_period"]
w("## Real-time loop budget (recorded session)")
w("")
w("`wmr-hil run sessions/paper-controllable-sat-realtime.yaml --duration 10 --domain 191` "
  "(recorder on), then `wmr-latency budget FILE.mcap --json --plot`: per cycle, differences of "
  "the writers' stamp_ns (CLOCK_MONOTONIC, one host) joined by seq.")
w("")
if budget:
    cy = budget["cycles"]
    w(f"{cy['seqs']} seqs; {cy['with_sensor']} sensor, {cy['with_command']} command, "
      f"{cy['with_ground_truth']} ground-truth samples recorded; {cy['applied_own_command']} "
      f"cycles applied their own command, {cy['applied_older_or_safe_command']} an older one or "
      f"the safe state; sensor_to_command over the period: {cy['sensor_to_command_over_period']}.")
    w("")
    w("| hop | n | min µs | p50 µs | p90 | p99 | max | p50 % of 10 ms | p99 % | max % |")
    w("|---|---|---|---|---|---|---|---|---|---|")
    for name in HOPS:
        h = budget["hops"][name]
        u, s = h["us"], h["share_of_period_pct"] or {}
        w(f"| {name} | {u['samples']} | {fmt(u['min'])} | {fmt(u['p50'])} | {fmt(u['p90'])} | {fmt(u['p99'])} | "
          f"{fmt(u['max'])} | {fmt(s.get('p50'), 2)} | {fmt(s.get('p99'), 2)} | "
          f"{fmt(s.get('max'), 2)} |")
    w("")
    w("What each hop measures:")
    w("")
    for name in HOPS:
        h = budget["hops"][name]
        w(f"- `{name}` ({h['from']} → {h['to']}): {h['measures']}")
else:
    w(f"not measured (session exit {rc('budget_session')}, budget exit {rc('budget')})")
w("")

# ---- google benchmark ---------------------------------------------------------------------------
for name, title, what in [
        ("core_bench", "Functional core (`bench/wmr_core_bench`)",
         "Google Benchmark, one thread, default repetitions; real and CPU time per iteration."),
        ("codec_bench", "Wire codecs (`bench/wmr_codec_bench`)",
         "Google Benchmark. CdrEncode/CdrDecode: the generated PubSubType's serialize() into a "
         "SerializedPayload_t (4-byte encapsulation included) and deserialize() back, `bytes` = "
         "payload length. SerialEncode: wmr::serial::EncodeTo (SI → fixed-point wire struct, CRC, "
         "COBS) into a reserved vector; SerialDecode: one whole frame through StreamDecoder::Push; "
         "`bytes` = encoded frame with delimiters.")]:
    j = load(name + ".json")
    w(f"## {title}")
    w("")
    w(what + f" (exit {rc(name)}.)")
    w("")
    if not j:
        w("no output")
        w("")
        continue
    w("| benchmark | real time | CPU time | iterations | counters |")
    w("|---|---|---|---|---|")
    for b in j.get("benchmarks", []):
        unit = b.get("time_unit", "ns")
        ctr = {k: v for k, v in b.items() if k not in {
            "name", "family_index", "per_family_instance_index", "run_name", "run_type",
            "repetitions", "repetition_index", "threads", "iterations", "real_time", "cpu_time",
            "time_unit", "aggregate_name", "aggregate_unit", "label", "error_occurred",
            "error_message"}}
        cs = ", ".join(f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}" for k, v in ctr.items())
        w(f"| {b['name']} | {b['real_time']:.4g} {unit} | {b['cpu_time']:.4g} {unit} | "
          f"{b['iterations']} | {cs} |")
    ctx = j.get("context", {})
    w("")
    w(f"Library context: {ctx.get('num_cpus', '?')} CPUs at {ctx.get('mhz_per_cpu', '?')} MHz, "
      f"Google Benchmark library build type {ctx.get('library_build_type', '?')} (Debian's "
      "package; the measured code is the build dir's own, RelWithDebInfo -O2 -g in the shipped "
      "configuration), load average at its start "
      f"{ctx.get('load_avg', '?')}.")
    w("")


def verbatim(name, title, method):
    w(f"## {title}")
    w("")
    w(method + f" Exit {rc(name)}, {fmt(float(read(name + '.seconds', '0') or 0))} s. Its output, "
      "verbatim:")
    w("")
    w("```")
    w(read(name + ".log", "(no output)")[-6000:])
    w("```")
    w("")


if os.path.exists(os.path.join(OUT, "lockstep_speed.rc")):
    verbatim("lockstep_speed", "The whole lockstep run (`bench/lockstep_speed.py BUILD --runs 3`)",
             "The whole `wmr-hil run` of the 140 s lockstep paper session (start-up, discovery, "
             "cycles, teardown and outputs), recorder on and off, against the bare Fast DDS "
             "round trips of the same lockstep profiles, interleaved, 3 runs; CPU time from each "
             "process's getrusage in its stats file.")
if os.path.exists(os.path.join(OUT, "sigkill_loss.rc")):
    verbatim("sigkill_loss", "What a SIGKILL of the recorder loses (`bench/sigkill_loss.py 5`)",
             "A 10 s real-time session recorded and the recorder SIGKILLed at a random time "
             "between 2 and 7 s, 5 times: the time between the last message the independent "
             "reader finds in the file and the kill (the recorder closes a chunk every 1 s).")
if os.path.exists(os.path.join(OUT, "soak.rc")):
    verbatim("soak", "Soak: one long real-time HIL session (`bench/soak.py`)",
             "sessions/hil-robot-emulated.yaml with the recorder on (wmr-controller, "
             "wmr-serial-bridge --role robot, wmr-board-sim, wmr-record, wmr-hil) for "
             "WMR_SOAK_S seconds: each process's VmRSS from its first sample after start-up to "
             "its last, and the session's deadline misses, safe-state entries, late commands "
             "and lost samples. Goal: flat memory, 0 safe-state entries, 0 lost samples.")
if os.path.exists(os.path.join(OUT, "latency_security.rc")):
    verbatim("latency_security", "What DDS Security costs (`wmr-latency --security off,on`)",
             "Each configuration (sensor payload, listener dispatch, udp, best effort and "
             "reliable) without and with DDS Security (authentication builtin.PKI-DH, access "
             "control, AES-GCM on every submessage and payload: the governance of "
             "`scripts/make-pki.sh`), side by side in the same run; `vs_unsecured` is the "
             "secured side's percentile over the plain one's (latency/README.md).")
if os.path.exists(os.path.join(OUT, "sweep_bench.rc")):
    verbatim("sweep_bench", "In-process runs and sweeps (`bench/sweep_bench.py BUILD --runs 15`)",
             "The whole `wmr-sim` process of the 140 s paper scenario (fork to exit: start-up, "
             "the loop, samples.csv and summary.json), 15 runs after one warm-up, goal >= 3000x "
             "real time; and `wmr-sweep sweeps/controllable-random.yaml` (100 runs) on 1 thread "
             "and on every core, in runs per second against the wmr-sim processes per second of "
             "the same benchmark.")
verbatim("session_bench", "Sessions (`bench/session_bench.sh`)",
         "The lockstep 140 s paper session over DDS against the bare ping-pong round trips it is "
         "made of (same QoS, same run), and a 20 s real-time session's loop figures from "
         "plant.stats.json.")
if os.path.exists(os.path.join(OUT, "qos_ablation.rc")):
    verbatim("qos_ablation", "What the endpoint QoS costs (`bench/qos_ablation.sh BUILD 3 3000`)",
             "The BEST_EFFORT ping-pong on `config/dds/loopback.xml` as shipped and on variants "
             "without its `<deadline>` (15 ms) and/or `<liveliness>` (AUTOMATIC, 100 ms lease) "
             "policies, each with its bare Fast DDS baseline on the same file; 3 interleaved runs "
             "per variant. Both policies are served by timers on the participant's event thread "
             "(the deadline is re-armed for every sample; the writer's liveliness is asserted "
             "and the reader's lease checked): inferred from these figures, not traced inside "
             "Fast DDS. What removing each policy gains in this run is in the rows themselves.")
if os.path.exists(os.path.join(OUT, "recorder_bench.rc")):
    verbatim("recorder_bench", "Recorder (`bench/recorder_bench.sh`)",
             "Owned by the recorder's engineers; method in recorder/BENCHMARK.md.")
if os.path.exists(os.path.join(OUT, "serial_bench.rc")):
    verbatim("serial_bench", "Serial bridge (`bench/serial_bench.sh BUILD 10`)",
             "Owned by the serial bridge's engineers; method in serial_bridge/BENCHMARK.md; run "
             "here with 10 s per session instead of its default 30 s to bound the suite.")
if os.path.exists(os.path.join(OUT, "firmware_bench.rc")):
    verbatim("firmware_bench", "Firmware in the loop (`bench/firmware_bench.py BUILD 10`)",
             "The main board's PIC16F877 firmware (firmware/README.md): flash and RAM from "
             "gpasm's listing; the turnaround the gpsim module measures in instruction cycles "
             "(end of a SIM_SENSOR on RC7 to the BOARD_SETPOINT's start bit on RC6: the law, the "
             "wire conversion, the frame and its CRC) at 100 Hz in real time, of the 50 000 of a "
             "10 ms cycle at 20 MHz; gpsim's CPU share (getrusage over wall time) in that run; "
             "gpsim free running; and a 15 s hil-controller-gpsim session through wmr-hil.")

w("## Steps")
w("")
w("```")
w(read("run.log"))
w("```")
with open(DEST, "w") as f:
    f.write("\n".join(lines) + "\n")
