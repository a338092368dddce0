"""The recorder's and the replayer's less travelled options, each run at least once and checked in
the files by the independent reader (tests/mcap-js/verify.mjs --seq):

- wmr-record --split-bytes: several files whose union holds every seq once, none lost or doubled
  at a split;
- wmr-record --split-seconds: more than one file;
- wmr-replay --start S, with S a third into the source's sensor samples (in log time, which in
  lockstep is as fast as the machine ran): its first sensor seq is above 0, and from there on
  every seq is there;
- wmr-replay --loop: more than one pass (each seq several times) until stopped;
- wmr-replay --paused: nothing published before SIGUSR1, everything after it.

The source is a 3 s lockstep session recorded by wmr-hil (301 samples per cyclic topic).
Domains 96-99, none of the other tests'.
"""
import json
import signal
import subprocess
import time

from rectest import SOURCE, binary, check, main, run, start_recorder, stop

CYCLIC = ("wmr/command", "wmr/controller_state", "wmr/ground_truth", "wmr/sensor")
N = 301  # 3 s at 10 ms, seq 0..300


def seqs(mcap):
    r = subprocess.run(["node", str(SOURCE / "tests/mcap-js/verify.mjs"), "--seq", str(mcap)],
                       capture_output=True, text=True, timeout=60)
    check(r.returncode == 0, f"verify.mjs {mcap.name}: {r.stderr}")
    info = json.loads(r.stdout)
    check(info["complete"], f"{mcap.name} is not a complete file")
    return info


def replay(a, domain, *extra, rate="0", timeout=60):
    r = run([binary("wmr-replay"), str(a), "--domain", str(domain), "--pacing", "lockstep",
             "--rate", rate, "--wait-readers", "1", "--exclude", "wmr/health"] + list(extra),
            timeout)
    check(r.returncode == 0, f"wmr-replay {' '.join(extra)}: exit {r.returncode}: {r.stderr[-1500:]}")


STARTED = []  # every process this test starts: none may outlive it, whatever fails


def recorder(tmp, domain, out, *extra):
    p = start_recorder(tmp, domain, out, "lockstep", ["--exclude", "wmr/health"] + list(extra))
    STARTED.append(p)
    return p


def spawn(args, **kw):
    p = subprocess.Popen(args, **kw)
    STARTED.append(p)
    return p


def test(tmp):
    try:
        body(tmp)
    finally:
        for p in STARTED:
            if p.poll() is None:
                p.kill()
                p.wait()


def body(tmp):
    r = run([binary("wmr-hil"), "run", str(SOURCE / "sessions/paper-controllable-sat-lockstep.yaml"),
             "--out", str(tmp / "A"), "--duration", "3", "--domain", "96", "--quiet"], 60)
    check(r.returncode == 0, f"wmr-hil: exit {r.returncode}: {r.stderr[-1500:]}")
    a = tmp / "A" / "paper-controllable-sat-lockstep.mcap"
    src_info = seqs(a)
    src = src_info["seq_per_topic"]
    for t in CYCLIC:
        check(src[t]["distinct"] == N and src[t]["messages"] == N, f"source {t}: {src[t]}")
    # Log times (ns): the lockstep run's cycles took as long as this machine needed for them.
    file_first = int(src_info["first_log_time"])
    sensor_first = int(src["wmr/sensor"]["first_log_time"])
    sensor_span_s = (int(src["wmr/sensor"]["last_log_time"]) - sensor_first) / 1e9
    check(sensor_span_s > 0, f"source sensor log times span {sensor_span_s} s")

    # --split-bytes: the union of the files holds each seq exactly once.
    rec = recorder(tmp, 97, tmp / "split.mcap", "--split-bytes", "60000", "--chunk-bytes", "16384")
    replay(a, 97)
    check(stop(rec) == 0, "wmr-record --split-bytes did not stop cleanly")
    parts = sorted(tmp.glob("split_*.mcap"))
    check(len(parts) >= 2, f"--split-bytes 60000 wrote {len(parts)} file(s)")
    per_topic = {t: {} for t in CYCLIC}
    for part in parts:
        for t, q in seqs(part)["seq_per_topic"].items():
            if t in per_topic:
                per_topic[t][part.name] = q
    for t in CYCLIC:
        total = sum(q["messages"] for q in per_topic[t].values())
        distinct = sum(q["distinct"] for q in per_topic[t].values())
        lo = min(q["min"] for q in per_topic[t].values())
        hi = max(q["max"] for q in per_topic[t].values())
        check(total == N and distinct == N and lo == 0 and hi == N - 1,
              f"{t} over {len(parts)} split files: {per_topic[t]}")
    print(f"--split-bytes: {len(parts)} files, each cyclic topic's {N} seqs once across them")

    # --split-seconds: replayed at a rate that stretches the sensor samples over ~3 s, a 1 s split
    # makes several files.
    rec = recorder(tmp, 98, tmp / "secs.mcap", "--split-seconds", "1")
    replay(a, 98, rate=f"{sensor_span_s / 3.0:.6f}")
    check(stop(rec) == 0, "wmr-record --split-seconds did not stop cleanly")
    secs = sorted(tmp.glob("secs_*.mcap"))
    check(len(secs) >= 2, f"--split-seconds 1 over a 3 s replay wrote {len(secs)} file(s)")
    print(f"--split-seconds: {len(secs)} files")

    # --start: a third into the sensor samples (seconds from the file's first message).
    start_s = (sensor_first - file_first) / 1e9 + sensor_span_s / 3.0
    rec = recorder(tmp, 99, tmp / "start.mcap")
    replay(a, 99, "--start", f"{start_s:.6f}")
    check(stop(rec) == 0, "wmr-record (for --start) did not stop cleanly")
    s = seqs(tmp / "start.mcap")["seq_per_topic"]["wmr/sensor"]
    check(0 < s["min"] < N - 1 and s["max"] == N - 1 and s["distinct"] == s["max"] - s["min"] + 1
          and s["duplicates"] == 0,
          f"--start {start_s:.4f}: sensor seqs {s}, expected k..300 for some k > 0, no gap")
    print(f"--start {start_s:.4f} s: sensor seq {s['min']}..{s['max']}")

    # --loop: several passes until stopped.
    rec = recorder(tmp, 97, tmp / "loop.mcap")
    loop = spawn([binary("wmr-replay"), str(a), "--domain", "97", "--pacing",
                             "lockstep", "--rate", "0", "--wait-readers", "1", "--topics",
                             "wmr/sensor", "--loop"], stderr=open(tmp / "loop.log", "w"))
    time.sleep(4)
    check(loop.poll() is None, f"wmr-replay --loop ended by itself: {(tmp / 'loop.log').read_text()}")
    check(stop(loop) == 0, "wmr-replay --loop did not stop cleanly on SIGTERM")
    check(stop(rec) == 0, "wmr-record (for --loop) did not stop cleanly")
    s = seqs(tmp / "loop.mcap")["seq_per_topic"]["wmr/sensor"]
    check(s["distinct"] == N and s["messages"] >= 2 * N,
          f"--loop for 4 s: sensor {s}, expected every seq at least twice")
    print(f"--loop: {s['messages']} sensor messages = {s['messages'] / N:.1f} passes")

    # --paused: nothing before SIGUSR1.
    rec = recorder(tmp, 98, tmp / "paused.mcap")
    paused = spawn([binary("wmr-replay"), str(a), "--domain", "98", "--pacing",
                               "lockstep", "--rate", "0", "--wait-readers", "1", "--topics",
                               "wmr/sensor", "--paused"], stdin=subprocess.DEVNULL,
                              stderr=open(tmp / "paused.log", "w"))
    time.sleep(1.5)
    check(paused.poll() is None, f"--paused did not wait: {(tmp / 'paused.log').read_text()}")
    resumed_ns = time.time_ns()  # the recorder's log time is CLOCK_REALTIME
    paused.send_signal(signal.SIGUSR1)
    check(paused.wait(30) == 0, f"wmr-replay --paused: exit {paused.returncode}")
    check(stop(rec) == 0, "wmr-record (for --paused) did not stop cleanly")
    info = seqs(tmp / "paused.mcap")
    s = info["seq_per_topic"]["wmr/sensor"]
    check(s["distinct"] == N and s["messages"] == N, f"--paused: sensor {s}")
    first = int(info["first_log_time"])
    check(first >= resumed_ns - 5_000_000,
          f"--paused: first sample received {(resumed_ns - first) / 1e6:.1f} ms before SIGUSR1")
    print(f"--paused: first sample {(first - resumed_ns) / 1e6:.1f} ms after SIGUSR1, all {N} then")


if __name__ == "__main__":
    main(test)
