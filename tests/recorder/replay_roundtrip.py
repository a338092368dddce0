"""Record, replay, record again: a 10 s lockstep paper session recorded by the session launcher
(wmr-hil run, domain 176), replayed by wmr-replay as fast as possible with the lockstep QoS into
a fresh wmr-record on domain 177, holds the same messages in both files: the same topics, the
same count per topic and the same CDR payload bytes per (topic, seq), checked by
`wmr-export A --compare B` and, independently of that code, by the CSV export of every topic.

wmr/health is left out of the comparison: each file holds the health of the processes that
were running when it was written (the second recorder's own health among them), so it differs
by design; the test checks that --compare does see that difference when health is included.

Both recordings must be complete: exactly 1001 messages per cyclic topic (seq 0..1000), no seq
gap, none backwards, each topic's log times in its seq order (what the replay publishes by), nothing lost, counted in the recorder's stats AND in the file by the
independent reader (tests/mcap-js/verify.mjs --seq), as recorder/README.md claims."""
import json
import subprocess

from rectest import SOURCE, binary, check, main, read_json, run, start_recorder, stop

DOMAIN_SESSION = 176
DOMAIN_REPLAY = 177
SESSION = "paper-controllable-sat-lockstep"
CYCLIC = ("wmr/command", "wmr/controller_state", "wmr/ground_truth", "wmr/sensor")
PARAMETER_TOPICS = ("wmr/parameter_answer", "wmr/parameter_request")  # issue 15
CYCLES = 1001  # seq 0..1000 for 10 s at 10 ms


def expect_complete(mcap):
    """Each cyclic topic holds seq 0..CYCLES-1 exactly once, decoded from the payloads by
    @mcap/core (tests/mcap-js), which shares no code with the recorder."""
    r = subprocess.run(["node", str(SOURCE / "tests/mcap-js/verify.mjs"), "--seq", str(mcap)],
                       capture_output=True, text=True, timeout=120)
    check(r.returncode == 0, f"verify.mjs {mcap.name}: {r.stderr}")
    seqs = json.loads(r.stdout)["seq_per_topic"]
    for topic in CYCLIC:
        # log_time_inversions 0: replayed in log-time order, the topic keeps its seq order (a
        # repaired sample stamped with its late reception time once replayed 23 places late).
        want = {"messages": CYCLES, "distinct": CYCLES, "min": 0, "max": CYCLES - 1,
                "duplicates": 0, "log_time_inversions": 0}
        got = {k: seqs.get(topic, {}).get(k) for k in want}
        check(got == want, f"{mcap.name}: {topic} holds {seqs.get(topic)}, want {want}")


def test(tmp):
    # 1. The session records itself: DIR/<session name>.mcap.
    r = run([binary("wmr-hil"), "run", str(SOURCE / f"sessions/{SESSION}.yaml"), "--out",
             str(tmp / "A"), "--duration", "10", "--domain", str(DOMAIN_SESSION), "--quiet"], 50)
    check(r.returncode == 0, f"wmr-hil run exit {r.returncode}: {r.stderr[-2000:]}")
    a = tmp / "A" / f"{SESSION}.mcap"
    check(a.exists(), f"the session wrote no {a}")
    stats_a = read_json(tmp / "A" / "recorder.stats.json")
    gaps_a = {t: int(stats_a.get(f"{t}.seq_gaps", "0")) for t in CYCLIC}
    written_a = {t: int(stats_a[f"{t}.written"]) for t in CYCLIC}
    check(not any(gaps_a.values()) and all(n == CYCLES for n in written_a.values()),
          f"the session's own recording is incomplete: written {written_a}, seq gaps {gaps_a}")
    expect_complete(a)

    # 2. Replay it as fast as possible into a fresh recorder on another domain.
    b = tmp / "B.mcap"
    rec = start_recorder(tmp, DOMAIN_REPLAY, b, "lockstep")
    try:
        r = run([binary("wmr-replay"), str(a), "--domain", str(DOMAIN_REPLAY), "--pacing",
                 "lockstep", "--rate", "0", "--wait-readers", "1"], 40)
        (tmp / "replay.log").write_text(r.stderr)
        check(r.returncode == 0, f"wmr-replay exit {r.returncode}: {r.stderr[-2000:]}")
        print(r.stderr.strip().splitlines()[-1])
        check(stop(rec) == 0, f"wmr-record exit {rec.returncode}: "
              f"{(tmp / 'record.log').read_text()[-2000:]}")
    finally:
        if rec.poll() is None:
            rec.kill()
            rec.wait(5)
    stats = read_json(tmp / "record.json")
    for topic in CYCLIC:
        for name in ("dds_samples_lost", "dds_samples_rejected", "queue_overflows"):
            key = f"{topic}.{name}"
            check(stats.get(key, "0") == "0", f"second recording: {key} = {stats.get(key)}")
    for topic in CYCLIC:
        for name in ("seq_gaps", "seq_backwards"):
            key = f"{topic}.{name}"
            check(stats.get(key, "0") == "0", f"second recording: {key} = {stats.get(key)}")
        check(stats[f"{topic}.written"] == str(CYCLES),
              f"second recording: {topic}.written = {stats[f'{topic}.written']}, want {CYCLES}")
    expect_complete(b)

    # 3. The same messages: topics, counts, payload bytes per (topic, seq).
    report = tmp / "compare.json"
    r = run([binary("wmr-export"), str(a), "--compare", str(b), "--exclude", "wmr/health",
             "--out", str(report)], 60)
    print(r.stdout.rstrip())
    check(r.returncode == 0, f"wmr-export --compare exit {r.returncode}: {r.stdout}{r.stderr}")
    cmp = json.loads(report.read_text())
    check(cmp["same"] is True and cmp["excluded"] == ["wmr/health"], f"report: {cmp}")
    check(sorted(cmp["topics"]) == sorted(CYCLIC + PARAMETER_TOPICS),
          f"topics compared: {sorted(cmp['topics'])}")
    for topic, t in cmp["topics"].items():
        if topic in PARAMETER_TOPICS:  # recorded channels, no change made in this session
            check(t["messages_a"] == 0 and t["messages_b"] == 0, f"{topic}: {t}")
            continue
        n = written_a[topic]
        check(n == CYCLES and t["messages_a"] == n and t["messages_b"] == n and
              t["identical"] == n, f"{topic}: {t} (want {CYCLES} identical)")

    # Independently of --compare: every field of every message, by CSV export, in seq order.
    for topic in CYCLIC:
        rows = []
        for f in (a, b):
            r = run([binary("wmr-export"), str(f), "--topic", topic], 30)
            check(r.returncode == 0, f"wmr-export {f} --topic {topic}: {r.stderr}")
            lines = r.stdout.splitlines()
            rows.append([lines[0]] + sorted(lines[1:], key=lambda line: int(line.split(",")[1])))
        check(len(rows[0]) == written_a[topic] + 1, f"{topic}: {len(rows[0]) - 1} rows in A")
        check(rows[0] == rows[1], f"{topic}: the CSV exports of A and B differ")
    print(f"CSV exports identical for {', '.join(CYCLIC)}")

    # The comparison is not blind: with health included the files differ (other processes).
    r = run([binary("wmr-export"), str(a), "--compare", str(b)], 60)
    check(r.returncode == 1, f"--compare with wmr/health: exit {r.returncode}, expected 1 "
          f"(different): {r.stdout}")
    print("with wmr/health: DIFFERENT, as expected")


if __name__ == "__main__":
    main(test)
