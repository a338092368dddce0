"""HIL session, robot role, through wmr-hil: sessions/hil-robot-emulated.yaml (wmr-controller +
wmr-board-sim --role robot behind a pty + wmr-serial-bridge --role robot), 20 s in real time.
The launcher starts the emulator, waits for its pty link, starts the bridge, and ends the session
when the emulator stops. samples.csv is the emulator's true state (marked as emulator truth); it
is compared, sample by sample after 5 s, with the SIL run of the same scenario and controller
(sessions/paper-controllable-sat-potentiometer-lockstep.yaml, wheel-speed output, lockstep):
e2 within 1 mm of SIL, the welding point's distance from the seam (|e2|) below 1 mm, e3 within
0.01 rad of SIL. e1 is printed, not checked: it is not observable through the potentiometers
(Eq. (40)), so a host stall that puts the emulated robot in its safe state while the seam's
reference moves on leaves a lasting e1 offset (noisy VM)."""
import csv
import math
import time

from serialtest import SOURCE, binary, check, main, read_json

DOMAIN_HIL = "123"
DOMAIN_SIL = "124"
DURATION = "20"
SETTLE_S = 5.0


def rows(path):
    with open(path) as f:
        return {round(float(r["t"]) * 100): r for r in csv.DictReader(f)}


def hil_run(args, timeout):
    import subprocess
    t0 = time.monotonic()
    p = subprocess.run([binary("wmr-hil"), "run"] + args + ["--quiet"], capture_output=True,
                       text=True, timeout=timeout)
    return p, time.monotonic() - t0


def test(tmp):
    hil, hil_s = hil_run([str(SOURCE / "sessions/hil-robot-emulated.yaml"), "--out",
                          str(tmp / "hil"), "--domain", DOMAIN_HIL, "--duration", DURATION], 55)
    print(f"HIL session: exit {hil.returncode} in {hil_s:.1f} s")
    check(hil.returncode == 0, f"wmr-hil (HIL) exit {hil.returncode}: {hil.stderr[-3000:]}")
    sil, sil_s = hil_run([str(SOURCE / "sessions/paper-controllable-sat-potentiometer-lockstep.yaml"),
                          "--out", str(tmp / "sil"), "--domain", DOMAIN_SIL, "--duration", DURATION,
                          "--set-controller", "controller.output=wheel_speed",
                          "--set-plant", "controller.output=wheel_speed"], 55)
    print(f"SIL lockstep session: exit {sil.returncode} in {sil_s:.1f} s")
    check(sil.returncode == 0, f"wmr-hil (SIL) exit {sil.returncode}: {sil.stderr[-3000:]}")

    s = read_json(tmp / "hil/summary.json")
    check(s["ground_truth_source"] == "emulator", f"ground truth source {s['ground_truth_source']}")
    check(s["runner"]["end"] == "plant-finished", f"end {s['runner']['end']}")
    procs = s["processes"]
    check(set(procs) >= {"controller", "plant.board", "plant.bridge"}, f"processes {list(procs)}")
    for name in ("controller", "plant.board", "plant.bridge"):
        check(procs[name]["exit_code"] == 0, f"{name} exit {procs[name]['exit_code']}")
    board = procs["plant.board"]["stats"]
    bridge = procs["plant.bridge"]["stats"]
    dds = s["dds"]
    print(f"HIL: {dds['ground_truth_received']}/{dds['ground_truth_expected']} ground truth, "
          f"{dds['controller_state_received']} controller states; board {board['setpoints_accepted']} "
          f"set-points, {board['safe_entries'] if 'safe_entries' in board else '?'} safe entries; "
          f"bridge {bridge['frames_in']} frames in, rejected {bridge['decoder']['rejected_frames']}; "
          f"convergence (e2, e3) {s['convergence_observable']['time_s']} s")
    check(dds["ground_truth_received"] >= 1900, f"too few ground-truth samples: {dds}")
    check(bridge["handshakes"] == 1 and bridge["reconnects"] == 0, "re-handshake or reconnect")

    h = rows(tmp / "hil/samples.csv")
    g = rows(tmp / "sil/samples.csv")
    worst = {"e2_mm": 0.0, "e3_rad": 0.0, "weld_off_seam_mm": 0.0, "v_weld_mm_s": 0.0}
    compared = 0
    for k, r in h.items():
        if k * 0.01 < SETTLE_S or k not in g:
            continue
        q = g[k]
        compared += 1
        worst["e2_mm"] = max(worst["e2_mm"], abs(float(r["e2"]) - float(q["e2"])) * 1e3)
        worst["e3_rad"] = max(worst["e3_rad"], abs(float(r["e3"]) - float(q["e3"])))
        worst["v_weld_mm_s"] = max(worst["v_weld_mm_s"],
                                   abs(float(r["v_weld"]) - float(q["v_weld"])) * 1e3)
        # The welding point's distance from the seam is e2 (Eq. (18), normal to the seam);
        # compared separately as |e2| of each run against 1 mm.
        worst["weld_off_seam_mm"] = max(worst["weld_off_seam_mm"], abs(float(r["e2"])) * 1e3)
    e1_h = float(h[max(h)]["e1"]) * 1e3
    e1_g = float(g[max(g)]["e1"]) * 1e3
    print(f"after {SETTLE_S} s, {compared} samples: HIL - SIL max |de2| {worst['e2_mm']:.4f} mm, "
          f"max |de3| {worst['e3_rad']:.5f} rad, max |dv_weld| {worst['v_weld_mm_s']:.3f} mm/s; "
          f"HIL max |e2| {worst['weld_off_seam_mm']:.4f} mm; final e1 HIL {e1_h:.2f} mm, "
          f"SIL {e1_g:.2f} mm (not observable through Eq. (40))")
    check(compared >= 1400, f"too few samples compared: {compared}")
    check(worst["e2_mm"] < 1.0, f"e2 differs from SIL by more than 1 mm: {worst}")
    check(worst["weld_off_seam_mm"] < 1.0, f"welding point off the seam by 1 mm or more: {worst}")
    check(worst["e3_rad"] < 0.01, f"e3 differs from SIL by 0.01 rad or more: {worst}")


if __name__ == "__main__":
    main(test)
