"""Helpers for the recorder's cross-process tests: a lockstep (or real-time) session recorded by
wmr-record, the independent @mcap/core reader, and the export tool. Python stdlib only; each test
uses its own DDS domain in 150..199."""
import json
import signal
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "integration"))
from wmrtest import SOURCE, TestFailure, binary, check, main, read_json, run  # noqa: E402,F401

SCENARIO = str(SOURCE / "scenarios/paper-controllable-sat.yaml")
MCAP_JS = SOURCE / "tests/mcap-js"


def stop(proc, sig=signal.SIGTERM, timeout=10):
    """Sends sig and waits; kills on timeout. Returns the exit code."""
    if proc.poll() is None:
        proc.send_signal(sig)
    try:
        return proc.wait(timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait(5)
        raise TestFailure(f"{proc.args[0]} did not stop within {timeout} s of signal {sig}")


def start_recorder(tmp, domain, out, pacing="lockstep", extra=()):
    log = open(tmp / "record.log", "w")
    return subprocess.Popen([binary("wmr-record"), "--domain", str(domain), "--pacing", pacing,
                             "--out", str(out), "--stats-file", str(tmp / "record.json")]
                            + list(extra), stderr=log)


def start_controller(tmp, domain, pacing="lockstep", extra=(), name="controller"):
    log = open(tmp / f"{name}.log", "w")
    return subprocess.Popen([binary("wmr-controller"), "--scenario", SCENARIO, "--domain",
                             str(domain), "--pacing", pacing] + list(extra), stderr=log)


def run_plant(tmp, domain, duration, pacing="lockstep", timeout=50):
    """Runs the plant to its end (it waits for the recorder's ground-truth reader, and for the
    controller's and the recorder's wmr/sensor readers)."""
    r = run([binary("wmr-plant"), "--scenario", SCENARIO, "--domain", str(domain), "--pacing",
             pacing, "--duration", str(duration), "--min-truth-readers", "1",
             "--min-sensor-readers", "2",
             "--stats-file", str(tmp / "plant.json")], timeout=timeout)
    (tmp / "plant.log").write_text(r.stderr)
    check(r.returncode == 0, f"wmr-plant exit {r.returncode}: {r.stderr[-2000:]}")


def wait_ready(log, proc, timeout=15):
    """Waits for the controller's "ready" line: its wmr/sensor reader exists only from then on
    (it waits for --min-state-readers first), and the plant, which counts the recorder's
    wmr/sensor reader as a match, must not publish sample 0 before it."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if "ready for robot" in Path(log).read_text():
            time.sleep(0.2)
            return
        check(proc.poll() is None, f"the controller exited: {Path(log).read_text()}")
        time.sleep(0.05)
    raise TestFailure(f"the controller is not ready after {timeout} s")


def record_session(tmp, domain, duration=10, pacing="lockstep", out_name="run.mcap"):
    """Controller + recorder + plant; the controller waits for the recorder's state reader and
    the plant for its ground-truth reader, so nothing is published before the recorder matched."""
    out = tmp / out_name
    rec = start_recorder(tmp, domain, out, pacing)
    ctrl = start_controller(tmp, domain, pacing, ["--min-state-readers", "1"])
    try:
        wait_ready(tmp / "controller.log", ctrl)
        t0 = time.monotonic()
        run_plant(tmp, domain, duration, pacing)
        print(f"plant ran {duration} s of {pacing} session in {time.monotonic() - t0:.1f} s wall")
        time.sleep(1.0)  # the last reliable samples reach the recorder
        check(stop(rec) == 0, f"wmr-record exit {rec.returncode}: {(tmp / 'record.log').read_text()[-2000:]}")
    finally:
        for p in (rec, ctrl):
            if p.poll() is None:
                p.kill()
                p.wait(5)
    return out


def verify_js(path):
    """The independent reader's view of a file (tests/mcap-js/verify.mjs)."""
    r = run(["bash", str(MCAP_JS / "setup.sh")], timeout=300)
    check(r.returncode == 0, f"tests/mcap-js/setup.sh failed: {r.stderr}")
    r = run(["node", str(MCAP_JS / "verify.mjs"), str(path)], timeout=60)
    check(r.returncode == 0, f"verify.mjs failed on {path}: {r.stderr}")
    return json.loads(r.stdout)


def verify_js_many(paths):
    """verify_js --seq of several files (with every Metadata record's values), in order."""
    r = run(["bash", str(MCAP_JS / "setup.sh")], timeout=300)
    check(r.returncode == 0, f"tests/mcap-js/setup.sh failed: {r.stderr}")
    infos = []
    for path in paths:
        r = run(["node", str(MCAP_JS / "verify.mjs"), "--seq", "--metadata", str(path)],
                timeout=60)
        check(r.returncode == 0, f"verify.mjs failed on {path}: {r.stderr}")
        infos.append(json.loads(r.stdout))
    return infos


def csv_rows(path):
    lines = Path(path).read_text().splitlines()
    header = lines[0].split(",")
    return header, [dict(zip(header, line.split(","))) for line in lines[1:]]
