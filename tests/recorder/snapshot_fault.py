"""wmr-record --mode snapshot in a real-time session (recorder/README.md, "Snapshot mode"):
an event asked for with `wmr-hil recorder snapshot`, then the controller killed: the plant's
SAFE_STATE health is an event by itself. Each event file holds the seconds before and after its
trigger and nothing older or newer; no other file is written."""
import signal
import subprocess
import time

from rectest import (SCENARIO, binary, check, main, read_json, run, start_recorder, stop,
                     verify_js_many)

DOMAIN = 175
BEFORE_S = 2.0
AFTER_S = 1.5
# The first message of a window lies within this of its start (100 Hz topics; a host stall of
# ~50 ms on this VM delays receptions, it does not remove them).
COVER_S = 0.3


def event_records(info):
    """The wmr.recorder.event metadata of one file: [(trigger_ns, reason)], first = the opener."""
    return [(int(m["values"]["trigger_log_time_ns"]), m["values"]["reason"])
            for m in info["metadata"] if m["name"] == "wmr.recorder.event"]


def check_window(name, info, trigger_ns):
    lo = trigger_ns - int(BEFORE_S * 1e9)
    hi = trigger_ns + int(AFTER_S * 1e9)
    first, last = int(info["first_log_time"]), int(info["last_log_time"])
    print(f"{name}: {info['messages']} messages from trigger {(first - trigger_ns) / 1e9:+.3f} s "
          f"to {(last - trigger_ns) / 1e9:+.3f} s")
    check(first >= lo, f"{name}: a message {(lo - first) / 1e9:.3f} s older than the window")
    check(last <= hi, f"{name}: a message {(last - hi) / 1e9:.3f} s after the window")
    check(first <= lo + int(COVER_S * 1e9),
          f"{name}: the seconds before the trigger are missing (first message "
          f"{(first - trigger_ns) / 1e9:+.3f} s)")
    for topic, s in info["seq_per_topic"].items():
        check(s["duplicates"] == 0, f"{name}: {topic} has {s['duplicates']} duplicate seqs")
    gt = info["seq_per_topic"]["wmr/ground_truth"]
    # ground_truth is RELIABLE in real time: every plant cycle of the window, once.
    check(gt["distinct"] == int(gt["max"]) - int(gt["min"]) + 1,
          f"{name}: wmr/ground_truth has gaps: {gt}")


def test(tmp):
    out = tmp / "snap.mcap"
    rec = start_recorder(tmp, DOMAIN, out, "realtime",
                         ["--mode", "snapshot", "--snapshot-before", str(BEFORE_S),
                          "--snapshot-after", str(AFTER_S)])
    common = ["--scenario", SCENARIO, "--domain", str(DOMAIN), "--pacing", "realtime"]
    ctrl = subprocess.Popen([binary("wmr-controller")] + common,
                            stderr=open(tmp / "controller.log", "w"))
    plant = subprocess.Popen([binary("wmr-plant")] + common +
                             ["--duration", "12", "--command-timeout-cycles", "5",
                              "--min-truth-readers", "1", "--min-sensor-readers", "2",
                              "--stats-file", str(tmp / "plant.json")],
                             stderr=open(tmp / "plant.log", "w"))
    try:
        time.sleep(4.0)
        r = run([binary("wmr-hil"), "recorder", str(DOMAIN), "snapshot", "--reason", "by hand"],
                timeout=20)
        print(r.stdout.strip())
        check(r.returncode == 0 and "snapshot" in r.stdout,
              f"snapshot request: exit {r.returncode}: {r.stdout} {r.stderr}")
        time.sleep(2.5)  # past the first event's end
        kill_ns = time.time_ns()  # CLOCK_REALTIME, the recorder's log-time clock
        ctrl.send_signal(signal.SIGKILL)
        ctrl.wait(5)
        check(plant.wait(30) == 0, f"plant exit code {plant.returncode}")
        time.sleep(1.0)
        check(stop(rec, signal.SIGINT) == 0,
              f"wmr-record exit {rec.returncode}: {(tmp / 'record.log').read_text()[-2000:]}")
    finally:
        for p in (plant, ctrl, rec):
            if p.poll() is None:
                p.kill()
                p.wait()

    check(not out.exists(), "snapshot mode wrote the continuous file too")
    files = sorted(tmp.glob("snap_event_*.mcap"))
    check(len(files) >= 2, f"want the requested event and the safe-state event: {files}")
    infos = verify_js_many(files)
    for f, info in zip(files, infos):
        check(info["complete"], f"{f.name} is not a complete MCAP file")
    requested = event_records(infos[0])
    check(requested and requested[0][1].startswith("request"),
          f"{files[0].name} was not opened by the request: {requested}")
    check_window(files[0].name, infos[0], requested[0][0])
    # The safe-state event: the first event opened after the kill, by the plant's health.
    after_kill = [(f, info, event_records(info)[0]) for f, info in zip(files, infos)
                  if event_records(info)[0][0] >= kill_ns]
    check(after_kill, f"no event after the kill: {[event_records(i) for i in infos]}")
    f, info, (trigger_ns, reason) = after_kill[0]
    print(f"{f.name}: {reason}")
    check(reason.startswith("wmr-plant") and "SAFE_STATE" in reason,
          f"{f.name}: not the plant's safe state: {reason}")
    check_window(f.name, info, trigger_ns)
    cmd = info["seq_per_topic"].get("wmr/command")
    check(cmd is not None and int(cmd["last_log_time"]) < trigger_ns,
          f"{f.name}: commands after the safe state (the controller was dead): {cmd}")
    stats = read_json(tmp / "record.json")
    check(int(stats["snapshot.events"]) == len(files),
          f"stats count {stats['snapshot.events']} events, {len(files)} files")
    check(int(stats["requests"]) == 1 and int(stats["requests_refused"]) == 0,
          f"requests: {stats['requests']}, refused {stats['requests_refused']}")
    written = sum(i["messages"] for i in infos)
    check(int(stats["total.written"]) == written,
          f"stats say {stats['total.written']} written, the files hold {written}")


if __name__ == "__main__":
    main(test)
