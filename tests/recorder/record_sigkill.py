"""SIGKILL of wmr-record in the middle of a real-time session: the file reads (with the
independent reader too) up to its last complete chunk, says complete: false, and what it keeps
is a gap-free prefix of the session. How much the kill costs (the time between the last message
kept and the kill: about the recorder's 1 s flush interval) is a wall-clock figure on a noisy VM,
so it is printed here and measured over several kills by bench/sigkill_loss.py, not asserted."""
import signal
import time

import subprocess

from rectest import (SCENARIO, binary, check, csv_rows, main, run, start_controller,
                     start_recorder, verify_js)

DOMAIN = 151
KILL_AFTER_S = 5.0


def kill_mid_session(tmp, domain=DOMAIN, kill_after_s=KILL_AFTER_S):
    """Records a 10 s real-time session and SIGKILLs the recorder after kill_after_s. Returns
    (path of the killed file, CLOCK_REALTIME ns of the kill)."""
    out = tmp / "killed.mcap"
    rec = start_recorder(tmp, domain, out, "realtime")
    ctrl = start_controller(tmp, domain, "realtime", ["--min-state-readers", "1"])
    plant = subprocess.Popen([binary("wmr-plant"), "--scenario", SCENARIO, "--domain",
                              str(domain), "--pacing", "realtime", "--duration", "10",
                              "--min-truth-readers", "1"], stderr=open(tmp / "plant.log", "w"))
    try:
        time.sleep(kill_after_s)
        check(plant.poll() is None, "the plant ended before the recorder was killed")
        killed_ns = time.time_ns()  # CLOCK_REALTIME, the clock of the messages' log_time
        rec.send_signal(signal.SIGKILL)
        rec.wait(5)
        check(plant.wait(20) == 0, f"plant exit {plant.returncode}")
    finally:
        for p in (plant, rec, ctrl):
            if p.poll() is None:
                p.kill()
                p.wait(5)
    return out, killed_ns


def test(tmp):
    out, killed_ns = kill_mid_session(tmp)
    js = verify_js(out)
    print("verify.mjs:", js)
    check(js["complete"] is False, "a killed recording claims to be complete")
    check(js["schemas"] == 7 and js["channels"] == 7, f"schemas/channels: {js}")

    r = run([binary("wmr-export"), str(out), "--topic", "wmr/ground_truth"], 30)
    check(r.returncode == 2 and "incomplete" in r.stderr,
          f"export of a killed file without --allow-incomplete: exit {r.returncode} {r.stderr}")
    csv = tmp / "gt.csv"
    r = run([binary("wmr-export"), str(out), "--topic", "wmr/ground_truth", "--out", str(csv),
             "--allow-incomplete"], 30)
    check(r.returncode == 0, f"wmr-export --allow-incomplete: {r.stderr}")
    _, rows = csv_rows(csv)
    seqs = [int(x["seq"]) for x in rows]
    check(seqs == list(range(len(seqs))), "the kept ground truth is not a gap-free prefix")
    check(js["messages_per_topic"].get("wmr/ground_truth") == len(seqs), "JS and C++ disagree")
    # What the kill cost: the time between the last message kept and the kill.
    lost_s = (killed_ns - int(js["last_log_time"])) / 1e9
    print(f"kept {len(seqs)} ground-truth samples; the last kept message was received "
          f"{lost_s:.2f} s before the SIGKILL")
    check(len(seqs) > 100, f"only {len(seqs)} samples kept")
    # Not a bound in time (bench/sigkill_loss.py measures that): the file cannot hold a message
    # received after the kill.
    check(lost_s >= 0, f"the file holds a message logged {-lost_s:.2f} s after the kill")

if __name__ == "__main__":
    main(test)
