#!/usr/bin/env python3
"""In-process runs: the whole `wmr-sim` process of the 140 s paper scenario (start-up, loop,
samples.csv and summary.json written) against `wmr-sweep` runs per second on 1 thread and on
every core, in the same benchmark. Prints figures; asserts nothing.

Usage: bench/sweep_bench.py [BUILD_DIR] [--runs N] [--baseline WMR_SIM] [--sim-only]
       (default build/, 15 wmr-sim runs)

- wmr-sim: N whole processes back to back, wall time of each from this script (fork to exit):
  mean +- stddev, median, min, max, and the median as a multiple of real time (goal >= 3000x).
  CPU time of each child (user + sys, wait4) per run: the CSV writer thread overlaps the loop,
  so the CPU time can be larger than the wall time on 2 cores.
- --baseline WMR_SIM: another wmr-sim binary (e.g. main's), run alternately with this build's
  (A B A B ...) so both see the same load; its figures and the ratio are printed beside.
- --sim-only: skip the sweeps.
- wmr-sweep sweeps/controllable-random.yaml (100 runs of 140 s): runs per second from its
  sweep.json on 1 thread and on every core, against the 1 / median wmr-sim processes a second.
"""
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

def option(name):
    return sys.argv[sys.argv.index(name) + 1] if name in sys.argv else None


valued = {i + 1 for i, a in enumerate(sys.argv) if a in ("--runs", "--baseline")}
args = [a for i, a in enumerate(sys.argv) if i and i not in valued and not a.startswith("--")]
build = os.path.abspath(args[0] if args else "build")
runs = int(option("--runs") or 15)
src = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sim = os.path.join(build, "sim", "wmr-sim")
sweep = os.path.join(build, "sim", "wmr-sweep")
scenario = os.path.join(src, "scenarios", "paper-controllable-sat.yaml")
duration_s = 140.0

with open("/proc/loadavg") as f:
    print("load average before:", " ".join(f.read().split()[:3]), "on", os.cpu_count(), "cores")



def run_sim(exe, out):
    """One whole wmr-sim process: (wall s, CPU s of the child)."""
    t0 = time.perf_counter()
    pid = os.spawnv(os.P_NOWAIT, exe, [exe, scenario, "--out", out, "-q"])
    _, status, usage = os.wait4(pid, 0)
    wall = time.perf_counter() - t0
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit(f"{exe} failed ({status})")
    return wall, usage.ru_utime + usage.ru_stime


def describe(name, walls, cpus, loop_s):
    med = statistics.median(walls)
    mean = statistics.mean(walls)
    sd = statistics.stdev(walls) if len(walls) > 1 else 0.0
    print(f"{name}: whole process, 140 s scenario, {len(walls)} runs: mean {mean * 1e3:.1f} "
          f"+- {sd * 1e3:.1f} ms, median {med * 1e3:.1f} (min {min(walls) * 1e3:.1f}, max "
          f"{max(walls) * 1e3:.1f}) = {duration_s / med:.0f}x real time (goal 3000x: "
          f"{'met' if duration_s / med >= 3000 else 'missed'}); CPU {statistics.mean(cpus) * 1e3:.1f} "
          f"ms per run; its loop alone {loop_s * 1e3:.1f} ms in the last run")
    return med


baseline = option("--baseline")
with tempfile.TemporaryDirectory() as tmp:
    exes = [("wmr-sim", sim)] + ([("baseline", os.path.abspath(baseline))] if baseline else [])
    walls = {name: [] for name, _ in exes}
    cpus = {name: [] for name, _ in exes}
    for k in range(runs + 1):
        for name, exe in exes:
            wall, cpu = run_sim(exe, os.path.join(tmp, name))
            if k:  # the first run of each warms the page cache
                walls[name].append(wall)
                cpus[name].append(cpu)
    meds = {}
    for name, _ in exes:
        summary = json.load(open(os.path.join(tmp, name, "summary.json")))
        meds[name] = describe(name, walls[name], cpus[name], summary["runner"]["wall_time_s"])
    med = meds["wmr-sim"]
    if baseline:
        print(f"baseline / wmr-sim (median wall): {meds['baseline'] / med:.2f}; CPU: "
              f"{statistics.mean(cpus['baseline']) / statistics.mean(cpus['wmr-sim']):.2f}")
    print(f"wmr-sim processes per second (1 / median): {1 / med:.1f}")
    if "--sim-only" in sys.argv:
        threads_list = ()
    else:
        threads_list = ("1", str(os.cpu_count()))
    for threads in threads_list:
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
