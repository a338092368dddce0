"""Live parameters on the emulated board (issue 15): a HIL controller session through wmr-hil
(wmr-plant in real time, wmr-board-sim --role controller behind a pty, wmr-serial-bridge --role
controller, wmr-record), about 14 s of robot time. `wmr-hil set SESSION` (no --process: the
session's controller is a board, so the request goes to wmr-serial-bridge) changes k1 and q1 at
seq N; three bad changes are rejected with their reason: a negative gain (the scenario's reader),
a boundary layer whose inverse does not fit the board's Q8.24 (the board's table) and k2, which
the board's law does not have (not supported).

The expected commands come from the board's C law run offline on the recorded wmr/sensor samples
(wmr-serial-board-law) with a constant table built from the scenario, with and without
--set of the change: every command the board computed before N is the unchanged law's, every one
from N on the changed law's (bit for bit, through the same wire quantisation), and the two laws
differ on at least 100 of the samples from N on (the converged robot makes many commands round to
the same wire value), so the change took effect at N and not before, and the rejected ones
changed nothing. The recording holds the requests and the answers."""
import csv
import io
import re
import subprocess
import time

from serialtest import SOURCE, binary, check, main, read_json

DOMAIN = 177
SCENARIO = SOURCE / "scenarios/paper-controllable-sat-potentiometer.yaml"
AT_SEQ = 900
CHANGE = ["controller.gains.k1=4.0", "controller.gains.q1=3"]


def hil_set(session, *args, timeout_s=30):
    r = subprocess.run([binary("wmr-hil"), "set", str(session), *args, "--timeout", str(timeout_s)],
                       capture_output=True, text=True, timeout=timeout_s * 2 + 10)
    print(f"set {' '.join(args)} -> {r.returncode}: {r.stdout.strip()} {r.stderr.strip()}")
    return r


def export(mcap, topic):
    r = subprocess.run([binary("wmr-export"), str(mcap), "--topic", topic], capture_output=True,
                       text=True, timeout=120)
    check(r.returncode == 0, f"wmr-export {topic}: {r.stderr[-1000:]}")
    return list(csv.DictReader(io.StringIO(r.stdout)))


def board_law(samples, extra):
    lines = "".join(f"{s['seq']} {s['pot_linear_raw']} {s['pot_angle_raw']} {s['w_rw_rad_s']} "
                    f"{s['w_lw_rad_s']} {s['l_m']} {s['omega_r_rad_s']}\n" for s in samples)
    r = subprocess.run([binary("wmr-serial-board-law"), "--scenario", str(SCENARIO), *extra],
                       input=lines, capture_output=True, text=True, timeout=60)
    check(r.returncode == 0, f"wmr-serial-board-law: {r.stderr}")
    out = {}
    for line in r.stdout.splitlines():
        seq, *cmd = line.split()
        out[int(seq)] = tuple(float(x) for x in cmd)
    return out


def test(tmp):
    session_file = tmp / "hil-params.yaml"
    session_file.write_text(f"""name: hil-params
scenario: {SCENARIO}
pacing: realtime
robot_id: 1
domain_id: {DOMAIN}
dds_profiles: {SOURCE / 'config/dds/loopback.xml'}
duration_s: 14
startup_timeout_s: 15
components:
  plant: {{kind: sim, set: [], args: []}}
  controller: {{kind: serial-emulated}}
  recorder: {{enabled: true}}
""")
    out = tmp / "hil"
    session = subprocess.Popen([binary("wmr-hil"), "run", str(session_file), "--out", str(out),
                                "--quiet"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               text=True)
    good = None
    try:
        for _ in range(200):  # written before the processes start
            if (out / "session.yaml").exists():
                break
            time.sleep(0.1)
        # The good change first (it waits for its seq), the bad ones while it waits.
        good = subprocess.Popen([binary("wmr-hil"), "set", str(out / "session.yaml"), "--at-seq",
                                 str(AT_SEQ), *CHANGE, "--timeout", "40"],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        time.sleep(1.0)
        rejected = [(["controller.gains.k1=-1"], "out of range", "must be >= 0"),
                    (["controller.boundary_layer=0.005"], "out of range", "Q8.24"),
                    (["controller.gains.k2=1"], "not supported", "constant table")]
        for args, reason, why in rejected:
            r = hil_set(out / "session.yaml", *args)
            check(r.returncode == 2, f"{args}: exit {r.returncode}, want 2 (rejected)")
            check(f"rejected ({reason})" in r.stdout and why in r.stdout,
                  f"{args}: not '{reason}' / '{why}': {r.stdout}")
            check("wmr-serial-bridge" in r.stdout, f"{args}: answered by {r.stdout}")
        gout, gerr = good.communicate(timeout=60)
        print(f"good change -> {good.returncode}: {gout.strip()} {gerr.strip()}")
        check(good.returncode == 0, f"good change: exit {good.returncode}: {gout} {gerr}")
        check("scheduled for seq" in gout, f"no 'scheduled' answer: {gout!r}")
        m = re.search(r"applied at seq (\d+)", gout)
        check(m is not None and int(m.group(1)) == AT_SEQ, f"not applied at {AT_SEQ}: {gout!r}")
        stdout, stderr = session.communicate(timeout=90)
    finally:
        for p in (good, session):
            if p is not None and p.poll() is None:
                p.kill()
                p.wait()
    check(session.returncode == 0, f"session exit {session.returncode}: {stderr[-3000:]}")
    s = read_json(out / "summary.json")
    board = s["processes"]["controller.board"]["stats"]
    bridge = s["processes"]["controller.bridge"]["stats"]
    print(f"board: {board['param_sets']} PARAM_SETs, applied {board['params_applied']}, refused "
          f"{board['params_refused']}, events {board['param_events']}; fixed vs float "
          f"{board['fixed_vs_float_max_abs']}; bridge: sent {bridge['param_sets_sent']}, resent "
          f"{bridge['param_resends']}")
    # The rejected changes never reached the board; the good one did, once (2 PARAM_SETs).
    check(board["params_applied"] == 1 and board["param_sets"] == 2 and board["params_refused"] == 0,
          f"board counters: {board}")

    mcap = out / "hil-params.mcap"
    requests = export(mcap, "wmr/parameter_request")
    answers = export(mcap, "wmr/parameter_answer")
    print("recorded requests:", [r["values"] for r in requests])
    print("recorded answers (outcome, reason, seq):",
          [(a["outcome"], a["reason"], a["applied_seq"]) for a in answers])
    check(len(requests) == 4 and requests[0]["values"] == ";".join(CHANGE),
          f"recorded requests: {requests}")
    check(all(a["process"] == "wmr-serial-bridge" for a in answers), "answers' process")
    # The good change scheduled, then applied at its seq; the 3 bad ones rejected (2 out of
    # range, 2 out of range, 8 not supported). The bad ones are sent while the good one waits
    # for its seq, so a rejection may be answered after the application (seen in 1 of 5 runs):
    # the order is checked per request, not across them.
    outcomes = [(a["outcome"], a["reason"]) for a in answers]
    check(sorted(outcomes) == sorted([("0", "0"), ("2", "2"), ("2", "2"), ("2", "8"), ("1", "0")]),
          f"recorded answers: {outcomes}")
    check(outcomes.index(("0", "0")) < outcomes.index(("1", "0")),
          f"the good change's 'applied' was recorded before its 'scheduled': {outcomes}")
    check([a["outcome"] for a in answers if a["reason"] != "0"] == ["2", "2", "2"] and
          [a["reason"] for a in answers if a["outcome"] == "2"] == ["2", "2", "8"],
          f"the rejections are not in the order they were sent: {outcomes}")
    applied = next(a for a in answers if a["outcome"] == "1")
    check(applied["applied_seq"] == str(AT_SEQ), f"applied answer: {applied}")

    samples = export(mcap, "wmr/sensor")
    commands = {}
    for c in export(mcap, "wmr/command"):
        commands.setdefault(int(c["seq"]), []).append(
            (float(c["w_rw_sp_rad_s"]), float(c["w_lw_sp_rad_s"]), float(c["ldot_m_s"])))
    plain = board_law(samples, [])
    changed = board_law(samples, [x for a in CHANGE for x in ("--set", a)])
    matched = {"before": 0, "after": 0}
    differ_after = 0
    safe_only = 0
    for seq, got in sorted(commands.items()):
        if seq not in plain:
            continue
        board_answers = [c for c in got if c != (0.0, 0.0, 0.0)]
        if not board_answers:
            safe_only += 1  # the bridge's safe command for a sample the board missed
            continue
        want = plain[seq] if seq < AT_SEQ else changed[seq]
        check(want in board_answers,
              f"seq {seq}: command {board_answers} is not the {'un' if seq < AT_SEQ else ''}"
              f"changed law's {want} (other law: {changed[seq] if seq < AT_SEQ else plain[seq]})")
        matched["before" if seq < AT_SEQ else "after"] += 1
        if seq >= AT_SEQ and plain[seq] != changed[seq]:
            differ_after += 1
    print(f"commands matched: {matched}; from seq {AT_SEQ} on the laws differ on {differ_after}; "
          f"safe-only samples {safe_only}")
    check(matched["before"] > AT_SEQ * 0.9, f"too few commands before {AT_SEQ}: {matched}")
    check(matched["after"] > 300, f"too few commands from {AT_SEQ} on: {matched}")
    # Once the robot has converged the two laws often round to the same wire value (1e-3 rad/s),
    # so not every command shows the change (about 60 % in one run); on these it is visible.
    check(differ_after >= 100,
          f"the change shows in only {differ_after} of {matched['after']} commands")


if __name__ == "__main__":
    main(test)
