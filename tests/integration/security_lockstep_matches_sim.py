"""With DDS Security on (authentication, access control, encryption: a PKI made by
scripts/make-pki.sh in the test's folder, `wmr-hil run --security DIR`), a lockstep paper session
still gives the in-process runner's trajectory bit for bit, every process says it joined secured
and as whom, and the recorder's file of the secured session reads back complete in the
independent @mcap/core reader (tests/mcap-js/verify.mjs --seq): each seq of each cyclic topic
once."""
import time

from wmrtest import (SOURCE, binary, check, check_recording_complete, check_same_samples, main,
                     make_pki, read_json, run)

IDENTITIES = {"plant": "CN=plant,O=wmr-hil", "controller": "CN=controller,O=wmr-hil",
              "recorder": "CN=recorder,O=wmr-hil"}


def test(tmp):
    t0 = time.monotonic()
    pki = make_pki(tmp / "pki")
    pki_s = time.monotonic() - t0
    sim_dir, dds_dir = tmp / "sim", tmp / "dds"
    r = run([binary("wmr-sim"), str(SOURCE / "scenarios/paper-controllable-sat.yaml"),
             "--out", str(sim_dir), "-q"], timeout=60)
    check(r.returncode == 0, f"wmr-sim failed: {r.stderr}")
    t0 = time.monotonic()
    r = run([binary("wmr-hil"), "run", str(SOURCE / "sessions/paper-controllable-sat-lockstep.yaml"),
             "--out", str(dds_dir), "--domain", "230", "--security", str(pki)], timeout=170)
    wall = time.monotonic() - t0
    check(r.returncode == 0, f"wmr-hil failed ({r.returncode}): {r.stderr[-3000:]}")
    check("DDS Security on" in r.stderr and "CN=launcher,O=wmr-hil" in r.stderr,
          f"the launcher's participant is not secured: {r.stderr[:2000]}")
    for process, subject in IDENTITIES.items():
        log = (dds_dir / f"{process}.log").read_text()
        check(f"DDS Security on (authentication, access control, encryption): identity "
              f"'{process}'" in log and subject in log, f"{process}.log: not secured:\n{log[:2000]}")
    check_same_samples(sim_dir / "samples.csv", dds_dir / "samples.csv", 14001)
    s = read_json(dds_dir / "summary.json")
    check(s["session"]["security"] == str(pki), f"summary.json session.security: {s['session']}")
    check(s["dds"]["ground_truth_missing"] == 0, f"ground truth missing: {s['dds']}")
    plant = read_json(dds_dir / "plant.stats.json")
    parts = plant["dds_participants"]
    # The controller, the recorder and the launcher: each authenticated, nobody else around.
    check(parts["secured"] and parts["authorized"] == 3 and parts["unauthenticated"] == 0 and
          parts["refused"] == 0, f"the plant's participants: {parts}")
    check(plant["command_writers_matched_total"] == 1, f"command writers: {plant}")

    check_recording_complete(dds_dir / "paper-controllable-sat-lockstep.mcap", 14001)
    print(f"PKI made in {pki_s:.1f} s; secured lockstep session: 14001 rows identical to wmr-sim, "
          f"recording complete; {wall:.1f} s of wall time; plant loop {plant['run_wall_s']:.2f} s")


if __name__ == "__main__":
    main(test)
