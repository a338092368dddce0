"""A fleet in real time (sessions/fleet-3-realtime.yaml: three robots, one wmr-plant and one
wmr-controller each): SIGKILL of robot 2's controller at robot time >= FAULT_AT_S of a DURATION_S
session. Robot 2's plant goes to its safe state within command_timeout_cycles + 2 of its own published cycles and
tracks again once the launcher has restarted its controller; robots 1 and 3 see nothing: no
safe-state entry, and their errors stay within the paper's tolerance (0.5 mm, 0.5 deg) from the
fault to the end of the session, as they were before it. The recording holds every robot's
ground truth gap-free (the independent @mcap/core reader, per robot).

Label realtime: a wall-clock session on a shared 2-core VM.
"""
import signal

from session_run import (HilRun, back_within_tolerance, check_fleet_ground_truth,
                         check_robot_went_safe_and_back, first_entry_after, robot_rows,
                         worst_error, write_session)
from wmrtest import check, main, read_json

DOMAIN = 81
THRESHOLD = 5  # realtime.command_timeout_cycles of the session
FAULT_AT_S = 5.0
DURATION_S = 20
VICTIM = 2
OTHERS = (1, 3)
RESTART = "{kind: sim, restart: {policy: on-failure, max_restarts: 1, backoff_s: 0.5}}"


def test(tmp):
    session = write_session(tmp, "fleet-3-realtime.yaml", "fleet-kill", DURATION_S,
                            {"plant": "{kind: sim}", "controller": RESTART,
                             "recorder": "{enabled: true}"})
    hil = HilRun(tmp, session, DOMAIN)
    try:
        hil.wait_robot_time(FAULT_AT_S)
        fault_ns = hil.signal(f"robot-{VICTIM}/controller", signal.SIGKILL)
        rc = hil.wait(60)
    finally:
        hil.stop()
    print(f"wmr-hil exit code {rc}")
    check(rc == 0, f"wmr-hil exit {rc}: a fault the restart policy handled fails no run:\n"
          + hil.console())
    s = hil.summary()
    faults = s["faults"]
    check(len(faults) == 1 and faults[0]["process"] == f"robot-{VICTIM}/controller" and
          faults[0]["action"] == "restarted", f"want the one fault injected: {faults}")
    # Robot time at the fault: the launcher's plant cycle then (the robot furthest behind).
    check(faults[0]["plant_cycle"] is not None, f"the fault has no plant cycle: {faults[0]}")
    fault_t = faults[0]["plant_cycle"] * 0.01
    out = hil.out
    f = faults[0]
    print(f"launcher: robot-{VICTIM}/controller died at t={f['session_time_s']:.2f} s, restarted "
          f"at t={f.get('restarted_at_s', float('nan')):.2f} s (session time)")

    check_robot_went_safe_and_back(out, VICTIM, fault_ns, THRESHOLD, "the SIGKILL",
                                   instances=False)

    for rid in OTHERS:
        stats = read_json(out / f"robot-{rid}" / "plant.stats.json")
        check(first_entry_after(stats, fault_ns) is None,
              f"robot {rid} entered its safe state after robot {VICTIM}'s controller was "
              f"killed: {stats['safe_state_events']}")
        rows = robot_rows(out, rid)
        # From a little before the fault: the cycle the launcher had may lag the plants'.
        t_fault = max(fault_t - 0.5, 0.0)
        conv = back_within_tolerance(rows, 0.0)
        check(conv is not None and conv < t_fault,
              f"robot {rid} was not tracking before the fault (within tolerance from {conv})")
        worst = worst_error(rows, t_fault, 1e9)
        print(f"robot {rid}: no safe state; worst error from the fault to the end "
              f"{worst:.2f} x the tolerance; late commands {stats.get('late_commands')}")
        check(worst < 1.0, f"robot {rid}'s tracking was disturbed: {worst:.2f} x the tolerance")
        ctrl = s["processes"][f"robot-{rid}/controller"]
        check(ctrl["restarts"] == 0 and ctrl["exit_code"] == 0, f"robot {rid}: {ctrl}")

    check_fleet_ground_truth(out / "fleet-kill.mcap", (VICTIM,) + OTHERS, DURATION_S)


if __name__ == "__main__":
    main(test)
