"""Not one packet leaves loopback: a lockstep and a real-time session run inside a network
namespace of this test's own, whose only other interface is one end of a veth pair (the other end
in a second namespace, with an address on both sides, IPv6 off so the kernel itself sends
nothing). Whatever the processes sent to any address but 127.0.0.1 (multicast discovery, a
unicast peer, a broadcast) would leave through that veth: its tx_packets counter must not move,
exactly 0, not "no more than an idle window". The recording of the lockstep session must also be
complete, so the session really ran in there.

The check can fail: Cyclone DDS's ddsperf with its default configuration, run for 2 s in the same
kind of namespace, sent 7 packets through the veth (2026-12-17).

Needs root (ip netns); without it exits 77 (a skip for ctest), or fails under WMR_NO_SKIP=1.
"""
import json
import os
import subprocess
import sys

from wmrtest import SOURCE, binary, check, main, read_json, run

PID = os.getpid()
NS, PEER = f"wmrlo{PID % 10000}", f"wmrpeer{PID % 10000}"
VETH, VETH_PEER = f"wlo{PID % 10000}", f"wpe{PID % 10000}"


def sh(*args):
    return subprocess.run(list(args), check=True, capture_output=True, text=True)


def setup():
    sh("ip", "netns", "add", NS)
    sh("ip", "netns", "add", PEER)
    sh("ip", "link", "add", VETH, "type", "veth", "peer", "name", VETH_PEER)
    sh("ip", "link", "set", VETH, "netns", NS)
    sh("ip", "link", "set", VETH_PEER, "netns", PEER)
    for ns, dev, addr in ((NS, VETH, "10.203.0.1/24"), (PEER, VETH_PEER, "10.203.0.2/24")):
        # IPv6 off before the link is up: no router solicitation or DAD packet of the kernel's.
        sh("ip", "netns", "exec", ns, "sysctl", "-q", "-w", f"net.ipv6.conf.{dev}.disable_ipv6=1")
        sh("ip", "-n", ns, "addr", "add", addr, "dev", dev)
        sh("ip", "-n", ns, "link", "set", dev, "up")
        sh("ip", "-n", ns, "link", "set", "lo", "up")
    # A default route through the veth: a packet to any address but 127.0.0.1 has a way out.
    sh("ip", "-n", NS, "route", "add", "default", "via", "10.203.0.2")


def teardown():
    for ns in (NS, PEER):
        subprocess.run(["ip", "netns", "del", ns], capture_output=True)


def veth_tx():
    return int(sh("ip", "netns", "exec", NS, "cat",
                  f"/sys/class/net/{VETH}/statistics/tx_packets").stdout)


def session(tmp, name, extra):
    out = tmp / name
    r = run(["ip", "netns", "exec", NS, binary("wmr-hil"), "run",
             str(SOURCE / f"sessions/{name}.yaml"), "--out", str(out), "--domain", "217",
             "--quiet"] + extra, timeout=120)
    check(r.returncode == 0, f"{name} in the namespace: exit {r.returncode}: {r.stderr[-1500:]}")
    return out


def test(tmp):
    try:
        setup()
    except (subprocess.CalledProcessError, FileNotFoundError, PermissionError) as e:
        teardown()
        reason = (getattr(e, "stderr", "") or str(e)).strip()
        if os.environ.get("WMR_NO_SKIP") == "1":
            raise AssertionError(f"cannot create network namespaces (WMR_NO_SKIP=1): {reason}")
        print(f"SKIPPED: cannot create network namespaces / veth here: {reason}")
        sys.exit(77)
    try:
        before = veth_tx()
        check(before == 0, f"the veth sent {before} packets before any process ran")
        lockstep = session(tmp, "paper-controllable-sat-lockstep", ["--duration", "5"])
        after_lockstep = veth_tx()
        realtime = session(tmp, "paper-controllable-sat-realtime", ["--duration", "3"])
        after = veth_tx()
    finally:
        teardown()
    v = run(["node", str(SOURCE / "tests/mcap-js/verify.mjs"), "--seq",
             str(lockstep / "paper-controllable-sat-lockstep.mcap")], timeout=60)
    check(v.returncode == 0, f"verify.mjs: {v.stderr}")
    seqs = json.loads(v.stdout)["seq_per_topic"]
    check(seqs["wmr/sensor"]["distinct"] == 501, f"lockstep recording: {seqs['wmr/sensor']}")
    check(read_json(realtime / "summary.json")["dds"]["ground_truth_received"] > 200,
          "the real-time session did not run")
    print(f"veth tx packets: {before} before, {after_lockstep} after the lockstep session, "
          f"{after} after the real-time session")
    check(after_lockstep == 0 and after == 0,
          f"{after} packets left the namespace through the veth (lockstep: {after_lockstep})")


if __name__ == "__main__":
    main(test)
