"""A fleet served as instances in real time (sessions/fleet-3-realtime.yaml with fleet_mode:
instances: three robots, one wmr-plant and one wmr-controller for all): SIGSTOP of the one
controller for about 1 s at robot time >= FAULT_AT_S, then SIGCONT. Every robot's plant goes to
its safe state within command_timeout_cycles + 2 of its own published cycles after its last
fresh command (each robot's aliveness follows the writer its own gate follows), every robot
resumes tracking when the controller answers again and is back within the paper's tolerance
(0.5 mm, 0.5 deg) for 1 s; no robot's gate ever applied another robot's command
(wrong_robot = 0, other_writer = 0); the launcher saw the stop and waited (no restart); the
recording holds every robot's ground truth gap-free (the independent @mcap/core reader).

Label realtime: a wall-clock session on a shared 2-core VM.
"""
import signal
import time

from session_run import (HilRun, check_fleet_ground_truth, check_robot_went_safe_and_back,
                         write_session)
from wmrtest import check, main, read_json

DOMAIN = 88
THRESHOLD = 5  # realtime.command_timeout_cycles of the session
FAULT_AT_S = 5.0
STOP_S = 1.0
DURATION_S = 16
ROBOTS = (1, 2, 3)


def test(tmp):
    session = write_session(tmp, "fleet-3-realtime.yaml", "fleet-instances-stop", DURATION_S, {},
                            extra=["fleet_mode: instances"])
    hil = HilRun(tmp, session, DOMAIN)
    try:
        hil.wait_robot_time(FAULT_AT_S)
        fault_ns = hil.signal("controller", signal.SIGSTOP)
        time.sleep(STOP_S)
        hil.signal("controller", signal.SIGCONT)
        rc = hil.wait(60)
    finally:
        hil.stop()
    print(f"wmr-hil exit code {rc}")
    check(rc == 0, f"wmr-hil exit {rc}:\n" + hil.console())
    s = hil.summary()
    check(s["session"]["fleet_mode"] == "instances", f"session: {s['session']}")
    check(sorted(s["processes"]) == ["controller", "plant", "recorder"],
          f"processes: {sorted(s['processes'])}")
    faults = s["faults"]
    check(len(faults) == 1 and faults[0]["process"] == "controller" and
          faults[0]["signal"] == "SIGSTOP" and faults[0]["action"] == "waited" and
          "continued_at_s" in faults[0], f"want the one stop injected: {faults}")
    check(s["processes"]["controller"]["restarts"] == 0, "a stopped controller was restarted")
    print(f"launcher: controller stopped for {faults[0]['stopped_for_s']:.2f} s (as it saw it)")

    out = hil.out
    for rid in ROBOTS:
        stats, _, _ = check_robot_went_safe_and_back(out, rid, fault_ns, THRESHOLD, "the SIGSTOP",
                                                     instances=True)
        gate = stats["command_gate"]["commands"]
        check(gate["wrong_robot"] == 0 and gate["other_writer"] == 0,
              f"robot {rid}'s gate saw another robot's or writer's commands: {gate}")
        ctrl = read_json(out / f"robot-{rid}" / "controller.stats.json")
        check(ctrl["robot_id"] == rid, f"robot-{rid}/controller.stats.json: {ctrl}")

    check_fleet_ground_truth(out / "fleet-instances-stop.mcap", ROBOTS, DURATION_S)


if __name__ == "__main__":
    main(test)
