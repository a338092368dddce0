"""HIL, robot role: wmr-controller (wheel-speed output) + wmr-serial-bridge --role robot +
wmr-board-sim --role robot over a pty, real time, 20 s. The emulated robot converges: the errors
its potentiometers give (Eq. (40) from the 10-bit counts it sends) stay below 1 mm after 5 s. They
are computed by an observer on wmr/sensor (wmr-serial-truth-observer), not taken from the
emulator's own report, which is printed beside them."""
import subprocess
import time

from serialtest import POT_SCENARIO, binary, check, main, read_json, stop, wait_for_link

DOMAIN = "120"


def test(tmp):
    port = str(tmp / "board")
    common = ["--scenario", POT_SCENARIO, "--domain", DOMAIN, "--pacing", "realtime"]
    board = subprocess.Popen([binary("wmr-board-sim"), "--role", "robot", "--pty-link", port,
                              "--scenario", POT_SCENARIO, "--duration", "20", "--settle", "5",
                              "--stats-file", str(tmp / "board.json")],
                             stdout=subprocess.DEVNULL, stderr=open(tmp / "board.log", "w"))
    ctrl = subprocess.Popen([binary("wmr-controller")] + common +
                            ["--set", "controller.output=wheel_speed"],
                            stderr=open(tmp / "controller.log", "w"))
    observer = subprocess.Popen([binary("wmr-serial-truth-observer"), "--domain", DOMAIN,
                                 "--settle", "5", "--scenario", POT_SCENARIO,
                                 "--out", str(tmp / "observer.json")])
    try:
        wait_for_link(port)
        bridge = subprocess.Popen([binary("wmr-serial-bridge"), "--port", port, "--role", "robot",
                                   "--stats-file", str(tmp / "bridge.json")] + common,
                                  stderr=open(tmp / "bridge.log", "w"))
        t0 = time.monotonic()
        check(board.wait(45) == 0, f"board emulator exit code {board.returncode}")
        print(f"run took {time.monotonic() - t0:.1f} s")
        codes = stop(bridge, ctrl, observer)
        check(codes == [0, 0, 0], f"bridge/controller/observer exit codes {codes}")
    finally:
        for p in (board, ctrl, observer):
            if p.poll() is None:
                p.kill()
    b = read_json(tmp / "board.json")
    s = read_json(tmp / "bridge.json")
    rep = b["reported_max_abs_after_settle"]
    print(f"board: {b['ticks']} ticks, {b['frames_in']} frames in, {b['setpoints_accepted']} "
          f"set-points, reported max |e| after 5 s: e1 {rep['e1_m'] * 1e3:.4f} mm, "
          f"e2 {rep['e2_m'] * 1e3:.4f} mm, e3 {rep['e3_rad']:.5f} rad; "
          f"truth e1 {b['final_truth']['e1_m'] * 1e3:.2f} mm (unobservable by Eq. (40))")
    print(f"bridge: {s['frames_in']} in, {s['frames_out']} out, rejected "
          f"{s['decoder']['rejected_frames']}, rtt {s['rtt_us']}, report->setpoint "
          f"{s['report_to_setpoint_us']}; board report->setpoint {b['report_to_setpoint_us']}")
    check(b["t_s"] >= 19.9, f"the run ended early at t = {b['t_s']} s")
    obs = read_json(tmp / "observer.json")["sensor_errors"]
    m = obs["max_abs_after_settle"]
    print(f"observer on wmr/sensor: {obs['samples']} samples ({obs['samples_after_settle']} after "
          f"5 s, last t {obs['last_t_s']:.2f} s), max |e| after 5 s from the raw counts: "
          f"e1 {m['e1_m'] * 1e3:.4f} mm, e2 {m['e2_m'] * 1e3:.4f} mm, e3 {m['e3_rad']:.5f} rad")
    check(obs["samples_after_settle"] >= 1200 and obs["last_t_s"] >= 19.0,
          f"the observer saw too little of the run: {obs}")
    check(m["e1_m"] < 1e-3 and m["e2_m"] < 1e-3,
          f"sensed errors not below 1 mm after 5 s: {m}")
    check(m["e3_rad"] < 0.01, f"heading error not converged: {m}")
    check(s["decoder"]["rejected_frames"] == 0 and b["rx"]["crc_errors"] == 0,
          "frames rejected on a clean pty")
    check(s["frames_in"] >= 1900, f"too few frames from the board: {s['frames_in']}")
    check(b["setpoints_accepted"] >= 1500, f"too few set-points applied: {b['setpoints_accepted']}")
    check(s["handshakes"] == 1 and s["reconnects"] == 0, "unexpected re-handshake or reconnect")


if __name__ == "__main__":
    main(test)
