#!/usr/bin/env python3
"""Benchmark (prints figures; not a test, not in ctest): how a fleet's cost grows with the number
of robots, in both fleet modes (issue 14). For each mode and each N:

- real time: one session of N robots (sessions/fleet-3-realtime.yaml's scenario, robot k with
  disturbance.seed=k), the recorder on, --duration seconds of robot time (default 8). From the
  processes' own stats files: CPU time per robot-cycle of each kind of process (the plants' and
  the controllers' summed over their processes, divided by the robot-cycles the plants ran; the
  recorder's and the launcher's likewise), the loop latency p50/p99 (sensor written -> command
  received, each robot's histogram; the table shows the worst robot's), late commands, safe-state
  entries, sensor samples no command answered, the recorder's loss on the cyclic topics (DDS
  lost + rejected + queue overflows + samples written that it never received) and the host's
  UDP RcvbufErrors (/proc/net/snmp) over the run;
- lockstep (--lockstep-duration s of robot time, default 5, the recorder off): the aggregate
  robot-cycles per second (every robot's cycles over the plant's loop wall time, run_wall_s: the
  slowest plant's in process-per-robot), next to N x the N = 1 figure of the same mode in the same
  run.

fleet_mode process-per-robot: one wmr-plant and one wmr-controller per robot (2 participants per
robot: the loopback profile's maxInitialPeersRange of 32 allows N <= 14 with the recorder, the
launcher and 2 tools' participants; the launcher refuses more, shown as rc 2). fleet_mode
instances: one wmr-plant and one wmr-controller for every robot (4 participants whatever N).
Every run is bounded (wmr-hil's watchdog, and a 60 s timeout here); the profiles are
config/dds/loopback-fleet.xml (the fleet sessions').

--csv FILE writes every row (mode, pacing, N and the figures above) as CSV; --plot FILE.png draws
each figure against N from it (tools/plot/plot_fleet.gp, gnuplot), one line per mode.

Usage: bench/fleet_scale.py [--build build] [--mode process-per-robot|instances|both]
       [--robots 1,2,4,8,16,32] [--duration 8] [--lockstep-duration 5] [--no-lockstep]
       [--no-realtime] [--domain 89] [--csv FILE] [--plot FILE.png]
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SOURCE = Path(__file__).resolve().parent.parent
CYCLIC = ("wmr/sensor", "wmr/command", "wmr/ground_truth", "wmr/controller_state")
PER_ROBOT_MAX = 14  # (32 - launcher - recorder - 2 tools) / 2


def session_file(tmp, mode, pacing, n, duration, recorder):
    base = "fleet-3-realtime.yaml" if pacing == "realtime" else "fleet-3-lockstep.yaml"
    lines = [f"base: {SOURCE / 'sessions' / base}", f"name: fleet-{mode}-{pacing}-{n}",
             f"duration_s: {duration}", f"fleet_mode: {mode}", "robots:"]
    for k in range(1, n + 1):
        lines.append(f"  - {{robot_id: {k}, scenario: "
                     f"{SOURCE / 'scenarios/paper-controllable-sat.yaml'}, "
                     f"set: [disturbance.seed={k}]}}")
    lines += ["components:", "  plant: {kind: sim}", "  controller: {kind: sim}",
              f"  recorder: {{enabled: {'true' if recorder else 'false'}}}"]
    path = Path(tmp) / f"fleet-{mode}-{pacing}-{n}.yaml"
    path.write_text("\n".join(lines) + "\n")
    return path


def read(path):
    try:
        return json.loads(Path(path).read_text())
    except (OSError, ValueError):
        return None


def rcvbuf_errors():
    """The host's UDP RcvbufErrors (every socket: other work on the host counts too)."""
    lines = [l.split() for l in Path("/proc/net/snmp").read_text().splitlines()
             if l.startswith("Udp:")]
    return int(lines[1][lines[0].index("RcvbufErrors")])


def one_run(build, tmp, mode, pacing, n, duration, domain, recorder):
    out = Path(tmp) / f"out-{mode}-{pacing}-{n}"
    rcv0 = rcvbuf_errors()
    t0 = time.monotonic()
    try:
        r = subprocess.run([str(Path(build) / "launcher/wmr-hil"), "run",
                            str(session_file(tmp, mode, pacing, n, duration, recorder)), "--out",
                            str(out), "--domain", str(domain), "--quiet", "--watchdog", "55"],
                           capture_output=True, text=True, timeout=60)
        rc, err = r.returncode, r.stderr
    except subprocess.TimeoutExpired:
        rc, err = -1, "timed out after 60 s"
    wall = time.monotonic() - t0
    fleet = read(out / "summary.json") or {}
    row = {"n": n, "rc": rc, "wall_s": wall, "cycles": 0, "late": 0, "safe": 0,
           "p50_us": 0.0, "p99_us": 0.0, "loop_wall_s": 0.0,
           "cpu": {"plant": 0.0, "controller": 0.0}, "rcvbuf": rcvbuf_errors() - rcv0,
           "uncontrolled": 0, "ctrl_cycles": 0, "skipped": 0}
    for k in range(1, n + 1):
        plant = read(out / f"robot-{k}" / "plant.stats.json") or {}
        ctrl = read(out / f"robot-{k}" / "controller.stats.json") or {}
        row["cycles"] += plant.get("cycles", 0)
        row["ctrl_cycles"] += ctrl.get("cycles", 0)
        row["skipped"] += plant.get("skipped_slots", 0)  # cycles without a sensor sample
        row["late"] += plant.get("late_commands", 0)
        row["safe"] += plant.get("safe_state_entries", 0)
        # A robot whose plant never applied a command (no stats, or every cycle before the first
        # command): its cycles ran but nothing controlled it, so its figures mean nothing. Fast
        # DDS's default of 10 instances per reader once hid robots 11..N this way.
        if plant.get("cycles_before_first_command", 1) >= max(plant.get("cycles", 0), 1):
            row["uncontrolled"] += 1
        lat = plant.get("loop_latency_us") or {}
        row["p50_us"] = max(row["p50_us"], lat.get("p50") or 0.0)
        row["p99_us"] = max(row["p99_us"], lat.get("p99") or 0.0)
        row["loop_wall_s"] = max(row["loop_wall_s"], plant.get("run_wall_s", 0.0))
        if mode == "process-per-robot":
            row["cpu"]["plant"] += plant.get("cpu_s", 0.0)
            row["cpu"]["controller"] += ctrl.get("cpu_s", 0.0)
    if mode == "instances":  # one process each: its own file (the robots' cpu_s is the same)
        row["cpu"]["plant"] = (read(out / "plant.stats.json") or {}).get("cpu_s", 0.0)
        row["cpu"]["controller"] = (read(out / "controller.stats.json") or {}).get("cpu_s", 0.0)
    rec = read(out / "recorder.stats.json") or {}
    row["cpu"]["recorder"] = rec.get("cpu_s", 0.0)
    row["cpu"]["launcher"] = (fleet.get("runner") or {}).get("cpu_s", 0.0)
    # What the recorder missed of what was written: its own counts of loss, plus each topic's
    # samples written (the plants' cycles for wmr/ground_truth, less their skipped slots for
    # wmr/sensor, the controllers' cycles for wmr/command and wmr/controller_state) that it never
    # received. Not its seq gaps: a skipped slot is a gap in the plant's sensor seqs, and a
    # command's seq is the sensor sample it answers, so a sample the controller never answered
    # (its KEEP_LAST 1 reader keeps the newest) is a gap in what the controller wrote, recorded
    # as written. Those are `unanswered`.
    sensors = row["cycles"] - row["skipped"]
    written = {"wmr/sensor": sensors, "wmr/ground_truth": row["cycles"],
               "wmr/command": row["ctrl_cycles"], "wmr/controller_state": row["ctrl_cycles"]}
    row["recorder_loss"] = sum(
        sum(int(rec.get(f"{t}.{k}", 0)) for k in ("dds_samples_lost", "dds_samples_rejected",
                                                  "queue_overflows")) +
        max(0, written[t] - int(rec.get(f"{t}.received", 0))) for t in CYCLIC) if rec else None
    row["unanswered"] = max(0, sensors - row["ctrl_cycles"])
    if rc != 0:
        row["error"] = (err.strip().splitlines()[-1:] or ["?"])[0][:160]
    return row


def print_realtime(mode, rows, duration):
    print(f"\nreal time, {mode}: {duration:g} s of robot time per N, recorder on")
    print(f"{'N':>3} {'rc':>3} {'robot-cycles':>12} {'plant us/rc':>11} {'ctrl us/rc':>10} "
          f"{'rec us/rc':>9} {'hil us/rc':>9} {'lat p50 us':>10} {'lat p99 us':>10} "
          f"{'late %':>6} {'safe':>4} {'unansw':>6} {'rec loss':>8} {'RcvbufErr':>9} {'unctl':>5} "
          f"{'wall s':>6}")
    for r in rows:
        c = max(r["cycles"], 1)
        per = {k: v / c * 1e6 for k, v in r["cpu"].items()}
        print(f"{r['n']:>3} {r['rc']:>3} {r['cycles']:>12} {per['plant']:>11.1f} "
              f"{per['controller']:>10.1f} {per['recorder']:>9.1f} {per['launcher']:>9.1f} "
              f"{r['p50_us']:>10.0f} {r['p99_us']:>10.0f} {100.0 * r['late'] / c:>6.2f} "
              f"{r['safe']:>4} {r['unanswered']:>6} {str(r['recorder_loss']):>8} {r['rcvbuf']:>9} "
              f"{r['uncontrolled']:>5} {r['wall_s']:>6.1f}" + (f"  ({r['error']})" if "error" in r else ""))


def print_lockstep(mode, rows, duration):
    print(f"\nlockstep, {mode}: {duration:g} s of robot time per robot, recorder off")
    print(f"{'N':>3} {'rc':>3} {'robot-cycles':>12} {'loop s':>7} {'robot-cycles/s':>14} "
          f"{'N x N=1':>9} {'ratio':>6} {'plant us/rc':>11} {'ctrl us/rc':>10} {'unctl':>5} "
          f"{'wall s':>6}")
    one = next((r for r in rows if r["n"] == 1 and r["rc"] == 0), None)
    single = one["cycles"] / one["loop_wall_s"] if one and one["loop_wall_s"] > 0 else None
    for r in rows:
        c = max(r["cycles"], 1)
        rate = r["cycles"] / r["loop_wall_s"] if r["loop_wall_s"] > 0 else 0.0
        ideal = r["n"] * single if single else None
        per = {k: v / c * 1e6 for k, v in r["cpu"].items()}
        print(f"{r['n']:>3} {r['rc']:>3} {r['cycles']:>12} {r['loop_wall_s']:>7.2f} "
              f"{rate:>14.0f} {ideal if ideal is None else round(ideal):>9} "
              f"{(rate / ideal if ideal else 0):>6.2f} {per['plant']:>11.1f} "
              f"{per['controller']:>10.1f} {r['uncontrolled']:>5} {r['wall_s']:>6.1f}"
              + (f"  ({r['error']})" if "error" in r else ""))


CSV_FIELDS = ("mode", "pacing", "n", "rc", "robot_cycles", "plant_us_rc", "ctrl_us_rc",
              "rec_us_rc", "hil_us_rc", "lat_p50_us", "lat_p99_us", "late_pct", "safe",
              "rec_loss", "rcvbuf_errors", "uncontrolled", "robot_cycles_per_s",
              "n_times_single_per_s", "unanswered")


def csv_rows(mode, pacing, rows):
    one = next((r for r in rows if r["n"] == 1 and r["rc"] == 0), None)
    single = one["cycles"] / one["loop_wall_s"] if one and one["loop_wall_s"] > 0 else None
    out = []
    for r in rows:
        c = max(r["cycles"], 1)
        per = {k: v / c * 1e6 for k, v in r["cpu"].items()}
        rate = r["cycles"] / r["loop_wall_s"] if r["loop_wall_s"] > 0 else 0.0
        out.append({"mode": mode, "pacing": pacing, "n": r["n"], "rc": r["rc"],
                    "robot_cycles": r["cycles"], "plant_us_rc": round(per["plant"], 1),
                    "ctrl_us_rc": round(per["controller"], 1),
                    "rec_us_rc": round(per.get("recorder", 0.0), 1),
                    "hil_us_rc": round(per.get("launcher", 0.0), 1),
                    "lat_p50_us": round(r["p50_us"]), "lat_p99_us": round(r["p99_us"]),
                    "late_pct": round(100.0 * r["late"] / c, 3), "safe": r["safe"],
                    "rec_loss": "" if r["recorder_loss"] is None else r["recorder_loss"],
                    "rcvbuf_errors": r["rcvbuf"], "uncontrolled": r["uncontrolled"],
                    "robot_cycles_per_s": round(rate) if pacing == "lockstep" else "",
                    "n_times_single_per_s": round(r["n"] * single) if single and
                    pacing == "lockstep" else "", "unanswered": r["unanswered"]})
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", default=str(SOURCE / "build"))
    ap.add_argument("--mode", default="both",
                    choices=("process-per-robot", "instances", "both"))
    ap.add_argument("--robots", default="1,2,4,8,16,32",
                    help="N of each run (process-per-robot: those above 14 are skipped)")
    ap.add_argument("--duration", type=float, default=8.0)
    ap.add_argument("--lockstep-duration", type=float, default=5.0)
    ap.add_argument("--no-lockstep", action="store_true")
    ap.add_argument("--no-realtime", action="store_true")
    ap.add_argument("--domain", type=int, default=89)
    ap.add_argument("--csv", help="write every row here (CSV)")
    ap.add_argument("--plot", help="draw the figures against N into this PNG (needs --csv)")
    a = ap.parse_args()
    if a.plot and not a.csv:
        sys.exit("fleet_scale.py: --plot needs --csv (the plot is drawn from that file)")
    table = []
    counts = [int(x) for x in a.robots.split(",")]
    if a.duration > 12 or a.lockstep_duration > 10:
        sys.exit("fleet_scale.py: --duration at most 12 s, --lockstep-duration at most 10 s "
                 "(each N within ~30 s of wall time)")
    modes = ("process-per-robot", "instances") if a.mode == "both" else (a.mode,)
    print(f"machine: {os.cpu_count()} cores; load average before: "
          f"{Path('/proc/loadavg').read_text().split()[:3]}; commit "
          f"{subprocess.run(['git', '-C', str(SOURCE), 'rev-parse', '--short', 'HEAD'], capture_output=True, text=True).stdout.strip()}")
    with tempfile.TemporaryDirectory() as tmp:
        for mode in modes:
            ns = [n for n in counts if mode == "instances" or n <= PER_ROBOT_MAX]
            if mode == "process-per-robot" and any(n > PER_ROBOT_MAX for n in counts):
                ns.append(PER_ROBOT_MAX) if PER_ROBOT_MAX not in ns else None
            if not a.no_realtime:
                rows = [one_run(a.build, tmp, mode, "realtime", n, a.duration, a.domain, True)
                        for n in ns]
                print_realtime(mode, rows, a.duration)
                table += csv_rows(mode, "realtime", rows)
            if not a.no_lockstep:
                rows = [one_run(a.build, tmp, mode, "lockstep", n, a.lockstep_duration, a.domain,
                                False) for n in ns]
                print_lockstep(mode, rows, a.lockstep_duration)
                table += csv_rows(mode, "lockstep", rows)
            sys.stdout.flush()
    print("\nus/rc: CPU microseconds per robot-cycle (all of that kind of process together, "
          "start-up and discovery included); lat: the worst robot's plant loop latency "
          "percentile; unansw: sensor samples no command answered (the sensor samples the plants "
          "wrote less the controllers' cycles); rec loss: what the recorder missed on the four cyclic topics (its DDS "
          "losses, rejections and queue overflows, and samples written that it never received; "
          "not its seq gaps, which also count the plants' skipped slots and the unanswered "
          "samples); RcvbufErr: the host's UDP receive-buffer drops over "
          "the run (any process); loop s: the plant loop's wall time (start-up excluded)")
    print(f"load average after: {Path('/proc/loadavg').read_text().split()[:3]}")
    if a.csv:
        with open(a.csv, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=CSV_FIELDS)
            w.writeheader()
            w.writerows(table)
        print(f"wrote {a.csv}")
    if a.plot:
        r = subprocess.run(["gnuplot", "-e", f"csv='{a.csv}'; out='{a.plot}'",
                            str(SOURCE / "tools/plot/plot_fleet.gp")], capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit(f"fleet_scale.py: gnuplot failed: {r.stderr.strip()}")
        print(f"wrote {a.plot}")


if __name__ == "__main__":
    main()
