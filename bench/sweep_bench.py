#!/usr/bin/env python3
"""In-process runs: the whole `wmr-sim` process of the 140 s paper scenario (start-up, loop,
samples.csv and summary.json written) against `wmr-sweep` runs per second on 1 thread and on
every core, in the same benchmark. Prints figures; asserts nothing.

Usage: bench/sweep_bench.py [BUILD_DIR] [--runs N]    (default build/, 15 wmr-sim runs)

- wmr-sim: N whole processes back to back, wall time of each from this script (fork to exit):
  median, min, max, and the median as a multiple of real time (goal >= 3000x). CPU time of the
  children (user + sys, getrusage) per run: the CSV writer thread overlaps the loop, so the CPU
  time is larger than the wall time on 2 cores.
- wmr-sweep sweeps/controllable-random.yaml (100 runs of 140 s): runs per second from its
  sweep.json on 1 thread and on every core, against the 1 / median wmr-sim processes a second.
"""
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time

args = [a for a in sys.argv[1:] if not a.startswith("--")]
build = os.path.abspath(args[0] if args else "build")
runs = int(sys.argv[sys.argv.index("--runs") + 1]) if "--runs" in sys.argv else 15
src = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sim = os.path.join(build, "sim", "wmr-sim")
sweep = os.path.join(build, "sim", "wmr-sweep")
scenario = os.path.join(src, "scenarios", "paper-controllable-sat.yaml")
duration_s = 140.0

with open("/proc/loadavg") as f:
    print("load average before:", " ".join(f.read().split()[:3]), "on", os.cpu_count(), "cores")

with tempfile.TemporaryDirectory() as tmp:
    walls = []
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    for k in range(runs + 1):
        t0 = time.perf_counter()
        subprocess.run([sim, scenario, "--out", os.path.join(tmp, "sim"), "-q"], check=True)
        if k:  # the first run warms the page cache
            walls.append(time.perf_counter() - t0)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime) / (runs + 1)
    summary = json.load(open(os.path.join(tmp, "sim", "summary.json")))
    med = statistics.median(walls)
    print(f"wmr-sim, whole process, 140 s scenario, {runs} runs: median {med * 1e3:.1f} ms "
          f"(min {min(walls) * 1e3:.1f}, max {max(walls) * 1e3:.1f}) = {duration_s / med:.0f}x "
          f"real time (goal 3000x: {'met' if duration_s / med >= 3000 else 'missed'}); "
          f"CPU {cpu * 1e3:.1f} ms per run; its loop alone {summary['runner']['wall_time_s'] * 1e3:.1f} ms "
          f"in the last run")
    print(f"wmr-sim processes per second (1 / median): {1 / med:.1f}")
    for threads in ("1", str(os.cpu_count())):
        out = os.path.join(tmp, "sweep" + threads)
        subprocess.run([sweep, os.path.join(src, "sweeps", "controllable-random.yaml"), "--out",
                        out, "--threads", threads, "-q"], check=True)
        r = json.load(open(os.path.join(out, "sweep.json")))["runner"]
        print(f"wmr-sweep controllable-random ({json.load(open(os.path.join(out, 'sweep.json')))['runs']} "
              f"runs of 140 s), {threads} thread(s): {r['wall_time_s']:.2f} s, "
              f"{r['runs_per_s']:.1f} runs/s = {r['runs_per_s'] * med:.2f}x the wmr-sim processes "
              f"per second")

with open("/proc/loadavg") as f:
    print("load average after:", " ".join(f.read().split()[:3]))
