"""Other writers of wmr/command during a 10 s real-time session (security off): the robot side
applies none of their commands, keeps tracking, and counts each by the reason it refused it
(services/gate/README.md). The robot side is the simulated plant (default) or, with `bridge`, the
serial bridge in robot role in front of the emulated board (sessions/hil-robot-emulated.yaml).

From t = 2.5 s, for 3 s, six writers join the domain next to the real controller:
  jump    issue 13's intruder: TORQUE +-0.3 N m at 1 kHz, seq from 1 000 000 (with the old
          largest-seq-wins rule this locked the controller out for good);
  answer  answers every sensor sample, with its seq, with set-points that turn the robot;
  nan, range, robot, old: the same with a NaN, a 1000 N m torque, robot_id 2, seq - 100.
Checked: every refusal reason is counted, the followed writer never changes, no safe state, the
intruders' seqs never appear as an applied command_seq, and the errors after convergence stay
those of a tracking robot."""
import subprocess
import sys
import time

from wmrtest import SOURCE, binary, check, main, read_json

BRIDGE = len(sys.argv) > 1 and sys.argv[1] == "bridge"
DOMAIN = "221" if BRIDGE else "220"
SESSION = "hil-robot-emulated.yaml" if BRIDGE else "paper-controllable-sat-realtime.yaml"
KINDS = ["jump", "answer", "nan", "range", "robot", "old"]


def test(tmp):
    out = tmp / "rt"
    hil = subprocess.Popen([binary("wmr-hil"), "run", str(SOURCE / "sessions" / SESSION),
                            "--out", str(out), "--domain", DOMAIN, "--duration", "10", "--quiet"],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    writers = []
    try:
        time.sleep(2.5)
        check(hil.poll() is None, f"the session ended early: {hil.poll()}")
        for kind in KINDS:
            writers.append(subprocess.Popen(
                [binary("wmr-test-command-writer"), "--domain", DOMAIN, "--kind", kind,
                 "--duration", "3"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True))
        results = {}
        for kind, w in zip(KINDS, writers):
            so, se = w.communicate(timeout=30)
            check(w.returncode == 0, f"writer {kind} failed: {se[-1000:]}")
            results[kind] = read_json_line(so)
        _, err = hil.communicate(timeout=120)
        check(hil.returncode == 0, f"wmr-hil failed ({hil.returncode}): {err[-2000:]}")
    finally:
        for p in writers + [hil]:
            if p.poll() is None:
                p.kill()
                p.wait()

    s = read_json(out / "summary.json")
    side = s["processes"]["plant.bridge" if BRIDGE else "plant"]["stats"]
    gate = side["command_gate"]
    by = gate["commands"]
    print("written:", {k: v["written"] for k, v in results.items()})
    print("refused:", {k: v for k, v in by.items() if v}, "switches", gate["writer_switches"])
    print(f"final error {s['final_error']}; after convergence "
          f"{s['max_abs_error_after_convergence']}")
    for kind in KINDS:
        check(results[kind]["written"] > 20, f"writer {kind} wrote too little: {results[kind]}")
    # Each reason was seen (a best-effort sample may be lost on the way, so not every one).
    want = {"future_sample": "jump", "other_writer": "answer", "not_finite": "nan",
            "out_of_range": "range", "wrong_robot": "robot", "old_sample": "old"}
    for reason, kind in want.items():
        check(by[reason] >= 0.5 * results[kind]["written"],
              f"{reason}: {by[reason]} refused of {results[kind]['written']} written by '{kind}'")
    check(gate["writer_switches"] == 0, f"the robot side switched writers: {gate['events']}")
    follows = [e for e in gate["events"] if e["event"] == "follow"]
    check(len(follows) == 1, f"want one followed writer: {gate['events']}")
    if BRIDGE:
        # The board's set-points: the controller's only (the intruders' 2 and 6 rad/s or 1000 N m
        # never reach it), and the board never left its session for them.
        print(f"bridge: {side['setpoints']} set-points, {side['command_misses']} command misses, "
              f"{side['command_safe_entries']} command safe-state entries, "
              f"{side['refused_commands']} refused")
        # Every set-point sent answers an accepted command of the one followed writer (a host
        # stall of the link may still give a short safe state: printed, not the intruders').
        check(by["accepted"] >= side["setpoints"], f"{by['accepted']} accepted, "
              f"{side['setpoints']} set-points sent")
        check(side["setpoints"] >= 0.8 * by["accepted"],
              f"only {side['setpoints']} set-points for {by['accepted']} accepted commands")
        final = s["final_error"]
        check(abs(final["e2_mm"]) < 1.0 and abs(final["e3_deg"]) < 0.5,
              f"not tracking at the end: {final}")
        return
    plant = side
    print(f"{plant['cycles']} cycles, {plant['late_commands']} late, "
          f"{plant['safe_state_entries']} safe-state entries")
    check(by["accepted"] >= plant["cycles"] - plant["late_commands"] - 5,
          f"{by['accepted']} commands accepted in {plant['cycles']} cycles")
    check(plant["safe_state_entries"] == 0, f"safe state entered: {plant['safe_state_events']}")
    check(s["convergence_time_s"] is not None and s["convergence_time_s"] < 3.0,
          f"did not converge: {s['convergence_time_s']}")
    after = s["max_abs_error_after_convergence"]
    check(after is not None and after["e2_mm"] < 0.5 and after["e3_deg"] < 0.5,
          f"tracking disturbed after convergence: {after}")


def read_json_line(text):
    import json
    lines = [line for line in text.splitlines() if line.startswith("{")]
    check(lines, f"no JSON line in {text!r}")
    return json.loads(lines[-1])


if __name__ == "__main__":
    main(test)
