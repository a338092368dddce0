"""wmr-hil set against a running real-time session (issue 15). Bad values are rejected with their
reason (wrong type, out of range, not finite, unknown name, too late) and exit 2; a good change is
"applied at seq N", exit 0. From the recording: the answers are all there, and a fresh controller
fed the recorded sensor samples (wmr-replay --swap-controller) answers exactly as the session's
controller did before seq N and differently from N on: the change took effect at N and not
before, and the rejected requests (all sent before it) changed nothing. With the recorded change
re-sent at its seq (the swap mode's default) the fresh controller answers identically throughout.
wmr-export --summary and wmr-plot list and mark the applied change."""
import csv
import io
import json
import re
import subprocess
import time

from wmrtest import SOURCE, binary, check, main, run

DOMAIN = 161  # the session; 162, 163 the swapped controllers
SCENARIO = str(SOURCE / "scenarios/paper-controllable-sat.yaml")


def hil_set(session, *args, timeout_s=20):
    r = run([binary("wmr-hil"), "set", str(session), *args, "--timeout", str(timeout_s)],
            timeout=timeout_s * 2 + 10)
    print(f"set {' '.join(args)} -> {r.returncode}: {r.stdout.strip()} {r.stderr.strip()}")
    return r


def swap(tmp, mcap, domain, extra, name):
    log = open(tmp / f"{name}.log", "w")
    ctrl = subprocess.Popen([binary("wmr-controller"), "--scenario", SCENARIO, "--domain",
                             str(domain), "--pacing", "lockstep"], stderr=log)
    try:
        report = tmp / f"{name}.json"
        r = run([binary("wmr-replay"), str(mcap), "--swap-controller", "--domain", str(domain),
                 "--report", str(report)] + extra, timeout=120)
        print(r.stdout, r.stderr[-500:])
    finally:
        ctrl.terminate()
        ctrl.wait(10)
    check(report.exists(), f"{name}: no report (exit {r.returncode}): {r.stderr[-1500:]}")
    return r, json.loads(report.read_text())


def test(tmp):
    out = tmp / "rt"
    # 40 s of robot time: each `wmr-hil set` is a new participant (discovery included), and the
    # eight of them must all find the controller still running on a loaded 2-core host.
    session = subprocess.Popen(
        [binary("wmr-hil"), "run", str(SOURCE / "sessions/paper-controllable-sat-realtime.yaml"),
         "--out", str(out), "--domain", str(DOMAIN), "--duration", "40", "--quiet"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        for _ in range(100):  # written before the processes start
            if (out / "session.yaml").exists():
                break
            time.sleep(0.1)
        rejected = [(["controller.gains.k1=abc"], "wrong type"),
                    (["controller.gains.k1=-1"], "out of range"),
                    (["controller.gains.k3=nan"], "not finite"),
                    (["controller.gains.k9=1"], "unknown name"),
                    (["controller.law=fixed-torch"], "unknown name"),
                    (["controller.switching=smooth"], "out of range"),
                    (["--at-seq", "2", "controller.gains.k1=1"], "too late")]
        for args, reason in rejected:
            # The session's own DIR/session.yaml: its domain, and its recorder to wait for.
            r = hil_set(out / "session.yaml", *args)
            check(r.returncode == 2, f"{args}: exit {r.returncode}, want 2 (rejected)")
            check(f"rejected ({reason})" in r.stdout, f"{args}: not '{reason}': {r.stdout}")
        r = hil_set(DOMAIN, "--readers", "2", "controller.gains.k1=4.0", "controller.gains.q1=3")
        check(r.returncode == 0, f"good change: exit {r.returncode}: {r.stdout} {r.stderr}")
        m = re.search(r"applied at seq (\d+)", r.stdout)
        check(m is not None, f"no 'applied at seq' in {r.stdout!r}")
        seq = int(m.group(1))
        stdout, stderr = session.communicate(timeout=120)
    finally:
        if session.poll() is None:
            session.kill()
            session.wait()
    check(session.returncode == 0, f"session exit {session.returncode}: {stderr[-2000:]}")
    mcap = out / "paper-controllable-sat-realtime.mcap"

    r = run([binary("wmr-export"), str(mcap), "--topic", "wmr/parameter_answer"], timeout=60)
    check(r.returncode == 0, f"wmr-export: {r.stderr}")
    answers = list(csv.DictReader(io.StringIO(r.stdout)))
    outcomes = [(a["outcome"], a["reason"]) for a in answers]
    print("recorded answers (outcome, reason):", outcomes)
    # 4 wrong type, 2 out of range, 3 not finite, 1 unknown name, 6 too late (idl: enum order).
    check(outcomes == [("2", "4"), ("2", "2"), ("2", "3"), ("2", "1"), ("2", "1"), ("2", "2"),
                       ("2", "6"), ("0", "0"), ("1", "0")], f"recorded answers: {outcomes}")
    check(answers[-1]["applied_seq"] == str(seq), f"applied answer: {answers[-1]}")
    r = run([binary("wmr-export"), str(mcap), "--topic", "wmr/parameter_request"], timeout=60)
    requests = list(csv.DictReader(io.StringIO(r.stdout)))
    check(len(requests) == 8 and requests[-1]["values"] ==
          "controller.gains.k1=4.0;controller.gains.q1=3", f"recorded requests: {requests}")

    # Without the change: the same commands up to N-1, different from N on.
    r, plain = swap(tmp, mcap, DOMAIN + 1, ["--skip-parameter-changes"], "plain")
    print(f"without the change: first divergent seq {plain['first_divergent_seq']} (applied at {seq})")
    check(r.returncode == 1 and plain["first_divergent_seq"] == seq,
          f"without the change the first divergent seq is {plain['first_divergent_seq']}, want {seq}")
    check(plain["compared"] > seq + 100, f"only {plain['compared']} commands compared")
    # With the recorded change re-sent at its seq: identical.
    r, again = swap(tmp, mcap, DOMAIN + 2, [], "replayed")
    check(r.returncode == 0 and again["identical"] and again["parameter_changes_resent"] == 1,
          f"with the change re-sent: exit {r.returncode}, {again}")

    r = run([binary("wmr-export"), str(mcap), "--summary", "--out", str(tmp / "export")], 60)
    check(r.returncode == 0, f"wmr-export --summary: {r.stderr}")
    rows = (tmp / "export/parameter_changes.csv").read_text().splitlines()
    check(len(rows) == 2 and rows[1].split(",")[1] == str(seq), f"parameter_changes.csv: {rows}")
    r = run([binary("wmr-plot"), str(mcap), "--out", str(tmp / "plot")], 120)
    check(r.returncode == 0, f"wmr-plot: {r.stderr}")
    marks = (tmp / "plot/parameter_changes.gp").read_text()
    check(marks.count("set arrow") == 1 and f"(seq {seq})" in marks, f"marks: {marks}")
    check((tmp / "plot/errors_full.png").stat().st_size > 0, "no errors_full.png")
    print(f"applied at seq {seq}; before it the commands are the scenario controller's, from it on not")


if __name__ == "__main__":
    main(test)
