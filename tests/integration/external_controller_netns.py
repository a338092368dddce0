"""A session across two "hosts": two network namespaces of this test's own joined by a veth pair
(10.231.K.1/30 and .2/30, on the veth only; IPv6 off). Namespace A holds a Fast DDS Discovery
Server (`fastdds discovery`) on its veth address, and `wmr-hil run` with the plant and the
recorder; its session's controller is kind external. The test starts `wmr-controller` itself in
namespace B. Every participant is a Discovery Server client (scripts/make-dds-profile.py, the
profile docs/TWO-HOSTS.md tells users to make): no multicast, no initial peers.

Checked: a lockstep session whose samples.csv is wmr-sim's byte for byte (and a gap-free
recording); a real-time session that converges like the local one (convergence_time_s < 3 s;
every safe-state entry a host stall causes is followed by a resumption; the count is printed);
the controller SIGKILLed in a third session is reported lost by the launcher, as a dead local
one is (exit 1, a fault ending the session); traffic did cross the veth; and nothing left the
namespaces: the tx_packets counter of every host interface but lo is the same after as before.

Needs root (ip netns) and the fastdds CLI (fastdds-tools): without them exits 77 (a skip for
ctest), or fails under WMR_NO_SKIP=1. Domains 64-66."""
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

from wmrtest import SOURCE, binary, check, check_recording_complete, check_same_samples, main, \
    read_json, run

PID = os.getpid()
K = PID % 250
NS = [f"wmrx-{PID}-a", f"wmrx-{PID}-b"]
VETH = [f"wxa{PID % 100000}", f"wxb{PID % 100000}"]
ADDR = [f"10.231.{K}.1", f"10.231.{K}.2"]
DS_PORT = 11811


def sh(*args):
    return subprocess.run(list(args), check=True, capture_output=True, text=True, timeout=20)


def skip(reason):
    if os.environ.get("WMR_NO_SKIP") == "1":
        raise AssertionError(f"cannot run (WMR_NO_SKIP=1, nothing may skip): {reason}")
    print(f"SKIPPED: {reason}")
    sys.exit(77)


def setup():
    sh("ip", "netns", "add", NS[0])
    sh("ip", "netns", "add", NS[1])
    sh("ip", "link", "add", VETH[0], "type", "veth", "peer", "name", VETH[1])
    for i in range(2):
        sh("ip", "link", "set", VETH[i], "netns", NS[i])
        # IPv6 off before the link is up: no router solicitation or DAD packet of the kernel's.
        sh("ip", "netns", "exec", NS[i], "sysctl", "-q", "-w",
           f"net.ipv6.conf.{VETH[i]}.disable_ipv6=1")
        sh("ip", "-n", NS[i], "addr", "add", ADDR[i] + "/30", "dev", VETH[i])
        sh("ip", "-n", NS[i], "link", "set", VETH[i], "up")
        sh("ip", "-n", NS[i], "link", "set", "lo", "up")


def teardown():
    for ns in NS:
        subprocess.run(["ip", "netns", "del", ns], capture_output=True)


def host_tx():
    """tx_packets of every interface of the host's own namespace but lo."""
    out = {}
    for iface in sorted(Path("/sys/class/net").iterdir()):
        if iface.name != "lo":
            out[iface.name] = int((iface / "statistics" / "tx_packets").read_text())
    return out


def veth_tx(i):
    return int(sh("ip", "netns", "exec", NS[i], "cat",
                  f"/sys/class/net/{VETH[i]}/statistics/tx_packets").stdout)


def stop_group(proc, sig=signal.SIGTERM):
    if proc.poll() is None:
        os.killpg(proc.pid, sig)
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()


def write_session(tmp, name, base, domain, duration):
    f = tmp / f"{name}.yaml"
    f.write_text(f"base: {SOURCE / 'sessions' / base}\n"
                 f"name: {name}\n"
                 f"domain_id: {domain}\n"
                 f"duration_s: {duration}\n"
                 f"startup_timeout_s: 30\n"
                 f"dds_profiles: {tmp / 'host-a.xml'}\n"
                 f"components:\n"
                 f"  controller: {{kind: external}}\n")
    return f


def controller_command(tmp, pacing, domain, stats):
    """wmr-controller as the launcher would start it (launcher/README.md, "What each process
    gets"), with the recorder's state reader too, and namespace B's profile."""
    return [binary("wmr-controller"), "--scenario",
            str(SOURCE / "scenarios/paper-controllable-sat.yaml"), "--pacing", pacing,
            "--robot-id", "1", "--domain", str(domain), "--profiles", str(tmp / "host-b.xml"),
            "--stats-file", str(stats), "--startup-timeout", "30", "--min-state-readers", "2"]


def session(tmp, name, base, domain, duration, pacing, kill_controller_at=None):
    """wmr-hil in A, then the controller in B. Returns (wmr-hil's result, out dir, controller's
    stats or exit, seconds from the controller's start to its health seen by the launcher)."""
    out = tmp / name
    f = write_session(tmp, name, base, domain, duration)
    t_launch = time.monotonic()
    hil = subprocess.Popen(["ip", "netns", "exec", NS[0], binary("wmr-hil"), "run", str(f),
                            "--out", str(out), "--quiet"], stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, text=True, start_new_session=True)
    stats = tmp / f"{name}.controller.stats.json"
    ctl = None
    try:
        time.sleep(1.0)  # the launcher is waiting for the controller's health now
        t_ctl = time.monotonic()
        ctl = subprocess.Popen(["ip", "netns", "exec", NS[1]] +
                               controller_command(tmp, pacing, domain, stats),
                               stdout=subprocess.DEVNULL,
                               stderr=open(tmp / f"{name}.controller.log", "w"),
                               start_new_session=True)
        if kill_controller_at is not None:
            # Robot time: the launcher's samples in A are not readable from here, so wall time
            # after the controller's health was seen (the plant then runs in real time).
            time.sleep(kill_controller_at)
            os.killpg(ctl.pid, signal.SIGKILL)
        stdout, stderr = hil.communicate(timeout=180)
    finally:
        if hil.poll() is None:
            stop_group(hil)
        if ctl is not None:
            stop_group(ctl)
    summary = read_json(out / "summary.json")
    seen = summary["processes"]["controller"].get("seen_after_s")
    discovery = None if seen is None else seen - (t_ctl - t_launch)
    return hil.returncode, stderr, out, summary, stats, discovery


def test(tmp):
    if shutil.which("fastdds") is None:
        skip("`fastdds` not found (Debian package fastdds-tools): no Discovery Server")
    try:
        setup()
    except (subprocess.CalledProcessError, FileNotFoundError, PermissionError) as e:
        teardown()
        skip("cannot create network namespaces / veth here: "
             f"{(getattr(e, 'stderr', '') or str(e)).strip()}")
    server = None
    try:
        for i, host in enumerate(("host-a", "host-b")):
            r = run([sys.executable, str(SOURCE / "scripts/make-dds-profile.py"), "--address",
                     ADDR[i], "--server", f"{ADDR[0]}:{DS_PORT}", "--out",
                     str(tmp / f"{host}.xml")], timeout=20)
            check(r.returncode == 0, f"make-dds-profile.py: {r.stderr}")
        tx_before = host_tx()
        check(veth_tx(0) == 0 and veth_tx(1) == 0, "the veth sent packets before anything ran")
        server = subprocess.Popen(["ip", "netns", "exec", NS[0], "fastdds", "discovery", "-i", "0",
                                   "-l", ADDR[0], "-p", str(DS_PORT)], stdout=subprocess.PIPE,
                                  stderr=subprocess.STDOUT, text=True, start_new_session=True)

        # Lockstep: bit for bit with the in-process runner.
        sim = tmp / "sim"
        r = run([binary("wmr-sim"), str(SOURCE / "scenarios/paper-controllable-sat.yaml"),
                 "--out", str(sim), "-q", "--set", "duration_s=5"], timeout=60)
        check(r.returncode == 0, f"wmr-sim: {r.stderr}")
        rc, err, out, s, stats, disc_l = session(tmp, "ext-lockstep",
                                                 "paper-controllable-sat-lockstep.yaml", 64, 5,
                                                 "lockstep")
        check(rc == 0, f"lockstep session: exit {rc}: {err[-2500:]}")
        check_same_samples(sim / "samples.csv", out / "samples.csv", 501)
        check_recording_complete(out / "ext-lockstep.mcap", 501)
        c = s["processes"]["controller"]
        check(c["external"] is True and c["state"] in ("alive", "stopped"), f"controller: {c}")
        check(c["health"] is not None and c["health"]["samples"] >= 1, f"no health figures: {c}")
        # The hint the launcher gives is the command this test ran, but for the profiles file
        # (this host's) and the stats file (left out).
        ran = controller_command(tmp, "lockstep", 64, stats)
        ran[0] = "wmr-controller"
        i = ran.index("--stats-file")
        del ran[i:i + 2]
        hint = list(c["suggested_command"])
        hint[hint.index("--profiles") + 1] = str(tmp / "host-b.xml")
        check(hint == ran, f"the launcher's hint {hint} is not the command that ran {ran}")
        lockstep_wall = s["runner"]["wall_time_s"] - c["seen_after_s"]  # from the match on
        veth_after_lockstep = veth_tx(1)
        check(veth_after_lockstep >= 501, f"only {veth_after_lockstep} packets left namespace B: "
                                          "the commands did not cross the veth")

        # Real time: converges like the local session (tests/integration/realtime_session.py).
        rc, err, out, s, stats, disc_r = session(tmp, "ext-realtime",
                                                 "paper-controllable-sat-realtime.yaml", 65, 8,
                                                 "realtime")
        check(rc == 0, f"real-time session: exit {rc}: {err[-2500:]}")
        plant = s["processes"]["plant"]["stats"]
        check(plant["cycles"] == 801, f"{plant['cycles']} plant cycles, want 801")
        # A 50 ms gap of commands (a host stall of this loaded 2-core VM) puts the plant in its
        # safe state; tracking must then come back: every entry is followed by a resumption.
        events = plant.get("safe_state_events", [])
        enters = sum(1 for e in events if e["event"] == "enter")
        resumes = sum(1 for e in events if e["event"] == "resume")
        check(enters == plant["safe_state_entries"] and resumes == enters,
              f"the plant stayed in its safe state: {events}")
        check(s["convergence_time_s"] is not None and s["convergence_time_s"] < 3.0,
              f"did not converge like the local session: {s['convergence_time_s']} (safe-state "
              f"events {events}, late commands {plant['late_commands']})")
        rt_latency = plant.get("loop_latency_us")
        rt_safe, rt_late = plant["safe_state_entries"], plant["late_commands"]

        # The controller killed: lost, as a dead local controller is.
        rc, err, out, s, stats, disc_k = session(tmp, "ext-killed",
                                                 "paper-controllable-sat-realtime.yaml", 66, 20,
                                                 "realtime", kill_controller_at=6.0)
        check(rc == 1, f"a lost external controller must fail the run: exit {rc}")
        faults = s["faults"]
        check(len(faults) == 1 and faults[0]["process"] == "controller" and
              faults[0]["exit_code"] == 4 and faults[0]["action"] == "ended-session",
              f"faults: {json.dumps(faults)[:1500]}")
        check("controller (kind external, wmr/health 'wmr-controller') was lost" in err and
              "no wmr/health from it" in faults[0]["external_detail"],
              f"the launcher did not say it was lost: {err[-1500:]} {faults[0]}")
        lost_after = faults[0]["session_time_s"]

        check(server.poll() is None, "the discovery server exited early")
        veth = (veth_tx(0), veth_tx(1))
    finally:
        if server is not None:
            stop_group(server)
        teardown()
    tx_after = host_tx()
    print(f"discovery through the server (controller start -> its health seen by the "
          f"launcher): {disc_l:.2f} s lockstep, {disc_r:.2f} s real time, {disc_k:.2f} s")
    print(f"lockstep: 501 cycles across the veth in {lockstep_wall:.2f} s of wall time from the "
          f"controller's health seen to the end (start-up and teardown included: "
          f"{1000 * lockstep_wall / 501:.2f} ms per cycle, an upper bound of one round trip "
          f"sensor -> controller -> command)")
    print(f"real time: {rt_safe} safe-state entries (each resumed), {rt_late} late commands of "
          f"801 cycles, loop latency {rt_latency}")
    print(f"controller SIGKILLed: the launcher ended the session at t={lost_after:.2f} s")
    print(f"veth tx packets: A {veth[0]}, B {veth[1]}; host interfaces tx_packets "
          f"before {tx_before}, after {tx_after}")
    check(tx_after == tx_before,
          f"packets left through a host interface: before {tx_before}, after {tx_after}")


if __name__ == "__main__":
    main(test)
