"""kill -9 of the controller in a real-time session: the plant reaches the safe state within
the threshold plus 2 cycles and says so; a restarted controller resumes tracking."""
import signal
import subprocess
import time

from wmrtest import SOURCE, binary, check, main, read_json

DOMAIN = "211"
THRESHOLD = 5


def test(tmp):
    scenario = str(SOURCE / "scenarios/paper-controllable-sat.yaml")
    common = ["--scenario", scenario, "--domain", DOMAIN, "--pacing", "realtime"]
    ctrl_log = open(tmp / "controller1.log", "w")
    ctrl = subprocess.Popen([binary("wmr-controller")] + common, stderr=ctrl_log)
    plant_log = open(tmp / "plant.log", "w")
    plant = subprocess.Popen([binary("wmr-plant")] + common +
                             ["--duration", "8", "--command-timeout-cycles", str(THRESHOLD),
                              "--stats-file", str(tmp / "plant.json")], stderr=plant_log)
    ctrl2 = None
    try:
        time.sleep(3.0)
        check(plant.poll() is None, "the plant ended before the controller was killed")
        kill_ns = time.monotonic_ns()  # CLOCK_MONOTONIC, the clock of the plant's stamps
        ctrl.send_signal(signal.SIGKILL)
        ctrl.wait(5)
        time.sleep(1.5)
        ctrl2 = subprocess.Popen([binary("wmr-controller")] + common,
                                 stderr=open(tmp / "controller2.log", "w"))
        check(plant.wait(30) == 0, f"plant exit code {plant.returncode}")
        ctrl2.send_signal(signal.SIGTERM)
        check(ctrl2.wait(10) == 0, "the restarted controller did not stop cleanly on SIGTERM")
    finally:
        # Whatever failed above, no process of this test outlives it (a restarted controller
        # left running would answer the next test's, or a retry's, sensor samples).
        for p in (plant, ctrl, ctrl2):
            if p is not None and p.poll() is None:
                p.kill()
                p.wait()

    stats = read_json(tmp / "plant.json")
    events = stats["safe_state_events"]
    # A host stall of 50 ms on a loaded machine can cause an earlier, legitimate entry; the one
    # under test is the first that follows the kill.
    enters = [e for e in events if e["event"] == "enter" and e["stamp_ns"] >= kill_ns]
    check(len(enters) >= 1, f"no safe-state entry after the kill: {events}")
    first = enters[0]
    # Lag in the plant's own cycles: samples it slept through (a host stall) published nothing
    # for a controller to answer, so they are not the controller's lateness.
    slept = first["slept_cycles_since_fresh_command"]
    lag = first["sample"] - first["last_fresh_command_sample"] - slept
    print(f"safe state at sample {first['sample']}, {lag} published cycles after the last fresh "
          f"command ({slept} slept through; {first['reason']}); {len(events)} events in all")
    check(lag <= THRESHOLD + 2, f"safe state {lag} cycles after the controller stopped answering")
    resumes = [e for e in events if e["event"] == "resume" and e["sample"] > first["sample"]]
    check(len(resumes) >= 1, f"tracking did not resume: {events}")
    log = (tmp / "plant.log").read_text()
    check("safe state at sample" in log and "tracking resumes" in log,
          "the plant did not report the safe state and the resumption in its log")
    # The killed controller's liveliness loss was seen, and only one entry was needed.
    check(stats["liveliness_lost"] >= 1, "liveliness loss of the killed controller not counted")
    # The restarted controller is a new wmr/command writer: the command gate followed it
    # (services/gate/README.md), the switch at the resumption's sample at the latest.
    gate = stats["command_gate"]
    switches = [e for e in gate["events"] if e["event"] == "switch"]
    print(f"command gate: {gate['writer_switches']} writer switch(es) {switches}")
    check(gate["writer_switches"] == 1 and len(switches) == 1,
          f"want one switch to the restarted controller: {gate}")
    check(switches[0]["sample"] <= resumes[0]["sample"],
          f"switch at sample {switches[0]['sample']} after the resumption {resumes[0]}")


if __name__ == "__main__":
    main(test)
