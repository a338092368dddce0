"""HIL, controller role: wmr-plant (real time, potentiometer sensor) + wmr-serial-bridge --role
controller + wmr-board-sim --role controller: the board's fixed-point controllable-torch law
drives the simulated plant. The plant's ground truth converges in e2 and e3 as in the paper's
controllable-torch case (e1 is not observable through Eq. (40) and stays near its initial value,
as in the in-process run of the same scenario). The board's fixed-point law is judged by the
observer, not by the board: it runs the floating-point law on each wmr/sensor sample and matches
the wmr/command the bridge published for it by seq; wheel-speed set-points within 1.5e-3 rad/s and
the torch rate within 3e-6 m/s (1.5 wire LSB, as for s1, s2 below); the board's own comparison
(`fixed_vs_float_max_abs`, before wire quantisation) is printed. The bridge publishes the board's
sliding variables s1, s2 (BOARD_SETPOINT) on wmr/controller_state; the observer runs the float law
on each wmr/sensor sample and matches it by seq: s1 within 1.5e-4 m/s, s2 within 1.5e-3 rad/s
(1.5 wire LSB: half an LSB of rounding plus the wire quantisation of the board's inputs)."""
import subprocess
import time

from serialtest import POT_SCENARIO, binary, check, main, read_json, stop, wait_for_link

DOMAIN = "121"


def test(tmp):
    port = str(tmp / "board")
    common = ["--scenario", POT_SCENARIO, "--domain", DOMAIN, "--pacing", "realtime"]
    board = subprocess.Popen([binary("wmr-board-sim"), "--role", "controller", "--pty-link", port,
                              "--scenario", POT_SCENARIO, "--settle", "5",
                              "--stats-file", str(tmp / "board.json")],
                             stdout=subprocess.DEVNULL, stderr=open(tmp / "board.log", "w"))
    observer = subprocess.Popen([binary("wmr-serial-truth-observer"), "--domain", DOMAIN,
                                 "--settle", "5", "--scenario", POT_SCENARIO,
                                 "--out", str(tmp / "truth.json")])
    bridge = None
    try:
        wait_for_link(port)
        bridge = subprocess.Popen([binary("wmr-serial-bridge"), "--port", port,
                                   "--role", "controller",
                                   "--stats-file", str(tmp / "bridge.json")] + common,
                                  stderr=open(tmp / "bridge.log", "w"))
        t0 = time.monotonic()
        plant = subprocess.run([binary("wmr-plant")] + common +
                               ["--duration", "15", "--stats-file", str(tmp / "plant.json")],
                               stderr=open(tmp / "plant.log", "w"), timeout=50)
        print(f"plant ran {time.monotonic() - t0:.1f} s")
        check(plant.returncode == 0, f"plant exit code {plant.returncode}")
        time.sleep(0.5)
        codes = stop(bridge, board, observer)
        check(codes == [0, 0, 0], f"bridge/board/observer exit codes {codes}")
    finally:
        for p in (board, observer, bridge):
            if p is not None and p.poll() is None:
                p.kill()
    truth = read_json(tmp / "truth.json")
    b = read_json(tmp / "board.json")
    s = read_json(tmp / "bridge.json")
    p = read_json(tmp / "plant.json")
    m = truth["max_abs_after_settle"]
    d = b["fixed_vs_float_max_abs"]
    print(f"truth after 5 s: max |e2| {m['e2_m'] * 1e3:.4f} mm, max |e3| {m['e3_rad']:.5f} rad, "
          f"final e1 {truth['final']['e1_m'] * 1e3:.2f} mm; {truth['samples']} samples")
    print(f"fixed vs float: {d}; board round trip {s['sim_sensor_to_board_setpoint_us']}; "
          f"plant loop latency {p['loop_latency_us']}; late commands {p['late_commands']}")
    check(truth["samples"] >= 1400, f"too few ground-truth samples: {truth['samples']}")
    check(m["e2_m"] < 1e-3, f"e2 did not converge below 1 mm: {m}")
    check(m["e3_rad"] < 0.01, f"e3 did not converge: {m}")
    check(abs(truth["final"]["e1_m"]) < 0.0135, f"e1 grew: {truth['final']}")
    check(truth["safe_state_samples"] == 0 and p["safe_state_entries"] == 0,
          "the plant entered its safe state")
    check(b["compared_samples"] >= 1400, f"too few board updates: {b['compared_samples']}")
    cmd = truth["command"]
    print(f"wmr/command against the observer's float law: {cmd}")
    check(cmd["matched"] >= 1200, f"too few commands matched: {cmd}")
    check(cmd["wrong_mode"] == 0, f"commands not in wheel-speed mode: {cmd}")
    check(cmd["wheel_speed_sp_max_abs_diff_rad_s"] < 1.5e-3
          and cmd["torch_rate_max_abs_diff_m_s"] < 3e-6,
          f"the board's set-points are not the float law's: {cmd}")
    # Not vacuous: the set-points move far beyond the tolerance.
    check(cmd["wheel_speed_sp_max_abs_rad_s"] > 0.1 and cmd["torch_rate_max_abs_m_s"] > 3e-5,
          f"set-points never moved: {cmd}")
    check(s["decoder"]["rejected_frames"] == 0, "frames rejected on a clean pty")
    cs = truth["controller_state"]
    print(f"wmr/controller_state from the board: {cs}; bridge published "
          f"{s['controller_states']}")
    # (The observer keeps only the last wmr/sensor sample, so a host stall can cost it a match.)
    check(cs["matched"] >= 1200 and s["controller_states"] >= 1400,
          f"too few controller states matched: {cs}")
    check(cs["non_finite"] == 0, f"non-finite s1/s2 published: {cs}")
    check(cs["s1_max_abs_diff_m_s"] < 1.5e-4 and cs["s2_max_abs_diff_rad_s"] < 1.5e-3,
          f"the board's s1, s2 are not the float law's: {cs}")
    # Not vacuous: the sliding variables move far beyond the tolerance during convergence.
    check(cs["s1_max_abs_m_s"] > 1.5e-3 and cs["s2_max_abs_rad_s"] > 1.5e-2,
          f"s1, s2 never left zero: {cs}")


if __name__ == "__main__":
    main(test)
