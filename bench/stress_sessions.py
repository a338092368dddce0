#!/usr/bin/env python3
"""Runs N wmr-hil sessions back to back, each on a fresh DDS domain, and sorts the faults.

    bench/stress_sessions.py N [SESSION ...] [--recorder on|off|both] [--out DIR] [--fail-fast]

For every session it watches the launcher and its children (their parent is the launcher) and
the plant's log. Faults, by kind:

  stall        the plant gave up waiting for the controller ("... at sample k"): k is reported
  linger       a component of the session (plant, controller, recorder) was still alive more
               than --linger-s (1 s) after the plant's last cycle, or the launcher more than
               --launcher-linger-s (3 s: it writes the session's tables after the last cycle);
               every thread's stack of each such process is saved with gdb -batch first
  recording    the recording (read by tests/mcap-js/verify.mjs, the independent MCAP reader, not
               by the recorder's counters) does not hold exactly one sample of each seq 0..N per
               cyclic topic, or the recorder counted a queue overflow
  timeout      the session outlived --timeout-s and was killed
  other        any other non-zero exit of the launcher

Passing sessions' folders are removed unless --keep-all; failing ones are kept with every log.
The last line is "stress: N passed, F failed" and the exit status is 1 when any session failed.
Nothing is retried. Every participant uses the session's profiles (loopback only by default).
"""

from __future__ import annotations

import argparse
import collections
import json
import os
import pathlib
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
CYCLIC = ("wmr/sensor", "wmr/command", "wmr/ground_truth", "wmr/controller_state")
STALL = re.compile(r"lockstep: (controller [a-z ]+) at sample (\d+)")
DONE = re.compile(r"done after (\d+) cycles")


def children_of(pid: int) -> list[int]:
    """The launcher's children (cheap: no /proc scan, so the watcher does not load the machine)."""
    out = []
    try:
        for task in pathlib.Path(f"/proc/{pid}/task").iterdir():
            out += [int(c) for c in (task / "children").read_text().split()]
    except OSError:
        pass
    return out


def comm(pid: int) -> str:
    try:
        return pathlib.Path(f"/proc/{pid}/comm").read_text().strip()
    except OSError:
        return "?"


def alive(pid: int) -> bool:
    try:
        stat = pathlib.Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return False
    return stat[stat.rfind(")") + 2] != "Z"


def save_stacks(pid: int, path: pathlib.Path) -> None:
    gdb = shutil.which("gdb")
    if gdb is None:
        path.write_text("gdb not installed (apt-get install gdb): no stacks\n")
        return
    try:
        r = subprocess.run([gdb, "-batch", "-ex", "thread apply all bt", "-p", str(pid)],
                           capture_output=True, text=True, timeout=60, stdin=subprocess.DEVNULL)
        path.write_text(r.stdout + r.stderr)
    except subprocess.TimeoutExpired:
        path.write_text("gdb did not finish within 60 s\n")


def recording_faults(mcap: pathlib.Path, cycles: int, recorder_stats: pathlib.Path) -> list[str]:
    """What is wrong with the recording, read by @mcap/core (tests/mcap-js), not by our code."""
    if not mcap.exists():
        return [f"no recording {mcap.name}"]
    r = subprocess.run(["node", str(ROOT / "tests/mcap-js/verify.mjs"), "--seq", str(mcap)],
                       capture_output=True, text=True, timeout=120)
    if r.returncode != 0:
        return [f"verify.mjs failed: {r.stderr.strip()[:300]}"]
    info = json.loads(r.stdout)
    faults = []
    if not info["complete"]:
        faults.append("file not closed (no summary)")
    for topic in CYCLIC:
        s = info["seq_per_topic"].get(topic)
        if s is None:
            faults.append(f"{topic}: no message")
            continue
        if s["messages"] != cycles or s["distinct"] != cycles or s["min"] != 0 or s["max"] != cycles - 1:
            faults.append(f"{topic}: {s['messages']} messages, {s['distinct']} distinct seqs "
                          f"{s['min']}..{s['max']}, expected {cycles} (0..{cycles - 1})")
    try:
        st = json.loads(recorder_stats.read_text())
        overflows = int(st.get("total.queue_overflows", 0))
        if overflows:
            faults.append(f"recorder queue overflowed {overflows} times")
    except (OSError, ValueError):
        faults.append("no readable recorder.stats.json")
    return faults


def run_one(i: int, session: pathlib.Path, recorder: bool, domain: int, out: pathlib.Path,
            a: argparse.Namespace, tmp: pathlib.Path) -> dict:
    if not recorder:
        # The same session with the recorder off: a session file may name a base file.
        norec = tmp / f"{session.stem}-norec.yaml"
        if not norec.exists():
            norec.write_text(f"base: {session.resolve()}\nname: {session.stem}-norec\n"
                             "components:\n  recorder: {enabled: false}\n")
        session = norec
    d = out / f"{i:04d}-{session.stem}"
    shutil.rmtree(d, ignore_errors=True)
    cmd = [str(a.bin / "launcher/wmr-hil"), "run", str(session), "--out", str(d), "--domain",
           str(domain), "--quiet"]
    t0 = time.monotonic()
    launcher = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                stdin=subprocess.DEVNULL, text=True)
    seen: dict[int, str] = {}
    t_done = None
    lingered: dict[int, str] = {}
    checked_children = checked_launcher = False
    plant_log = d / "plant.log"
    killed = False
    while True:
        now = time.monotonic()
        if launcher.poll() is not None:
            break
        for c in children_of(launcher.pid):
            seen.setdefault(c, comm(c))
        if t_done is None and plant_log.exists():
            try:
                if DONE.search(plant_log.read_text(errors="replace")):
                    t_done = now
            except OSError:
                pass
        if t_done is not None and now - t_done > a.linger_s and not checked_children:
            checked_children = True
            for pid in seen:
                if alive(pid):
                    lingered[pid] = comm(pid)
                    save_stacks(pid, d / f"stacks-{lingered[pid]}-{pid}.txt")
        if (t_done is not None and now - t_done > a.launcher_linger_s and not checked_launcher
                and alive(launcher.pid)):
            checked_launcher = True
            lingered[launcher.pid] = "wmr-hil"
            save_stacks(launcher.pid, d / f"stacks-wmr-hil-{launcher.pid}.txt")
        if now - t0 > a.timeout_s:
            killed = True
            for pid in list(seen) + [launcher.pid]:
                if alive(pid):
                    save_stacks(pid, d / f"stacks-timeout-{comm(pid)}-{pid}.txt")
                    try:
                        os.kill(pid, signal.SIGKILL)
                    except ProcessLookupError:
                        pass
            launcher.wait()
            break
        time.sleep(0.02)
    wall = time.monotonic() - t0
    output = launcher.stdout.read() if launcher.stdout else ""
    d.mkdir(parents=True, exist_ok=True)
    (d / "wmr-hil.out").write_text(output)
    # A child still running after the launcher (an orphan) is a linger too.
    for pid, name in seen.items():
        if alive(pid):
            lingered.setdefault(pid, name)
            save_stacks(pid, d / f"stacks-orphan-{name}-{pid}.txt")
            os.kill(pid, signal.SIGKILL)

    result = {"i": i, "session": session.stem, "dir": str(d), "rc": launcher.returncode,
              "wall_s": wall, "faults": []}
    plant_text = plant_log.read_text(errors="replace") if plant_log.exists() else ""
    m = STALL.search(plant_text)
    if m:
        result["faults"].append(("stall", f"{m.group(1)} at sample {m.group(2)}"))
    if lingered:
        result["faults"].append(("linger", ", ".join(f"{n} (pid {p})" for p, n in lingered.items())
                                 + " alive past the bound after the last cycle"))
    if killed:
        result["faults"].append(("timeout", f"killed after {a.timeout_s} s"))
    try:
        summary = json.loads((d / "summary.json").read_text())
        # Robot time over the whole run's wall time as measured here (start-up, teardown and
        # the launcher's outputs included), not the launcher's own figure.
        robot_s = summary["runner"]["speed_vs_real_time"] * summary["runner"]["wall_time_s"]
        result["speed"] = robot_s / wall
    except (OSError, ValueError, KeyError):
        summary = None
    if recorder and launcher.returncode == 0:
        dm = DONE.search(plant_text)
        cycles = int(dm.group(1)) if dm else 0
        for f in recording_faults(d / f"{session.stem}.mcap", cycles, d / "recorder.stats.json"):
            result["faults"].append(("recording", f))
    if launcher.returncode != 0 and not result["faults"]:
        tail = " | ".join(output.strip().splitlines()[-3:])
        result["faults"].append(("other", f"wmr-hil exit {launcher.returncode}: {tail[:400]}"))
    return result


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("n", type=int, help="sessions per (session file, recorder setting)")
    p.add_argument("sessions", nargs="*", type=pathlib.Path,
                   default=[ROOT / "sessions/paper-controllable-sat-lockstep.yaml"])
    p.add_argument("--recorder", choices=("on", "off", "both"), default="on",
                   help="run each session with its recorder on, off, or both (default: on)")
    p.add_argument("--bin", type=pathlib.Path, default=ROOT / "build")
    p.add_argument("--out", type=pathlib.Path, default=ROOT / "out/stress")
    # Domains 30-59: none of the tests' (64-95, 100-232), so a stress run and the suite can share
    # the machine.
    p.add_argument("--domain-base", type=int, default=30, help="first domain (then +1 mod 30)")
    p.add_argument("--linger-s", type=float, default=1.0)
    p.add_argument("--launcher-linger-s", type=float, default=3.0)
    p.add_argument("--timeout-s", type=float, default=120.0)
    p.add_argument("--fail-fast", action="store_true", help="stop at the first fault")
    p.add_argument("--keep-all", action="store_true", help="keep passing sessions' folders too")
    a = p.parse_args()
    if a.n < 1 or a.n > 2000:
        p.error("N must be 1..2000 (the run is bounded)")
    if not (a.bin / "launcher/wmr-hil").exists():
        p.error(f"no {a.bin / 'launcher/wmr-hil'}: build first (bash scripts/build.sh)")
    a.out.mkdir(parents=True, exist_ok=True)
    settings = {"on": [True], "off": [False], "both": [True, False]}[a.recorder]
    plan = [(s, r) for s in a.sessions for r in settings for _ in range(a.n)]
    results = []
    kinds: collections.Counter[str] = collections.Counter()
    with tempfile.TemporaryDirectory(prefix="wmr-stress-") as tmp:
        for i, (session, recorder) in enumerate(plan):
            domain = a.domain_base + i % 30
            r = run_one(i, session, recorder, domain, a.out, a, pathlib.Path(tmp))
            r["recorder"] = recorder
            results.append(r)
            status = "ok" if not r["faults"] else "FAULT"
            speed = f"{r['speed']:.0f}x" if "speed" in r else "-"
            print(f"[{i + 1}/{len(plan)}] {r['session']} recorder={'on' if recorder else 'off'} "
                  f"domain={domain}: {status} in {r['wall_s']:.2f} s ({speed} real time)"
                  + "".join(f"\n    {k}: {t}" for k, t in r["faults"]), flush=True)
            for k, _ in r["faults"]:
                kinds[k] += 1
            if not r["faults"] and not a.keep_all:
                shutil.rmtree(r["dir"], ignore_errors=True)
            if r["faults"] and a.fail_fast:
                break
    failed = [r for r in results if r["faults"]]
    print("\n== stress summary")
    for recorder in settings:
        rs = [r for r in results if r["recorder"] == recorder]
        if not rs:
            continue
        walls = sorted(r["wall_s"] for r in rs)
        speeds = sorted(r["speed"] for r in rs if "speed" in r)
        med = walls[len(walls) // 2]
        line = (f"recorder {'on ' if recorder else 'off'}: {len(rs)} sessions, "
                f"{sum(1 for r in rs if r['faults'])} failed; wall p50 {med:.2f} s, "
                f"max {walls[-1]:.2f} s")
        if speeds:
            line += f"; whole run p50 {speeds[len(speeds) // 2]:.0f}x real time"
        print(line)
    for k in ("stall", "linger", "recording", "timeout", "other"):
        print(f"  {k:9s} {kinds.get(k, 0)}")
    for r in failed:
        print(f"  failed: {r['dir']}: " + "; ".join(f"{k}: {t}" for k, t in r["faults"]))
    print(f"stress: {len(results) - len(failed)} passed, {len(failed)} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
