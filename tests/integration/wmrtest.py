"""Helpers for the cross-process tests: start wmr-hil processes, read their outputs.

Every process these tests start uses the shipped loopback-only profiles (the default); each
test uses its own DDS domain so tests can run side by side.
"""
import ctypes
import json
import os
import signal
import socket
import struct
import subprocess
import sys
import threading
import time
from pathlib import Path

SOURCE = Path(__file__).resolve().parents[2]


class TestFailure(Exception):
    pass


def check(condition, message):
    if not condition:
        raise TestFailure(message)


def build_dir():
    return Path(os.environ.get("WMR_BUILD_DIR", SOURCE / "build"))


def binary(name):
    b = build_dir()
    for sub in ("plant_server", "controller", "sim", "launcher", "recorder", "serial_bridge",
                "tests", "latency"):
        p = b / sub / name
        if p.exists():
            return str(p)
    raise TestFailure(f"{name} not found under {b}")


def non_loopback_tx_packets():
    """Sum of tx_packets over every interface but lo."""
    total = 0
    for iface in Path("/sys/class/net").iterdir():
        if iface.name == "lo":
            continue
        try:
            total += int((iface / "statistics" / "tx_packets").read_text())
        except OSError:
            pass
    return total


def children(pid):
    """The child pids of `pid` (every thread's)."""
    out = []
    for task in os.listdir(f"/proc/{pid}/task"):
        with open(f"/proc/{pid}/task/{task}/children") as f:
            out += [int(c) for c in f.read().split()]
    return out


def comm(pid):
    try:
        with open(f"/proc/{pid}/comm") as f:
            return f.read().strip()
    except OSError:
        return ""


def make_pki(out, components=None):
    """A session PKI made by scripts/make-pki.sh into `out` (a test's temporary folder)."""
    args = ["bash", str(SOURCE / "scripts/make-pki.sh"), str(out)]
    if components:
        args += ["--components", ",".join(components)]
    r = run(args, timeout=120)
    check(r.returncode == 0, f"make-pki.sh failed ({r.returncode}): {r.stderr}")
    return Path(out)


def udp_ports(pid):
    """The local ports of the UDP sockets process `pid` holds now."""
    inodes = set()
    try:
        for fd in os.listdir(f"/proc/{pid}/fd"):
            try:
                link = os.readlink(f"/proc/{pid}/fd/{fd}")
            except OSError:
                continue
            if link.startswith("socket:["):
                inodes.add(link[8:-1])
    except OSError:
        return set()
    ports = set()
    with open("/proc/net/udp") as f:
        for line in f.readlines()[1:]:
            fields = line.split()
            if fields[9] in inodes:
                ports.add(int(fields[1].split(":")[1], 16))
    return ports


def domain_ports(domain):
    """The RTPS port range of a DDS domain (7400 + 250 * domain, 250 ports)."""
    base = 7400 + 250 * domain
    return range(base, min(base + 250, 65536))


_SO_ATTACH_FILTER = 26
_SO_RCVBUFFORCE = 33


def _udp_port_filter(lo, hi):
    """A classic BPF program (struct sock_fprog) that passes the IPv4 UDP frames received on an
    Ethernet-framed link (PACKET_HOST) whose destination port is in [lo, hi], unfragmented."""
    prog = [
        (0x20, 0, 0, 0xFFFFF004),     # ld pkttype
        (0x15, 0, 10, 0),             # jeq PACKET_HOST, else drop
        (0x28, 0, 0, 12),             # ldh [12]: ethertype
        (0x15, 0, 8, 0x0800),         # jeq IPv4, else drop
        (0x30, 0, 0, 23),             # ldb [23]: protocol
        (0x15, 0, 6, 17),             # jeq UDP, else drop
        (0x28, 0, 0, 20),             # ldh [20]: flags, fragment offset
        (0x45, 4, 0, 0x1FFF),         # jset fragment offset: drop
        (0xB1, 0, 0, 14),             # ldx 4 * ([14] & 0xf): IP header length
        (0x48, 0, 0, 16),             # ldh [x + 16]: destination port
        (0x35, 0, 1, lo),             # jge lo, else drop
        (0x25, 0, 1, hi),             # jgt hi: drop, else pass
        (0x06, 0, 0, 0),              # drop
        (0x06, 0, 0, 0x40000),        # pass the whole frame
    ]
    code = b"".join(struct.pack("HBBI", c, jt, jf, k) for c, jt, jf, k in prog)
    buf = ctypes.create_string_buffer(code)  # the kernel copies the program when attached
    return struct.pack("HL", len(prog), ctypes.addressof(buf)), buf


class LoopbackCapture:
    """Every IPv4 UDP datagram on lo to a port in `ports`, as (time, src port, dst port, payload):
    a raw AF_PACKET socket (root), each packet taken once (as received by the host)."""

    def __init__(self, ports):
        self.ports = ports
        self.packets = []
        self.lock = threading.Lock()
        self._stop = threading.Event()
        self._sock = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.htons(0x0003))
        # The kernel keeps only what the test may want (a socket filter on the port range), in a
        # large buffer: under load a Python reader of every lo packet dropped RTPS datagrams the
        # positive controls count, and cost the session CPU.
        fprog, self._filter = _udp_port_filter(min(ports, default=1), max(ports, default=0))
        self._sock.setsockopt(socket.SOL_SOCKET, _SO_ATTACH_FILTER, fprog)
        self._sock.setsockopt(socket.SOL_SOCKET, _SO_RCVBUFFORCE, 64 << 20)
        self._sock.bind(("lo", 0))
        self._sock.settimeout(0.2)
        self._thread = threading.Thread(target=self._loop, daemon=True)
        self._thread.start()

    def _loop(self):
        while not self._stop.is_set():
            try:
                frame, addr = self._sock.recvfrom(70000)
            except socket.timeout:
                continue
            if addr[2] != socket.PACKET_HOST or len(frame) < 14 + 20 + 8:
                continue
            if struct.unpack("!H", frame[12:14])[0] != 0x0800:
                continue
            ip = frame[14:]
            ihl = (ip[0] & 0x0F) * 4
            if ip[9] != 17:
                continue
            src, dst = struct.unpack("!HH", ip[ihl:ihl + 4])
            if dst in self.ports:
                with self.lock:
                    self.packets.append((time.monotonic(), src, dst, bytes(ip[ihl + 8:])))

    def snapshot(self):
        with self.lock:
            return list(self.packets)

    def stop(self):
        if self._stop.is_set():
            return
        self._stop.set()
        self._thread.join()
        self._sock.close()


def check_same_samples(sim_csv, dds_csv, rows):
    """The session's samples.csv is wmr-sim's byte for byte, `rows` rows; else the first
    differing line of each."""
    a, b = Path(sim_csv).read_bytes(), Path(dds_csv).read_bytes()
    n = a.count(b"\n") - 1
    check(n == rows, f"wmr-sim wrote {n} rows, want {rows}")
    if a != b:
        la, lb = a.decode().splitlines(), b.decode().splitlines()
        first = next((i for i, (x, y) in enumerate(zip(la, lb)) if x != y), min(len(la), len(lb)))
        raise TestFailure(f"samples differ from line {first + 1}:\n sim {la[first] if first < len(la) else '<end>'}"
                          f"\n dds {lb[first] if first < len(lb) else '<end>'}")


CYCLIC_TOPICS = ("wmr/sensor", "wmr/command", "wmr/ground_truth", "wmr/controller_state")


def check_recording_complete(mcap, samples):
    """The recording, read by @mcap/core (tests/mcap-js/verify.mjs --seq), holds each seq
    0..samples-1 of every cyclic topic exactly once. Returns verify.mjs's report."""
    v = run(["node", str(SOURCE / "tests/mcap-js/verify.mjs"), "--seq", str(mcap)], timeout=120)
    check(v.returncode == 0, f"verify.mjs failed: {v.stderr}")
    info = json.loads(v.stdout)
    for topic in CYCLIC_TOPICS:
        s = info["seq_per_topic"][topic]
        got = {k: s[k] for k in ("messages", "distinct", "min", "max", "duplicates")}
        check(got == {"messages": samples, "distinct": samples, "min": 0, "max": samples - 1,
                      "duplicates": 0}, f"{topic} in the recording: {s}")
    return info


def run(args, timeout, **kw):
    return subprocess.run(args, capture_output=True, text=True, timeout=timeout, **kw)


def read_json(path):
    with open(path) as f:
        return json.load(f)


def main(test):
    """Runs test(tmpdir) and prints a closing line ctest's log shows."""
    import tempfile
    with tempfile.TemporaryDirectory(prefix="wmr-it-") as tmp:
        try:
            test(Path(tmp))
        except TestFailure as e:
            print(f"FAIL: {e}")
            print("0 passed, 1 failed")
            sys.exit(1)
    print("1 passed, 0 failed")
