#!/usr/bin/env python3
"""wmr-latency across two network namespaces joined by a veth pair (10.200.0.1/24 and
10.200.0.2/24, inside the namespaces only), with profiles derived from config/dds/loopback.xml
and restricted to the veth addresses. The echo runs in one namespace (`wmr-latency echo`), the
ping in the other (`--external-echo`). Everything is created here and torn down at the end. If
`ip netns` is not permitted (or the fastdds CLI is missing), prints SKIPPED with the reason and
exits 77, which ctest shows as a skip (SKIP_RETURN_CODE), never as a pass; with WMR_NO_SKIP=1 (set
by scripts/test.sh, where install-deps.sh installed everything) a skip is a failure instead.

Three runs: unicast discovery (initial peer = the other side's address); the same through a
Fast DDS Discovery Server (`fastdds discovery -i 0 -l <B's address>`, started in namespace B,
both sides CLIENTs with no initial peer); and data sharing with both processes inside
namespace A, whose counters then hold that run's traffic alone."""

import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile

EXE = os.environ.get("WMR_LATENCY", "wmr-latency")
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PID = os.getpid()
NS = ["wmrlat%da" % PID, "wmrlat%db" % PID]
VETH = ["wl%da" % (PID % 100000), "wl%db" % (PID % 100000)]
ADDR = ["10.200.0.1", "10.200.0.2"]


def ip(*args, check=True):
    return subprocess.run(["ip", *args], capture_output=True, text=True, check=check, timeout=10)


def fail(msg):
    print("FAILED: " + msg)
    sys.exit(1)


def profile_for(own, peer):
    """loopback.xml with every 127.0.0.1 replaced by this side's veth address, except the
    initial peer, which is the other side's."""
    with open(os.path.join(ROOT, "config", "dds", "loopback.xml")) as f:
        xml = f.read()
    head, sep, rest = xml.partition("<initialPeersList>")
    peers, sep2, tail = rest.partition("</initialPeersList>")
    if not sep or not sep2:
        fail("loopback.xml has no initialPeersList")
    head = head.replace("127.0.0.1", own)
    tail = tail.replace("127.0.0.1", own)
    peers = peers.replace("127.0.0.1", peer)
    out = head + sep + peers + sep2 + tail
    if "127.0.0.1" in re.sub(r"<!--.*?-->", "", out, flags=re.S):
        fail("a loopback address is left in the derived profile")
    return out


def setup():
    ip("netns", "add", NS[0])
    ip("netns", "add", NS[1])
    ip("link", "add", VETH[0], "type", "veth", "peer", "name", VETH[1])
    for i in range(2):
        ip("link", "set", VETH[i], "netns", NS[i])
        ip("-n", NS[i], "addr", "add", ADDR[i] + "/24", "dev", VETH[i])
        ip("-n", NS[i], "link", "set", VETH[i], "up")
        # lo too: a process sending to its own namespace's address (the Discovery Server's
        # clients in B, data sharing in A) goes through lo, which a new namespace has down.
        ip("-n", NS[i], "link", "set", "lo", "up")


def teardown():
    for ns in NS:
        ip("netns", "del", ns, check=False)  # deleting a namespace deletes its veth end


def datasharing_isolated(tmp, domain):
    """The data-sharing configuration with both processes inside namespace A, whose only
    traffic is then theirs: /proc/net/snmp there counts the UDP datagrams of this run alone.
    Data sharing carries the samples, so far fewer datagrams than the 2 per round trip UDP
    needs, and fewer loopback bytes than one 1 KiB sample per round trip, must be counted."""
    out = os.path.join(tmp, "ds.json")
    count = 1000
    cmd = ["ip", "netns", "exec", NS[0], EXE, "--transport", "datasharing", "--payload", "1k",
           "--reliability", "best_effort", "--count", str(count), "--warmup", "50",
           "--domain", str(domain), "--json", out, "--log-level", "warn"]
    print("$ " + " ".join(cmd), flush=True)
    proc = subprocess.run(cmd, timeout=40, capture_output=True, text=True)
    print(proc.stdout)
    if proc.returncode != 0:
        print(proc.stderr)
        fail("datasharing run exited with %d" % proc.returncode)
    with open(out) as f:
        (e,) = json.load(f)["configurations"]
    s, ds, net = e["samples"], e["datasharing"], e["net"]["measurement"]
    if s["received"] != count:
        fail("datasharing: %s" % s)
    if ds["ping_direction"] is not True or ds["reply_direction"] is not True:
        fail("datasharing: Fast DDS did not map the writers' pools: %s" % ds)
    # Over the measured round trips UDP would need >= 2 datagrams and >= 2 KiB each; left are
    # liveliness and discovery announcements.
    if net["udp_out_datagrams"] >= count // 2 or net["loopback_tx_bytes"] >= count * 1024:
        fail("datasharing: samples went over UDP: %s" % net)
    print("PASSED: datasharing in %s: %d round trips, %d UDP datagrams and %d loopback bytes "
          "while measuring"
          % (NS[0], s["received"], net["udp_out_datagrams"], net["loopback_tx_bytes"]))


def tx_packets(i):
    out = ip("-n", NS[i], "-s", "-j", "link", "show", VETH[i]).stdout
    return json.loads(out)[0]["stats64"]["tx"]["packets"]


# The server of `fastdds discovery -i 0`: its GUID prefix is fixed by the id (44.53.<id>.5f...).
DS_PREFIX = "44.53.00.5f.45.50.52.4f.53.49.4d.41"
DS_PORT = 11811


def client_profile_for(own, server):
    """The veth profile of `own` as a Discovery Server CLIENT of `server`:DS_PORT: no initial
    peers (the only way to find the other side is through the server), the same UDPv4-only
    transport, the discovery and user locators pinned to the veth address.

    Without the transport's interfaceWhiteList: with it, Fast DDS 2.9.1 clients never matched
    through the server (measured here: 20 s without a match, the same profile minus the
    whitelist matches in ~1 s). Inside these namespaces the sockets then bind 0.0.0.0 of a
    namespace that holds only lo and its veth end, whose peer is the other namespace: still
    nothing can leave the machine."""
    xml = profile_for(own, own)
    head, sep, rest = xml.partition("<initialPeersList>")
    _, sep2, tail = rest.partition("</initialPeersList>")
    if not sep or not sep2:
        fail("derived profile has no initialPeersList")
    xml = head.rstrip() + tail
    xml, n = re.subn(r"<interfaceWhiteList>.*?</interfaceWhiteList>", "", xml, flags=re.S)
    if n != 1:
        fail("derived profile: want one interfaceWhiteList, found %d" % n)
    client = ("<discovery_config><discoveryProtocol>CLIENT</discoveryProtocol>"
              "<discoveryServersList><RemoteServer prefix=\"%s\">"
              "<metatrafficUnicastLocatorList><locator><udpv4><address>%s</address>"
              "<port>%d</port></udpv4></locator></metatrafficUnicastLocatorList>"
              "</RemoteServer></discoveryServersList></discovery_config>"
              % (DS_PREFIX, server, DS_PORT))
    if xml.count("<builtin>") != 1:
        fail("derived profile: want one <builtin>")
    return xml.replace("<builtin>", "<builtin>" + client)


def run_pair(tmp, files, domain, label):
    """The echo in namespace B, the ping (--external-echo) in A, RELIABLE, 1000 round trips."""
    echo_json = os.path.join(tmp, "echo-%s.json" % label)
    out = os.path.join(tmp, "run-%s.json" % label)
    common = ["--reliability", "reliable", "--domain", str(domain), "--log-level", "warn"]
    echo = subprocess.Popen(["ip", "netns", "exec", NS[1], EXE, "echo", "--profiles", files[1],
                             "--out", echo_json, "--max-seconds", "50", *common])
    try:
        tx_before = tx_packets(0)
        cmd = ["ip", "netns", "exec", NS[0], EXE, "--external-echo", "--profiles", files[0],
               "--count", "1000", "--warmup", "50", "--json", out, *common]
        print("$ " + " ".join(cmd), flush=True)
        proc = subprocess.run(cmd, timeout=45, capture_output=True, text=True)
        print(proc.stdout)
        if proc.returncode != 0:
            print(proc.stderr)
            fail("%s: wmr-latency exited with %d" % (label, proc.returncode))
        tx_after = tx_packets(0)
        echo.send_signal(signal.SIGTERM)
        echo.wait(timeout=10)
    finally:
        if echo.poll() is None:
            echo.kill()
            echo.wait()
    with open(out) as f:
        (e,) = json.load(f)["configurations"]
    with open(echo_json) as f:
        echoed = json.load(f)["echoed"]
    s, r = e["samples"], e["rtt_us"]
    if s["received"] != 1000 or s["lost"] != 0:
        fail("%s: RELIABLE across the veth: %s" % (label, s))
    if not 0 < r["min"] <= r["p50"] <= r["p99"] <= r["max"]:
        fail("%s: percentiles out of order: %s" % (label, r))
    if echoed < 1000:
        fail("%s: the echo answered %d pings" % (label, echoed))
    # Every round trip crossed the veth: at least one datagram out of namespace A each.
    if tx_after - tx_before < 1000:
        fail("%s: only %d packets left %s: traffic did not take the veth" %
             (label, tx_after - tx_before, VETH[0]))
    print("PASSED (%s): %d round trips across %s <-> %s, p50 %.1f us, %d packets on the veth"
          % (label, s["received"], ADDR[0], ADDR[1], r["p50"], tx_after - tx_before))


def discovery_server_pair(tmp, domain):
    """The same run, discovered through a Fast DDS Discovery Server (`fastdds discovery`) in
    namespace B on its veth address; both sides are its clients. Reported SKIPPED, with the
    reason, if the fastdds CLI (Debian package fastdds-tools) is missing."""
    fastdds = shutil.which("fastdds")
    if fastdds is None:
        skip("`fastdds` not found (Debian package fastdds-tools): the discovery-server run "
             "cannot be made")
    files = []
    for i in range(2):
        path = os.path.join(tmp, "client%d.xml" % i)
        with open(path, "w") as f:
            f.write(client_profile_for(ADDR[i], ADDR[1]))
        files.append(path)
    cmd = ["ip", "netns", "exec", NS[1], fastdds, "discovery", "-i", "0", "-l", ADDR[1], "-p",
           str(DS_PORT)]
    print("$ " + " ".join(cmd), flush=True)
    # Its own process group: the CLI is a Python wrapper that runs the server as its child.
    server = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                              start_new_session=True)
    try:
        run_pair(tmp, files, domain, "discovery server")
        if server.poll() is not None:
            fail("the discovery server exited early: %s" % server.stdout.read())
    finally:
        stop_group(server)
    # The control: the same two clients without the server must not find each other, so the
    # run above was discovered through it (not by some fallback to multicast or peers).
    echo = subprocess.Popen(["ip", "netns", "exec", NS[1], EXE, "echo", "--profiles", files[1],
                             "--max-seconds", "5", "--domain", str(domain), "--log-level",
                             "error"])
    try:
        proc = subprocess.run(["ip", "netns", "exec", NS[0], EXE, "ping", "--profiles", files[0],
                               "--count", "10", "--startup-timeout", "1.5", "--domain",
                               str(domain), "--log-level", "error"],
                              timeout=20, capture_output=True, text=True)
    finally:
        echo.send_signal(signal.SIGTERM)
        echo.wait(timeout=10)
    if proc.returncode != 3:
        fail("without the discovery server the clients still matched (exit %d)"
             % proc.returncode)
    print("PASSED (discovery server control): without the server no match within 1.5 s")


def stop_group(proc):
    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGTERM)
        try:
            proc.wait(timeout=5)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()


SKIP = 77  # ctest SKIP_RETURN_CODE (latency/CMakeLists.txt)


def skip(reason):
    """A check that cannot run here: a skip for ctest, or a failure where nothing may skip."""
    if os.environ.get("WMR_NO_SKIP") == "1":
        print("FAILED (WMR_NO_SKIP=1, nothing may skip): " + reason)
        sys.exit(1)
    print("SKIPPED: " + reason)
    sys.exit(SKIP)


def main():
    try:
        setup()
    except (subprocess.CalledProcessError, FileNotFoundError, PermissionError) as e:
        reason = getattr(e, "stderr", "") or str(e)
        teardown()
        skip("cannot create network namespaces / veth here: %s" % reason.strip())
    try:
        domain = 210 + PID % 20
        with tempfile.TemporaryDirectory(prefix="wmr-latency-netns.") as tmp:
            files = []
            for i in range(2):
                path = os.path.join(tmp, "veth%d.xml" % i)
                with open(path, "w") as f:
                    f.write(profile_for(ADDR[i], ADDR[1 - i]))
                files.append(path)
            run_pair(tmp, files, domain, "unicast discovery")
            discovery_server_pair(tmp, domain)
            datasharing_isolated(tmp, domain)
        return 0
    finally:
        teardown()


if __name__ == "__main__":
    sys.exit(main())
