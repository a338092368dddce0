"""The firmware's law in gpsim against the C board core, on a table of SIM_SENSOR inputs.

Each input goes to the firmware (PIC machine code in gpsim, over its pty) as a SIM_SENSOR; its
BOARD_SETPOINT must carry, in every field (wheel set-points, l-dot, s1, s2, e1, e2, e3), the C
core's wire value (wmr_law_update + wmr_law_to_wire, as wmr-board-sim runs it: the helper
wmr-firmware-law-reference) within one LSB. The table: the paper's start (e3 = +-15 deg, |e2| about
10 mm, at rest, l = 0.2 m), the potentiometers' ends, the sliding surfaces around 0 and around the
boundary layer (sat's corners), set-points saturating the int16 wire range, and seeded random
inputs over the robot's ranges and over the whole wire ranges. The test also checks that the
table reaches what it claims (saturated and unsaturated sat, clamped fields), so it cannot pass
on a table that misses them."""
import random
import subprocess

from fwlink import (BOARD_SETPOINT, POT_SCENARIO, SIM_SENSOR, Firmware, Port, binary_in,
                    board_setpoint, check, main, sim_sensor)

FIELDS = ("wheel_right", "wheel_left", "torch_rate", "s1", "s2", "e1", "e2", "e3")


def table():
    rows = []
    # The paper's start: e3 = +-15 deg is count 511.5 +- 255.75, |e2| ~ 10 mm is 511.5 +- 255.75.
    for lin in (255, 256, 767, 768):
        for rot in (255, 256, 767, 768):
            rows.append((lin, rot, 0, 0, 20000, 0))
    # The potentiometers' ends and middle (e2 = +-20 mm, e3 = +-30 deg), moving and at rest.
    for lin in (0, 1, 511, 512, 1022, 1023):
        for rot in (0, 1, 511, 512, 1022, 1023):
            rows.append((lin, rot, 300, 300, 20000, 0))
            rows.append((lin, rot, -5000, 7000, 10000, -300))
    # Around the sliding surfaces' zero and the boundary layer: at the seam (counts 511/512),
    # wheel speeds near nu_r / r = 0.3 rad/s, small and larger differences.
    for wr in (0, 250, 290, 299, 300, 301, 310, 350, 600, 1500):
        for wl in (0, 290, 300, 310, 1500):
            for rot in (500, 511, 512, 523):
                rows.append((511, rot, wr, wl, 20000, 0))
                rows.append((512, rot, wr, wl, 20000, 30))
    # Set-points beyond the int16 wire range (clamped), torch length and omega_r at their ends.
    for w in (32767, -32767, 30000, -30000):
        rows.append((0, 1023, w, -w, 65535, 32767))
        rows.append((1023, 0, w, w, 0, -32768))
    rows.append((512, 512, -32768, -32768, 20000, 0))
    rng = random.Random(16)
    for _ in range(300):  # the robot's ranges
        rows.append((rng.randint(0, 1023), rng.randint(0, 1023), rng.randint(-20000, 20000),
                     rng.randint(-20000, 20000), rng.randint(10000, 30000), rng.randint(-300, 300)))
    for _ in range(100):  # the whole wire ranges
        rows.append((rng.randint(0, 1023), rng.randint(0, 1023), rng.randint(-32768, 32767),
                     rng.randint(-32768, 32767), rng.randint(0, 65535),
                     rng.randint(-32768, 32767)))
    return rows


def reference(rows):
    text = "".join(" ".join(str(v) for v in r) + "\n" for r in rows)
    out = subprocess.run([binary_in("firmware", "wmr-firmware-law-reference"), "--scenario",
                          POT_SCENARIO], input=text, capture_output=True, text=True, timeout=60,
                         check=True).stdout.split("\n")
    return [dict(zip(FIELDS, map(int, line.split()))) for line in out if line.strip()]


def test(tmp):
    rows = table()
    expected = reference(rows)
    check(len(expected) == len(rows), "the reference answered %d of %d rows"
          % (len(expected), len(rows)))
    # What the table must reach (from the C core's values): both regimes of sat(s / theta)
    # (theta = 0.1: |s1| > 1000 LSB of 1e-4 m/s, |s2| > 100 LSB of 1e-3 rad/s), signs of both,
    # and clamped wheel set-points.
    s1 = [e["s1"] for e in expected]
    s2 = [e["s2"] for e in expected]
    check(any(abs(v) > 1000 for v in s1) and any(0 < abs(v) < 1000 for v in s1),
          "the table misses a regime of sat(s1 / theta)")
    check(any(abs(v) > 100 for v in s2) and any(0 < abs(v) < 100 for v in s2),
          "the table misses a regime of sat(s2 / theta)")
    check(min(s1) < 0 < max(s1) and min(s2) < 0 < max(s2), "the table misses a sign of s")
    check(any(e["wheel_right"] in (32767, -32768) for e in expected),
          "the table never clamps a wheel set-point")

    fw = Firmware(tmp)
    try:
        port = Port(fw.link)
        port.handshake()
        worst = dict.fromkeys(FIELDS, 0)
        exact = 0
        for i, (row, exp) in enumerate(zip(rows, expected)):
            seq = port.send(SIM_SENSOR, sim_sensor(*row))
            f, _ = port.wait_for(BOARD_SETPOINT, 2.0, lambda f, s=seq: f[2][16] == s)
            check(f is not None, f"row {i} {row}: no BOARD_SETPOINT answering seq {seq}")
            got = board_setpoint(f[2])
            diffs = {k: abs(got[k] - exp[k]) for k in FIELDS}
            for k in FIELDS:
                worst[k] = max(worst[k], diffs[k])
            bad = {k: (got[k], exp[k]) for k in FIELDS if diffs[k] > 1}
            check(not bad, f"row {i} {row}: firmware vs C core beyond 1 LSB: {bad}")
            exact += all(d == 0 for d in diffs.values())
        stats = fw.read_stats()
        print(f"{len(rows)} inputs: {exact} answered bit for bit as the C core, the largest "
              f"differences (wire LSB): {worst}")
        print(f"turnaround (last SIM_SENSOR byte to the first BOARD_SETPOINT byte), instruction "
              f"cycles: p50 {stats['turnaround_cycles_p50']}, max "
              f"{stats['turnaround_cycles_max']} (50 000 per 10 ms cycle)")
        check(port.rejected == 0, f"{port.rejected} frames from the firmware failed the checks")
        check(stats["framing_errors"] == 0, "framing errors on the firmware's TX line")
    finally:
        fw.quit()


if __name__ == "__main__":
    main(test)
