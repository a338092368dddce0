"""A fleet in real time (sessions/fleet-3-realtime.yaml: three robots, one wmr-plant and one
wmr-controller each): SIGKILL of robot 2's controller at robot time >= FAULT_AT_S of a DURATION_S
session. Robot 2's plant goes to its safe state within command_timeout_cycles + 2 of its own published cycles and
tracks again once the launcher has restarted its controller; robots 1 and 3 see nothing: no
safe-state entry, and their errors stay within the paper's tolerance (0.5 mm, 0.5 deg) from the
fault to the end of the session, as they were before it. The recording holds every robot's
ground truth gap-free (the independent @mcap/core reader, per robot).

Label realtime: a wall-clock session on a shared 2-core VM.
"""
import csv
import signal

from session_run import (HilRun, back_within_tolerance, first_entry_after,
                         first_resume_after, published_lag, recording_seqs, worst_error)
from wmrtest import SOURCE, check, main, read_json

DOMAIN = 81
THRESHOLD = 5  # realtime.command_timeout_cycles of the session
FAULT_AT_S = 5.0
DURATION_S = 20
VICTIM = 2
OTHERS = (1, 3)


def rows_of(out, rid):
    with open(out / f"robot-{rid}" / "samples.csv") as f:
        return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]


def test(tmp):
    session = tmp / "fleet-kill.yaml"
    session.write_text("\n".join([
        f"base: {SOURCE / 'sessions/fleet-3-realtime.yaml'}",
        "name: fleet-kill",
        f"duration_s: {DURATION_S}",
        "components:",
        "  plant: {kind: sim}",
        "  controller: {kind: sim, restart: {policy: on-failure, max_restarts: 1, backoff_s: 0.5}}",
        "  recorder: {enabled: true}",
    ]) + "\n")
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

    victim = read_json(out / f"robot-{VICTIM}" / "plant.stats.json")
    entry = first_entry_after(victim, fault_ns)
    check(entry is not None, f"robot {VICTIM}'s plant never entered its safe state: "
          f"{victim['safe_state_events']}")
    lag = published_lag(entry)
    print(f"robot {VICTIM}: safe state at sample {entry['sample']}, {lag} published cycles after "
          f"the last fresh command ({entry['reason']}), "
          f"{(entry['stamp_ns'] - fault_ns) / 1e6:.0f} ms after the SIGKILL")
    check(lag <= THRESHOLD + 2, f"robot {VICTIM}: safe state {lag} cycles after the last fresh "
          f"command (threshold {THRESHOLD} + 2)")
    resume = first_resume_after(victim, entry["sample"])
    check(resume is not None, f"robot {VICTIM} never left its safe state")
    rows = rows_of(out, VICTIM)
    t_back = back_within_tolerance(rows, resume["t_s"])
    print(f"robot {VICTIM}: tracking resumed at t = {resume['t_s']:.2f} s, within tolerance "
          f"again at t = {t_back} s")
    check(t_back is not None, f"robot {VICTIM} never back within the tolerance for 1 s")

    for rid in OTHERS:
        stats = read_json(out / f"robot-{rid}" / "plant.stats.json")
        check(first_entry_after(stats, fault_ns) is None,
              f"robot {rid} entered its safe state after robot {VICTIM}'s controller was "
              f"killed: {stats['safe_state_events']}")
        rows = rows_of(out, rid)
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

    js = recording_seqs(out / "fleet-kill.mcap")
    check(js["complete"], "the recording is not complete")
    for rid in (VICTIM,) + OTHERS:
        g = js["seq_per_robot"].get(f"wmr/ground_truth@{rid}")
        check(g is not None and g["duplicates"] == 0 and g["min"] == 0 and
              g["distinct"] == g["max"] + 1 and g["max"] == DURATION_S * 100,
              f"robot {rid}'s ground truth in the recording: {g}")
    print("recording: every robot's ground truth gap-free")


if __name__ == "__main__":
    main(test)
