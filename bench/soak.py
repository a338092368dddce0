#!/usr/bin/env python3
"""Soak: one long real-time HIL session with the recorder and the serial bridge (robot role,
emulated board behind a pty: sessions/hil-robot-emulated.yaml with the recorder on), and what
drifts over it: each process's resident memory (VmRSS) sampled every --every seconds from start
to end, deadline misses, safe-state entries, late commands and lost samples (summary.json, the
stats files and the recorder's counters). A benchmark, not a test: it prints figures, asserts
nothing, and ends with one SOAK line for bench/results_md.py.

    bench/soak.py [--duration 3600] [--every 30] [--out DIR]     (DDS domain 198)

Goal (issue 13): flat memory, 0 safe-state entries, 0 lost samples. Needs build/ (WMR_BUILD_DIR)."""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SOURCE = Path(__file__).resolve().parents[1]
BUILD = Path(os.environ.get("WMR_BUILD_DIR", SOURCE / "build"))
DOMAIN = 198


def children(pid):
    """{pid: name} of the direct children of pid."""
    out = {}
    for p in Path("/proc").iterdir():
        if not p.name.isdigit():
            continue
        try:
            fields = (p / "stat").read_text().rsplit(")", 1)[1].split()
            if int(fields[1]) == pid:
                out[int(p.name)] = (p / "comm").read_text().strip()
        except (OSError, IndexError, ValueError):
            pass
    return out


def rss_kib(pid):
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    except OSError:
        pass
    return None


def find(d, *keys):
    for k in keys:
        if not isinstance(d, dict) or k not in d:
            return None
        d = d[k]
    return d


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=3600.0, help="robot time [s]")
    ap.add_argument("--every", type=float, default=30.0, help="memory sample interval [s]")
    ap.add_argument("--out", type=Path, default=None, help="keep the session's folder here")
    a = ap.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="wmr-soak."))
    out = a.out or tmp / "out"
    session = tmp / "soak.yaml"
    session.write_text(f"base: {SOURCE / 'sessions/hil-robot-emulated.yaml'}\n"
                       f"name: soak\nduration_s: {a.duration}\n"
                       "components:\n  recorder: {enabled: true}\n")
    hil = subprocess.Popen([str(BUILD / "launcher/wmr-hil"), "run", str(session), "--out",
                            str(out), "--domain", str(DOMAIN), "--quiet"],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    t0 = time.monotonic()
    series = {}  # name -> [(t_s, rss_kib)]
    while hil.poll() is None:
        now = time.monotonic() - t0
        for pid, name in children(hil.pid).items():
            r = rss_kib(pid)
            if r is not None:
                series.setdefault(name, []).append((round(now, 1), r))
        r = rss_kib(hil.pid)
        if r is not None:
            series.setdefault("wmr-hil", []).append((round(now, 1), r))
        deadline = time.monotonic() + a.every
        while hil.poll() is None and time.monotonic() < deadline:
            time.sleep(0.5)
    _, err = hil.communicate()
    wall = time.monotonic() - t0
    print(f"wmr-hil exit {hil.returncode} after {wall:.0f} s wall")
    if hil.returncode != 0:
        print(err[-3000:])
    summary = json.loads((out / "summary.json").read_text()) if (out / "summary.json").exists() \
        else {}
    procs = summary.get("processes", {})
    memory = {}
    for name, pts in sorted(series.items()):
        # The first sample after start-up (a process allocates its history and buffers first) and
        # the last one before it exited.
        start = pts[min(1, len(pts) - 1)][1]
        end = pts[-1][1]
        # Growth over the second half of the run: the histories and buffers a process fills in
        # its first minutes are not a leak; what still grows then is.
        half = next((r for t, r in pts if t >= pts[-1][0] / 2), end)
        memory[name] = {"start_kib": start, "end_kib": end, "max_kib": max(p[1] for p in pts),
                        "samples": len(pts), "growth_kib": end - start,
                        "second_half_growth_kib": end - half, "series": pts}
        print(f"{name:22} RSS {start / 1024:7.1f} MiB at {pts[min(1, len(pts) - 1)][0]:6.0f} s -> "
              f"{half / 1024:7.1f} MiB at half time -> "
              f"{end / 1024:7.1f} MiB at {pts[-1][0]:6.0f} s (max {memory[name]['max_kib'] / 1024:.1f})")
    figures = {"duration_s": a.duration, "wall_s": round(wall, 1), "exit": hil.returncode,
               "memory": memory, "dds": summary.get("dds"), "processes": {}}
    keys = ["cycles", "ticks", "deadline_misses", "safe_state_entries", "safe_entries",
            "link_safe_entries", "command_safe_entries", "late_commands", "stale_commands",
            "refused_commands", "command_misses", "skipped_clock_cycles", "skipped_ticks",
            "total.received", "total.written", "total.dds_samples_lost", "total.seq_gaps",
            "total.queue_overflows"]
    for name, p in procs.items():
        stats = p.get("stats") or {}
        figures["processes"][name] = {k: stats[k] for k in keys if k in stats}
        print(f"{name:12} {figures['processes'][name]}")
    print("dds:", json.dumps(summary.get("dds")))
    (tmp / "soak.json").write_text(json.dumps(figures, indent=2))
    safe = sum(int(v.get(k, 0)) for v in figures["processes"].values()
               for k in ("safe_state_entries", "safe_entries", "link_safe_entries",
                         "command_safe_entries"))
    # The emulated robot owns robot time: at its last sample it stops talking, and the bridge's
    # link timeout then trips once before the launcher stops it. That entry (at the session's last
    # sample) is the end of the run, not a fault; counted apart.
    last = (summary.get("dds") or {}).get("ground_truth_expected", 0) - 1
    at_end = sum(1 for p in procs.values()
                 for e in ((p.get("stats") or {}).get("safe_state_events") or [])
                 if e.get("event") == "enter" and e.get("sample", -1) >= last > 0)
    safe -= at_end
    rec = figures["processes"].get("recorder", {})
    # Lost by the recorder: what DDS reported lost and what its queue dropped. Its seq gaps are
    # printed apart: they include seqs never published (slots the emulated board or the plant
    # slept through: skipped_ticks, skipped_clock_cycles), which no reader could receive.
    rec_lost = sum(int(rec.get(k, 0)) for k in ("total.dds_samples_lost",
                                                "total.queue_overflows"))
    rec_gaps = int(rec.get("total.seq_gaps", 0))
    misses = sum(int(v.get("deadline_misses", 0)) for v in figures["processes"].values())
    late = sum(int(v.get("late_commands", 0)) for v in figures["processes"].values())
    lost = find(summary, "dds", "ground_truth_missing")
    growth = max((m["growth_kib"] for m in memory.values()), default=0)
    late_growth = max((m["second_half_growth_kib"] for m in memory.values()), default=0)
    print(f"SOAK duration_s={a.duration:.0f} safe_state_entries={safe} "
          f"safe_state_entries_at_end={at_end} deadline_misses={misses} "
          f"late_commands={late} ground_truth_missing={lost} recorder_lost={rec_lost} "
          f"recorder_seq_gaps={rec_gaps} "
          f"max_rss_growth_kib={growth} max_second_half_growth_kib={late_growth} "
          f"figures={tmp / 'soak.json'}")
    return 0 if hil.returncode == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
