"""The firmware's link and session in gpsim, driven by the test's own host (PROTOCOL.md, stdlib):

- before HELLO: HEARTBEAT every 10 board cycles exactly (their cycle fields), status safe, not
  handshaken; a SIM_SENSOR is not answered; the drive-enable pin RD0 low;
- HELLO: robot role refused (result 1, role 0), period 20 ms refused (result 2), the controller
  role accepted (result 0, role 2, the nonce echoed, board id 1, firmware 0x10, capabilities
  0x7A, seq restarting at 0); every BOARD_SETPOINT answers its SIM_SENSOR's seq with status
  handshaken | controller | enabled | link ok, its own seq +1 per frame; RD0 high;
- link loss: SIM_SENSOR stops -> exactly one FAULT reason 2 (link timeout) whose cycle is 5 board
  cycles (4 if the tick fell between the last SIM_SENSOR and the HEARTBEAT that dated it) after
  the last SIM_SENSOR, then HEARTBEATs with status safe and link not ok, RD0 low; SIM_SENSOR again
  -> answered, RD0 high;
- bad input: a SIM_SENSOR with a flipped payload byte (CRC), one with an A/D count > 1023 (range),
  a frame of an unknown id, a runt: none answered, the next HEARTBEAT has faults bit 6 (receive
  errors), the one after not; a valid SIM_SENSOR right after the
  garbage is answered (resynchronised at the delimiter);
- ESTOP: latched (SIM_SENSOR not answered, HEARTBEAT faults bit 7, status safe, RD0 low) until a
  new HELLO, after which SIM_SENSOR is answered again."""
import struct
import time

from fwlink import (BOARD_SETPOINT, ESTOP, FAULT, HEARTBEAT, HELLO, HELLO_ACK, SIM_SENSOR,
                    Firmware, Port, check, cobs_encode, crc16, frame, main, sim_sensor)

SENSOR = sim_sensor(600, 480, 300, 300, 20000, 0)
ST_ENABLED, ST_SAFE, ST_LINK_OK, ST_CTRL, ST_STALE, ST_HANDSHAKEN = 1, 2, 4, 8, 64, 128


def heartbeat_reply(port, timeout=1.0):
    """Sends a HEARTBEAT and returns the board's answer (cycle, status, faults)."""
    port.send(HEARTBEAT, struct.pack("<HBB", 0, 0, 0))
    f, _ = port.wait_for(HEARTBEAT, timeout)
    check(f is not None, "no HEARTBEAT reply")
    return struct.unpack("<HBB", f[2])


def drive(port, n):
    """n SIM_SENSORs, one per 10 ms, each answered: the BOARD_SETPOINTs' (seq, payload)."""
    out = []
    for _ in range(n):
        t = time.monotonic()
        seq = port.send(SIM_SENSOR, SENSOR)
        f, _ = port.wait_for(BOARD_SETPOINT, 1.0, lambda f, s=seq: f[2][16] == s)
        check(f is not None, f"SIM_SENSOR seq {seq} not answered")
        out.append((f[1], f[2]))
        time.sleep(max(0.0, 0.01 - (time.monotonic() - t)))
    return out


def not_answered(port, what, window=0.15):
    f, _ = port.wait_for(BOARD_SETPOINT, window)
    check(f is None, f"{what} was answered")


def test(tmp):
    fw = Firmware(tmp)
    try:
        port = Port(fw.link)
        # Before HELLO.
        f, seen = port.wait_for(HEARTBEAT, 1.0)
        check(f is not None, "no HEARTBEAT before HELLO")
        beats = [x for x in seen if x[0] == HEARTBEAT] + [x for x in port.frames(0.55)
                                                          if x[0] == HEARTBEAT]
        cycles = [struct.unpack("<HBB", b[2])[0] for b in beats]
        gaps = {b - a for a, b in zip(cycles, cycles[1:])}
        check(len(cycles) >= 5 and gaps == {10}, f"idle HEARTBEAT cycles {cycles}")
        status = struct.unpack("<HBB", beats[-1][2])[1]
        check(status & ST_SAFE and not status & ST_HANDSHAKEN, f"status before HELLO {status:#x}")
        port.send(SIM_SENSOR, SENSOR)
        not_answered(port, "a SIM_SENSOR before HELLO")
        check(fw.read_stats()["en_level"] == 0, "RD0 high before HELLO")

        # HELLO: refused roles and periods, then accepted.
        for role, period, result in ((1, 10, 1), (2, 20, 2)):
            port.seq = 0
            port.send(HELLO, struct.pack("<BBH", role, period, 0x0101 * role))
            ack, _ = port.wait_for(HELLO_ACK, 1.0)
            check(ack is not None, f"no HELLO_ACK for role {role} period {period}")
            a = struct.unpack("<BBHHBB", ack[2])
            check(a[4] == 0 and a[5] == result, f"HELLO role {role} period {period}: ack {a}")
        (board_id, fw_version, caps, nonce, role, result), ack_seq = port.handshake(nonce=0xBEEF)
        print(f"HELLO_ACK: board {board_id}, firmware {fw_version:#x}, capabilities {caps:#x}")
        check((board_id, fw_version, caps, nonce, role, result, ack_seq) ==
              (1, 0x10, 0x7A, 0xBEEF, 2, 0, 0), "HELLO_ACK fields")
        answers = drive(port, 30)
        seqs = [s for s, _ in answers]
        check(seqs == list(range(seqs[0], seqs[0] + 30)), f"BOARD_SETPOINT seqs {seqs}")
        status = answers[-1][1][17]
        check(status == ST_HANDSHAKEN | ST_CTRL | ST_ENABLED | ST_LINK_OK,
              f"status while driving {status:#x}")
        check(fw.read_stats()["en_level"] == 1, "RD0 low while the law drives")

        # Link loss: the firmware's watchdog.
        falls = fw.read_stats()["en_falls"]
        port.send(SIM_SENSOR, SENSOR)
        c0 = heartbeat_reply(port)[0]
        fault, seen = port.wait_for(FAULT, 1.0)
        check(fault is not None, "no FAULT after the SIM_SENSORs stopped")
        reason, detail, cycle = struct.unpack("<BBH", fault[2])
        print(f"FAULT reason {reason} at board cycle {cycle}, last SIM_SENSOR at cycle ~{c0}")
        check(reason == 2 and detail == 0, f"FAULT reason {reason} detail {detail}")
        check(cycle - c0 in (4, 5), f"the watchdog tripped {cycle - c0} cycles after the input")
        rest = port.frames(0.5)
        check(not [x for x in rest if x[0] == FAULT], "more than one FAULT for one silence")
        beats = [struct.unpack("<HBB", x[2]) for x in rest if x[0] == HEARTBEAT]
        check(beats and all(b[1] & ST_SAFE and not b[1] & ST_LINK_OK for b in beats),
              f"HEARTBEATs after the timeout {beats}")
        st = fw.read_stats()
        check(st["en_level"] == 0 and st["en_falls"] > falls,
              f"RD0 after the timeout: {st['en_level']}, falls {st['en_falls']}")
        drive(port, 10)
        check(fw.read_stats()["en_level"] == 1, "RD0 low after the input came back")

        # Bad input: nothing answered, counted, then resynchronised.
        good = frame(SIM_SENSOR, 200, SENSOR)
        raw = bytes([1, SIM_SENSOR, 201, 12]) + SENSOR
        crc = crc16(raw)
        flipped = bytearray(raw + bytes([crc >> 8, crc & 0xFF]))
        flipped[6] ^= 0x10
        bad_adc = bytes([1, SIM_SENSOR, 202, 12]) + sim_sensor(1024, 480, 0, 0, 0, 0)
        unknown = bytes([1, 0x7F, 203, 4, 1, 2, 3, 4])
        runt = bytes([1, SIM_SENSOR, 204])
        bad_frames = [b"\x00" + cobs_encode(bytes(flipped)) + b"\x00"]
        for body in (bad_adc, unknown, runt):
            c = crc16(body)
            bad_frames.append(b"\x00" + cobs_encode(body + bytes([c >> 8, c & 0xFF])) + b"\x00")
        time.sleep(0.2)  # let the watchdog's FAULT and HEARTBEATs pass
        port.frames(0.1)
        for bf in bad_frames:
            port.send_raw(bf)
        f, seen = port.wait_for(BOARD_SETPOINT, 0.15)
        check(f is None, "a damaged SIM_SENSOR was answered")
        # The next HEARTBEAT (idle, every 100 ms, or the answer to one) reports them once.
        beats = [struct.unpack("<HBB", x[2]) for x in seen if x[0] == HEARTBEAT]
        faults = beats[0][2] if beats else heartbeat_reply(port)[2]
        check(faults & 0x40, f"receive errors not reported: faults {faults:#x}")
        check(not heartbeat_reply(port)[2] & 0x40, "receive errors reported twice")
        port.send_raw(b"\x00" + bytes([0x55] * 40) + good)
        f, _ = port.wait_for(BOARD_SETPOINT, 1.0, lambda f: f[2][16] == 200)
        check(f is not None, "no answer to a valid SIM_SENSOR after over-long garbage")

        # ESTOP: latched until HELLO.
        port.send(ESTOP, struct.pack("<BBH", 1, 0, 0))
        time.sleep(0.05)
        port.frames(0.05)
        port.send(SIM_SENSOR, SENSOR)
        not_answered(port, "a SIM_SENSOR after ESTOP")
        cyc, status, faults = heartbeat_reply(port)
        check(faults & 0x80 and status & ST_SAFE, f"after ESTOP: status {status:#x}, "
              f"faults {faults:#x}")
        check(fw.read_stats()["en_level"] == 0, "RD0 high with an ESTOP latched")
        port.handshake(nonce=0x4242)
        drive(port, 5)
        check(not heartbeat_reply(port)[2] & 0x80, "ESTOP still latched after HELLO")
        check(port.rejected == 0, f"{port.rejected} frames from the firmware failed the checks")
        st = fw.read_stats()
        print(f"gpsim: {st['sim_s']:.2f} s simulated in {st['wall_s']:.2f} s, CPU "
              f"{st['cpu_s']:.2f} s; bytes to / from the PIC {st['bytes_to_pic']} / "
              f"{st['bytes_from_pic']}; framing errors {st['framing_errors']}")
        check(st["framing_errors"] == 0, "framing errors on the firmware's TX line")
    finally:
        fw.quit()


if __name__ == "__main__":
    main(test)
