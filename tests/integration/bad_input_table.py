"""Bad input, one row per case: the scenario reader (through wmr-sim), the session reader and
wmr-hil's own flags. Each row gives the input, the exit code the tool must return and the words
its message must hold (the file or flag named, and what is wrong). Only two rows start a DDS
participant: the profiles file Fast DDS itself must reject, and the serial bridge (domain 218).
"""
import subprocess

from wmrtest import SOURCE, binary, check, main

SCENARIO = SOURCE / "scenarios/paper-controllable-sat.yaml"
SESSION = SOURCE / "sessions/paper-controllable-sat-lockstep.yaml"

# (name, file text or None, --set overrides, expected exit, words that must be in the message)
SCENARIO_ROWS = [
    ("period zero", None, ["control_period_s=0"], 2, ["control_period_s", "must be > 0"]),
    ("period negative", None, ["control_period_s=-0.01"], 2, ["control_period_s", "must be > 0"]),
    ("absurdly many periods", None, ["control_period_s=1e-9"], 2,
     ["duration_s", "more than 1e8 control periods"]),
    ("arc of 0 degrees", None, ["path.segments=[{arc: {radius_m: 0.25, angle_deg: 0}}]"], 2,
     ["path.segments[0].arc.angle_deg", "must be != 0"]),
    ("start_m of one number", None, ["path.start_m=[0.28]"], 2,
     ["path.start_m", "must be a list of 2 numbers"]),
    ("adc_bits above 16", None, ["sensor.errors=potentiometer", "sensor.potentiometer.adc_bits=17"],
     2, ["adc_bits"]),
    ("NaN gain", None, ["controller.gains.k1=.nan"], 2, ["controller.gains.k1"]),
    ("unknown key", None, ["controller.gains.k9=1"], 2, ["unknown key", "k9"]),
    ("top level a list", "- 1\n- 2\n", [], 2, ["the top level must be a map"]),
    ("base cycle", "base: {self}\nname: x\n", [], 2, ["base files form a cycle"]),
    ("not YAML", "a: [1, 2\nb: {\n", [], 2, ["not valid YAML"]),
    # Found fuzzing the readers (tools/fuzz/README.md): each hung or escaped as another error.
    ("period above 1 s", None, ["control_period_s=2", "duration_s=10"], 2,
     ["control_period_s", "must be <= 1 s"]),
    ("base: /dev/zero", "base: /dev/zero\nname: x\n", [], 2,
     ["base: /dev/zero: not a regular file"]),
    ("a list as a key", f"base: {SCENARIO}\n? [a, b]\n: 1\n", [], 2,
     ["a key must be a name, got [a, b]"]),
    ("a NUL in a name", "name: a\0b\n", [], 2, ["line 1, column 8: control character U+0000"]),
]

# (name, session text after `base: <the paper lockstep session>`, extra flags, exit, words)
SESSION_ROWS = [
    ("duration 0", "duration_s: 0\n", [], 2, ["duration_s", "must be > 0"]),
    ("robot_id too big", "robot_id: 70000\n", [], 2, ["robot_id", "must be <= 65535"]),
    ("domain_id too big", "domain_id: 233\n", [], 2, ["domain_id", "must be <= 232"]),
    ("command_timeout_cycles 0", "realtime: {command_timeout_cycles: 0}\n", [], 2,
     ["realtime.command_timeout_cycles", "must be >= 1"]),
    ("profiles file missing", "dds_profiles: /nonexistent/wmr.xml\n", [], 2,
     ["dds_profiles", "no such file"]),
    ("profiles Fast DDS rejects", "dds_profiles: {bad_xml}\n", [], 2,
     ["could not load the DDS profiles file", "bad.xml"]),
    ("--duration -1", "", ["--duration", "-1"], 2, ["--duration", "must be > 0"]),
    ("--watchdog 0", "", ["--watchdog", "0"], 2, ["--watchdog", "must be > 0"]),
    ("--domain 300", "", ["--domain", "300"], 2, ["--domain", "0..232"]),
    ("unknown component kind", "components: {plant: {kind: warp-drive}}\n", [], 2,
     ["components.plant.kind", "warp-drive"]),
    ("command_gate on_invalid", "command_gate: {on_invalid: maybe}\n", [], 2,
     ["command_gate.on_invalid", "hold or safe"]),
    ("command_gate limit NaN", "command_gate: {max_abs_torque_nm: .nan}\n", [], 2,
     ["command_gate.max_abs_torque_nm", "finite number > 0"]),
]


def test(tmp):
    bad_xml = tmp / "bad.xml"
    bad_xml.write_text("<dds><profiles><participant profile_name='x'><rtps><bogus/></rtps>"
                       "</participant></profiles></dds>\n")
    failures = []
    for name, text, sets, code, words in SCENARIO_ROWS:
        path = SCENARIO
        if text is not None:
            path = tmp / f"scenario-{len(failures)}-{abs(hash(name))}.yaml"
            path.write_text(text.replace("{self}", path.name))
        args = [binary("wmr-sim"), str(path), "--out", str(tmp / "out"), "-q"]
        for s in sets:
            args += ["--set", s]
        failures += run_row("wmr-sim", name, args, code, words + [path.name])
    for name, text, flags, code, words in SESSION_ROWS:
        path = tmp / f"session-{abs(hash(name))}.yaml"
        path.write_text(f"base: {SESSION}\n" + text.replace("{bad_xml}", str(bad_xml)))
        args = [binary("wmr-hil"), "run", str(path), "--out", str(tmp / "hil"), "--quiet"] + flags
        failures += run_row("wmr-hil", name, args, code, words)
    # A serial port that does not exist: the bridge fails at start-up instead of retrying until a
    # watchdog ends the run (it waits only when asked: --wait-for-port). Domain 218.
    failures += run_row("bridge", "serial port missing",
                        [binary("wmr-serial-bridge"), "--port", str(tmp / "no-such-tty"),
                         "--role", "robot", "--domain", "218", "--scenario", str(SCENARIO)],
                        2, ["serial port", "no-such-tty", "does not exist", "--wait-for-port"])
    # The plant's own flag (no participant: the flags are checked first).
    failures += run_row("plant", "--command-gate unknown key",
                        [binary("wmr-plant"), "--scenario", str(SCENARIO), "--command-gate",
                         "colour=red"], 2, ["--command-gate", "colour=red", "unknown key"])
    check(not failures, "\n".join(failures))
    print(f"{len(SCENARIO_ROWS) + len(SESSION_ROWS)} rows: exit codes and messages as expected")


def run_row(tool, name, args, code, words):
    r = subprocess.run(args, capture_output=True, text=True, timeout=60, stdin=subprocess.DEVNULL)
    message = (r.stderr + r.stdout).strip()
    last = message.splitlines()[-1] if message else ""
    print(f"{tool:8} {name:28} exit {r.returncode}: {last[:150]}")
    problems = []
    if r.returncode != code:
        problems.append(f"exit {r.returncode}, expected {code}")
    missing = [w for w in words if w not in message]
    if missing:
        problems.append(f"message lacks {missing}")
    return [f"{tool} {name}: {'; '.join(problems)}: {message[-400:]}"] if problems else []


if __name__ == "__main__":
    main(test)
