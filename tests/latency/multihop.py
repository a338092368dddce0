#!/usr/bin/env python3
"""wmr-latency's chains: the real wmr-controller as the echo (the ping plays the plant: SensorSample
on wmr/sensor, Command taken on wmr/command), directly and through one relay process. RELIABLE
(the lockstep profiles), 300 round trips each: every one answered, the controller ran Update()
for each, the relay forwarded each both ways, and the JSON says how many DDS hops and processes
made the round trip. No latency is asserted (the host is a noisy shared VM)."""

import json
import os
import subprocess
import sys
import tempfile

EXE = os.environ.get("WMR_LATENCY", "wmr-latency")
CONTROLLER = os.environ.get("WMR_CONTROLLER", "")
COUNT = 300


def fail(msg):
    print("FAILED: " + msg)
    sys.exit(1)


def check(cond, msg):
    if not cond:
        fail(msg)


def main():
    domain = 108 + os.getpid() % 8  # 3 domains from here: 108..117, no other test uses them
    with tempfile.TemporaryDirectory(prefix="wmr-latency-multihop.") as tmp:
        out = os.path.join(tmp, "chain.json")
        cmd = [EXE, "--echo", "controller", "--relays", "0,1", "--reliability", "reliable",
               "--count", str(COUNT), "--warmup", "20", "--domain", str(domain), "--json", out,
               "--log-level", "warn"]
        if CONTROLLER:
            cmd += ["--controller-exe", CONTROLLER]
        print("$ " + " ".join(cmd), flush=True)
        proc = subprocess.run(cmd, timeout=60, capture_output=True, text=True)
        print(proc.stdout)
        if proc.returncode != 0:
            print(proc.stderr)
            fail("wmr-latency exited with %d" % proc.returncode)
        with open(out) as f:
            entries = json.load(f)["configurations"]
    check(len(entries) == 2, "want 2 configurations, got %d" % len(entries))
    for e, relays in zip(entries, (0, 1)):
        name = e["name"]
        check("error" not in e, "%s: %s" % (name, e.get("error")))
        check(e["echo"] == "wmr-controller", "%s: echo %s" % (name, e["echo"]))
        check(e["relays"] == relays and e["hops"] == 2 * (relays + 1),
              "%s: relays %s hops %s" % (name, e["relays"], e["hops"]))
        check(len(e["chain"]) == relays + 2, "%s: chain %s" % (name, e["chain"]))
        s, r = e["samples"], e["rtt_us"]
        check(s["received"] == COUNT and s["lost"] == 0, "%s: RELIABLE chain: %s" % (name, s))
        check(0 < r["min"] <= r["p50"] <= r["p99"] <= r["max"], "%s: percentiles %s" % (name, r))
        stats = e["controller_stats"]
        check(stats is not None and stats["cycles"] >= COUNT and stats["invalid_measurements"] == 0,
              "%s: the controller's counters %s" % (name, stats))
        check(e["cpu"]["echo"] is not None and e["cpu"]["echo"]["total_s"] > 0,
              "%s: controller CPU %s" % (name, e["cpu"]["echo"]))
        check(len(e["relay_processes"]) == relays, "%s: relay processes" % name)
        for link in e["relay_processes"]:
            fwd = link["forwarded"]
            check(fwd["pings"] >= COUNT and fwd["replies"] >= COUNT,
                  "%s: relay forwarded %s" % (name, fwd))
        print("%s: %d hops, p50 %.1f us" % (name, e["hops"], r["p50"]))
    print("PASSED: the real controller answered every ping, directly and through a relay")


if __name__ == "__main__":
    main()
