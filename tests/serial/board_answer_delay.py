"""wmr-board-sim --answer-delay-us (the real board's wire and work time, for experiments such as
bench/firmware_e2_trace.py delayed:US): with a 30 ms delay, three periods, every SIM_SENSOR is
still answered exactly once, in order, with the same BOARD_SETPOINT as without the delay, and no
answer leaves before its SIM_SENSOR's delay has passed (a lower bound: the board holds the
answer; nothing here bounds how late it may come). The host side is the firmware tests'
PROTOCOL.md-only one (tests/firmware/fwlink.py); no DDS."""
import os
import select
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "firmware"))
from fwlink import (BOARD_SETPOINT, POT_SCENARIO, SIM_SENSOR, Port, binary,  # noqa: E402
                    board_setpoint, check, cobs_decode, main, parse, sim_sensor, stop,
                    wait_for_link)

DELAY_S = 0.030
INPUTS = [sim_sensor(500 + i, 520 - i, 100 * i, -50 * i, 1500 + i, 3 * i) for i in range(20)]


def answers(tmp, delay_us):
    link = tmp / f"board{delay_us}"
    board = subprocess.Popen([binary("wmr-board-sim"), "--role", "controller", "--pty-link",
                              str(link), "--scenario", POT_SCENARIO, "--answer-delay-us",
                              str(delay_us)], stdout=subprocess.DEVNULL,
                             stderr=open(tmp / f"board{delay_us}.log", "w"))
    try:
        wait_for_link(str(link))
        port = Port(str(link))
        port.handshake()
        sent, got, buf = {}, {}, bytearray()

        def read_until(until):
            # Each read stamped as it returns, so an answer is never taken for later than it came.
            nonlocal buf
            while (left := until - time.monotonic()) > 0:
                r, _, _ = select.select([port.fd], [], [], left)
                if not r:
                    continue
                try:
                    buf += os.read(port.fd, 4096)
                except BlockingIOError:
                    continue
                stamp = time.monotonic()
                while 0 in buf:
                    i = buf.index(0)
                    chunk, buf = bytes(buf[:i]), buf[i + 1:]
                    f = parse(cobs_decode(chunk)) if chunk else None
                    if f is not None and f[0] == BOARD_SETPOINT:
                        got.setdefault(board_setpoint(f[2])["answers"], []).append((stamp, f))

        t_next = time.monotonic()
        for payload in INPUTS:  # one SIM_SENSOR per 10 ms period, as the bridge sends them
            t_next += 0.010
            read_until(t_next)
            before = time.monotonic()  # before the write: the board cannot have read it earlier
            sent[port.send(SIM_SENSOR, payload)] = before
        deadline = time.monotonic() + 1.0
        while time.monotonic() < deadline and len(got) < len(INPUTS):
            read_until(time.monotonic() + 0.01)
        port.close()
    finally:
        code = stop(board)[0]
    check(code == 0, f"wmr-board-sim exit code {code}")
    return sent, got


def test(tmp):
    sent0, got0 = answers(tmp, 0)
    sent, got = answers(tmp, int(DELAY_S * 1e6))
    check(sorted(got) == sorted(sent) and all(len(v) == 1 for v in got.values()),
          f"answers with the delay: {sorted((k, len(v)) for k, v in got.items())} for the "
          f"SIM_SENSOR seqs {sorted(sent)}")
    order = [board_setpoint(v[0][1][2])["answers"] for v in sorted(got.values())]
    check(order == sorted(sent), f"answers out of order: {order}")
    early = [(s, round((got[s][0][0] - sent[s]) * 1e3, 2)) for s in sent
             if got[s][0][0] - sent[s] < DELAY_S]
    check(not early, f"answers before their {DELAY_S * 1e3:.0f} ms: {early}")
    # The same law on the same inputs: the delay changes when, not what (the frame seq may differ).
    same = [s for s in sent if s in got0 and got0[s][0][1][2] == got[s][0][1][2]]
    check(len(same) == len(INPUTS), f"{len(INPUTS) - len(same)} answers differ from the run "
          f"without the delay")
    lat = sorted(got[s][0][0] - sent[s] for s in sent)
    print(f"{len(INPUTS)} SIM_SENSORs answered once each, in order; with {DELAY_S * 1e3:.0f} ms "
          f"of delay the answers came {lat[0] * 1e3:.2f}-{lat[-1] * 1e3:.2f} ms after their "
          f"SIM_SENSOR (without: "
          f"{min(got0[s][0][0] - sent0[s] for s in sent0 if s in got0) * 1e3:.2f} ms at least)")


if __name__ == "__main__":
    main(test)
