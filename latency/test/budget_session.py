#!/usr/bin/env python3
"""wmr-latency budget on a real recording: a 5 s real-time session of
sessions/paper-controllable-sat-realtime.yaml run by wmr-hil on domain 190 (it records
DIR/paper-controllable-sat-realtime.mcap), then `wmr-latency budget --json --plot`. Checks every
field is there, the cycles were joined, and the percentiles are ordered (min <= p50 <= p90 <= p99
<= max). No maximum latency is asserted: the host is a noisy shared VM."""

import json
import os
import subprocess
import sys
import tempfile

LATENCY = os.environ.get("WMR_LATENCY", "wmr-latency")
HIL = os.environ.get("WMR_HIL", "wmr-hil")
SRC = os.environ.get("WMR_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
HOPS = ["sensor_to_command", "sensor_to_state", "state_to_command", "command_to_applied",
        "sensor_to_applied", "slack_to_period"]
US_KEYS = ["samples", "min", "p50", "p90", "p99", "p99_9", "max", "mean", "stddev"]
CYCLE_KEYS = ["seqs", "with_sensor", "with_controller_state", "with_command", "with_ground_truth",
              "applied_own_command", "applied_older_or_safe_command",
              "applied_but_command_not_recorded", "sensor_to_command_over_period"]


def fail(msg):
    print("FAILED: " + msg)
    sys.exit(1)


def check(cond, msg):
    if not cond:
        fail(msg)


def run(cmd, timeout):
    print("$ " + " ".join(cmd), flush=True)
    proc = subprocess.run(cmd, timeout=timeout, capture_output=True, text=True)
    print(proc.stdout[-4000:])
    if proc.returncode != 0:
        print(proc.stderr[-4000:])
        fail(f"{cmd[0]} exited {proc.returncode}")


def main():
    session = os.path.join(SRC, "sessions", "paper-controllable-sat-realtime.yaml")
    with tempfile.TemporaryDirectory(prefix="wmr-budget-test.") as tmp:
        out = os.path.join(tmp, "session")
        run([HIL, "run", session, "--out", out, "--duration", "5", "--domain", "190", "--quiet"],
            timeout=28)
        mcap = os.path.join(out, "paper-controllable-sat-realtime.mcap")
        check(os.path.isfile(mcap), "no recording at " + mcap)
        js = os.path.join(tmp, "budget.json")
        png = os.path.join(tmp, "budget.png")
        run([LATENCY, "budget", mcap, "--json", js, "--plot", png], timeout=10)
        with open(js) as f:
            j = json.load(f)
        for key in ["file", "robot_id", "period_ms", "cycles", "hops", "sensor_interval_us",
                    "machine", "method"]:
            check(key in j, "missing field " + key)
        check(j["period_ms"] == 10, "period_ms is not 10")
        for key in CYCLE_KEYS:
            check(isinstance(j["cycles"].get(key), int), "cycles." + key + " missing")
        # Counted against the plant's own cycles, not the wall clock: the samples it published
        # are its cycles minus the slots it slept through (a host stall); best effort may lose a
        # few on the way to the recorder.
        with open(os.path.join(out, "summary.json")) as f:
            plant = json.load(f)["processes"]["plant"]["stats"]
        published = plant["cycles"] - plant["slept_cycles"]
        print(f"plant: {plant['cycles']} cycles, {plant['slept_cycles']} slept through; "
              f"budget: {j['cycles']}")
        check(j["cycles"]["with_sensor"] >= 0.9 * published,
              f"{j['cycles']['with_sensor']} sensor samples joined of {published} published")
        check(j["cycles"]["applied_own_command"] >= 0.5 * j["cycles"]["with_sensor"],
              f"{j['cycles']['applied_own_command']} cycles applied their own command")
        for hop in HOPS:
            h = j["hops"].get(hop)
            check(h is not None, "missing hop " + hop)
            for key in ["from", "to", "measures", "us", "share_of_period_pct"]:
                check(key in h, f"{hop}: missing {key}")
            u = h["us"]
            for key in US_KEYS:
                check(key in u, f"{hop}: missing us.{key}")
            check(u["samples"] >= 100, f"{hop}: fewer than 100 samples")
            check(u["min"] <= u["p50"] <= u["p90"] <= u["p99"] <= u["max"],
                  f"{hop}: percentiles not ordered: {u}")
            s = h["share_of_period_pct"]
            check(s["p50"] <= s["p99"] <= s["max"], f"{hop}: shares not ordered: {s}")
        for hop in HOPS[:5]:  # latencies: positive (one host, one monotonic clock)
            check(j["hops"][hop]["us"]["min"] > 0, f"{hop}: a non-positive latency")
        # The whole cycle spans the plant's next slot.
        s2a = j["hops"]["sensor_to_applied"]["us"]
        check(s2a["p50"] > 5000, f"sensor_to_applied p50 {s2a['p50']} us is not about a period")
        check(j["hops"]["sensor_to_command"]["us"]["p50"] <= s2a["p50"],
              "sensor_to_command longer than the whole cycle")
        check(os.path.isfile(png) and os.path.getsize(png) > 0, "no plot written")
    print("OK")


if __name__ == "__main__":
    main()
