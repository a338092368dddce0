#!/usr/bin/env python3
"""Benchmark (prints figures; not a test): how fast the whole lockstep paper session runs.

    bench/lockstep_speed.py [BUILD_DIR] [--runs 3] [--json OUT.json]

Each run, interleaved so that a slow moment of this VM hits every variant alike:
  1. `wmr-hil run sessions/paper-controllable-sat-lockstep.yaml` with the recorder on, then the
     same session with it off: the WHOLE run's wall time as measured here (process start-up,
     discovery, the 14001 cycles, teardown and the launcher's outputs included), as real-time
     speed = 140 s of robot time / wall time;
  2. the bare Fast DDS ping-pong the loop is made of (bench/wmr_dds_pingpong, the same lockstep
     profiles of the same file, 14001 round trips, the reply written from the listener).
From the processes' stats files: each process's CPU time (getrusage), the recorder's per
recorded message and the launcher's per cycle; the plant's loop time (run_wall_s) against the
bare round trips of the same run. Goals (issue "Lockstep sessions that never stall"): the whole
run >= 60x real time with the recorder, >= 80x without; the loop within 1.5x of the bare round
trips; the recorder <= 10 us of CPU per recorded message.
DDS domains 61-62. Loopback only (the shipped profiles).
"""

from __future__ import annotations

import argparse
import json
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
SESSION = ROOT / "sessions/paper-controllable-sat-lockstep.yaml"
PROFILES = ROOT / "config/dds/loopback.xml"


def session(build: pathlib.Path, yaml: pathlib.Path, out: pathlib.Path) -> dict:
    t0 = time.monotonic()
    r = subprocess.run([str(build / "launcher/wmr-hil"), "run", str(yaml), "--out", str(out),
                        "--domain", "61", "--quiet"], capture_output=True, text=True, timeout=300)
    wall = time.monotonic() - t0
    if r.returncode != 0:
        raise SystemExit(f"wmr-hil failed ({r.returncode}): {r.stderr[-1500:]}")
    s = json.loads((out / "summary.json").read_text())
    procs = s["processes"]
    cpu = {name: p["stats"]["cpu_s"] for name, p in procs.items()
           if isinstance(p.get("stats"), dict) and "cpu_s" in p["stats"]}
    cpu["launcher"] = s["runner"]["cpu_s"]
    robot_s = s["runner"]["speed_vs_real_time"] * s["runner"]["wall_time_s"]
    plant = procs["plant"]["stats"]
    row = {"wall_s": wall, "speed": robot_s / wall, "cycles": plant["cycles"],
           "loop_s": plant["run_wall_s"], "cpu_s": cpu}
    if "recorder" in procs:
        row["recorded_messages"] = int(procs["recorder"]["stats"]["total.written"])
    return row


def bare(build: pathlib.Path, cycles: int) -> float:
    exe = str(build / "bench/wmr_dds_pingpong")
    pong = subprocess.Popen([exe, "pong", str(PROFILES), "62", "lockstep"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        time.sleep(0.5)
        r = subprocess.run([exe, "ping", str(PROFILES), "62", str(cycles), "lockstep"],
                           capture_output=True, text=True, timeout=120)
        if r.returncode != 0:
            raise SystemExit(f"bare ping-pong failed: {r.stderr[-500:]}")
        return json.loads(r.stdout)["wall_s"]
    finally:
        pong.terminate()
        pong.wait()


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("build", nargs="?", type=pathlib.Path, default=ROOT / "build")
    p.add_argument("--runs", type=int, default=3)
    p.add_argument("--json", type=pathlib.Path)
    a = p.parse_args()
    if not 1 <= a.runs <= 20:
        p.error("--runs must be 1..20")
    with open("/proc/cpuinfo") as f:
        model = next((l.split(":", 1)[1].strip() for l in f if l.startswith("model name")), "?")
    print(f"machine: {len(__import__('os').sched_getaffinity(0))} cores, {model}")
    print(f"load average before: {open('/proc/loadavg').read().split()[:3]}")
    runs = []
    with tempfile.TemporaryDirectory(prefix="wmr-speed-") as tmp:
        tmp = pathlib.Path(tmp)
        norec = tmp / "norec.yaml"
        norec.write_text(f"base: {SESSION}\nname: speed-norec\n"
                         "components:\n  recorder: {enabled: false}\n")
        for i in range(a.runs):
            on = session(a.build, SESSION, tmp / f"on{i}")
            off = session(a.build, norec, tmp / f"off{i}")
            b = bare(a.build, on["cycles"])
            runs.append({"recorder_on": on, "recorder_off": off, "bare_s": b})
            print(f"run {i + 1}: whole run {on['wall_s']:.2f} s ({on['speed']:.0f}x) with the "
                  f"recorder, {off['wall_s']:.2f} s ({off['speed']:.0f}x) without; plant loop "
                  f"{on['loop_s']:.2f} / {off['loop_s']:.2f} s; bare round trips {b:.2f} s",
                  flush=True)
    med = statistics.median
    on_speed = med(r["recorder_on"]["speed"] for r in runs)
    off_speed = med(r["recorder_off"]["speed"] for r in runs)
    ratio = med(r["recorder_off"]["loop_s"] / r["bare_s"] for r in runs)
    ratio_on = med(r["recorder_on"]["loop_s"] / r["bare_s"] for r in runs)
    rec_us = med(r["recorder_on"]["cpu_s"]["recorder"] / r["recorder_on"]["recorded_messages"] * 1e6
                 for r in runs)
    cycles = runs[0]["recorder_on"]["cycles"]

    def cpu(variant: str, name: str) -> float:
        return med(r[variant]["cpu_s"].get(name, float("nan")) for r in runs)

    print(f"\nmedians of {a.runs} runs ({cycles} cycles each):")
    print(f"whole run, recorder on:  {on_speed:.0f}x real time (goal >= 60x): "
          f"{'met' if on_speed >= 60 else 'MISSED'}")
    print(f"whole run, recorder off: {off_speed:.0f}x real time (goal >= 80x): "
          f"{'met' if off_speed >= 80 else 'MISSED'}")
    bare_med = med(r["bare_s"] for r in runs)
    print(f"bare Fast DDS round trips alone: {bare_med:.2f} s = {140.0 / bare_med:.0f}x real time "
          f"(the floor of any loop made of them, before start-up and teardown)")
    print(f"plant loop / bare round trips: {ratio:.2f} without the recorder, {ratio_on:.2f} with it "
          f"(goal <= 1.5 without: {'met' if ratio <= 1.5 else 'MISSED'})")
    print(f"recorder CPU per recorded message: {rec_us:.1f} us (goal <= 10 us: "
          f"{'met' if rec_us <= 10 else 'MISSED'})")
    print(f"launcher CPU per cycle: {cpu('recorder_on', 'launcher') / cycles * 1e6:.1f} us "
          f"(recorder on), {cpu('recorder_off', 'launcher') / cycles * 1e6:.1f} us (off)")
    for name in ("plant", "controller", "recorder", "launcher"):
        print(f"  CPU {name:10s}: {cpu('recorder_on', name):.2f} s with the recorder, "
              f"{cpu('recorder_off', name):.2f} s without "
              f"({cpu('recorder_on', name) / cycles * 1e6:.0f} / "
              f"{cpu('recorder_off', name) / cycles * 1e6:.0f} us per cycle)")
    print(f"load average after: {open('/proc/loadavg').read().split()[:3]}")
    if a.json:
        a.json.write_text(json.dumps({"runs": runs, "on_speed": on_speed, "off_speed": off_speed,
                                      "loop_over_bare": ratio, "recorder_us_per_msg": rec_us},
                                     indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
