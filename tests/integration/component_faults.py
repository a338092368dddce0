"""One component's fault in the middle of a real-time wmr-hil session, one case per ctest:

  controller-kill   SIGKILL of wmr-controller (restart: on-failure)
  controller-stop   SIGSTOP of wmr-controller for 1 s, then SIGCONT
  plant-kill        SIGKILL of wmr-plant (it owns robot time: the session ends)
  plant-stop        SIGSTOP of wmr-plant for 1 s, then SIGCONT
  recorder-kill     SIGKILL of wmr-record (restart: on-failure, a new file)
  bridge-kill       SIGKILL of wmr-serial-bridge, controller role (the board's law drives the
                    simulated plant, sessions/hil-controller-emulated.yaml; restart: on-failure)

The fault comes at robot time >= 5 s of a 14 s session (15 s for the bridge). For each, what the
launcher said and recorded (summary.json faults), what the others did counted in their own cycles,
the recording (read by the independent @mcap/core reader) complete up to the fault, and where
a component is restarted, tracking back within the paper's tolerance (0.5 mm, 0.5 deg, held for
1 s of robot time; e2, e3 only with the potentiometer sensor, where e1 is not observable). The
printed figures (cycles to the safe state, lost samples, time to resume tracking) are
measurements; only what the design promises is asserted: the plant's safe state within
command_timeout_cycles + 2 of its own published cycles after the last fresh command.

Label realtime: wall-clock sessions on a shared 2-core VM.
"""
import signal
import sys
import time

from session_run import (HilRun, back_within_tolerance, check_gap_free, check_safe_entry,
                         first_resume_after, published_lag, recording_seqs, worst_error,
                         write_session)
from wmrtest import check, main, read_json

THRESHOLD = 5  # realtime.command_timeout_cycles of the shipped sessions
STALL_HOLD = 25  # wmr-plant --stall-hold-cycles (default)
FAULT_AT_S = 5.0
RESTART = "restart: {policy: on-failure, max_restarts: 2, backoff_s: 0.5}"
SIL = "paper-controllable-sat-realtime.yaml"

CASES = {
    "controller-kill": {"domain": 132, "target": "controller", "signal": "kill",
                        "components": {"controller": "{kind: sim, " + RESTART + "}",
                                       "recorder": "{enabled: true}"}},
    "controller-stop": {"domain": 133, "target": "controller", "signal": "stop",
                        "components": {"controller": "{kind: sim, " + RESTART + "}",
                                       "recorder": "{enabled: true}"}},
    "plant-kill": {"domain": 134, "target": "plant", "signal": "kill",
                   "components": {"controller": "{kind: sim, " + RESTART + "}",
                                  "recorder": "{enabled: true}"}},
    "plant-stop": {"domain": 135, "target": "plant", "signal": "stop",
                   "components": {"recorder": "{enabled: true}"}},
    "recorder-kill": {"domain": 136, "target": "recorder", "signal": "kill",
                      "components": {"recorder": "{enabled: true, " + RESTART + "}"}},
    "bridge-kill": {"domain": 137, "target": "controller.bridge", "signal": "kill",
                    "base": "hil-controller-emulated.yaml", "duration": 15,
                    "components": {"controller": "{kind: serial-emulated, " + RESTART + "}"}},
}


def inject(hil, target, how):
    """The fault; returns the CLOCK_MONOTONIC ns it was sent at."""
    if how == "kill":
        return hil.signal(target, signal.SIGKILL)
    t = hil.signal(target, signal.SIGSTOP)
    time.sleep(1.0)
    hil.signal(target, signal.SIGCONT)
    return t


def only_fault(summary, target, event):
    faults = summary["faults"]
    print("launcher:", *[c for f in faults for c in f["consequences"]], sep="\n  ")
    check(len(faults) == 1, f"{len(faults)} faults recorded, expected the one injected: {faults}")
    f = faults[0]
    check(f["process"] == target and f["event"] == event,
          f"the fault recorded is {f['process']} {f['event']}, not {target} {event}")
    return f


def restarted_after_kill(hil, rc, target):
    """A SIGKILLed component restarted by its policy: the run did not fail, and the one fault
    recorded says so. Returns (summary, fault)."""
    check(rc == 0, f"wmr-hil exit {rc}: a fault the restart policy handled fails no run:\n"
          + hil.console())
    s = hil.summary()
    f = only_fault(s, target, "died")
    check(f["signal"] == "SIGKILL" and f["action"] == "restarted", f"fault: {f}")
    return s, f


def safe_state_lag(plant, fault_ns, what):
    """The plant's first safe-state entry after the fault, within the threshold + 2 of its own
    published cycles; returns the entry."""
    return check_safe_entry(plant, fault_ns, THRESHOLD, what)


def tracking_back(rows, resume, fault_t, errors=("e1", "e2", "e3")):
    """Tracking within the tolerance (held 1 s) after the plant's resumption; prints how long
    after the fault (robot time) and the worst error before it."""
    check(resume is not None, "the plant never left its safe state")
    t_back = back_within_tolerance(rows, resume["t_s"], errors)
    worst = worst_error(rows, fault_t, t_back if t_back is not None else 1e9, errors)
    print(f"plant: tracking resumed at sample {resume['sample']} (t = {resume['t_s']:.2f} s, "
          f"{resume['t_s'] - fault_t:.2f} s after the fault); {'/'.join(errors)} back within "
          f"tolerance at t = {t_back} s" +
          (f" ({t_back - fault_t:.2f} s after the fault)" if t_back is not None else "") +
          f"; worst error meanwhile {worst:.1f} x the tolerance")
    check(t_back is not None, f"{'/'.join(errors)} never back within the tolerance for 1 s after "
          f"the resumption at t = {resume['t_s']:.2f} s")
    return t_back


def fault_robot_time(rows, fault):
    """Robot time of the plant's cycle the launcher had when it saw the fault."""
    cycle = fault["plant_cycle"]
    check(cycle is not None, f"the fault has no plant cycle: {fault}")
    return rows[min(cycle, len(rows) - 1)]["t"]


def check_recording(out, name, through):
    js = recording_seqs(out / f"{name}.mcap")
    gt = check_gap_free(js, "wmr/ground_truth", 0, through=through)
    print(f"recording: complete {js['complete']}, ground truth seq 0..{gt['max']} gap-free "
          f"({gt['messages']} samples)")
    check(js["complete"], f"{name}.mcap is not complete: the recorder did not finish it")
    return js


def test_case(tmp, case):
    c = CASES[case]
    name = f"fault-{case}"
    session = write_session(tmp, c.get("base", SIL), name, c.get("duration", 14), c["components"])
    hil = HilRun(tmp, session, c["domain"])
    try:
        hil.wait_robot_time(FAULT_AT_S)
        fault_ns = inject(hil, c["target"], c["signal"])
        rc = hil.wait(60)
    finally:
        hil.stop()
    print(f"wmr-hil exit code {rc}")
    CHECKS[case](hil, rc, fault_ns, name)


def controller_kill(hil, rc, fault_ns, name):
    s, f = restarted_after_kill(hil, rc, "controller")
    check(hil.said("controller (pid ") and hil.said("died at t=") and hil.said(": signal SIGKILL;"),
          "the launcher did not say at once that the controller died of SIGKILL")
    check(s["processes"]["controller"]["restarts"] == 1, "the controller was not restarted once")
    plant = read_json(hil.out / "plant.stats.json")
    entry = safe_state_lag(plant, fault_ns, "the SIGKILL")
    rows = hil.rows()
    tracking_back(rows, first_resume_after(plant, entry["sample"]), fault_robot_time(rows, f))
    restarted = read_json(hil.out / "controller.restart1.stats.json")
    print(f"restarted controller: {restarted['cycles']} cycles, {restarted['exit_reason']}")
    check(restarted["cycles"] > 100 and restarted["exit_code"] == 0,
          f"the restarted controller: {restarted}")
    check_recording(hil.out, name, through=s["dds"]["ground_truth_expected"] - 1)


def controller_stop(hil, rc, fault_ns, name):
    check(rc == 0, f"wmr-hil exit {rc}:\n" + hil.console())
    s = hil.summary()
    f = only_fault(s, "controller", "stopped")
    check(f["signal"] == "SIGSTOP" and f["action"] == "waited" and "continued_at_s" in f,
          f"fault: {f}")
    print(f"launcher: controller stopped for {f['stopped_for_s']:.2f} s (as it saw it)")
    check(s["processes"]["controller"]["restarts"] == 0, "a stopped controller was restarted")
    plant = read_json(hil.out / "plant.stats.json")
    entry = safe_state_lag(plant, fault_ns, "the SIGSTOP")
    rows = hil.rows()
    tracking_back(rows, first_resume_after(plant, entry["sample"]), fault_robot_time(rows, f))
    check_recording(hil.out, name, through=s["dds"]["ground_truth_expected"] - 1)


def plant_kill(hil, rc, fault_ns, name):
    check(rc == 1, f"wmr-hil exit {rc}: the plant's death must fail the run:\n" + hil.console())
    check(hil.said("plant (") and hil.said("failed: signal SIGKILL"),
          "the launcher did not say the plant died of SIGKILL")
    s = hil.summary()
    check(s["runner"]["end"] == "process-failed", f"end: {s['runner']['end']}")
    f = only_fault(s, "plant", "died")
    check(f["action"] == "ended-session", f"fault: {f}")
    for other in ("controller", "recorder"):
        o = f["others"][other]
        check(o["running_at_fault"], f"{other} was not running when the plant died")
        p = s["processes"][other]
        check(p["exit_code"] == 0 and not p["killed_after_sigterm_timeout"],
              f"{other} did not stop cleanly after the plant's death: {p}")
    ctrl = read_json(hil.out / "controller.stats.json")
    rows = hil.rows()
    print(f"plant: {len(rows)} ground-truth samples reached the launcher (last seq "
          f"{len(rows) - 1}, the launcher had cycle {f['plant_cycle']} at the fault); the "
          f"controller answered {ctrl['cycles']} samples and stopped: {ctrl['exit_reason']}")
    # Every sample the plant published before it died, as far as the launcher saw them.
    check_recording(hil.out, name, through=f["plant_cycle"])
    check(s["dds"]["ground_truth_missing"] == s["dds"]["ground_truth_expected"] - len(rows),
          "samples.csv has gaps before the plant's death")


def plant_stop(hil, rc, fault_ns, name):
    check(rc == 0, f"wmr-hil exit {rc}:\n" + hil.console())
    s = hil.summary()
    f = only_fault(s, "plant", "stopped")
    check(f["signal"] == "SIGSTOP" and "continued_at_s" in f, f"fault: {f}")
    plant = read_json(hil.out / "plant.stats.json")
    # The frozen plant skipped ~100 slots; it integrated them (robot time keeps up with the wall
    # clock) but published no sample for them: slept, not late.
    print(f"plant: skipped slots {plant['skipped_slots']}, slept cycles {plant['slept_cycles']}, "
          f"late commands {plant['late_commands']}, safe-state events "
          f"{plant['safe_state_events']}")
    check(plant["skipped_slots"] >= 80, f"the 1 s freeze skipped only {plant['skipped_slots']} "
          "slots")
    check(plant["slept_cycles"] == plant["skipped_slots"],
          f"slept cycles {plant['slept_cycles']} != skipped slots {plant['skipped_slots']}")
    # The held command drives the robot for STALL_HOLD slept slots at most; the rest of the
    # freeze is integrated in the safe state, left when the controller answers again.
    events = plant["safe_state_events"]
    stall = [i for i, e in enumerate(events)
             if e["event"] == "enter" and "slept through" in e["reason"]]
    check(len(stall) == 1, f"want one safe-state entry for the freeze, got {events}")
    e = events[stall[0]]
    check(f"slept through {STALL_HOLD + 1} slots" in e["reason"] and
          e["slept_cycles_since_fresh_command"] >= STALL_HOLD + 1,
          f"the safe state did not come after {STALL_HOLD} held slots: {e}")
    check(stall[0] + 1 < len(events) and events[stall[0] + 1]["event"] == "resume",
          f"the robot never left the safe state after the freeze: {events}")
    print(f"plant: safe state at sample {e['sample']} after {STALL_HOLD} held slots of the "
          f"freeze, resumed at sample {events[stall[0] + 1]['sample']}")
    for e in events:
        if e["event"] == "enter" and e["last_fresh_command_sample"] is not None and \
                "slept through" not in e["reason"]:
            check(published_lag(e) >= THRESHOLD or "liveliness" in e["reason"],
                  f"safe state after {published_lag(e)} published cycles: slept cycles were "
                  f"counted as the controller's lateness: {e}")
    ctrl = s["processes"]["controller"]
    check(ctrl["exit_code"] == 0 and ctrl["restarts"] == 0, f"controller: {ctrl}")
    rows = hil.rows()
    fault_t = fault_robot_time(rows, f)
    t_back = back_within_tolerance(rows, fault_t + 1.0)
    worst = worst_error(rows, fault_t, fault_t + 3.0)
    print(f"tracking: worst error over the 3 s from the freeze {worst:.1f} x the tolerance; "
          f"back within it (held 1 s) at t = {t_back} s")
    check(t_back is not None, "tracking never came back within the tolerance after the freeze")
    js = check_recording(hil.out, name, through=s["dds"]["ground_truth_expected"] - 1)
    sensor = js["seq_per_topic"]["wmr/sensor"]
    never = sensor["max"] + 1 - sensor["distinct"]
    print(f"recording: wmr/sensor misses {never} seqs (never published: the plant slept "
          f"{plant['slept_cycles']} cycles)")


def recorder_kill(hil, rc, fault_ns, name):
    s, _ = restarted_after_kill(hil, rc, "recorder")
    first = recording_seqs(hil.out / f"{name}.mcap")
    check(first["complete"] is False, "the killed recorder's file claims to be complete")
    gt1 = check_gap_free(first, "wmr/ground_truth", 0)
    second = recording_seqs(hil.out / f"{name}.restart1.mcap")
    check(second["complete"], "the restarted recorder's file is not complete")
    gt2 = second["seq_per_topic"]["wmr/ground_truth"]
    check_gap_free(second, "wmr/ground_truth", gt2["min"],
                   through=s["dds"]["ground_truth_expected"] - 1)
    lost = gt2["min"] - gt1["max"] - 1
    print(f"recordings: the killed one holds ground truth 0..{gt1['max']} (a clean prefix), the "
          f"restarted one {gt2['min']}..{gt2['max']}: {lost} samples (cycles) recorded by "
          f"neither, {lost / 100:.2f} s of the session (the killed recorder's unflushed chunk, "
          f"the 0.5 s back-off, the new one's discovery)")
    check(lost >= 0, f"the two recordings overlap: {gt1} {gt2}")
    plant = read_json(hil.out / "plant.stats.json")
    after = [e for e in plant["safe_state_events"] if e["stamp_ns"] >= fault_ns]
    print(f"plant: safe-state events after the kill (not the recorder's doing unless it shows "
          f"on each run): {after}")
    print(f"launcher: {s['dds']['ground_truth_received']} of {s['dds']['ground_truth_expected']} "
          f"ground-truth samples")


def bridge_kill(hil, rc, fault_ns, name):
    _, f = restarted_after_kill(hil, rc, "controller.bridge")
    plant = read_json(hil.out / "plant.stats.json")
    entry = safe_state_lag(plant, fault_ns, "the bridge's SIGKILL")
    rows = hil.rows()
    # Potentiometers (40): e1 is not observable, so it is not part of what tracking means here.
    tracking_back(rows, first_resume_after(plant, entry["sample"]), fault_robot_time(rows, f),
                  errors=("e2", "e3"))
    again = read_json(hil.out / "controller.bridge.restart1.stats.json")
    board = read_json(hil.out / "controller.board.stats.json")
    print(f"restarted bridge: {again['exit_reason']}, handshakes {again.get('handshakes')}; "
          f"board: HELLOs {board['hellos']}, SIM_SENSORs answered {board['sim_sensors']}")
    check(board["hellos"] >= 2, "the board never saw the restarted bridge's HELLO")


CHECKS = {"controller-kill": controller_kill, "controller-stop": controller_stop,
          "plant-kill": plant_kill, "plant-stop": plant_stop, "recorder-kill": recorder_kill,
          "bridge-kill": bridge_kill}

if __name__ == "__main__":
    main(lambda tmp: test_case(tmp, sys.argv[1]))
