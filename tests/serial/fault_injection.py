"""Fault injection, robot role: a man-in-the-middle relay (mitm_relay.py) between the bridge and
the board emulator flips bits (BER 3e-4), drops bytes (1e-4) and stops the link for 1 s.
- No corrupted frame is accepted: the relay checks every frame it delivered as a receiver would;
  each receiver's accepted count equals the number of acceptable frames delivered, and every one
  of those is a frame the sender really sent.
- The bridge reaches its safe state within the link timeout + 2 cycles after the last valid
  frame, and so does the board (its own timeout); tracking resumes after the pause."""
import subprocess
import sys
import time

from serialtest import (POT_SCENARIO, SOURCE, binary, check, main, read_json, stop,
                        wait_for_link)

DOMAIN = "122"
TIMEOUT_MS = 50
CYCLE_MS = 10


def test(tmp):
    board_port, bridge_port = str(tmp / "board"), str(tmp / "relay")
    common = ["--scenario", POT_SCENARIO, "--domain", DOMAIN, "--pacing", "realtime"]
    board = subprocess.Popen([binary("wmr-board-sim"), "--role", "robot", "--pty-link",
                              board_port, "--scenario", POT_SCENARIO, "--duration", "22",
                              "--stats-file", str(tmp / "board.json")],
                             stdout=subprocess.DEVNULL, stderr=open(tmp / "board.log", "w"))
    ctrl = subprocess.Popen([binary("wmr-controller")] + common +
                            ["--set", "controller.output=wheel_speed"],
                            stderr=open(tmp / "controller.log", "w"))
    relay = bridge = None
    try:
        wait_for_link(board_port)
        relay = subprocess.Popen([sys.executable, str(SOURCE / "tests/serial/mitm_relay.py"),
                                  "--board", board_port, "--link", bridge_port,
                                  "--ber", "3e-4", "--drop", "1e-4", "--pause-at", "9",
                                  "--pause", "1", "--seed", "7",
                                  "--stats", str(tmp / "relay.json")])
        wait_for_link(bridge_port)
        bridge = subprocess.Popen([binary("wmr-serial-bridge"), "--port", bridge_port,
                                   "--role", "robot", "--link-timeout-ms", str(TIMEOUT_MS),
                                   "--stats-file", str(tmp / "bridge.json")] + common,
                                  stderr=open(tmp / "bridge.log", "w"))
        check(board.wait(50) == 0, f"board emulator exit code {board.returncode}")
        codes = stop(bridge, ctrl, relay)
        check(codes[:2] == [0, 0], f"bridge/controller exit codes {codes}")
    finally:
        for p in (board, ctrl, relay, bridge):
            if p is not None and p.poll() is None:
                p.kill()
    r = read_json(tmp / "relay.json")
    b = read_json(tmp / "board.json")
    s = read_json(tmp / "bridge.json")
    dec = s["decoder"]
    print(f"relay: {r['to_host']} to host, {r['to_board']} to board")
    print(f"bridge accepted {s['frames_in']}, rejected {dec['rejected_frames']} "
          f"(crc {dec['crc_errors']}, cobs {dec['cobs_errors']}, length {dec['length_errors']}), "
          f"gaps {dec['sequence_gaps']}; board accepted {b['frames_in']}, rx {b['rx']}")
    # No corrupted frame accepted, none of the intact ones lost.
    for name, accepted, d in (("bridge", s["frames_in"], r["to_host"]),
                              ("board", b["frames_in"], r["to_board"])):
        # The relay decodes what it delivered like a receiver would: every acceptable frame it
        # delivered is one the sender sent (none escaped), and the receiver accepted just those.
        check(d["escaped"] == 0, f"{d['escaped']} damaged frames towards the {name} pass the CRC")
        # (The last frames may still be in flight when the emulator stops.)
        check(d["valid_delivered"] - 2 <= accepted <= d["valid_delivered"],
              f"{name} accepted {accepted} frames, {d['valid_delivered']} were acceptable")
        check(abs(accepted - d["intact_frames"]) <= 3,
              f"{name} accepted {accepted}, {d['intact_frames']} arrived intact")
        check(d["frames"] - d["intact_frames"] >= 10, f"too little corruption towards the {name}")
    check(dec["rejected_frames"] >= 10, "the bridge rejected too few frames")

    # The pause: the bridge's safe state within the threshold + 2 cycles of the last valid frame.
    p0, p1 = r["pause_start_ns"], r["pause_end_ns"]
    events = s["safe_state_events"]
    enters = [e for e in events if e["event"] == "enter" and p0 <= e["stamp_ns"] <= p1 and
              "board" in e["reason"]]
    check(len(enters) >= 1, f"no bridge safe state during the pause: {events}")
    e = enters[0]
    lag_ms = (e["stamp_ns"] - e["last_valid_frame_ns"]) / 1e6
    print(f"bridge safe state {lag_ms:.1f} ms after the last valid frame, "
          f"{(e['stamp_ns'] - p0) / 1e6:.1f} ms after the link stopped")
    check(lag_ms <= TIMEOUT_MS + 2 * CYCLE_MS, f"safe state {lag_ms:.1f} ms after the last frame")
    resumes = [x for x in events if x["event"] == "resume" and x["stamp_ns"] > p1]
    check(resumes, f"the bridge did not resume after the pause: {events}")
    benters = [x for x in b["safe_state_events"] if x["event"] == "enter"
               and p0 <= x["stamp_ns"] <= p1]
    check(benters, f"the board did not enter its own safe state: {b['safe_state_events']}")
    bresumes = [x for x in b["safe_state_events"] if x["event"] == "resume"
                and x["stamp_ns"] > p1]
    check(bresumes, "the board did not resume tracking after the pause")
    fin = b["final_reported"]
    print(f"final reported errors: e1 {fin['e1_m'] * 1e3:.4f} mm, e2 {fin['e2_m'] * 1e3:.4f} mm, "
          f"e3 {fin['e3_rad']:.5f} rad")
    check(abs(fin["e1_m"]) < 1e-3 and abs(fin["e2_m"]) < 1e-3 and abs(fin["e3_rad"]) < 0.01,
          f"tracking did not recover: {fin}")


if __name__ == "__main__":
    main(test)
