"""A man-in-the-middle pty relay between wmr-serial-bridge and wmr-board-sim, for fault
injection: flips bits at a given bit error rate, drops bytes, and stops the link entirely for a
while. It segments each direction at the original 0x00 delimiters and counts, per direction, the
frames it delivered intact (every byte of the frame and its closing delimiter unchanged, and
a delimiter delivered just before it), so a
test can compare the receivers' accepted-frame counters with what really arrived unharmed.

  mitm_relay.py --board PATH --link PATH --ber 3e-4 --drop 1e-4 --pause-at 8 --pause 1
                --seed 1 --stats PATH
Runs until SIGTERM; writes the stats JSON then. Times are CLOCK_MONOTONIC (time.monotonic_ns).
"""
import argparse
import collections
import json
import os
import random
import select
import signal
import time
import tty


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
        self.valid_delivered = self.escaped = 0
        self.frames = self.intact = self.flipped_bits = self.dropped = self.bytes = 0

    def process(self, data, paused):
        out = bytearray()
        for b in data:
            self.bytes += 1
            o = b
            if paused or self.rng.random() < self.drop:
                o = None
                self.dropped += 1
            else:
                for bit in range(8):
                    if self.rng.random() < self.ber:
                        o ^= 1 << bit
                        self.flipped_bits += 1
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
                        self.valid_delivered += 1
                        if bytes(self.out_seg) not in self.recent:
                            self.escaped += 1  # a damaged frame that passes every check
                    self.out_seg = bytearray()
            if b != 0:
                self.unit_len += 1
                self.unit_intact = self.unit_intact and not damaged
                continue
            # An original delimiter ends the unit.
            if self.unit_len > 0:
                self.frames += 1
                if self.unit_intact and not damaged and self.start_ok:
                    self.intact += 1
            self.unit_intact = True
            self.unit_len = 0
        return bytes(out)

    def stats(self):
        return {"bytes": self.bytes, "frames": self.frames, "intact_frames": self.intact,
                "valid_delivered": self.valid_delivered, "escaped": self.escaped,
                "flipped_bits": self.flipped_bits, "dropped_bytes": self.dropped}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--board", required=True, help="the board emulator's pty link")
    ap.add_argument("--link", required=True, help="symlink to create for the bridge")
    ap.add_argument("--ber", type=float, default=0.0)
    ap.add_argument("--drop", type=float, default=0.0)
    ap.add_argument("--pause-at", type=float, default=-1.0, help="seconds after start")
    ap.add_argument("--pause", type=float, default=0.0, help="seconds the link is dead")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--stats", required=True)
    a = ap.parse_args()

    board = os.open(a.board, os.O_RDWR | os.O_NOCTTY)
    tty.setraw(board)
    master, slave = os.openpty()
    tty.setraw(slave)
    tmp = a.link + ".tmp"
    if os.path.lexists(tmp):
        os.unlink(tmp)
    os.symlink(os.ttyname(slave), tmp)
    os.rename(tmp, a.link)

    rng = random.Random(a.seed)
    to_board = Direction(rng, a.ber, a.drop)
    to_host = Direction(rng, a.ber, a.drop)
    running = [True]
    signal.signal(signal.SIGTERM, lambda *_: running.__setitem__(0, False))
    start = time.monotonic_ns()
    pause_start = start + int(a.pause_at * 1e9) if a.pause_at >= 0 else None
    pause_end = pause_start + int(a.pause * 1e9) if pause_start is not None else None
    while running[0]:
        try:
            ready, _, _ = select.select([board, master], [], [], 0.05)
        except InterruptedError:
            continue
        now = time.monotonic_ns()
        paused = pause_start is not None and pause_start <= now < pause_end
        for fd in ready:
            try:
                data = os.read(fd, 4096)
            except OSError:
                running[0] = False
                break
            try:
                if fd == board:
                    os.write(master, to_host.process(data, paused))
                else:
                    os.write(board, to_board.process(data, paused))
            except OSError:  # the board emulator has gone: the run is over
                running[0] = False
                break
    with open(a.stats, "w") as f:
        json.dump({"to_board": to_board.stats(), "to_host": to_host.stats(),
                   "pause_start_ns": pause_start, "pause_end_ns": pause_end}, f, indent=2)


if __name__ == "__main__":
    main()
