"""The firmware tests' host side of the board link, written from PROTOCOL.md alone (stdlib
only: a CRC, COBS and the frame layout of its own, sharing no code with the C board half, the
C++ host half or the firmware), and the firmware in gpsim as a process."""
import os
import select
import struct
import subprocess
import sys
import termios
import time
import tty
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "serial"))
from serialtest import (POT_SCENARIO, SOURCE, TestFailure, binary, check, main,  # noqa: E402,F401
                        read_json, stop, wait_for_link)
from wmrtest import build_dir  # noqa: E402

HELLO, HELLO_ACK, SIM_SENSOR, BOARD_SETPOINT = 0x01, 0x02, 0x20, 0x21
HEARTBEAT, FAULT, ESTOP, SETPOINT = 0x30, 0x40, 0x41, 0x11
PAYLOAD = {0x01: 4, 0x02: 8, 0x10: 14, 0x11: 8, 0x20: 12, 0x21: 18, 0x30: 4, 0x40: 4, 0x41: 4}
ROLE_CONTROLLER = 2


def crc16(data, crc=0xFFFF):
    """CRC-16/CCITT-FALSE, bit by bit (poly 0x1021, init 0xFFFF, MSB first)."""
    for b in data:
        crc ^= b << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) & 0xFFFF if crc & 0x8000 else (crc << 1) & 0xFFFF
    return crc


def cobs_encode(data):
    out, block = bytearray(), bytearray()
    for b in data:
        if b == 0:
            out += bytes([len(block) + 1]) + block
            block = bytearray()
        else:
            block.append(b)
    return bytes(out + bytes([len(block) + 1]) + block)


def cobs_decode(data):
    out, i = bytearray(), 0
    while i < len(data):
        code = data[i]
        if code == 0 or i + code > len(data):
            raise ValueError("bad COBS")
        out += data[i + 1:i + code]
        i += code
        if i < len(data) and code != 0xFF:
            out.append(0)
    return bytes(out)


def frame(msg_id, seq, payload):
    raw = bytes([1, msg_id, seq & 0xFF, len(payload)]) + payload
    crc = crc16(raw)
    return b"\x00" + cobs_encode(raw + bytes([crc >> 8, crc & 0xFF])) + b"\x00"


def parse(raw):
    """A decoded frame -> (id, seq, payload), or None if any check of PROTOCOL.md fails."""
    if len(raw) < 6 or crc16(raw) != 0 or raw[0] != 1:
        return None
    if raw[1] not in PAYLOAD or raw[3] != PAYLOAD[raw[1]] or len(raw) != 6 + raw[3]:
        return None
    return raw[1], raw[2], raw[4:4 + raw[3]]


def sim_sensor(adc_linear, adc_rotary, wr, wl, torch, omega):
    return struct.pack("<HHhhHh", adc_linear, adc_rotary, wr, wl, torch, omega)


def board_setpoint(payload):
    """The 18-byte payload -> dict of its fields (PROTOCOL.md section 2)."""
    f = struct.unpack("<8hBB", payload)
    names = ("wheel_right", "wheel_left", "torch_rate", "s1", "s2", "e1", "e2", "e3")
    d = dict(zip(names, f[:8]))
    d["answers"], d["status"] = f[8], f[9]
    return d


class Port:
    """The bridge's end of the pty: raw, with a frame reader that counts what it rejects."""

    def __init__(self, path):
        self.fd = os.open(path, os.O_RDWR | os.O_NOCTTY | os.O_NONBLOCK)
        tty.setraw(self.fd)
        termios.tcflush(self.fd, termios.TCIOFLUSH)
        self.buf = bytearray()
        self.pending = []  # frames read but not yet returned by wait_for
        self.rejected = 0
        self.seq = 0

    def close(self):
        os.close(self.fd)

    def send(self, msg_id, payload):
        data = frame(msg_id, self.seq, payload)
        self.seq = (self.seq + 1) & 0xFF
        os.write(self.fd, data)
        return (self.seq - 1) & 0xFF

    def send_raw(self, data):
        os.write(self.fd, data)

    def frames(self, timeout):
        """Frames (id, seq, payload) received within `timeout` s."""
        out = []
        deadline = time.monotonic() + timeout
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                return out
            r, _, _ = select.select([self.fd], [], [], left)
            if r:
                try:
                    self.buf += os.read(self.fd, 4096)
                except BlockingIOError:
                    pass
            while 0 in self.buf:
                i = self.buf.index(0)
                chunk, self.buf = bytes(self.buf[:i]), self.buf[i + 1:]
                if not chunk:
                    continue
                try:
                    f = parse(cobs_decode(chunk))
                except ValueError:
                    f = None
                if f is None:
                    self.rejected += 1
                else:
                    out.append(f)

    def frames_until_one(self, timeout):
        """Reads until at least one frame arrived (or timeout): the frames read."""
        deadline = time.monotonic() + timeout
        out = []
        while not out:
            left = deadline - time.monotonic()
            if left <= 0:
                break
            out = self.frames(min(left, 0.002)) if self.buf else self._read_some(left)
        return out

    def _read_some(self, timeout):
        r, _, _ = select.select([self.fd], [], [], timeout)
        if not r:
            return []
        return self.frames(0.0005)

    def wait_for(self, msg_id, timeout, pred=lambda f: True):
        """The first frame of id `msg_id` (and pred) within timeout, and every frame before it."""
        seen = []
        deadline = time.monotonic() + timeout
        while True:
            while self.pending:
                f = self.pending.pop(0)
                seen.append(f)
                if f[0] == msg_id and pred(f):
                    return f, seen
            left = deadline - time.monotonic()
            if left <= 0:
                return None, seen
            self.pending += self.frames_until_one(left)

    def handshake(self, nonce=0x1234, role=ROLE_CONTROLLER, period=10, timeout=2.0):
        self.seq = 0
        self.send(HELLO, struct.pack("<BBH", role, period, nonce))
        ack, _ = self.wait_for(HELLO_ACK, timeout,
                               lambda f: struct.unpack("<BBHHBB", f[2])[3] == nonce)
        check(ack is not None, "no HELLO_ACK within %.1f s" % timeout)
        return struct.unpack("<BBHHBB", ack[2]), ack[1]


def binary_in(sub, name):
    p = build_dir() / sub / name
    if not p.exists():
        raise TestFailure(f"{p} not found (build it)")
    return str(p)


def gpsim_tools():
    """(gpsim, the generated script) or a skip (exit 77; a failure under WMR_NO_SKIP=1)."""
    script = build_dir() / "firmware" / "wmr_board.stc"
    gpsim = None
    for d in os.environ.get("PATH", "").split(":"):
        if d and os.access(os.path.join(d, "gpsim"), os.X_OK):
            gpsim = os.path.join(d, "gpsim")
            break
    missing = [n for n, ok in (("gpsim", gpsim), (str(script), script.exists())) if not ok]
    if missing:
        reason = "not found: " + ", ".join(missing) + " (apt-get install gputils gpsim gpsim-dev)"
        if os.environ.get("WMR_NO_SKIP") == "1":
            raise TestFailure(reason + " and WMR_NO_SKIP=1")
        print("SKIP:", reason)
        sys.exit(77)
    return gpsim, script


class Firmware:
    """The firmware in gpsim behind a pty at `link` (real time unless pacing='free')."""

    def __init__(self, tmp, name="board", pacing="realtime"):
        gpsim, script = gpsim_tools()
        self.link = str(tmp / f"{name}.pty")
        self.control = str(tmp / f"{name}.ctl")
        self.stats = str(tmp / f"{name}.json")
        self.log = open(tmp / f"{name}.log", "w")
        env = dict(os.environ, WMR_GPSIM_LINK=self.link, WMR_GPSIM_CONTROL=self.control,
                   WMR_GPSIM_STATS=self.stats, WMR_GPSIM_PACING=pacing)
        self.proc = subprocess.Popen([gpsim, "-i", "-c", str(script)], stdin=subprocess.DEVNULL,
                                     stdout=self.log, stderr=subprocess.STDOUT, env=env)
        wait_for_link(self.link, 10)

    def command(self, line):
        with open(self.control, "w") as f:
            f.write(line + "\n")

    def read_stats(self, timeout=3.0):
        """Asks for the statistics and returns them (the file rewritten after the request)."""
        before = os.stat(self.stats).st_mtime_ns if os.path.exists(self.stats) else 0
        self.command("stats")
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if os.path.exists(self.stats) and os.stat(self.stats).st_mtime_ns != before:
                return read_json(self.stats)
            time.sleep(0.02)
        raise TestFailure("gpsim did not write its statistics")

    def quit(self, timeout=5):
        if self.proc.poll() is None:
            self.command("quit")
            try:
                self.proc.wait(timeout)
            except subprocess.TimeoutExpired:
                stop(self.proc)
        self.log.close()
        return self.proc.returncode

    def kill(self):
        self.proc.kill()
        self.proc.wait()
        self.log.close()
