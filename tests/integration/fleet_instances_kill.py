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
import csv
import signal

from session_run import (HilRun, back_within_tolerance, first_entry_after,
                         first_resume_after, published_lag, recording_seqs)
from wmrtest import SOURCE, check, main, read_json

DOMAIN = 82
THRESHOLD = 5  # realtime.command_timeout_cycles of the session
FAULT_AT_S = 5.0
DURATION_S = 18
ROBOTS = (1, 2, 3)


def rows_of(out, rid):
    with open(out / f"robot-{rid}" / "samples.csv") as f:
        return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]


def test(tmp):
    session = tmp / "fleet-instances-kill.yaml"
    session.write_text("\n".join([
        f"base: {SOURCE / 'sessions/fleet-3-realtime.yaml'}",
        "name: fleet-instances-kill",
        f"duration_s: {DURATION_S}",
        "fleet_mode: instances",
        "components:",
        "  plant: {kind: sim}",
        "  controller: {kind: sim, restart: {policy: on-failure, max_restarts: 1, backoff_s: 0.5}}",
        "  recorder: {enabled: true}",
    ]) + "\n")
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
        stats = read_json(out / f"robot-{rid}" / "plant.stats.json")
        check(stats["robot_id"] == rid, f"robot-{rid}/plant.stats.json: {stats.get('robot_id')}")
        entry = first_entry_after(stats, fault_ns)
        check(entry is not None, f"robot {rid} never entered its safe state: "
              f"{stats['safe_state_events']}")
        lag = published_lag(entry)
        print(f"robot {rid}: safe state at sample {entry['sample']}, {lag} published cycles "
              f"after the last fresh command ({entry['reason']}), "
              f"{(entry['stamp_ns'] - fault_ns) / 1e6:.0f} ms after the SIGKILL")
        check(lag <= THRESHOLD + 2, f"robot {rid}: safe state {lag} cycles after the last fresh "
              f"command (threshold {THRESHOLD} + 2)")
        resume = first_resume_after(stats, entry["sample"])
        check(resume is not None, f"robot {rid} never left its safe state")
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
        t_back = back_within_tolerance(rows_of(out, rid), resume["t_s"])
        print(f"robot {rid}: tracking resumed at t = {resume['t_s']:.2f} s, within tolerance "
              f"again at t = {t_back} s")
        check(t_back is not None, f"robot {rid} never back within the tolerance for 1 s")

    js = recording_seqs(out / "fleet-instances-kill.mcap")
    check(js["complete"], "the recording is not complete")
    for rid in ROBOTS:
        g = js["seq_per_robot"].get(f"wmr/ground_truth@{rid}")
        check(g is not None and g["duplicates"] == 0 and g["min"] == 0 and
              g["distinct"] == g["max"] + 1 and g["max"] == DURATION_S * 100,
              f"robot {rid}'s ground truth in the recording: {g}")
    print("recording: every robot's ground truth gap-free")


if __name__ == "__main__":
    main(test)
