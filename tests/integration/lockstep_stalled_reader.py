"""A recorder frozen for a second (SIGSTOP, SIGCONT) in the middle of a lockstep session only
slows the session: no stall, no lost sample, the trajectory still bit-exact with wmr-sim.

This is the deterministic form of the fault behind "one lockstep session in eight stalls"
(idl/README.md, "Lockstep"): once a reader stops acknowledging, a KEEP_ALL writer's window fills
and write() blocks. Written on a Fast DDS listener thread (as wmr-controller did up to 3fc4406),
the blocked write holds the thread that would process the acknowledgments that unblock it, for
the writer's whole max_blocking_time, and the plant's reply timeout fires. Written on the
process's own thread, the write resumes as soon as the recorder acknowledges again.
"""
import os
import signal
import subprocess
import time

from wmrtest import (SOURCE, binary, check, check_recording_complete, children, comm, main,
                     read_json, run)

FREEZE_S = 1.0  # below the lockstep writers' max_blocking_time (2 s, config/dds/loopback.xml)


def test(tmp):
    sim_dir, dds_dir = tmp / "sim", tmp / "dds"
    r = run([binary("wmr-sim"), str(SOURCE / "scenarios/paper-controllable-sat.yaml"),
             "--out", str(sim_dir), "-q"], timeout=60)
    check(r.returncode == 0, f"wmr-sim failed: {r.stderr}")
    hil = subprocess.Popen([binary("wmr-hil"), "run",
                            str(SOURCE / "sessions/paper-controllable-sat-lockstep.yaml"),
                            "--out", str(dds_dir), "--domain", "214", "--quiet"],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        # Wait until the plant runs its cycles, then freeze the recorder.
        plant_log = dds_dir / "plant.log"
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline:
            if plant_log.exists() and "running 14000 cycles" in plant_log.read_text():
                break
            if hil.poll() is not None:  # (the message reads stdout only then: it blocks)
                raise AssertionError(f"wmr-hil ended before the run started: {hil.stdout.read()}")
            time.sleep(0.01)
        else:
            raise AssertionError("the plant did not start its cycles within 30 s")
        time.sleep(0.3)
        recorder = [p for p in children(hil.pid) if comm(p) == "wmr-record"]
        kids = {p: comm(p) for p in children(hil.pid)}
        check(len(recorder) == 1, f"expected one wmr-record child, found {kids} (wmr-hil exit {hil.poll()})")
        os.kill(recorder[0], signal.SIGSTOP)
        time.sleep(FREEZE_S)
        os.kill(recorder[0], signal.SIGCONT)
        out, _ = hil.communicate(timeout=170)
    finally:
        if hil.poll() is None:
            hil.kill()
            hil.wait()
    check(hil.returncode == 0, f"wmr-hil failed ({hil.returncode}): {out[-2000:]}")
    plant = read_json(dds_dir / "plant.stats.json")
    check(plant["write_failures"] == 0, f"the plant's writes were refused: {plant}")
    check((sim_dir / "samples.csv").read_bytes() == (dds_dir / "samples.csv").read_bytes(),
          "samples.csv differs from wmr-sim's")
    # The recording, read by @mcap/core (tests/mcap-js), holds each seq of every cyclic topic once.
    check_recording_complete(dds_dir / "paper-controllable-sat-lockstep.mcap", 14001)
    print(f"recorder frozen {FREEZE_S} s mid-run: session complete, recording complete, "
          f"plant loop {plant['run_wall_s']:.2f} s")


if __name__ == "__main__":
    main(test)
