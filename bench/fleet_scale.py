#!/usr/bin/env python3
"""Benchmark sketch (prints figures; not a test, not in ctest): how a real-time fleet's cost grows
with the number of robots (issue 14). For each N in --robots (default 1, 2, 4, 8) one real-time
session of N robots (sessions/fleet-3-realtime.yaml's scenario, robot k with disturbance.seed=k),
one wmr-plant and one wmr-controller per robot (fleet_mode: process-per-robot), the recorder on,
--duration seconds of robot time (default 10; each N stays under 20 s of wall time with start-up).

Per N, from the processes' own stats files: CPU time per robot-cycle of each kind of process (the
plants' and the controllers' summed over the robots, divided by the robot-cycles the plants ran;
the recorder's and the launcher's likewise), the loop latency p50/p99 (sensor written -> command
received, each plant's histogram; the table shows the worst robot's), late commands, safe-state
entries and the recorder's loss (DDS lost + rejected + queue overflows + seq gaps on the cyclic
topics; wmr/health's losses apart). The sessions use sessions/fleet-3-realtime.yaml's profiles
(config/dds/loopback-fleet.xml).

Usage: bench/fleet_scale.py [--build build] [--robots 1,2,4,8] [--duration 10] [--domain 82]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SOURCE = Path(__file__).resolve().parent.parent
CYCLIC = ("wmr/sensor", "wmr/command", "wmr/ground_truth", "wmr/controller_state")


def session_file(tmp, n, duration):
    lines = [f"base: {SOURCE / 'sessions/fleet-3-realtime.yaml'}", f"name: fleet-scale-{n}",
             f"duration_s: {duration}", "robots:"]
    for k in range(1, n + 1):
        lines.append(f"  - {{robot_id: {k}, set: [disturbance.seed={k}]}}")
    lines += ["components:", "  plant: {kind: sim}", "  controller: {kind: sim}",
              "  recorder: {enabled: true}"]
    path = Path(tmp) / f"fleet-{n}.yaml"
    path.write_text("\n".join(lines) + "\n")
    return path


def read(path):
    try:
        return json.loads(Path(path).read_text())
    except (OSError, ValueError):
        return None


def one_run(build, tmp, n, duration, domain):
    out = Path(tmp) / f"out-{n}"
    t0 = time.monotonic()
    r = subprocess.run([str(Path(build) / "launcher/wmr-hil"), "run",
                        str(session_file(tmp, n, duration)), "--out", str(out), "--domain",
                        str(domain), "--quiet"], capture_output=True, text=True, timeout=120)
    wall = time.monotonic() - t0
    fleet = read(out / "summary.json") or {}
    row = {"n": n, "rc": r.returncode, "wall_s": wall, "cycles": 0, "late": 0, "safe": 0,
           "p50_us": 0.0, "p99_us": 0.0, "cpu": {"plant": 0.0, "controller": 0.0}}
    for k in range(1, n + 1):
        plant = read(out / f"robot-{k}" / "plant.stats.json") or {}
        ctrl = read(out / f"robot-{k}" / "controller.stats.json") or {}
        row["cycles"] += plant.get("cycles", 0)
        row["late"] += plant.get("late_commands", 0)
        row["safe"] += plant.get("safe_state_entries", 0)
        lat = plant.get("loop_latency_us") or {}
        row["p50_us"] = max(row["p50_us"], lat.get("p50") or 0.0)
        row["p99_us"] = max(row["p99_us"], lat.get("p99") or 0.0)
        row["cpu"]["plant"] += plant.get("cpu_s", 0.0)
        row["cpu"]["controller"] += ctrl.get("cpu_s", 0.0)
    rec = read(out / "recorder.stats.json") or {}
    row["cpu"]["recorder"] = rec.get("cpu_s", 0.0)
    row["cpu"]["launcher"] = (fleet.get("runner") or {}).get("cpu_s", 0.0)
    # On the four cyclic topics (wmr/health is KEEP_LAST and may drop a sample by design).
    row["recorder_loss"] = sum(int(rec.get(f"{t}.{k}", 0)) for t in CYCLIC for k in
                               ("dds_samples_lost", "dds_samples_rejected", "queue_overflows",
                                "seq_gaps")) if rec else None
    row["health_lost"] = int(rec.get("wmr/health.dds_samples_lost", 0)) if rec else None
    if r.returncode != 0:
        row["error"] = r.stderr.strip().splitlines()[-1:] or ["?"]
    return row


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", default=str(SOURCE / "build"))
    ap.add_argument("--robots", default="1,2,4,8")
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--domain", type=int, default=82)
    a = ap.parse_args()
    counts = [int(x) for x in a.robots.split(",")]
    if max(counts) > 15:
        sys.exit("fleet_scale.py: at most 15 robots: 2 participants per robot, the recorder and "
                 "the launcher must fit the loopback profile's maxInitialPeersRange of 32")
    if a.duration > 14:
        sys.exit("fleet_scale.py: --duration at most 14 s (each N within 20 s of wall time)")
    print(f"machine: {os.cpu_count()} cores; load average before: "
          f"{Path('/proc/loadavg').read_text().split()[:3]}")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for n in counts:
            rows.append(one_run(a.build, tmp, n, a.duration, a.domain))
    print(f"real time, {a.duration:g} s of robot time per N, recorder on, process-per-robot")
    print(f"{'N':>3} {'rc':>3} {'robot-cycles':>12} {'plant us/rc':>11} {'ctrl us/rc':>10} "
          f"{'rec us/rc':>9} {'hil us/rc':>9} {'lat p50 us':>10} {'lat p99 us':>10} {'late':>5} "
          f"{'late %':>6} {'safe':>4} {'rec loss':>8} {'health lost':>11} {'wall s':>6}")
    for r in rows:
        c = max(r["cycles"], 1)
        per = {k: v / c * 1e6 for k, v in r["cpu"].items()}
        print(f"{r['n']:>3} {r['rc']:>3} {r['cycles']:>12} {per['plant']:>11.1f} "
              f"{per['controller']:>10.1f} {per['recorder']:>9.1f} {per['launcher']:>9.1f} "
              f"{r['p50_us']:>10.0f} {r['p99_us']:>10.0f} {r['late']:>5} "
              f"{100.0 * r['late'] / c:>6.2f} {r['safe']:>4} {str(r['recorder_loss']):>8} "
              f"{str(r['health_lost']):>11} "
              f"{r['wall_s']:>6.1f}" + (f"  ({r['error'][0]})" if "error" in r else ""))
    print("us/rc: CPU microseconds per robot-cycle (all of that kind of process together, start-up "
          "and discovery included); lat: the worst robot's plant loop latency percentile; rec "
          "loss: the recorder's DDS losses, rejections, queue overflows and seq gaps on the four "
          "cyclic topics")
    print(f"load average after: {Path('/proc/loadavg').read_text().split()[:3]}")


if __name__ == "__main__":
    main()
