#!/usr/bin/env python3
"""Why max |e2| after 5 s differs between the firmware and the emulated board (issue 16): both
HIL controller sessions recorded (wmr-record through the session's recorder), then sample by
sample. Printed figures, nothing judged.

    bench/firmware_e2_trace.py [BUILD_DIR] [PAIRS] [DOMAIN] [gpsim|emulated|delayed:US]
                                          (default build/, 1 pair, 187, the firmware second)

For each run (sessions/hil-controller-{emulated,gpsim}.yaml with the recorder on, domains DOMAIN
and DOMAIN + 1): wmr/sensor, wmr/command and wmr/ground_truth exported (wmr-export); per sample
k the command answering k: its latency (command stamp - sensor stamp, one clock), whether the
plant applied it in its slot (ground truth command_seq) or held the previous one (late), and
whether it is what the C board law (wmr-firmware-law-reference: wmr_law_update +
wmr_law_to_wire) gives on that sample's wire input (the bridge's quantisation, PROTOCOL.md),
so a difference is timing, not arithmetic. Between the two runs: the first plant slot where the
applied command or the true state differs, the late slots of each, and max |e2| after 5 s with
where it happened."""
import csv
import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SRC = Path(__file__).resolve().parents[1]
BUILD = Path(sys.argv[1] if len(sys.argv) > 1 else SRC / "build").resolve()
PAIRS = int(sys.argv[2]) if len(sys.argv) > 2 else 1
DOMAIN = int(sys.argv[3]) if len(sys.argv) > 3 else 187
SCENARIO = SRC / "scenarios" / "paper-controllable-sat-potentiometer.yaml"
# The second run of a pair: the firmware, or (argument "emulated") the emulated board again, to
# see how much two runs of the same board differ, or ("delayed:US") the emulated board writing
# each answer US microseconds after its SIM_SENSOR (wmr-board-sim --answer-delay-us): the
# firmware's timing without the firmware.
SECOND_ARG = sys.argv[4] if len(sys.argv) > 4 else "gpsim"
DELAY_US = float(SECOND_ARG.split(":")[1]) if SECOND_ARG.startswith("delayed:") else None
SECOND = "hil-controller-" + ("emulated" if DELAY_US is not None else SECOND_ARG)


def delayed_bin_dir(tmp):
    """A --bin-dir for wmr-hil: the build's executables, wmr-board-sim with the answer delay."""
    d = tmp / "bin"
    d.mkdir(exist_ok=True)
    for name in ("wmr-plant", "wmr-controller", "wmr-serial-bridge", "wmr-record"):
        (d / name).symlink_to(bin_(name))
    wrapper = d / "wmr-board-sim"
    wrapper.write_text(f'#!/bin/sh\nexec {bin_("wmr-board-sim")} "$@" --answer-delay-us '
                       f'{DELAY_US}\n')
    wrapper.chmod(0o755)
    return d


def bin_(name):
    for sub in ("launcher", "recorder", "firmware", "serial_bridge", "plant_server", "controller"):
        p = BUILD / sub / name
        if p.exists():
            return str(p)
    raise SystemExit(f"{name} not built under {BUILD}")


def quantise(value, lsb):
    q = abs(value) / lsb
    return int(math.copysign(math.floor(q + 0.5), value))  # std::round: ties away from zero


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def run(tmp, name, domain, bin_dir=None):
    src = (SRC / "sessions" / f"{name}.yaml").read_text()
    src = src.replace("recorder: {enabled: false}", "recorder: {enabled: true}")
    src = src.replace("scenario: ../", f"scenario: {SRC}/").replace("dds_profiles: ../",
                                                                     f"dds_profiles: {SRC}/")
    yaml = tmp / f"{name}.yaml"
    yaml.write_text(src)
    out = tmp / name
    load = os.getloadavg()[0]
    extra = ["--bin-dir", str(bin_dir)] if bin_dir else []
    p = subprocess.run([bin_("wmr-hil"), "run", str(yaml), "--out", str(out), "--domain",
                        str(domain)] + extra, capture_output=True, text=True, timeout=120)
    if p.returncode != 0:
        raise SystemExit(f"{name}: wmr-hil exit {p.returncode}\n{p.stderr[-3000:]}")
    mcap = next(out.glob("*.mcap"))
    topics = {}
    for topic in ("wmr/sensor", "wmr/command", "wmr/ground_truth"):
        csv_path = out / (topic.split("/")[1] + ".csv")
        subprocess.run([bin_("wmr-export"), str(mcap), "--topic", topic, "--out", str(csv_path)],
                       check=True, capture_output=True)
        topics[topic] = read_csv(csv_path)
    sensors = {int(r["seq"]): r for r in topics["wmr/sensor"]}
    commands = {int(r["seq"]): r for r in topics["wmr/command"]}
    truth = sorted(topics["wmr/ground_truth"], key=lambda r: int(r["seq"]))
    # The C law on every recorded sample's wire input.
    seqs = sorted(sensors)
    lines = []
    for k in seqs:
        s = sensors[k]
        lines.append(f"{int(s['pot_linear_raw'])} {int(s['pot_angle_raw'])} "
                     f"{quantise(float(s['w_rw_rad_s']), 1e-3)} "
                     f"{quantise(float(s['w_lw_rad_s']), 1e-3)} "
                     f"{quantise(float(s['l_m']), 1e-5)} "
                     f"{quantise(float(s['omega_r_rad_s']), 1e-4)}")
    ref = subprocess.run([bin_("wmr-firmware-law-reference"), "--scenario", str(SCENARIO)],
                         input="\n".join(lines) + "\n", capture_output=True, text=True,
                         check=True).stdout.split("\n")
    law = {k: tuple(int(v) for v in ref[i].split()[:3]) for i, k in enumerate(seqs)}
    mismatch, missing, safe, lat = [], 0, 0, []
    for k in seqs:
        c = commands.get(k)
        if c is None:
            missing += 1
            continue
        lat.append((int(c["stamp_ns"]) - int(sensors[k]["stamp_ns"])) * 1e-6)
        got = (quantise(float(c["w_rw_sp_rad_s"]), 1e-3), quantise(float(c["w_lw_sp_rad_s"]), 1e-3),
               quantise(float(c["ldot_m_s"]), 2e-6))
        if got == (0, 0, 0) and law[k] != (0, 0, 0):
            safe += 1  # the bridge's safe command (the board missed its answer), not the law
        elif got != law[k]:
            mismatch.append((k, got, law[k]))
    applied = {int(r["seq"]): int(r["command_seq"]) for r in truth}
    offset = max(set(s - c for s, c in applied.items() if c < 2**63),
                 key=lambda d: sum(1 for s, c in applied.items() if s - c == d))
    late = [s for s, c in applied.items() if c < 2**63 and s - c != offset and s > 0]
    e2 = {int(r["seq"]): (float(r["t_s"]), float(r["e2_m"])) for r in truth}
    after = [(abs(v), t, s) for s, (t, v) in e2.items() if t >= 5.0]
    worst = max(after)
    # The same maximum without the 0.5 s after each late slot: the trajectory's own sub-count
    # motion, without the kicks of the commands the plant held.
    late_t = [e2[s][0] for s in late]
    quiet = [x for x in after if not any(0.0 <= x[1] - lt < 0.5 for lt in late_t)]
    worst_quiet = max(quiet) if quiet else (float("nan"), None, None)
    lat.sort()
    pct = lambda q: lat[min(len(lat) - 1, int(q * len(lat)))]  # noqa: E731
    label = name + (f" (answer delay {DELAY_US:.0f} us)" if bin_dir else "")
    print(f"{label} (load {load:.2f} at start): {len(seqs)} samples, {len(commands)} commands, "
          f"{missing} unanswered; latency sample->command p50 {pct(0.5):.2f} p90 {pct(0.9):.2f} "
          f"p99 {pct(0.99):.2f} max {lat[-1]:.2f} ms; the bridge's safe (zero) commands {safe}; "
          f"law commands differing from the C law on their own sample: {len(mismatch)} "
          f"{mismatch[:3]}; plant slots holding an older command: {len(late)}, "
          f"{sum(1 for s in late if e2[s][0] >= 5.0)} from 5 s (t = "
          f"{[round(e2[s][0], 2) for s in late][:12]}); max |e2| after 5 s "
          f"{worst[0] * 1e6:.3f} um at t = {worst[1]:.2f} s; without the 0.5 s after each late "
          f"slot {worst_quiet[0] * 1e6:.3f} um")
    return {"applied": applied, "e2": e2, "late": late, "worst": worst, "offset": offset,
            "worst_quiet": worst_quiet,
            "truth": {int(r["seq"]): r for r in truth}}


def compare(a, b):
    first_cmd = next((s for s in sorted(a["applied"]) if s in b["applied"] and
                      a["applied"][s] != b["applied"][s]), None)
    first_state = next((s for s in sorted(a["truth"]) if s in b["truth"] and
                        any(a["truth"][s][f] != b["truth"][s][f]
                            for f in ("x_m", "y_m", "phi_rad", "l_m"))), None)
    t = lambda s: None if s is None else round(a["e2"][s][0], 2)  # noqa: E731
    diff = [(s, a["applied"][s], b["applied"][s]) for s in sorted(a["applied"])
            if s in b["applied"] and a["applied"][s] != b["applied"][s]]
    none = 2**64 - 1
    show = [(s, "-" if x == none else x, "-" if y == none else y) for s, x, y in diff[:6]]
    print(f"  slots applying another command (slot, emulated's seq, firmware's seq; - none yet): "
          f"{len(diff)}, first {show}")
    same = sum(1 for s in a["e2"] if s in b["e2"] and a["e2"][s][1] == b["e2"][s][1])
    print(f"  pair: first slot applying another command seq t = {t(first_cmd)} s, first slot "
          f"with another true state t = {t(first_state)} s; identical e2 in {same} of "
          f"{len(a['e2'])} slots; e2 ratio firmware/emulated "
          f"{b['worst'][0] / a['worst'][0]:.2f}, without the 0.5 s after late slots "
          f"{b['worst_quiet'][0] / a['worst_quiet'][0]:.2f}")


def main():
    with tempfile.TemporaryDirectory(prefix="wmr-e2trace-") as d:
        tmp = Path(d)
        for i in range(PAIRS):
            pair = tmp / f"pair{i}"
            pair.mkdir()
            (pair / "second").mkdir()
            a = run(pair, "hil-controller-emulated", DOMAIN)
            b = run(pair / "second", SECOND, DOMAIN + 1,
                    delayed_bin_dir(pair) if DELAY_US is not None else None)
            compare(a, b)
            time.sleep(1)


if __name__ == "__main__":
    main()
