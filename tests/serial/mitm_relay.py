"""A man-in-the-middle pty relay between wmr-serial-bridge and wmr-board-sim, for fault
injection: flips bits at a given bit error rate, drops bytes, stops the link (both directions or
one), closes its bridge-facing pty, and follows the board emulator when it is killed and a new one
appears on the same pty link. It segments each direction at the original 0x00 delimiters and
counts, per direction, the frames it delivered intact (every byte of the frame and its closing
delimiter unchanged, and a delimiter delivered just before it), and decodes what it delivered as
a receiver would (`valid_delivered`; `escaped`: a delivered frame that passes every check but is
not one the sender sent), so a test can compare the receivers' accepted-frame counters with what
really arrived.

  mitm_relay.py --board PATH --link PATH [--ber 0] [--drop 0] [--seed 1] --stats PATH

Control: one command per line on stdin, applied when read and stamped in the stats (events):
  phase NAME           start a new phase: the stats keep each direction's counters per phase
  ber X | drop X       bit error rate / byte drop probability, both directions, from now on
  pause | resume       the link dead in both directions (every byte dropped) / alive again
  mute DIR | unmute DIR  the same for one direction, DIR = to_board or to_host
  close                close the bridge-facing pty (the bridge reads EIO) and remove the link
  open                 a new pty, the link pointed at it; bytes to the host flow again from the
                       first byte the bridge writes into it (nothing stale is queued for it)
The board side: when the emulator's pty hangs up (EIO, the emulator was killed) the relay drops
what the bridge sends and reopens --board as soon as the link there is a new one (a new symlink
inode: wmr-board-sim replaces it atomically), then resets its view of the board's receiver.
Runs until SIGTERM (or EOF on stdin is ignored); writes the stats JSON then. Times are
CLOCK_MONOTONIC (time.monotonic_ns), the clock of the bridge's and the emulator's stamps.
"""
import argparse
import collections
import fcntl
import json
import os
import random
import select
import signal
import sys
import time
import tty

COUNTERS = ("bytes", "frames", "intact_frames", "valid_delivered", "escaped", "flipped_bits",
            "dropped_bytes", "overflow_bytes")


def crc16(data):
    crc = 0xFFFF
    for b in data:
        crc ^= b << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) if crc & 0x8000 else crc << 1
            crc &= 0xFFFF
    return crc


def valid_frame(segment):
    """True if a delimited segment is a frame a receiver of protocol version 1 could accept
    (COBS well formed, CRC residue 0, version 1, length byte consistent)."""
    out, i = bytearray(), 0
    while i < len(segment):
        code = segment[i]
        if code == 0 or i + code > len(segment):
            return False
        out += segment[i + 1:i + code]
        i += code
        if code < 0xFF and i < len(segment):
            out.append(0)
    return (6 <= len(out) <= 24 and crc16(out) == 0 and out[0] == 1 and
            out[3] == len(out) - 6)


class Direction:
    def __init__(self, rng, ber, drop):
        self.rng, self.ber, self.drop = rng, ber, drop
        self.unit_intact = True   # no byte of the current unit damaged so far
        self.unit_len = 0         # non-zero bytes in the current unit
        self.start_ok = True      # the byte delivered before the unit's first byte was 0x00
        self.last_out = 0         # the last byte delivered (none yet counts as a delimiter)
        self.orig_seg = bytearray()
        self.out_seg = bytearray()
        self.recent = collections.deque(maxlen=512)  # original frames recently sent
        self.c = dict.fromkeys(COUNTERS, 0)

    def new_receiver(self):
        """A fresh receiver (a new board emulator): it has seen nothing of the current unit."""
        self.out_seg = bytearray()
        self.last_out = 0

    def process(self, data, dead):
        """The bytes to deliver for `data`; all of them are dropped if `dead`."""
        out = bytearray()
        c = self.c
        for b in data:
            c["bytes"] += 1
            o = b
            if dead or self.rng.random() < self.drop:
                o = None
                c["dropped_bytes"] += 1
            elif self.ber > 0:
                for bit in range(8):
                    if self.rng.random() < self.ber:
                        o ^= 1 << bit
                        c["flipped_bits"] += 1
            damaged = o != b
            if b != 0 and self.unit_len == 0:
                self.start_ok = self.last_out == 0
            if b != 0:
                self.orig_seg.append(b)
            else:
                if self.orig_seg:
                    self.recent.append(bytes(self.orig_seg))
                self.orig_seg = bytearray()
            if o is not None:
                out.append(o)
                self.last_out = o
                if o != 0:
                    self.out_seg.append(o)
                else:
                    if self.out_seg and valid_frame(self.out_seg):
                        c["valid_delivered"] += 1
                        if bytes(self.out_seg) not in self.recent:
                            c["escaped"] += 1  # a damaged frame that passes every check
                    self.out_seg = bytearray()
            if b != 0:
                self.unit_len += 1
                self.unit_intact = self.unit_intact and not damaged
                continue
            # An original delimiter ends the unit.
            if self.unit_len > 0:
                c["frames"] += 1
                if self.unit_intact and not damaged and self.start_ok:
                    c["intact_frames"] += 1
            self.unit_intact = True
            self.unit_len = 0
        return bytes(out)

    def snapshot(self):
        return dict(self.c)


def delta(now, before):
    return {k: now[k] - before[k] for k in COUNTERS}


class Relay:
    def __init__(self, a):
        self.a = a
        rng = random.Random(a.seed)
        self.dirs = {"to_board": Direction(rng, a.ber, a.drop),
                     "to_host": Direction(rng, a.ber, a.drop)}
        self.dead = {"to_board": False, "to_host": False}
        self.events = []
        self.phases = []
        self.board = self.board_ino = None
        self.master = self.slave = None
        self.host_waiting = False  # a new pty: nothing to the host before the bridge writes
        self.to_board_at_open = None
        self.open_board()
        self.open_link()
        self.start_phase("start")

    def event(self, name, **kw):
        self.events.append(dict(event=name, stamp_ns=time.monotonic_ns(), **kw))

    def start_phase(self, name):
        now = time.monotonic_ns()
        snap = {k: d.snapshot() for k, d in self.dirs.items()}
        if self.phases:
            self.phases[-1]["end_ns"] = now
            self.phases[-1]["_end"] = snap
        self.phases.append({"name": name, "start_ns": now, "end_ns": None,
                            "ber": self.dirs["to_host"].ber, "drop": self.dirs["to_host"].drop,
                            "_start": snap})

    # ---- the board side -------------------------------------------------------------------

    def open_board(self):
        try:
            ino = os.lstat(self.a.board).st_ino
            if ino == self.board_ino:
                return False  # still the dead emulator's link
            fd = os.open(self.a.board, os.O_RDWR | os.O_NOCTTY | os.O_NONBLOCK)
        except OSError:
            return False
        tty.setraw(fd)
        self.board, self.board_ino = fd, ino
        self.dirs["to_board"].new_receiver()
        self.to_board_at_open = self.dirs["to_board"].snapshot()
        self.event("board_open", target=os.readlink(self.a.board))
        return True

    def lose_board(self, why):
        os.close(self.board)
        self.board = None
        self.event("board_lost", why=why)

    # ---- the bridge side ------------------------------------------------------------------

    def open_link(self):
        self.master, self.slave = os.openpty()
        tty.setraw(self.slave)
        fl = fcntl.fcntl(self.master, fcntl.F_GETFL)
        fcntl.fcntl(self.master, fcntl.F_SETFL, fl | os.O_NONBLOCK)
        tmp = self.a.link + ".tmp"
        if os.path.lexists(tmp):
            os.unlink(tmp)
        os.symlink(os.ttyname(self.slave), tmp)
        os.rename(tmp, self.a.link)

    def close_link(self):
        if os.path.lexists(self.a.link):
            os.unlink(self.a.link)
        os.close(self.master)
        os.close(self.slave)
        self.master = self.slave = None

    # ---- traffic ---------------------------------------------------------------------------

    def write(self, fd, data, direction):
        if not data:
            return
        try:
            n = os.write(fd, data)
        except BlockingIOError:
            n = 0
        self.dirs[direction].c["overflow_bytes"] += len(data) - n

    def from_board(self, data):
        d = self.dirs["to_host"]
        dead = self.dead["to_host"] or self.master is None or self.host_waiting
        out = d.process(data, dead)
        if not dead:
            self.write(self.master, out, "to_host")

    def from_host(self, data):
        if self.host_waiting:
            self.host_waiting = False
            self.event("bridge_back")
        d = self.dirs["to_board"]
        dead = self.dead["to_board"] or self.board is None
        out = d.process(data, dead)
        if not dead:
            try:
                self.write(self.board, out, "to_board")
            except OSError:
                self.lose_board("write")

    def command(self, line):
        words = line.split()
        if not words:
            return
        cmd, args = words[0], words[1:]
        if cmd == "phase":
            self.start_phase(args[0])
        elif cmd in ("ber", "drop"):
            for d in self.dirs.values():
                setattr(d, cmd, float(args[0]))
        elif cmd in ("pause", "resume"):
            self.dead = dict.fromkeys(self.dead, cmd == "pause")
        elif cmd in ("mute", "unmute"):
            self.dead[args[0]] = cmd == "mute"
        elif cmd == "close" and self.master is not None:
            self.close_link()
        elif cmd == "open" and self.master is None:
            self.open_link()
            self.host_waiting = True
        else:
            self.event("bad_command", line=line)
            return
        self.event(cmd, args=args)

    def run(self):
        running = [True]
        signal.signal(signal.SIGTERM, lambda *_: running.__setitem__(0, False))
        stdin = sys.stdin.fileno()
        control, pending = True, b""
        while running[0]:
            fds = [fd for fd in (self.board, self.master) if fd is not None]
            if control:
                fds.append(stdin)
            try:
                ready, _, _ = select.select(fds, [], [], 0.02)
            except InterruptedError:
                continue
            if self.board is None:
                self.open_board()
            for fd in ready:
                if fd == stdin:
                    chunk = os.read(stdin, 4096)
                    if not chunk:
                        control = False  # EOF: no more commands
                    pending += chunk
                    while b"\n" in pending:
                        line, pending = pending.split(b"\n", 1)
                        self.command(line.decode())
                    continue
                if fd not in (self.board, self.master):
                    continue  # closed by an earlier command of this pass
                try:
                    data = os.read(fd, 4096)
                except BlockingIOError:
                    continue
                except OSError as e:
                    if fd == self.board:
                        self.lose_board(f"read: {e.strerror}")
                        continue
                    data = b""  # the bridge has the slave closed: nothing to read
                if fd == self.board:
                    if data:
                        self.from_board(data)
                    else:
                        self.lose_board("EOF")
                elif data:
                    self.from_host(data)
        self.start_phase("end")
        self.write_stats()

    def write_stats(self):
        phases = []
        for p in self.phases[:-1]:
            q = {k: v for k, v in p.items() if not k.startswith("_")}
            for k in self.dirs:
                q[k] = delta(p["_end"][k], p["_start"][k])
            phases.append(q)
        out = {k: d.snapshot() for k, d in self.dirs.items()}
        out["to_board_since_last_board_open"] = delta(self.dirs["to_board"].snapshot(),
                                                      self.to_board_at_open)
        out["phases"] = phases
        out["events"] = self.events
        with open(self.a.stats, "w") as f:
            json.dump(out, f, indent=2)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--board", required=True, help="the board emulator's pty link")
    ap.add_argument("--link", required=True, help="symlink to create for the bridge")
    ap.add_argument("--ber", type=float, default=0.0)
    ap.add_argument("--drop", type=float, default=0.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--stats", required=True)
    a = ap.parse_args()
    relay = Relay(a)
    if relay.board is None:
        sys.exit(f"mitm_relay: cannot open the board's pty {a.board}")
    relay.run()


if __name__ == "__main__":
    main()
