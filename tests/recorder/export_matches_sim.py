"""wmr-export --summary of a 10 s lockstep recording rebuilds the samples.csv that wmr-sim writes
for the same scenario and duration, byte for byte, and the same figures of merit."""
import json

from rectest import SCENARIO, binary, check, main, record_session, run

DOMAIN = 152


def test(tmp):
    out = record_session(tmp, DOMAIN, duration=10)
    r = run([binary("wmr-export"), str(out), "--summary", "--scenario", SCENARIO,
             "--out", str(tmp / "export")], 60)
    check(r.returncode == 0, f"wmr-export --summary: {r.stderr}")
    r = run([binary("wmr-sim"), SCENARIO, "--set", "duration_s=10", "--out", str(tmp / "sim"),
             "-q"], 60)
    check(r.returncode == 0, f"wmr-sim: {r.stderr}")
    exported = (tmp / "export/samples.csv").read_bytes()
    sim = (tmp / "sim/samples.csv").read_bytes()
    lines = exported.count(b"\n")
    check(lines == 1002, f"{lines} lines in the exported table")
    if exported != sim:
        a, b = exported.splitlines(), sim.splitlines()
        first = next((i for i, (x, y) in enumerate(zip(a, b)) if x != y), min(len(a), len(b)))
        raise AssertionError(f"samples.csv differ first at line {first + 1}:\n"
                             f"  export {a[first] if first < len(a) else b'<end>'}\n"
                             f"  sim    {b[first] if first < len(b) else b'<end>'}")
    print(f"samples.csv identical ({len(exported)} bytes)")
    ej = json.loads((tmp / "export/summary.json").read_text())
    sj = json.loads((tmp / "sim/summary.json").read_text())
    # The export names the robot whose samples it joined (a recording may hold a fleet's);
    # wmr-sim runs one robot and has no such key.
    check(ej.pop("robot_id", None) == 1, "the export's summary does not name robot 1")
    for key in ("scenario", "runner", "dds"):
        ej.pop(key, None)
        sj.pop(key, None)
    check(ej == sj, f"summary figures differ:\n{ej}\n{sj}")
    check(json.loads((tmp / "export/summary.json").read_text())["dds"]["ground_truth_missing"]
          == 0, "ground truth missing in the recording")


if __name__ == "__main__":
    main(test)
