"""Three robots in one lockstep session served as instances (fleet_mode: instances): one
wmr-plant and one wmr-controller, one participant each, serve all three robots of
sessions/fleet-3-lockstep.yaml, each with its own scenario, overrides and duration (12, 20 and
16 s: the shorter robots finish first while the others go on). Each robot's samples.csv is
wmr-sim's of its own scenario byte for byte (the expected value: the in-process runner, which
shares no DDS code), each robot's command gate accepted exactly its own commands and never saw
another robot's (wrong_robot = 0: the plant dispatches by robot_id) nor another writer's, each
robot's controller answered its own samples only, the session ran 4 participants (launcher,
recorder, plant, controller) and the one recording holds every robot's samples, each seq once,
counted by the independent @mcap/core reader."""
import csv
import time

from session_run import recording_seqs, robots_of_session_file
from wmrtest import SOURCE, binary, check, check_same_samples, main, read_json, run

DOMAIN = "87"
BASE = SOURCE / "sessions/fleet-3-lockstep.yaml"
DURATIONS = {1: 12, 2: 20, 3: 16}  # each robot's own duration_s (set:), no session duration


def write_session(tmp, robots):
    lines = ["name: fleet-instances", "pacing: lockstep",
             f"scenario: {SOURCE / 'scenarios/paper-controllable-sat.yaml'}",
             f"dds_profiles: {SOURCE / 'config/dds/loopback-fleet.xml'}",
             "startup_timeout_s: 10", "fleet_mode: instances", "robots:"]
    for rid, scenario, overrides in robots:
        sets = overrides + [f"duration_s={DURATIONS[rid]}"]
        lines += [f"  - robot_id: {rid}", f"    scenario: {scenario}",
                  f"    set: [{', '.join(sets)}]"]
    lines += ["components:", "  plant: {kind: sim}", "  controller: {kind: sim}",
              "  recorder: {enabled: true}"]
    path = tmp / "fleet-instances.yaml"
    path.write_text("\n".join(lines) + "\n")
    return path


def test(tmp):
    robots = robots_of_session_file(BASE)
    check(len(robots) == 3 and sorted(r[0] for r in robots) == sorted(DURATIONS),
          f"the shipped session should name robots {sorted(DURATIONS)}: {robots}")
    session = write_session(tmp, robots)
    out = tmp / "fleet"
    t0 = time.monotonic()
    r = run([binary("wmr-hil"), "run", str(session), "--out", str(out), "--domain", DOMAIN,
             "--quiet"], timeout=170)
    wall = time.monotonic() - t0
    check(r.returncode == 0, f"wmr-hil failed ({r.returncode}): {r.stderr[-3000:]}")
    fleet = read_json(out / "summary.json")
    check(fleet["session"]["fleet_mode"] == "instances", f"session: {fleet['session']}")
    check(sorted(fleet["processes"]) == ["controller", "plant", "recorder"],
          f"processes: {sorted(fleet['processes'])}: want one plant and one controller")
    with open(out / "fleet.csv") as f:
        table = {int(row["robot_id"]): row for row in csv.DictReader(f)}
    check(sorted(table) == sorted(DURATIONS), f"fleet.csv rows: {sorted(table)}")
    proc = read_json(out / "plant.stats.json")
    check(proc["robots"] == [rid for rid, _, _ in robots], f"plant.stats.json robots: {proc}")
    check(proc["commands_for_other_robots"] == 0, f"plant.stats.json: {proc}")
    check(proc["dds_participants"]["discovered"] == 3,
          f"the plant discovered {proc['dds_participants']}: want launcher, recorder, controller")

    total_rows = 0
    for rid, scenario, overrides in robots:
        rows = DURATIONS[rid] * 100 + 1
        total_rows += rows
        sim = tmp / f"sim-{rid}"
        args = [binary("wmr-sim"), str(scenario), "--out", str(sim), "-q"]
        for o in overrides + [f"duration_s={DURATIONS[rid]}"]:
            args += ["--set", o]
        r = run(args, timeout=60)
        check(r.returncode == 0, f"wmr-sim of robot {rid} failed: {r.stderr}")
        mine = out / f"robot-{rid}"
        check_same_samples(sim / "samples.csv", mine / "samples.csv", rows)
        s = read_json(mine / "summary.json")
        check(s["session"]["robot_id"] == rid, f"robot-{rid}/summary.json is robot "
              f"{s['session']['robot_id']}'s")
        check(s["dds"]["ground_truth_missing"] == 0, f"robot {rid}: {s['dds']}")
        check(s["convergence_time_s"] == read_json(sim / "summary.json")["convergence_time_s"],
              f"robot {rid}: the summaries disagree on the convergence time")
        check(int(table[rid]["samples"]) == rows and table[rid]["ok"] == "true",
              f"fleet.csv robot {rid}: {table[rid]}")
        ctrl = read_json(mine / "controller.stats.json")
        plant = read_json(mine / "plant.stats.json")
        gate = plant["command_gate"]["commands"]
        check(ctrl["robot_id"] == rid and ctrl["cycles"] == rows,
              f"robot {rid}'s controller answered {ctrl['cycles']} samples, want {rows}")
        check(plant["robot_id"] == rid and plant["cycles"] == rows and
              plant["exit_reason"] == "done", f"robot {rid}'s plant: {plant['cycles']} cycles, "
              f"{plant['exit_reason']}")
        check(gate["accepted"] == rows and gate["other_writer"] == 0 and
              gate["wrong_robot"] == 0, f"robot {rid}'s command gate: {gate}")
        print(f"robot {rid}: {rows} rows identical to wmr-sim's ({scenario.name} {overrides}, "
              f"{DURATIONS[rid]} s); gate accepted {gate['accepted']}, wrong_robot 0")
    check(proc["cycles"] == total_rows, f"the plant ran {proc['cycles']} robot-cycles, "
          f"want {total_rows}")

    js = recording_seqs(out / "fleet-instances.mcap")
    check(js["complete"], "the recording is not complete")
    for topic in ("wmr/sensor", "wmr/command", "wmr/ground_truth", "wmr/controller_state"):
        for rid, _, _ in robots:
            rows = DURATIONS[rid] * 100 + 1
            s = js["seq_per_robot"].get(f"{topic}@{rid}")
            check(s is not None, f"no {topic} of robot {rid} in the recording")
            check(s["messages"] == rows and s["distinct"] == rows and s["min"] == 0 and
                  s["max"] == rows - 1, f"{topic} of robot {rid}: {s}")
    print(f"3 robots ({total_rows} rows) identical to wmr-sim from one plant and one controller; "
          f"the recording holds each robot's samples once; {wall:.1f} s of wall time")


if __name__ == "__main__":
    main(test)
