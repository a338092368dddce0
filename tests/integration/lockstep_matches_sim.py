"""A lockstep paper session over DDS gives the in-process runner's trajectory, bit for bit."""
import time

from wmrtest import SOURCE, binary, check, check_same_samples, main, read_json, run


def test(tmp):
    sim_dir = tmp / "sim"
    dds_dir = tmp / "dds"
    r = run([binary("wmr-sim"), str(SOURCE / "scenarios/paper-controllable-sat.yaml"),
             "--out", str(sim_dir), "-q"], timeout=60)
    check(r.returncode == 0, f"wmr-sim failed: {r.stderr}")
    t0 = time.monotonic()
    r = run([binary("wmr-hil"), "run", str(SOURCE / "sessions/paper-controllable-sat-lockstep.yaml"),
             "--out", str(dds_dir), "--domain", "213", "--quiet"], timeout=170)
    wall = time.monotonic() - t0
    check(r.returncode == 0, f"wmr-hil failed ({r.returncode}): {r.stderr[-2000:]}")
    check_same_samples(sim_dir / "samples.csv", dds_dir / "samples.csv", 14001)
    s = read_json(dds_dir / "summary.json")
    check(s["convergence_time_s"] == read_json(sim_dir / "summary.json")["convergence_time_s"],
          "summaries disagree on the convergence time")
    check(s["dds"]["ground_truth_missing"] == 0, f"ground truth missing: {s['dds']}")
    print(f"14001 rows identical; lockstep session took {wall:.1f} s of wall time")


if __name__ == "__main__":
    main(test)
