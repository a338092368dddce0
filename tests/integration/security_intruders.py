"""A secured 12 s real-time session (wmr-hil run --security PKI, recorder on) while four intruders
try to steer robot 1 with plausible wmr/command samples (wmr-intruder: TORQUE +-0.3 N m, 200 Hz
for 4 s, seq from 1 000 000), and then a replay of the real controller's own datagrams:

  (a) no certificate (the plain loopback profile), twice;
  (b) a certificate of another CA (a PKI of its own in which it may write wmr/command);
  (c) a valid certificate of the session's CA whose permissions allow no write (role observer):
      Fast DDS refuses the writer in the intruder's own process (exit 10);
  (c2) the same valid certificate with forged permissions: granted wmr/command, signed by a
      permissions CA of its own; it passes its own checks, the plant must refuse it;
  (d) the RTPS datagrams the controller sent to the plant during 2 s, captured on lo with a raw
      AF_PACKET socket, sent again to the plant's ports (same bytes, same pacing) 2 s later.

The plant never applies an intruder's command: its wmr/command reader matched exactly one writer
in the whole run (the controller's), no ground-truth sample of the recording carries a command
seq at or above 1 000 000, and the command seq applied never goes backwards (a replayed command
would). It keeps tracking: no safe-state entry, under 1 % late, converged as the paper. The
attempts are visible in the plant's stats file (dds_participants: the GUIDs of (a), (b) and (c2)
among those discovered that never authenticated; (a)'s are refused at once, counted in `refused`
and logged; (b) and (c2) fail the handshake on their side and never complete it). The
secured traffic is encrypted: the type name wmr::msg::Command, plain in the discovery datagrams
the two (a) intruders send each other (the positive control of the capture; a secured
participant gets no discovery of endpoints from them), is in none of the controller's datagrams
to the plant. Nothing leaves loopback (the host-wide smoke bound of realtime_session.py).
Needs root (the raw socket); without it exits 77 (a skip), or fails under WMR_NO_SKIP=1."""
import json
import os
import shutil
import socket
import subprocess
import sys
import time

from wmrtest import (SOURCE, LoopbackCapture, binary, check, children, comm, domain_ports, main,
                     make_pki, non_loopback_tx_packets, read_json, run, udp_ports)

DOMAIN = 231
INTRUDER_SEQ = 1_000_000
MARKER = b"wmr::msg::Command"
NO_COMMAND = 2**64 - 1


def forged_pki(tmp, session, rogue):
    """The session's identity CA and the intruder's valid certificate, with the rogue PKI's
    permissions CA, governance and permissions (wmr/command granted to CN=intruder)."""
    forged = tmp / "forged"
    (forged / "intruder").mkdir(parents=True)
    shutil.copy(session / "identity_ca.pem", forged)
    shutil.copy(rogue / "permissions_ca.pem", forged)
    shutil.copy(rogue / "governance.p7s", forged)
    for f in ("cert.pem", "key.pem"):
        shutil.copy(session / "intruder" / f, forged / "intruder")
    shutil.copy(rogue / "intruder" / "permissions.p7s", forged / "intruder")
    return forged


def wait_for(pred, timeout, what):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        v = pred()
        if v:
            return v
        time.sleep(0.05)
    raise AssertionError(f"timed out waiting for {what}")


def ground_truth_rows(mcap, out_csv):
    r = run([binary("wmr-export"), str(mcap), "--topic", "wmr/ground_truth", "--out", str(out_csv)],
            timeout=60)
    check(r.returncode == 0, f"wmr-export of the secured recording failed: {r.stderr}")
    lines = out_csv.read_text().splitlines()
    header = lines[0].split(",")
    return [dict(zip(header, l.split(","))) for l in lines[1:]]


def test(tmp):
    try:
        LoopbackCapture(set()).stop()
    except PermissionError as e:
        if os.environ.get("WMR_NO_SKIP") == "1":
            raise AssertionError(f"cannot capture on lo (needs root; WMR_NO_SKIP=1): {e}")
        print(f"SKIPPED: cannot open a raw socket on lo (needs root): {e}")
        sys.exit(77)
    session_pki = make_pki(tmp / "pki", ["plant", "controller", "recorder", "launcher",
                                         "intruder:observer"])
    rogue_pki = make_pki(tmp / "rogue", ["intruder:controller"])
    forged = forged_pki(tmp, session_pki, rogue_pki)
    intruder = binary("wmr-intruder")
    common = [intruder, "--domain", str(DOMAIN), "--robot-id", "1", "--duration", "4",
              "--rate", "200", "--seq-start", str(INTRUDER_SEQ)]
    intruders = {
        "a-no-certificate": common,
        "a2-no-certificate": common,
        "b-other-ca": common + ["--security", str(rogue_pki)],
        "c-no-permission": common + ["--security", str(session_pki)],
        "c2-forged-permissions": common + ["--security", str(forged)],
    }
    out = tmp / "rt"
    cap = None
    before = non_loopback_tx_packets()
    t0 = time.monotonic()
    hil = subprocess.Popen([binary("wmr-hil"), "run",
                            str(SOURCE / "sessions/paper-controllable-sat-realtime.yaml"),
                            "--out", str(out), "--domain", str(DOMAIN), "--duration", "12",
                            "--security", str(session_pki), "--quiet"],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    procs, results, ports = {}, {}, {}
    try:
        wait_for(lambda: (out / "plant.log").exists() and
                 "running" in (out / "plant.log").read_text(), 30, "the plant to start")
        startup = time.monotonic() - t0
        kids = {comm(p): p for p in children(hil.pid)}
        plant_pid, ctl_pid = kids.get("wmr-plant"), kids.get("wmr-controller")
        check(plant_pid and ctl_pid, f"plant or controller not found among {kids}")
        plant_ports, ctl_ports = udp_ports(plant_pid), udp_ports(ctl_pid)
        check(plant_ports and ctl_ports, "no UDP sockets found for the plant or the controller")
        # The capture runs from just before the intruders start to the end of the replay's
        # window only: parsing every datagram of lo in Python costs CPU the session needs.
        cap = LoopbackCapture(set(domain_ports(DOMAIN)))
        for name, args in intruders.items():
            procs[name] = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                           text=True)
        # (d): 2 s of the controller's datagrams to the plant, while the intruders write. The
        # intruders' sockets are polled meanwhile (a loaded host may take a while to make them).
        t_cap0 = time.monotonic()
        while time.monotonic() - t_cap0 < 2.0:
            for name, p in procs.items():
                ports[name] = ports.get(name, set()) | udp_ports(p.pid)
            time.sleep(0.1)
        t_cap1 = time.monotonic()
        cap.stop()
        for name, p in procs.items():
            o, e = p.communicate(timeout=30)
            results[name] = (p.returncode, o, e)
        replay = [(t, dst, data) for t, src, dst, data in cap.snapshot()
                  if t_cap0 <= t < t_cap1 and src in ctl_ports and dst in plant_ports]
        check(len(replay) > 20, f"only {len(replay)} controller datagrams captured")
        sender = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        sender.bind(("127.0.0.1", 0))
        t_replay = time.monotonic()
        first = replay[0][0]
        for t, dst, data in replay:
            delay = (t - first) - (time.monotonic() - t_replay)
            if delay > 0:
                time.sleep(delay)
            sender.sendto(data, ("127.0.0.1", dst))
        sender.close()
        hil_out, _ = hil.communicate(timeout=120)
        busy = time.monotonic() - t0
    finally:
        for p in procs.values():
            if p.poll() is None:
                p.kill()
                p.wait()
        if hil.poll() is None:
            # SIGTERM: the launcher stops its children (SIGKILL would leave them running).
            hil.terminate()
            try:
                hil.wait(timeout=15)
            except subprocess.TimeoutExpired:
                hil.kill()
                hil.wait()
        if cap is not None:
            cap.stop()
    during = non_loopback_tx_packets() - before
    check(hil.returncode == 0, f"wmr-hil failed ({hil.returncode}): {hil_out[-3000:]}")

    # What each intruder could do on its own side.
    report = {}
    for name, (rc, o, e) in results.items():
        lines = [l for l in o.splitlines() if l.startswith("{")]
        check(lines, f"{name}: no report (exit {rc}): {o[-500:]} {e[-1500:]}")
        report[name] = json.loads(lines[-1])
        print(f"{name}: exit {rc}, {report[name]}")
    for name in ("a-no-certificate", "a2-no-certificate", "b-other-ca", "c2-forged-permissions"):
        check(results[name][0] == 0 and report[name]["written"] > 100,
              f"{name} should have written its commands (on its side): {report[name]}")
        check(report[name]["readers_matched_total"] == 0,
              f"{name}: a reader matched its wmr/command writer: {report[name]}")
    check(results["c-no-permission"][0] == 10 and report["c-no-permission"]["stage"] ==
          "writer-refused", f"c-no-permission: the writer was not refused: {report['c-no-permission']}")
    check("wmr/command" in report["c-no-permission"]["error"],
          f"c-no-permission: refusal does not name the topic: {report['c-no-permission']}")

    s = read_json(out / "summary.json")
    plant = s["processes"]["plant"]["stats"]
    parts = plant["dds_participants"]
    print(f"plant: {plant['cycles']} cycles, {plant['late_commands']} late, "
          f"{plant['stale_commands']} stale, {plant['rejected_commands']} rejected, "
          f"{plant['safe_state_entries']} safe-state entries; participants {parts}; "
          f"startup to running {startup:.2f} s; {len(replay)} datagrams replayed")
    check(plant["command_writers_matched_total"] == 1,
          f"the plant's wmr/command reader matched {plant['command_writers_matched_total']} writers")
    for name in ("a-no-certificate", "a2-no-certificate", "b-other-ca", "c2-forged-permissions"):
        check(report[name]["guid_prefix"] in parts["unauthenticated_guids"],
              f"{name} ({report[name]['guid_prefix']}) is not among the plant's unauthenticated "
              f"participants: {parts}")
    check(report["c-no-permission"]["guid_prefix"] not in parts["unauthenticated_guids"],
          f"c-no-permission holds a valid certificate and should have authenticated: {parts}")
    check(parts["refused"] >= 2, f"the (a) intruders were not refused: {parts}")
    check(plant["cycles"] == 1201, f"{plant['cycles']} cycles, want 1201")

    rows = ground_truth_rows(out / "paper-controllable-sat-realtime.mcap", tmp / "gt.csv")
    check(len(rows) >= 1190, f"the secured recording has {len(rows)} ground-truth samples")
    # command_seq is 2^64 - 1 in a cycle that applied no command (the safe state).
    applied = [int(r["command_seq"]) for r in rows if int(r["command_seq"]) != NO_COMMAND]
    check(len(applied) > 0.5 * len(rows), f"only {len(applied)} of {len(rows)} cycles applied a command")
    check(max(applied) < INTRUDER_SEQ, f"an intruder's command was applied: seq {max(applied)}")
    back = [(i, a, b) for i, (a, b) in enumerate(zip(applied, applied[1:])) if b < a]
    check(not back, f"the applied command seq went backwards (a replay applied?): {back[:5]}")

    # Encryption: the positive control sees the marker in plain discovery; the session does not.
    packets = cap.snapshot()
    plain_ports = ports["a-no-certificate"] | ports["a2-no-certificate"]
    plain = sum(1 for _, src, _, d in packets if src in plain_ports and MARKER in d)
    secured = sum(1 for _, src, dst, d in packets
                  if src in ctl_ports and dst in plant_ports and MARKER in d)
    total = sum(1 for _, src, dst, _ in packets if src in ctl_ports and dst in plant_ports)
    print(f"'{MARKER.decode()}' in {plain} datagrams of intruders (a), in {secured} of the "
          f"controller's {total} to the plant; {during} packets off loopback during the run")
    check(plain > 0, "positive control failed: the capture did not see the (a) intruders' discovery")
    check(secured == 0, f"{secured} controller datagrams carry '{MARKER.decode()}' in clear")
    idle_start = non_loopback_tx_packets()
    time.sleep(min(busy, 15.0))
    idle = non_loopback_tx_packets() - idle_start
    check(during <= idle + 10, f"{during} packets left loopback during the run ({idle} idle)")

    # Tracking as without security or intruders (realtime_session.py's criteria), last: a host
    # stall of this VM can trip these, and CI reruns a realtime test once.
    check(plant["safe_state_entries"] == 0, f"safe state entered: {plant['safe_state_events']}")
    check(plant["late_commands"] < 0.01 * plant["cycles"], f"{plant['late_commands']} late")
    check(s["convergence_time_s"] is not None and s["convergence_time_s"] < 3.0,
          f"did not converge like the paper: {s['convergence_time_s']}")


if __name__ == "__main__":
    main(test)
