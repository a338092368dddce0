"""SIGKILL of wmr-hil in the middle of a real-time session: no component outlives it.

The launcher starts every child with PR_SET_PDEATHSIG = SIGTERM (services/app ChildProcess,
die_with_parent), so when it is killed (kill -9, a CI timeout) the kernel sends each child
SIGTERM, which every component handles by stopping cleanly. This test is a child subreaper
(prctl PR_SET_CHILD_SUBREAPER), so the launcher's orphans are reparented to it and it can wait for
each one by pid and see how it ended. Checked, by pid: every process the launcher started has
ended within 2 s of the kill (not "looks gone": reaped, with its status), with exit code 0 (it
took the SIGTERM and stopped cleanly, not a crash or a SIGKILL), and it finished its files:

  sil  sessions/paper-controllable-sat-realtime.yaml (recorder, controller, plant): the plant's
       stats file says it stopped by signal (exit 0) with its last sample; the recording reads with
       the independent reader, complete (the recorder finalised it on SIGTERM) or a clean prefix,
       and holds every ground-truth seq from 0 to its last, beyond the kill.
  hil  sessions/hil-robot-emulated.yaml (controller, plant.board, plant.bridge): the robot-role
       bridge stopped by signal (its stop path sends SETPOINT ENABLE = 0 while the link is open;
       whether the emulator, SIGTERMed at the same moment, still took it is printed), the
       emulator ended cleanly.

Label realtime: a wall-clock session. The 2 s bound is what the issue asks. A process whose
launcher died skips the waits for its readers' acknowledgments (app::StopAckWait: WMR_PARENT_PID
is no longer its parent), so the plant and the recorder end within about 0.01 s of the SIGTERM
and the controller within 0.5 s (2026-12-18; before, ~1.6 s of bounded waits for the dead
launcher's readers).
"""
import ctypes
import os
import signal
import sys
import time

from session_run import HilRun, check_gap_free, recording_seqs, write_session
from wmrtest import check, main, read_json

PR_SET_CHILD_SUBREAPER = 36
GONE_WITHIN_S = 2.0
CASES = {
    "sil": {"domain": 130, "base": "paper-controllable-sat-realtime.yaml",
            "processes": ["recorder", "controller", "plant"],
            "components": {"recorder": "{enabled: true}"}},
    "hil": {"domain": 131, "base": "hil-robot-emulated.yaml",
            "processes": ["controller", "plant.board", "plant.bridge"], "components": {}},
}


def become_subreaper():
    libc = ctypes.CDLL(None, use_errno=True)
    if libc.prctl(PR_SET_CHILD_SUBREAPER, 1, 0, 0, 0) != 0:
        raise OSError(ctypes.get_errno(), "prctl(PR_SET_CHILD_SUBREAPER)")


def reap_within(pids, seconds):
    """Waits for each pid (our children once their parent died); {pid: (status, seconds)} of
    those that ended within `seconds` of now."""
    t0 = time.monotonic()
    ended = {}
    while len(ended) < len(pids) and time.monotonic() - t0 < seconds:
        for p in pids:
            if p in ended:
                continue
            try:
                r, status = os.waitpid(p, os.WNOHANG)
            except ChildProcessError:
                continue  # not reparented to us yet
            if r == p:
                ended[p] = (status, time.monotonic() - t0)
        time.sleep(0.005)
    return ended


def describe(status):
    if os.WIFSIGNALED(status):
        return f"signal {signal.Signals(os.WTERMSIG(status)).name}"
    return f"exit code {os.WEXITSTATUS(status)}"


def test_case(tmp, case):
    c = CASES[case]
    become_subreaper()
    session = write_session(tmp, c["base"], f"launcher-killed-{case}", 12, c["components"])
    hil = HilRun(tmp, session, c["domain"])
    pids = {}
    try:
        hil.wait_robot_time(4.0)
        pids = {name: hil.pid(name) for name in c["processes"]}
        kill_ns = time.monotonic_ns()
        os.kill(hil.proc.pid, signal.SIGKILL)
        hil.proc.wait(5)
        ended = reap_within(list(pids.values()), GONE_WITHIN_S)
    finally:
        hil.stop()
        for p in pids.values():  # reap whatever the stop killed
            try:
                os.waitpid(p, os.WNOHANG)
            except ChildProcessError:
                pass
    for name, p in pids.items():
        got = ended.get(p)
        print(f"{name} (pid {p}): " +
              (f"{describe(got[0])} {got[1]:.2f} s after the launcher's SIGKILL" if got
               else f"still running {GONE_WITHIN_S} s after the launcher's SIGKILL"))
    for name, p in pids.items():
        check(p in ended, f"{name} (pid {p}) outlived its launcher by more than "
              f"{GONE_WITHIN_S} s")
        status = ended[p][0]
        check(os.WIFEXITED(status) and os.WEXITSTATUS(status) == 0,
              f"{name} did not stop cleanly on its SIGTERM: {describe(status)}")

    out = hil.out
    if case == "sil":
        st = read_json(out / "plant.stats.json")
        print(f"plant: {st['exit_reason']} after {st['cycles']} cycles (exit {st['exit_code']})")
        check(st["exit_code"] == 0 and st["exit_reason"] == "stopped by signal",
              f"the plant's stats do not say it was stopped by its signal: {st['exit_reason']}")
        check(st["cycles"] >= 400, f"the plant ran only {st['cycles']} cycles")
        js = recording_seqs(out / "launcher-killed-sil.mcap")
        gt = check_gap_free(js, "wmr/ground_truth", 0, through=400)
        print(f"recording: complete {js['complete']}, ground truth seq 0..{gt['max']} "
              f"({gt['messages']} samples; the plant published {st['cycles']})")
        rec = read_json(out / "recorder.stats.json")
        print(f"recorder: received {rec['total.received']}, written {rec['total.written']}, "
              f"DDS samples lost {rec['total.dds_samples_lost']}")
    else:
        br = read_json(out / "plant.bridge.stats.json")
        print(f"bridge: {br['exit_reason']}, safe set-points sent {br['safe_setpoints']}")
        check(br["exit_reason"] == "stopped by signal",
              f"the bridge's stats do not say it was stopped by its signal: {br['exit_reason']}")
        # The emulator got its SIGTERM at the same moment, so whether the bridge's last
        # SETPOINT ENABLE = 0 reached it first is a race (printed, not checked): the robot it
        # emulates is gone with it either way. With a real robot (kind serial) only the bridge
        # runs, and its stop is what leaves the robot stopped.
        board = read_json(out / "plant.board.stats.json")
        last = [e for e in board["safe_state_events"] if e["stamp_ns"] >= kill_ns]
        print(f"board: {board['ticks']} ticks, set-points accepted "
              f"{board['setpoints_accepted']}; safe-state events after the kill: {last}; the "
              f"bridge's last link event: {br['link_events'][-1]['event']}")


if __name__ == "__main__":
    main(lambda tmp: test_case(tmp, sys.argv[1]))
