"""Firmware in the loop survives restarts on either side of the pty, the bridge reconnecting by
itself. wmr-plant (real time, 16 s) + wmr-serial-bridge --role controller + the firmware in gpsim
(wmr-board-gpsim), DDS domain 227:

- at 3 s the bridge is SIGKILLed and a new one started 0.5 s later on the same pty link: the
  firmware's watchdog trips (FAULT reason 2, its drive-enable output low) and the new bridge
  handshakes with the same, still running firmware;
- at 8 s gpsim is SIGKILLed (no clean-up: its pty disappears under the bridge) and a new
  wmr-board-gpsim started 0.5 s later: the bridge loses the link, reopens the path (now the new
  pty) with its backoff and handshakes with the new firmware, without being told;
- the new firmware then drives the plant to the end: it answers at least 500 SIM_SENSORs, and
  the plant's ground truth over the last 2 s (the observer, from 14 s) has |e2| < 0.5 mm and
  |e3| < 0.01 rad (converged again: convergence takes about 2 s from the paper's start)."""
import subprocess
import time

from fwlink import (POT_SCENARIO, binary, binary_in, check, gpsim_tools, main, read_json, stop,
                    wait_for_link)

DOMAIN = "227"


def test(tmp):
    gpsim_tools()
    port = str(tmp / "board")
    common = ["--scenario", POT_SCENARIO, "--domain", DOMAIN, "--pacing", "realtime"]

    def firmware(n):
        return subprocess.Popen([binary_in("firmware", "wmr-board-gpsim"), "--role", "controller",
                                 "--pty-link", port, "--scenario", POT_SCENARIO,
                                 "--stats-file", str(tmp / f"gpsim{n}.json")],
                                stdout=open(tmp / f"gpsim{n}.log", "w"), stderr=subprocess.STDOUT)

    def bridge(n):
        # At the firmware's 250 000 baud: a custom rate (termios2 BOTHER), which a pty stores.
        return subprocess.Popen([binary("wmr-serial-bridge"), "--port", port, "--baud", "250000",
                                 "--role", "controller", "--stats-file",
                                 str(tmp / f"bridge{n}.json")] +
                                common, stderr=open(tmp / f"bridge{n}.log", "w"))

    procs = []
    try:
        fw1 = firmware(1)
        procs.append(fw1)
        wait_for_link(port)
        observer = subprocess.Popen([binary("wmr-serial-truth-observer"), "--domain", DOMAIN,
                                     "--settle", "14", "--out", str(tmp / "truth.json")])
        procs.append(observer)
        # A rate out of range is refused at start, naming it (exit 2, before any DDS wait).
        bad = subprocess.run([binary("wmr-serial-bridge"), "--port", port, "--baud", "0",
                              "--role", "controller"] + common, capture_output=True, text=True,
                             timeout=30)
        check(bad.returncode == 2 and "baud rate 0 is out of range" in bad.stderr,
              f"--baud 0: exit {bad.returncode}, {bad.stderr[-500:]}")
        b1 = bridge(1)
        procs.append(b1)
        plant = subprocess.Popen([binary("wmr-plant")] + common +
                                 ["--duration", "16", "--stats-file", str(tmp / "plant.json")],
                                 stderr=open(tmp / "plant.log", "w"))
        procs.append(plant)
        t0 = time.monotonic()

        def at(t):
            time.sleep(max(0.0, t0 + t - time.monotonic()))

        at(3.0)
        b1.kill()
        b1.wait()
        at(3.5)
        b2 = bridge(2)
        procs.append(b2)
        at(8.0)
        fw1.kill()  # wmr-board-gpsim became gpsim: this is the simulator's pid
        fw1.wait()
        at(8.5)
        fw2 = firmware(2)
        procs.append(fw2)
        code = plant.wait(40)
        check(code == 0, f"plant exit code {code}")
        time.sleep(0.3)
        codes = stop(b2, fw2, observer)
        check(codes == [0, 0, 0], f"bridge / firmware / observer exit codes {codes}")
    finally:
        for p in procs:
            if p.poll() is None:
                p.kill()
    s2 = read_json(tmp / "bridge2.json")
    g2 = read_json(tmp / "gpsim2.json")
    truth = read_json(tmp / "truth.json")
    events = [e["event"] for e in s2["link_events"]]
    print(f"bridge 2: link events {events}, handshakes {s2['handshakes']}, disconnects "
          f"{s2['disconnects']}, reconnects {s2['reconnects']}, board FAULTs received "
          f"{s2['board_faults_received']}")
    print(f"firmware 2: {g2['turnaround_count']} SIM_SENSORs answered, {g2['sim_s']:.1f} s "
          f"simulated, {100 * g2['cpu_s'] / g2['wall_s']:.1f} % of a core")
    m = truth["max_abs_after_settle"]
    print(f"ground truth from 14 s: max |e2| {m['e2_m'] * 1e3:.4f} mm, max |e3| "
          f"{m['e3_rad']:.5f} rad")
    # The new bridge met the running firmware, then the new firmware after gpsim's death.
    check(events[:2] == ["open", "handshake"], f"bridge 2 did not handshake at once: {events}")
    check(s2["handshakes"] >= 2 and s2["reconnects"] >= 1,
          f"bridge 2 did not reconnect to the restarted firmware by itself: {events}")
    i = events.index("handshake", 2) if "handshake" in events[2:] else -1
    check(i > 0 and "disconnect" in events[2:i], f"no link loss before the second handshake: "
          f"{events}")
    check(g2["turnaround_count"] >= 500, f"the restarted firmware answered only "
          f"{g2['turnaround_count']} SIM_SENSORs")
    check(g2["framing_errors"] == 0, "framing errors on the restarted firmware's line")
    # Every open of the pty (bridge 1, bridge 2 and its reopen after gpsim's death) at 250 000.
    for n in (1, 2):
        log = (tmp / f"bridge{n}.log").read_text()
        check("open at 250000 baud (custom, termios2 BOTHER); a pseudo-terminal" in log,
              f"bridge {n} did not say it opened the pty at 250000 baud: {log[-2000:]}")
    check(m["e2_m"] < 0.5e-3 and m["e3_rad"] < 0.01, f"not converged after the restarts: {m}")


if __name__ == "__main__":
    main(test)
