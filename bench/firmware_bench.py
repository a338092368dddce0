#!/usr/bin/env python3
"""Firmware in the loop (firmware/, issue 16): what the PIC firmware costs, printed, not judged.

    bench/firmware_bench.py [BUILD_DIR] [SECONDS]      (default build/, 10 s)

1. Flash and RAM from gpasm's listing (build/firmware/wmr_board_fw.lst): program words used (the
   code and the trig table apart), RAM bytes (the symbol RAM_USED: every cblock's size).
2. Work per control cycle: the firmware in gpsim, real time, answering a SIM_SENSOR every 10 ms
   for SECONDS from this script's own host (inputs over the robot's ranges, seeded): the
   turnaround the gpsim module measures in instruction cycles (Fosc/4, 5 per us) from the end of
   a SIM_SENSOR's last byte on RC7 to the start bit of the BOARD_SETPOINT on RC6, i.e. the
   decode of the last byte, the law, the wire conversion, the frame and its CRC; of 50 000 per
   10 ms. gpsim's CPU share (getrusage of the simulator over the wall time) in the same run.
3. gpsim free running (WMR_GPSIM_PACING=free, the same traffic): simulated instruction cycles
   per second of wall time (MIPS).
4. A real-time HIL session through wmr-hil (sessions/hil-controller-gpsim.yaml, 15 s, DDS domain
   228): the bridge's SIM_SENSOR -> BOARD_SETPOINT latency (wire time of both frames, 21 + 27
   bytes at the firmware's 250 000 baud: 1.92 ms), deadline misses, the plant's late commands,
   gpsim's CPU share and how far its simulated time led the wall clock in an exchange."""
import json
import os
import random
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SRC = Path(__file__).resolve().parents[1]
BUILD = Path(sys.argv[1] if len(sys.argv) > 1 else SRC / "build").resolve()
SECONDS = float(sys.argv[2]) if len(sys.argv) > 2 else 10.0
os.environ["WMR_BUILD_DIR"] = str(BUILD)
sys.path.insert(0, str(SRC / "tests" / "firmware"))
from fwlink import BOARD_SETPOINT, SIM_SENSOR, Firmware, Port, sim_sensor  # noqa: E402


def listing():
    lst = (BUILD / "firmware" / "wmr_board_fw.lst").read_text()
    words = int(re.search(r"Program Memory Words Used:\s+(\d+)", lst).group(1))
    sym = {m.group(1): int(m.group(2), 16)
           for m in re.finditer(r"^(\w+)\s+([0-9A-F]{8})$", lst, re.M)}
    table = 2 * 3 * 512
    print(f"flash: {words} of 8192 program words ({100 * words / 8192:.1f} %): code "
          f"{words - table} (page 0 to {sym['page0_end']:#06x}, page 1 from 0x0800 to "
          f"{sym['page1_end']:#06x}), the trig table {table} (sin and 1 - cos, 512 entries of 3 "
          f"bytes each, from {sym['trig_s']:#06x})")
    print(f"RAM: {sym['RAM_USED']} of 368 bytes ({100 * sym['RAM_USED'] / 368:.1f} %)")


def drive(tmp, pacing, seconds):
    fw = Firmware(tmp, name=pacing, pacing=pacing)
    rng = random.Random(16)
    answered = 0
    try:
        port = Port(fw.link)
        port.handshake()
        t0 = time.monotonic()
        n = 0
        while time.monotonic() - t0 < seconds:
            n += 1
            row = (rng.randint(300, 700), rng.randint(300, 700), rng.randint(0, 2000),
                   rng.randint(0, 2000), rng.randint(15000, 25000), rng.randint(-300, 300))
            seq = port.send(SIM_SENSOR, sim_sensor(*row))
            f, _ = port.wait_for(BOARD_SETPOINT, 1.0, lambda f, s=seq: f[2][16] == s)
            answered += f is not None
            if pacing == "realtime":
                time.sleep(max(0.0, t0 + n * 0.01 - time.monotonic()))
        st = fw.read_stats()
    finally:
        fw.quit()
    return st, n, answered


def main():
    listing()
    with tempfile.TemporaryDirectory(prefix="wmr-fw-bench-") as d:
        tmp = Path(d)
        st, n, ok = drive(tmp, "realtime", SECONDS)
        t50, t99, tmax = (st[f"turnaround_cycles_{k}"] for k in ("p50", "p99", "max"))
        print(f"real time, {n} SIM_SENSORs at 100 Hz ({ok} answered) over {st['wall_s']:.1f} s:")
        print(f"  turnaround (instruction cycles, Fosc/4): p50 {t50} ({100 * t50 / 50000:.1f} % "
              f"of the 50 000 of a 10 ms cycle, {t50 / 5000:.2f} ms), p99 {t99}, max {tmax} "
              f"({100 * tmax / 50000:.1f} %)")
        print(f"  gpsim CPU: {st['cpu_s']:.2f} s over {st['wall_s']:.2f} s = "
              f"{100 * st['cpu_s'] / st['wall_s']:.1f} % of a core; pacing lag max "
              f"{st['max_lag_ms']:.1f} ms, resyncs {st['resyncs']}")
        st, n, ok = drive(tmp, "free", min(SECONDS, 3.0))
        print(f"free running, {n} SIM_SENSORs back to back ({ok} answered): "
              f"{st['cycles'] / st['wall_s'] / 1e6:.1f} M instruction cycles per wall second "
              f"({st['sim_s'] / st['wall_s']:.1f}x real time), gpsim CPU "
              f"{100 * st['cpu_s'] / st['wall_s']:.0f} % of a core")
        out = tmp / "session"
        p = subprocess.run([str(BUILD / "launcher" / "wmr-hil"), "run",
                            str(SRC / "sessions" / "hil-controller-gpsim.yaml"), "--out", str(out),
                            "--domain", "228"], capture_output=True, text=True, timeout=120)
        if p.returncode != 0:
            print(f"session: wmr-hil exit code {p.returncode}\n{p.stderr[-2000:]}")
            return 1
        s = json.load(open(out / "summary.json"))
        b = json.load(open(out / "controller.bridge.stats.json"))
        g = json.load(open(out / "controller.board.stats.json"))
        lat = b["sim_sensor_to_board_setpoint_us"]
        print(f"session hil-controller-gpsim (15 s): SIM_SENSOR -> BOARD_SETPOINT p50 "
              f"{lat['p50'] / 1000:.2f} ms, p90 {lat['p90'] / 1000:.2f} ms, p99 "
              f"{lat['p99'] / 1000:.2f} ms ({lat['samples']} samples); bridge deadline misses "
              f"{b['board_deadline_misses']}, plant late commands {s['dds']['late_commands']}, "
              f"safe-state entries {s['dds']['safe_state_entries']}; convergence (e2, e3) "
              f"{s['convergence_observable']['time_s']} s; gpsim "
              f"{100 * g['cpu_s'] / g['wall_s']:.1f} % of a core, lead max "
              f"{g['max_lead_ms']:.1f} ms (allowed {g['lead_us'] / 1000:.0f}), lag max "
              f"{g['max_lag_ms']:.1f} ms")
    return 0


if __name__ == "__main__":
    sys.exit(main())
