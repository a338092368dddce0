"""A 10 s lockstep session recorded by wmr-record: the independent @mcap/core reader finds one
schema per type, one channel per topic, every published sample (1001 per cyclic topic), the
recorder's metadata, and valid CRCs; the recorder counts no loss."""
from rectest import binary, check, csv_rows, main, read_json, record_session, run, verify_js

DOMAIN = 150
CYCLES = 1001  # seq 0..1000 for 10 s at 10 ms


def test(tmp):
    out = record_session(tmp, DOMAIN, duration=10)
    js = verify_js(out)
    print("verify.mjs:", js)
    stats = read_json(tmp / "record.json")
    print("recorder:", {k: v for k, v in stats.items() if v not in ("0", "1") and "." in k})
    check(js["complete"] is True, "the closed recording is not complete")
    check(js["schemas"] == 7 and js["channels"] == 7, f"schemas/channels: {js}")
    per = js["messages_per_topic"]
    for topic in ("wmr/sensor", "wmr/command", "wmr/ground_truth", "wmr/controller_state"):
        check(per.get(topic) == CYCLES, f"{topic}: {per.get(topic)} messages, expected {CYCLES}")
    check(per.get("wmr/health", 0) >= 2, f"wmr/health: {per.get('wmr/health')} messages")
    check(js["messages"] == sum(per.values()), "message total != sum per topic")
    check("wmr.recorder.stats" in js["metadata_names"] and
          "wmr.recorder.session" in js["metadata_names"], f"metadata: {js['metadata_names']}")

    # Nothing of the cyclic topics may be lost. wmr/health is KEEP_LAST 1 by design (the
    # newest state of each process): two states written back to back (STARTING, RUNNING) can
    # reach a reader as one, which the recorder counts as a lost sample, honestly.
    for topic in ("wmr/sensor", "wmr/command", "wmr/ground_truth", "wmr/controller_state"):
        for name in ("dds_samples_lost", "dds_samples_rejected", "seq_gaps"):
            key = f"{topic}.{name}"
            check(stats.get(key, "0") == "0", f"{key} = {stats.get(key)}")
    for key in ("total.queue_overflows", "total.serialize_failures", "total.dds_samples_rejected"):
        check(stats[key] == "0", f"{key} = {stats[key]}")
    check(int(stats["total.written"]) == js["messages"], "recorder's written count != file's")

    # The CDR payloads decode with the generated types: the ground truth exports as CSV.
    csv = tmp / "gt.csv"
    r = run([binary("wmr-export"), str(out), "--topic", "wmr/ground_truth", "--out", str(csv)], 30)
    check(r.returncode == 0, f"wmr-export: {r.stderr}")
    header, rows = csv_rows(csv)
    check(header[:4] == ["robot_id", "seq", "t_s", "stamp_ns"] and "command_seq" in header,
          f"header: {header}")
    check([int(r["seq"]) for r in rows] == list(range(CYCLES)), "ground-truth seqs not 0..1000")
    check(float(rows[-1]["t_s"]) == 10.0, f"last t_s {rows[-1]['t_s']}")


if __name__ == "__main__":
    main(test)
