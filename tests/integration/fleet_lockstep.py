"""Three robots in one lockstep session (sessions/fleet-3-lockstep.yaml: its own robot_id,
scenario and overrides each), one wmr-plant and one wmr-controller per robot: each robot's
samples.csv is wmr-sim's of its own scenario byte for byte, the fleet table has one row per robot
agreeing with each robot's summary, and the one recording holds every robot's samples, each seq
once, counted by the independent @mcap/core reader; wmr-export --summary --each-robot gives every
robot's table back from that file."""
import csv
import time

from session_run import recording_seqs, robots_of_session_file
from wmrtest import SOURCE, binary, check, check_same_samples, main, read_json, run

DOMAIN = "80"
DURATION_S = 20
ROWS = DURATION_S * 100 + 1
SESSION = SOURCE / "sessions/fleet-3-lockstep.yaml"


def test(tmp):
    robots = robots_of_session_file(SESSION)
    check(len(robots) == 3 and len({r[0] for r in robots}) == 3,
          f"the session should name 3 robots: {robots}")
    check(len({(str(r[1]), tuple(r[2])) for r in robots}) == 3,
          "the 3 robots should differ in scenario or overrides")
    out = tmp / "fleet"
    t0 = time.monotonic()
    r = run([binary("wmr-hil"), "run", str(SESSION), "--out", str(out), "--domain", DOMAIN,
             "--duration", str(DURATION_S), "--quiet"], timeout=170)
    wall = time.monotonic() - t0
    check(r.returncode == 0, f"wmr-hil failed ({r.returncode}): {r.stderr[-3000:]}")
    fleet = read_json(out / "summary.json")
    check(fleet["session"]["robots"] == [rid for rid, _, _ in robots],
          f"summary.json session.robots: {fleet['session']['robots']}")
    with open(out / "fleet.csv") as f:
        table = {int(row["robot_id"]): row for row in csv.DictReader(f)}
    check(sorted(table) == [rid for rid, _, _ in robots], f"fleet.csv rows: {sorted(table)}")

    trajectories = set()
    for rid, scenario, overrides in robots:
        sim = tmp / f"sim-{rid}"
        args = [binary("wmr-sim"), str(scenario), "--out", str(sim), "-q",
                "--set", f"duration_s={DURATION_S}"]
        for o in overrides:
            args += ["--set", o]
        r = run(args, timeout=60)
        check(r.returncode == 0, f"wmr-sim of robot {rid} failed: {r.stderr}")
        mine = out / f"robot-{rid}"
        check_same_samples(sim / "samples.csv", mine / "samples.csv", ROWS)
        trajectories.add((mine / "samples.csv").read_bytes())
        s = read_json(mine / "summary.json")
        check(s["session"]["robot_id"] == rid, f"robot-{rid}/summary.json is robot "
              f"{s['session']['robot_id']}'s")
        check(s["dds"]["ground_truth_missing"] == 0, f"robot {rid}: {s['dds']}")
        check(s["convergence_time_s"] == read_json(sim / "summary.json")["convergence_time_s"],
              f"robot {rid}: the summaries disagree on the convergence time")
        row = table[rid]
        conv = s["convergence_time_s"]
        check((row["convergence_time_s"] == "") if conv is None
              else float(row["convergence_time_s"]) == conv,
              f"fleet.csv robot {rid}: convergence {row['convergence_time_s']} != {conv}")
        check(int(row["samples"]) == ROWS and row["ok"] == "true", f"fleet.csv robot {rid}: {row}")
        # Each process kept its own robot's samples: the controller answered ROWS samples (not
        # the others' too), the plant's gate accepted ROWS commands, refused the others' robots'
        # by their robot_id and never took another writer's for its own.
        ctrl = read_json(mine / "controller.stats.json")
        gate = read_json(mine / "plant.stats.json")["command_gate"]["commands"]
        check(ctrl["cycles"] == ROWS, f"robot {rid}'s controller answered {ctrl['cycles']} samples")
        check(gate["accepted"] == ROWS and gate["other_writer"] == 0 and
              gate["wrong_robot"] > 0, f"robot {rid}'s command gate: {gate}")
        print(f"robot {rid}: {ROWS} rows identical to wmr-sim's ({scenario.name} {overrides}); "
              f"convergence {s['convergence_time_s']} s")
    check(len(trajectories) == 3, "two robots have the same trajectory: the overrides did not apply")

    # The recording's own join of each robot, against the launcher's tables.
    exported = tmp / "export"
    mcap = out / "fleet-3-lockstep.mcap"
    r = run([binary("wmr-export"), str(mcap), "--summary", "--each-robot", "--out",
             str(exported)], timeout=120)
    check(r.returncode == 0, f"wmr-export --each-robot failed: {r.stderr}")
    for rid, _, _ in robots:
        a = (exported / f"robot-{rid}" / "samples.csv").read_bytes()
        b = (out / f"robot-{rid}" / "samples.csv").read_bytes()
        check(a == b, f"robot {rid}: the recording's table differs from the launcher's")
    js = recording_seqs(mcap)
    check(js["complete"], "the recording is not complete")
    for topic in ("wmr/sensor", "wmr/command", "wmr/ground_truth", "wmr/controller_state"):
        for rid, _, _ in robots:
            s = js["seq_per_robot"].get(f"{topic}@{rid}")
            check(s is not None, f"no {topic} of robot {rid} in the recording")
            check(s["messages"] == ROWS and s["distinct"] == ROWS and s["min"] == 0 and
                  s["max"] == ROWS - 1, f"{topic} of robot {rid}: {s}")
        check(js["seq_per_topic"][topic]["messages"] == 3 * ROWS,
              f"{topic}: {js['seq_per_topic'][topic]['messages']} messages, want 3 x {ROWS}")
    print(f"3 robots x {ROWS} rows identical to wmr-sim; the recording holds each robot's "
          f"{ROWS} samples of every cyclic topic once; {wall:.1f} s of wall time")


if __name__ == "__main__":
    main(test)
