"""A wmr-hil session run in the background for the fault tests, and the checks they share.

HilRun starts `wmr-hil run` on a session file the test writes (a shipped session as `base:`,
with the test's overrides), reads its console as it comes (the pid of every process it starts
or restarts, the robot time of its progress lines) and stops everything whatever happens.
The checks take their expected values from elsewhere than the code under test: the paper's
convergence tolerance (services/metrics SummaryOptions: 0.5 mm, 0.5 deg) for tracking, the
plant's own cycles for lags (as kill_controller.py and host_stall.py count them), and the
independent @mcap/core reader (tests/mcap-js/verify.mjs --seq) for recordings.
"""
import csv
import json
import math
import os
import re
import signal
import subprocess
import threading
import time

from wmrtest import SOURCE, TestFailure, binary, check, read_json, run

TOLERANCE = {"e1": 0.5e-3, "e2": 0.5e-3, "e3": 0.5 * math.pi / 180.0}
MCAP_JS = SOURCE / "tests/mcap-js"


def write_session(tmp, base, name, duration_s, components, extra=()):
    """A session file over sessions/<base> with its own name, duration, top-level lines `extra`
    (e.g. "fleet_mode: instances") and component entries (YAML flow maps, e.g.
    {"controller": "{kind: sim, restart: {policy: on-failure}}"})."""
    lines = [f"base: {SOURCE / 'sessions' / base}", f"name: {name}", f"duration_s: {duration_s}"]
    lines += list(extra)
    if components:
        lines += ["components:"] + [f"  {c}: {spec}" for c, spec in components.items()]
    path = tmp / f"{name}.yaml"
    path.write_text("\n".join(lines) + "\n")
    return path


class HilRun:
    STARTED = re.compile(r"wmr-hil: (?:re)?started (\S+) \(pid (\d+)")
    PROGRESS = re.compile(r"wmr-hil: t=([0-9.]+)/")

    def __init__(self, tmp, session_file, domain, extra=()):
        self.out = tmp / "out"
        self.lines = []
        self.pids = {}  # process name -> [pid of each start, in order]
        self.robot_t = 0.0
        self._cv = threading.Condition()
        self.proc = subprocess.Popen(
            [binary("wmr-hil"), "run", str(session_file), "--out", str(self.out), "--domain",
             str(domain)] + list(extra),
            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def _read(self):
        for line in self.proc.stderr:
            with self._cv:
                self.lines.append(line.rstrip("\n"))
                m = self.STARTED.match(line)
                if m:
                    self.pids.setdefault(m.group(1), []).append(int(m.group(2)))
                m = self.PROGRESS.match(line)
                if m:
                    self.robot_t = float(m.group(1))
                self._cv.notify_all()

    def wait_robot_time(self, t_s, timeout=40):
        """Waits for a progress line at robot time >= t_s (they come once a second)."""
        end = time.monotonic() + timeout
        with self._cv:
            while self.robot_t < t_s:
                check(self.proc.poll() is None, "wmr-hil ended early:\n" + self.console())
                left = end - time.monotonic()
                check(left > 0, f"robot time {t_s} s not reached within {timeout} s:\n"
                      + self.console())
                self._cv.wait(min(left, 0.2))

    def pid(self, name, start=0):
        with self._cv:
            check(name in self.pids and len(self.pids[name]) > start,
                  f"no pid for start {start} of {name}:\n" + self.console())
            return self.pids[name][start]

    def signal(self, name, sig):
        """Sends sig to the process `name` (its latest start); returns CLOCK_MONOTONIC ns just
        before, the clock of the processes' stamp_ns."""
        pid = self.pid(name, len(self.pids.get(name, [])) - 1)
        t = time.monotonic_ns()
        os.kill(pid, sig)
        return t

    def wait(self, timeout=60):
        try:
            rc = self.proc.wait(timeout)
        except subprocess.TimeoutExpired:
            raise TestFailure(f"wmr-hil did not end within {timeout} s:\n" + self.console())
        self._reader.join(5)
        return rc

    def console(self):
        with self._cv:
            return "\n".join(self.lines[-40:])

    def said(self, text):
        with self._cv:
            return any(text in line for line in self.lines)

    def stop(self):
        """Whatever failed: nothing this run started outlives the test."""
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(15)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        for pids in self.pids.values():
            for p in pids:
                try:
                    os.kill(p, signal.SIGCONT)
                    os.kill(p, signal.SIGKILL)
                except ProcessLookupError:
                    pass

    def summary(self):
        return read_json(self.out / "summary.json")

    def rows(self):
        with open(self.out / "samples.csv") as f:
            return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]


def back_within_tolerance(rows, after_t, errors=("e1", "e2", "e3"), hold_s=1.0):
    """The first robot time >= after_t from which every error named stays within TOLERANCE for
    hold_s of robot time; None if it never does before the end."""
    start = None
    for r in rows:
        if r["t"] < after_t:
            continue
        if all(abs(r[e]) < TOLERANCE[e] for e in errors):
            start = r["t"] if start is None else start
            if r["t"] - start >= hold_s:
                return start
        else:
            start = None
    return None


def worst_error(rows, t0, t1, errors=("e1", "e2", "e3")):
    """The largest |error| / its tolerance over robot time [t0, t1) (1 = at the tolerance)."""
    worst = 0.0
    for r in rows:
        if t0 <= r["t"] < t1:
            worst = max([worst] + [abs(r[e]) / TOLERANCE[e] for e in errors])
    return worst


def first_entry_after(stats, stamp_ns):
    """The plant's first safe-state entry stamped after stamp_ns (CLOCK_MONOTONIC), or None."""
    enters = [e for e in stats["safe_state_events"]
              if e["event"] == "enter" and e["stamp_ns"] >= stamp_ns]
    return enters[0] if enters else None


def published_lag(entry):
    """Cycles between the last fresh command and the safe state, in samples the plant published
    (slots it slept through published nothing a controller could answer)."""
    return (entry["sample"] - entry["last_fresh_command_sample"]
            - entry["slept_cycles_since_fresh_command"])


def first_resume_after(stats, sample):
    resumes = [e for e in stats["safe_state_events"]
               if e["event"] == "resume" and e["sample"] > sample]
    return resumes[0] if resumes else None


def recording_seqs(path):
    """verify.mjs --seq on a recording (the independent reader): its JSON."""
    r = run(["bash", str(MCAP_JS / "setup.sh")], timeout=300)
    check(r.returncode == 0, f"tests/mcap-js/setup.sh failed: {r.stderr}")
    r = run(["node", str(MCAP_JS / "verify.mjs"), "--seq", str(path)], timeout=60)
    check(r.returncode == 0, f"verify.mjs failed on {path}: {r.stderr}")
    return json.loads(r.stdout)


def check_gap_free(js, topic, first=0, through=None):
    """The recording holds every seq of `topic` once from `first` to its largest, and at least up
    to `through`. Returns that topic's seq summary."""
    s = js["seq_per_topic"].get(topic)
    check(s is not None, f"no {topic} in the recording: {js}")
    check(s["duplicates"] == 0, f"{topic}: {s['duplicates']} duplicate seqs: {s}")
    check(s["min"] == first, f"{topic}: first seq {s['min']}, expected {first}: {s}")
    check(s["distinct"] == s["max"] - s["min"] + 1,
          f"{topic}: {s['max'] - s['min'] + 1 - s['distinct']} seqs missing between "
          f"{s['min']} and {s['max']}: {s}")
    if through is not None:
        check(s["max"] >= through, f"{topic}: the recording ends at seq {s['max']}, before "
              f"{through}: {s}")
    return s


def check_safe_entry(stats, fault_ns, threshold, what, who="plant"):
    """The plant's first safe-state entry after fault_ns (CLOCK_MONOTONIC), within threshold + 2
    of its own published cycles after its last fresh command; `what` names the fault, `who` the
    plant in the messages. Returns the entry."""
    e = first_entry_after(stats, fault_ns)
    check(e is not None, f"{who} never entered its safe state after {what}: "
          f"{stats['safe_state_events']}")
    lag = published_lag(e)
    print(f"{who}: safe state at sample {e['sample']}, {lag} published cycles after the last "
          f"fresh command ({e['slept_cycles_since_fresh_command']} slept through; "
          f"{e['reason']}), {(e['stamp_ns'] - fault_ns) / 1e6:.0f} ms after {what}")
    check(lag <= threshold + 2, f"{who}: safe state {lag} cycles after the last fresh command "
          f"(threshold {threshold} + 2)")
    return e


# Fleet sessions (DIR/robot-<id>/...): the checks the fleet fault tests share.

def robots_of_session_file(path):
    """(robot_id, scenario file, overrides) of each robot a fleet session file names: read here
    with a regular expression, not with the launcher's reader under test."""
    text = path.read_text()
    default = re.search(r"^scenario: (\S+)", text, re.M).group(1)
    robots = []
    for block in re.split(r"^  - ", text.split("\nrobots:\n", 1)[1], flags=re.M)[1:]:
        rid = int(re.search(r"robot_id: (\d+)", block).group(1))
        sc = re.search(r"scenario: (\S+)", block)
        sets = re.search(r"set: \[([^\]]*)\]", block)
        overrides = [s.strip() for s in sets.group(1).split(",")] if sets else []
        robots.append((rid, (path.parent / (sc.group(1) if sc else default)).resolve(),
                       overrides))
    return robots


def robot_rows(out, rid):
    """DIR/robot-<rid>/samples.csv as dicts of floats."""
    with open(out / f"robot-{rid}" / "samples.csv") as f:
        return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]


def check_robot_went_safe_and_back(out, rid, fault_ns, threshold, what, instances):
    """Robot rid's plant entered its safe state after fault_ns (CLOCK_MONOTONIC) within
    threshold + 2 of its own published cycles after its last fresh command, left it, and was back
    within TOLERANCE for 1 s afterwards. `what` names the fault in the messages; `instances`:
    fleet_mode instances, whose per-robot stats name their robot (a process-per-robot plant's
    are a one-robot plant's own). Returns (plant stats, entry event, resume event)."""
    stats = read_json(out / f"robot-{rid}" / "plant.stats.json")
    if instances:
        check(stats.get("robot_id") == rid,
              f"robot-{rid}/plant.stats.json: robot_id {stats.get('robot_id')}")
    entry = check_safe_entry(stats, fault_ns, threshold, what, who=f"robot {rid}")
    resume = first_resume_after(stats, entry["sample"])
    check(resume is not None, f"robot {rid} never left its safe state")
    t_back = back_within_tolerance(robot_rows(out, rid), resume["t_s"])
    print(f"robot {rid}: tracking resumed at t = {resume['t_s']:.2f} s, within tolerance "
          f"again at t = {t_back} s")
    check(t_back is not None, f"robot {rid} never back within the tolerance for 1 s")
    return stats, entry, resume


def check_fleet_ground_truth(mcap, robots, duration_s):
    """The recording (the independent reader) is complete and holds every robot's ground truth
    once per cycle, seq 0 to duration_s * 100."""
    js = recording_seqs(mcap)
    check(js["complete"], "the recording is not complete")
    for rid in robots:
        g = js["seq_per_robot"].get(f"wmr/ground_truth@{rid}")
        check(g is not None and g["duplicates"] == 0 and g["min"] == 0 and
              g["distinct"] == g["max"] + 1 and g["max"] == duration_s * 100,
              f"robot {rid}'s ground truth in the recording: {g}")
    print("recording: every robot's ground truth gap-free")
