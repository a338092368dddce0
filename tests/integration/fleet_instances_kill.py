"""A fleet served as instances in real time (sessions/fleet-3-realtime.yaml with fleet_mode:
instances: three robots, one wmr-plant and one wmr-controller for all): SIGKILL of the one
controller at robot time >= FAULT_AT_S, restarted by the launcher (restart policy on-failure).
Every robot's plant goes to its safe state within command_timeout_cycles + 2 of its own
published cycles after its last fresh command; every robot's gate switches once, to the
restarted controller's writer (a new writer GUID serving every robot), by the sample at which
that robot resumes; every robot is back within the paper's tolerance (0.5 mm, 0.5 deg) for 1 s;
no gate ever applied another robot's command (wrong_robot = 0); the recording holds every
robot's ground truth gap-free (the independent @mcap/core reader).

Label realtime: a wall-clock session on a shared 2-core VM.
"""
import signal

from session_run import (HilRun, check_fleet_ground_truth, check_robot_went_safe_and_back,
                         write_session)
from wmrtest import check, main

DOMAIN = 82
THRESHOLD = 5  # realtime.command_timeout_cycles of the session
FAULT_AT_S = 5.0
DURATION_S = 18
ROBOTS = (1, 2, 3)
RESTART = "{kind: sim, restart: {policy: on-failure, max_restarts: 1, backoff_s: 0.5}}"


def test(tmp):
    session = write_session(tmp, "fleet-3-realtime.yaml", "fleet-instances-kill", DURATION_S,
                            {"plant": "{kind: sim}", "controller": RESTART,
                             "recorder": "{enabled: true}"}, extra=["fleet_mode: instances"])
    hil = HilRun(tmp, session, DOMAIN)
    try:
        hil.wait_robot_time(FAULT_AT_S)
        fault_ns = hil.signal("controller", signal.SIGKILL)
        rc = hil.wait(60)
    finally:
        hil.stop()
    print(f"wmr-hil exit code {rc}")
    check(rc == 0, f"wmr-hil exit {rc}: a fault the restart policy handled fails no run:\n"
          + hil.console())
    s = hil.summary()
    check(s["session"]["fleet_mode"] == "instances", f"session: {s['session']}")
    check(sorted(s["processes"]) == ["controller", "plant", "recorder"],
          f"processes: {sorted(s['processes'])}")
    faults = s["faults"]
    check(len(faults) == 1 and faults[0]["process"] == "controller" and
          faults[0]["action"] == "restarted", f"want the one kill injected: {faults}")
    ctrl_proc = s["processes"]["controller"]
    check(ctrl_proc["restarts"] == 1, f"the controller was not restarted once: {ctrl_proc}")
    f = faults[0]
    print(f"launcher: controller died at t={f['session_time_s']:.2f} s, restarted at "
          f"t={f.get('restarted_at_s', float('nan')):.2f} s (session time)")

    out = hil.out
    for rid in ROBOTS:
        stats, _, resume = check_robot_went_safe_and_back(out, rid, fault_ns, THRESHOLD,
                                                          "SIGKILL", instances=True)
        gate = stats["command_gate"]
        switches = [e for e in gate["events"] if e["event"] == "switch"]
        print(f"robot {rid}: command gate {gate['writer_switches']} writer switch(es) {switches}")
        check(gate["writer_switches"] == 1 and len(switches) == 1,
              f"robot {rid}: want one switch to the restarted controller: {gate}")
        check(switches[0]["sample"] <= resume["sample"],
              f"robot {rid}: switch at sample {switches[0]['sample']} after the resumption "
              f"{resume}")
        check(gate["commands"]["wrong_robot"] == 0,
              f"robot {rid}'s gate saw another robot's commands: {gate['commands']}")

    check_fleet_ground_truth(out / "fleet-instances-kill.mcap", ROBOTS, DURATION_S)


if __name__ == "__main__":
    main(test)
