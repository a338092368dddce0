"""A lockstep session with a scheduled live parameter change (issue 15: the session's
scheduled_changes, passed to wmr-controller as --change) gives wmr-sim's trajectory with the same
--change, byte for byte; both differ from the run without the change from the change's seq on and
not before; and the recording holds the controller's "applied" answer at that seq."""
import csv
import io

from wmrtest import SOURCE, binary, check, check_same_samples, main, run

DOMAIN = 160
SEQ = 300
CHANGE = f"{SEQ}:controller.gains.k1=4.0,controller.gains.q1=3"
SCENARIO = str(SOURCE / "scenarios/paper-controllable-sat.yaml")


def sim(tmp, name, extra):
    out = tmp / name
    r = run([binary("wmr-sim"), SCENARIO, "--set", "duration_s=20", "--out", str(out), "-q"]
            + extra, timeout=60)
    check(r.returncode == 0, f"wmr-sim {extra}: {r.stderr}")
    return (out / "samples.csv").read_text().splitlines()


def bad_inputs(tmp):
    """What is wrong is named, before anything runs or after the timeout, with the exit code."""
    cases = [
        (["wmr-hil", "set", str(DOMAIN), "controller.gains.k1", "--timeout", "1"], 2,
         "expected name=value"),
        (["wmr-hil", "set", "no-such-session.yaml", "controller.gains.k1=2"], 2,
         "neither a session file nor a DDS domain id"),
        (["wmr-hil", "set", str(DOMAIN), "controller.gains.k1=2", "--timeout", "1"], 3,
         f"no wmr-controller on domain {DOMAIN} after 1 s"),
        (["wmr-sim", SCENARIO, "--out", str(tmp / "bad"), "--change", "5:controller.gains.k1=-2"],
         2, "controller.gains.k1: = '-2': must be >= 0"),
        (["wmr-controller", "--scenario", SCENARIO, "--domain", str(DOMAIN), "--change",
          "5:controller.law=fixed-torch"], 2, "controller.law is not a live parameter"),
    ]
    for args, code, text in cases:
        r = run([binary(args[0])] + args[1:], timeout=60)
        print(f"{' '.join(args[:4])} ... -> {r.returncode}: {(r.stdout + r.stderr).strip()[-200:]}")
        check(r.returncode == code and text in r.stdout + r.stderr,
              f"{args}: exit {r.returncode} (want {code}), '{text}' not in {r.stdout + r.stderr}")


def test(tmp):
    bad_inputs(tmp)
    session = tmp / "params-lockstep.yaml"
    session.write_text(
        f"base: {SOURCE / 'sessions/paper-controllable-sat-lockstep.yaml'}\n"
        "name: params-lockstep\n"
        f"scheduled_changes: ['{CHANGE}']\n")
    dds = tmp / "dds"
    r = run([binary("wmr-hil"), "run", str(session), "--out", str(dds), "--domain", str(DOMAIN),
             "--duration", "20", "--quiet"], timeout=170)
    check(r.returncode == 0, f"wmr-hil failed ({r.returncode}): {r.stderr[-2000:]}")

    changed = sim(tmp, "sim", ["--change", CHANGE])
    plain = sim(tmp, "plain", [])
    check_same_samples(tmp / "sim/samples.csv", dds / "samples.csv", 2001)
    # Line 0 is the header; line k + 1 is seq k. The change applies before the update of SEQ.
    first = next((i for i, (a, b) in enumerate(zip(plain, changed)) if a != b), None)
    check(first == SEQ + 1, f"first row changed by the change: seq {None if first is None else first - 1}, want {SEQ}")

    r = run([binary("wmr-export"), str(dds / "params-lockstep.mcap"), "--topic",
             "wmr/parameter_answer"], timeout=60)
    check(r.returncode == 0, f"wmr-export: {r.stderr}")
    answers = list(csv.DictReader(io.StringIO(r.stdout)))
    print("recorded answers:", answers)
    check(len(answers) == 1, f"{len(answers)} answers recorded, want 1")
    a = answers[0]
    check(a["outcome"] == "1" and a["applied_seq"] == str(SEQ) and a["request_id"] == "0"
          and a["message"] == CHANGE.split(":", 1)[1], f"answer: {a}")
    check(float(a["applied_t_s"]) == SEQ * 0.01, f"applied_t_s {a['applied_t_s']}")
    print(f"2001 rows identical to wmr-sim --change {CHANGE}; the change shows from seq {SEQ}")


if __name__ == "__main__":
    main(test)
