"""A host stall is not a lost controller: the real-time plant counts its command timeout in its
own cycles. The whole session (plant and controller) is frozen with SIGSTOP for 60 ms, three
times, as a stall of the VM's host freezes every process at once. Each freeze makes the plant
skip about 6 slots, more than its --command-timeout-cycles of 3; it integrates them with the held
command (robot time keeps up with the wall clock) but published no sample for them, so nothing
could answer them: they are counted as slept_cycles, not as late commands, and do not put the
robot in its safe state. Counted against what the plant itself measured: its skipped slots are
its slept cycles, one for one.

Checked: the plant's skipped slots >= 3 x 3 (the freezes happened and were seen), slept_cycles
== skipped_slots, no safe-state entry whose lag in published cycles is below the threshold (an
entry caused by slept cycles), and under 5 % of the cycles late. A safe-state entry with a real lag (the
controller alone descheduled for 30 ms on this 2-core VM) is printed, not failed: label realtime.
"""
import os
import signal
import subprocess
import time

from wmrtest import SOURCE, binary, check, main, read_json

DOMAIN = "219"
THRESHOLD = 3
FREEZES = 3
FREEZE_S = 0.06


def freeze(procs, seconds):
    for p in procs:
        os.kill(p.pid, signal.SIGSTOP)
    time.sleep(seconds)
    for p in procs:
        os.kill(p.pid, signal.SIGCONT)


def test(tmp):
    scenario = str(SOURCE / "scenarios/paper-controllable-sat.yaml")
    common = ["--scenario", scenario, "--domain", DOMAIN, "--pacing", "realtime"]
    ctrl = subprocess.Popen([binary("wmr-controller")] + common,
                            stderr=open(tmp / "controller.log", "w"))
    plant = subprocess.Popen([binary("wmr-plant")] + common +
                             ["--duration", "4", "--command-timeout-cycles", str(THRESHOLD),
                              "--stats-file", str(tmp / "plant.json")],
                             stderr=open(tmp / "plant.log", "w"))
    try:
        time.sleep(1.5)
        for _ in range(FREEZES):
            check(plant.poll() is None, "the plant ended before the freezes")
            freeze([plant, ctrl], FREEZE_S)
            time.sleep(0.4)
        check(plant.wait(30) == 0, f"plant exit code {plant.returncode}")
        ctrl.send_signal(signal.SIGTERM)
        check(ctrl.wait(10) == 0, "the controller did not stop cleanly on SIGTERM")
    finally:
        for p in (plant, ctrl):
            if p.poll() is None:
                os.kill(p.pid, signal.SIGCONT)
                p.kill()
                p.wait()
    st = read_json(tmp / "plant.json")
    events = st["safe_state_events"]
    print(f"plant: {st['cycles']} cycles, skipped slots {st['skipped_slots']}, slept cycles "
          f"{st['slept_cycles']}, late commands {st['late_commands']}, safe-state entries "
          f"{st['safe_state_entries']}: {events}")
    check(st["skipped_slots"] >= FREEZES * THRESHOLD,
          f"the freezes did not make the plant skip slots: {st['skipped_slots']}")
    check(st["slept_cycles"] == st["skipped_slots"],
          f"slept cycles {st['slept_cycles']} != skipped slots {st['skipped_slots']}")
    for e in events:
        if e["event"] != "enter" or e["last_fresh_command_sample"] is None:
            continue
        lag = e["sample"] - e["last_fresh_command_sample"] - e["slept_cycles_since_fresh_command"]
        check(lag >= THRESHOLD,
              f"safe state after {lag} published cycles (threshold {THRESHOLD}): slept cycles "
              f"were counted as the controller's lateness: {e}")
    check(st["late_commands"] < st["cycles"] * 0.05,
          f"{st['late_commands']} late commands in {st['cycles']} cycles")


if __name__ == "__main__":
    main(test)
