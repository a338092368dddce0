"""wmr-record paused, resumed and split while a real-time session runs (recorder/README.md,
"Control"), through `wmr-hil recorder` over DDS and SIGUSR1: the files hold every plant cycle
exactly once except those the pause skipped, and exactly those are missing, counted in the file;
a refused request says why; a recorder name nobody has gets no answer and exit 3."""
import signal
import subprocess
import time

from rectest import (SCENARIO, binary, check, main, read_json, run, start_recorder, stop,
                     verify_js_many)

DOMAIN = 176


def hil(tmp, *args, timeout_s=5):
    r = run([binary("wmr-hil"), "recorder", str(DOMAIN), *args, "--timeout", str(timeout_s)],
            timeout=timeout_s + 15)
    print(f"$ wmr-hil recorder {DOMAIN} {' '.join(args)} -> {r.returncode}\n{r.stdout.strip()}")
    return r


def test(tmp):
    out = tmp / "run.mcap"
    rec = start_recorder(tmp, DOMAIN, out, "realtime")
    common = ["--scenario", SCENARIO, "--domain", str(DOMAIN), "--pacing", "realtime"]
    ctrl = subprocess.Popen([binary("wmr-controller")] + common,
                            stderr=open(tmp / "controller.log", "w"))
    plant = subprocess.Popen([binary("wmr-plant")] + common +
                             ["--duration", "60", "--min-truth-readers", "1",
                              "--min-sensor-readers", "2",
                              "--stats-file", str(tmp / "plant.json")],
                             stderr=open(tmp / "plant.log", "w"))
    try:
        time.sleep(2.0)
        r = hil(tmp, "pause", "--reason", "test pause")
        check(r.returncode == 0 and "paused" in r.stdout, f"pause: {r.stdout} {r.stderr}")
        r = hil(tmp, "status")
        check(r.returncode == 0 and ", paused" in r.stdout, f"status while paused: {r.stdout}")
        time.sleep(0.5)
        r = hil(tmp, "resume")
        check(r.returncode == 0 and "resumed" in r.stdout, f"resume: {r.stdout} {r.stderr}")
        time.sleep(1.0)
        r = hil(tmp, "split")
        check(r.returncode == 0 and "run_001.mcap" in r.stdout, f"split: {r.stdout} {r.stderr}")
        r = hil(tmp, "snapshot")
        check(r.returncode == 1 and "REFUSED" in r.stdout and "--mode snapshot" in r.stdout,
              f"a snapshot of a continuous recorder must be refused with the reason: {r.stdout}")
        # Heard by wmr-record (which is not "nobody": it neither serves nor counts it), or not
        # even matched in time on a loaded machine: either way exit 3, nothing done.
        r = hil(tmp, "status", "--name", "nobody", timeout_s=2)
        check(r.returncode == 3 and ("no answer" in r.stderr or "no recorder" in r.stderr),
              f"a recorder nobody runs: exit {r.returncode}: {r.stderr}")
        time.sleep(1.0)
        rec.send_signal(signal.SIGUSR1)  # continuous mode: a split
        time.sleep(1.5)
        # Stopped here rather than at its duration: the requests above take a varying time.
        check(stop(plant, signal.SIGTERM) == 0, f"plant exit code {plant.returncode}")
        time.sleep(1.0)
        check(stop(rec, signal.SIGINT) == 0,
              f"wmr-record exit {rec.returncode}: {(tmp / 'record.log').read_text()[-2000:]}")
    finally:
        for p in (plant, ctrl, rec):
            if p.poll() is None:
                p.kill()
                p.wait()

    files = [out, tmp / "run_001.mcap", tmp / "run_002.mcap"]
    for f in files:
        check(f.exists(), f"{f.name} missing: {sorted(p.name for p in tmp.glob('*.mcap'))}")
    check(len(list(tmp.glob("*.mcap"))) == 3, f"want 3 files: {list(tmp.glob('*.mcap'))}")
    infos = verify_js_many(files)
    for f, info in zip(files, infos):
        check(info["complete"], f"{f.name} is not complete")
    gt = [i["seq_per_topic"]["wmr/ground_truth"] for i in infos]
    for f, s in zip(files, gt):
        print(f"{f.name}: ground truth seq {s['min']}..{s['max']}, {s['distinct']} distinct, "
              f"{s['messages']} messages")
        check(s["duplicates"] == 0, f"{f.name}: duplicate seqs {s}")
    pauses = [m["values"] for m in infos[0]["metadata"] if m["name"] == "wmr.recorder.pause"]
    check(len(pauses) == 1, f"want one pause record in {files[0].name}: {pauses}")
    skipped = int(pauses[0]["wmr/ground_truth.skipped"])
    paused_s = (int(pauses[0]["resumed_log_time_ns"]) - int(pauses[0]["paused_log_time_ns"])) / 1e9
    print(f"paused {paused_s:.2f} s: {skipped} ground-truth samples skipped")
    check(skipped > 0, "the pause skipped no ground truth")
    # The first file: 0..max with exactly the skipped seqs missing (one run of them).
    a = gt[0]
    check(int(a["min"]) == 0, f"{files[0].name} does not start at seq 0: {a}")
    check(int(a["max"]) + 1 - a["distinct"] == skipped,
          f"{files[0].name}: {int(a['max']) + 1 - a['distinct']} seqs missing, the pause record "
          f"says {skipped} were skipped")
    # Each split: the next file starts with the next seq; no gap, no duplicate.
    for prev, nxt, f in ((gt[0], gt[1], files[1]), (gt[1], gt[2], files[2])):
        check(int(nxt["min"]) == int(prev["max"]) + 1,
              f"{f.name} starts at {nxt['min']}, the file before ended at {prev['max']}")
        check(nxt["distinct"] == int(nxt["max"]) - int(nxt["min"]) + 1, f"{f.name} has gaps {nxt}")
    plant_stats = read_json(tmp / "plant.json")
    cycles = int(plant_stats["cycles"])
    check(int(gt[2]["max"]) + 1 == cycles,
          f"the last file ends at seq {gt[2]['max']}, the plant ran {cycles} cycles")
    stats = read_json(tmp / "record.json")
    check(int(stats["wmr/ground_truth.paused_skipped"]) == skipped,
          f"stats: {stats['wmr/ground_truth.paused_skipped']} skipped, file: {skipped}")
    check(int(stats["wmr/ground_truth.seq_gaps"]) == 0, "the pause was counted as seq gaps")
    check(int(stats["requests"]) == 6 and int(stats["requests_refused"]) == 1,
          f"requests {stats['requests']} (want pause, status, resume, split, snapshot and the "
          f"SIGUSR1 split), refused {stats['requests_refused']}")
    requests = [m["values"] for i in infos for m in i["metadata"]
                if m["name"] == "wmr.recorder.request"]
    commands = [(q["command"], q["ok"]) for q in requests]
    check(commands == [("pause", "true"), ("status", "true"), ("resume", "true"),
                       ("split", "true"), ("snapshot", "false"), ("split", "true")],
          f"the requests in the files: {commands}")


if __name__ == "__main__":
    main(test)
