"""Fault injection, robot role, one real-time session (about 30 s): wmr-controller +
wmr-serial-bridge + a man-in-the-middle relay (mitm_relay.py, driven phase by phase on its stdin)
+ wmr-board-sim. The phases, in order:

  kill       the board emulator SIGKILLed, a new one started 0.5 s later on the same pty link
  settle     4 s: the new emulated robot (plant time 0 again) converges
  ber-1e-5, ber-1e-4   2.5 s each: bits flipped at that rate, bytes dropped at 1e-4 (about
             0.2 % and 2 % of the frames rejected)
  trip       2.5 s at BER 1e-3 (about 17 % rejected): the bridge's link-quality rule with its
             shipped default (PROTOCOL.md 3: more than 10 % rejected over 1 s) declares the link
             bad: ESTOP reason 10, safe state; a clean window after the phase a new handshake
             (after-trip: 2.5 s)
  mute       0.3 s: host -> board dead only: the board's own watchdog trips and it sends FAULT
             reason 2 over the live direction (after-mute: 1.5 s)
  pause      1 s: both directions dead, the pty stays open (after-pause: 2 s)
  close      the relay closes the bridge's pty and removes its link for 1 s, then a new pty
             (after-close: 3 s)

What must hold:
- No corrupted frame is accepted: in every phase the frames the relay delivered that pass every
  receiver check are frames the sender really sent (`escaped` 0), and each receiver accepted just
  those (the bridge over the whole session, the second emulator since it appeared).
- Every loss of the link (kill, pause, close) puts the bridge in its safe state within the link
  timeout + 2 cycles, counted in the bridge's own 10 ms cycles (its cycle clock: periods the host
  slept through are not counted) between the last valid frame and the entry; then it resumes.
- The bridge reconnects by itself: a new handshake with the new emulator after the kill, a reopen
  of the port (backoff 100 ms .. 1 s) and a new handshake after the close.
- The board's FAULT (reason 2) reaches the bridge (its stats) during the mute; in the trip the
  bridge enters its safe state for "link bad", sends ESTOP, the board counts it, and the bridge
  handshakes again after the trip; no link-bad verdict in the BER sweep.
- Tracking holds at BER 1e-5 and 1e-4 (no link-bad verdict there): in the emulator's 0.5 s windows the errors it reports
  (Eq. (40)) stay below 1 mm (e1, e2) and 0.01 rad (e3), the true e2 below 1 mm, and the true
  along-track error e1 (which Eq. (40) cannot see) within 2 mm of its value after settling, so
  the robot never stood still for more than ~0.27 s in all. Tracking resumes after the trip, the
  mute, the pause and the close: the same bounds in the last window, no safe cycle in it, and e1 moving less than
  0.5 mm in the last 0.5 s (the robot keeps pace with the reference again).
No latency maximum is asserted (the VM has ~20 ms host stalls)."""
import signal
import subprocess
import sys
import time

from serialtest import (POT_SCENARIO, SOURCE, TestFailure, binary, check, main, read_json, stop,
                        wait_for_link)

DOMAIN = "122"
TIMEOUT_MS = 50   # the bridge's --link-timeout-ms: 5 cycles
SETTLE_S = 4.0
BERS = ("1e-5", "1e-4")  # tracking must hold; BER 1e-3 is the trip phase
E12_MAX_M, E3_MAX_RAD = 1e-3, 0.01
E1_DRIFT_MAX_M = 2e-3  # nu_r = 7.5 mm/s: 0.27 s of standing still


def start_board(tmp, name, port):
    return subprocess.Popen([binary("wmr-board-sim"), "--role", "robot", "--pty-link", port,
                             "--scenario", POT_SCENARIO, "--settle", str(SETTLE_S),
                             "--stats-file", str(tmp / f"{name}.json")],
                            stdout=subprocess.DEVNULL, stderr=open(tmp / f"{name}.log", "w"))


def wait_for_log(path, text, timeout):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if text in path.read_text():
            return
        time.sleep(0.02)
    raise TestFailure(f"'{text}' not in {path.name} within {timeout} s")


def run_session(tmp, board_port, bridge_port):
    common = ["--scenario", POT_SCENARIO, "--domain", DOMAIN, "--pacing", "realtime"]
    board1 = start_board(tmp, "board1", board_port)
    ctrl = subprocess.Popen([binary("wmr-controller")] + common +
                            ["--set", "controller.output=wheel_speed"],
                            stderr=open(tmp / "controller.log", "w"))
    relay = bridge = board2 = None
    procs = [board1, ctrl]
    try:
        wait_for_link(board_port)
        relay = subprocess.Popen([sys.executable, str(SOURCE / "tests/serial/mitm_relay.py"),
                                  "--board", board_port, "--link", bridge_port, "--seed", "7",
                                  "--stats", str(tmp / "relay.json")],
                                 stdin=subprocess.PIPE, text=True)
        procs.append(relay)

        def ctl(*lines):
            relay.stdin.write("".join(f"{x}\n" for x in lines))
            relay.stdin.flush()

        wait_for_link(bridge_port)
        bridge = subprocess.Popen([binary("wmr-serial-bridge"), "--port", bridge_port,
                                   "--role", "robot", "--link-timeout-ms", str(TIMEOUT_MS),
                                   "--stats-file", str(tmp / "bridge.json")] + common,
                                  stderr=open(tmp / "bridge.log", "w"))
        procs.append(bridge)
        wait_for_log(tmp / "board1.log", "the run starts", 30)
        time.sleep(1.5)
        t0 = time.monotonic()
        ctl("phase kill")
        time.sleep(0.05)
        board1.send_signal(signal.SIGKILL)
        board1.wait(5)
        time.sleep(0.5)
        board2 = start_board(tmp, "board2", board_port)
        procs.append(board2)
        wait_for_log(tmp / "board2.log", "the run starts", 10)
        ctl("phase settle")
        time.sleep(SETTLE_S)
        for ber in BERS:
            ctl(f"ber {ber}", "drop 1e-4", f"phase ber-{ber}")
            time.sleep(2.5)
        ctl("ber 1e-3", "drop 1e-4", "phase trip")
        time.sleep(2.5)
        ctl("ber 0", "drop 0", "phase after-trip")
        time.sleep(2.5)
        ctl("mute to_board", "phase mute")
        time.sleep(0.3)
        ctl("unmute to_board", "phase after-mute")
        time.sleep(1.5)
        ctl("pause", "phase pause")
        time.sleep(1.0)
        ctl("resume", "phase after-pause")
        time.sleep(1.5)
        ctl("close", "phase close")
        time.sleep(1.0)
        ctl("open", "phase after-close")
        time.sleep(3.0)
        print(f"phases took {time.monotonic() - t0:.1f} s")
        codes = stop(board2, bridge, ctrl, relay)
        check(codes[:3] == [0, 0, 0], f"board/bridge/controller exit codes {codes}")
    finally:
        for p in procs:
            if p.poll() is None:
                p.kill()


def phase(relay, name):
    return next(p for p in relay["phases"] if p["name"] == name)


def inside(stamp, p):
    return p["start_ns"] <= stamp <= p["end_ns"]


def test(tmp):
    board_port, bridge_port = str(tmp / "board"), str(tmp / "relay")
    run_session(tmp, board_port, bridge_port)
    r = read_json(tmp / "relay.json")
    b = read_json(tmp / "board2.json")
    s = read_json(tmp / "bridge.json")
    dec = s["decoder"]
    limit_cycles = s["link_timeout_cycles"] + 2
    print(f"bridge accepted {s['frames_in']}, rejected {dec['rejected_frames']} "
          f"(crc {dec['crc_errors']}, cobs {dec['cobs_errors']}, length {dec['length_errors']}), "
          f"gaps {dec['sequence_gaps']}; opens {s['opens']}, disconnects {s['disconnects']}, "
          f"handshakes {s['handshakes']}; clock {s['clock_cycles']} cycles, "
          f"{s['skipped_clock_cycles']} skipped; board 2 accepted {b['frames_in']}, rx {b['rx']}")

    # No corrupted frame accepted, per phase and over the session.
    for p in r["phases"]:
        for d in ("to_host", "to_board"):
            c = p[d]
            check(c["escaped"] == 0, f"{p['name']}: {c['escaped']} damaged frames {d} pass")
        h = p["to_host"]
        print(f"  {p['name']:11s} to host: {h['frames']} frames, {h['frames'] - h['intact_frames']}"
              f" damaged, {h['valid_delivered']} acceptable delivered; to board: "
              f"{p['to_board']['frames']} frames, "
              f"{p['to_board']['frames'] - p['to_board']['intact_frames']} damaged")
    host, board_side = r["to_host"], r["to_board_since_last_board_open"]
    for name, accepted, d, slack in (("bridge", s["frames_in"], host, 4),
                                     ("board 2", b["frames_in"], board_side, 2)):
        # The relay decodes what it delivered like a receiver would; the receiver accepted just
        # those (a few may be in flight when a pty closes or the emulator stops).
        check(d["valid_delivered"] - slack <= accepted <= d["valid_delivered"],
              f"{name} accepted {accepted} frames, {d['valid_delivered']} were acceptable")
        check(d["overflow_bytes"] == 0, f"the relay could not deliver {d['overflow_bytes']} bytes")
    worst = phase(r, "trip")["to_host"]
    check(worst["frames"] - worst["intact_frames"] >= 10, "too little corruption at BER 1e-3")
    check(dec["rejected_frames"] >= 10, "the bridge rejected too few frames")

    # Each loss of the link: the bridge's safe state within the timeout + 2 of its cycles.
    events = s["safe_state_events"]
    for name in ("kill", "pause", "close"):
        p = phase(r, name)
        enters = [e for e in events if e["event"] == "enter" and inside(e["stamp_ns"], p)
                  and "board" in e["reason"]]
        check(enters, f"{name}: no bridge safe state: {events}")
        e = enters[0]
        lag = e["cycle"] - e["last_valid_frame_cycle"]
        print(f"{name}: bridge safe state {lag} cycles ({e['silence_ms']:.1f} ms) after the last "
              f"valid frame")
        check(lag <= limit_cycles, f"{name}: safe state {lag} cycles after the last valid frame "
                                   f"(limit {limit_cycles})")
        check(any(x["event"] == "resume" and x["stamp_ns"] > e["stamp_ns"] for x in events),
              f"{name}: the bridge did not resume: {events}")

    # Reconnection by itself.
    links = s["link_events"]
    ev = {x["event"]: x["stamp_ns"] for x in r["events"]}  # the last of each
    kill = phase(r, "kill")
    hs = [x["stamp_ns"] for x in links if x["event"] == "handshake"]
    board_open = [x["stamp_ns"] for x in r["events"] if x["event"] == "board_open"
                  and inside(x["stamp_ns"], kill)]
    check(board_open, "the relay did not reopen the new emulator's pty")
    after = [t for t in hs if t > board_open[0]]
    check(after, "no handshake with the restarted emulator")
    print(f"kill: new emulator's pty reopened by the relay, handshake {(after[0] - board_open[0]) / 1e6:.0f}"
          f" ms later")
    check("bridge_back" in ev and s["disconnects"] >= 1 and s["reconnects"] >= 1,
          f"the bridge did not reopen its port after the close: {r['events']}, {links}")
    reopen = [x["stamp_ns"] for x in links if x["event"] == "open" and x["stamp_ns"] > ev["open"]]
    hs_close = [t for t in hs if t > ev["open"]]
    check(reopen and hs_close, f"no reopen and handshake after the pty came back: {links}")
    print(f"close: port reopened {(reopen[0] - ev['open']) / 1e6:.0f} ms after the pty came back "
          f"({(reopen[0] - ev['close']) / 1e6:.0f} ms after it closed), handshake "
          f"{(hs_close[0] - reopen[0]) / 1e6:.0f} ms later")
    check(s["handshakes"] >= 3, f"{s['handshakes']} handshakes: expected the first, after the "
                                f"kill and after the close")

    # The board's FAULT during the mute, received by the bridge.
    mute, after_mute = phase(r, "mute"), phase(r, "after-mute")
    sent = [f for f in b["faults"] if f["reason"] == 2 and inside(f["stamp_ns"], mute)]
    got = [f for f in s["board_faults"] if f["reason"] == 2
           and mute["start_ns"] <= f["stamp_ns"] <= after_mute["end_ns"]]
    check(sent, f"mute: the board sent no FAULT reason 2: {b['faults']}")
    check(got, f"mute: the bridge received no FAULT reason 2: {s['board_faults']}")
    print(f"mute: board FAULT (link timeout) sent {(sent[0]['stamp_ns'] - mute['start_ns']) / 1e6:.0f}"
          f" ms after the mute began, received by the bridge "
          f"{(got[0]['stamp_ns'] - sent[0]['stamp_ns']) / 1e6:.1f} ms later; "
          f"{b['faults_sent']} FAULTs sent, {s['board_faults_received']} received in the session")

    # The link-quality trip: link bad -> ESTOP -> safe state -> a new handshake after it.
    trip, after_trip = phase(r, "trip"), phase(r, "after-trip")
    bad = [e for e in events if e["event"] == "enter" and "link bad" in e["reason"]]
    # The window lags by up to its length (1 s): a verdict may come that late after the phase.
    window_ns = int(s["link_quality"]["window_ms"] * 1e6)
    check(bad and all(trip["start_ns"] <= e["stamp_ns"] <= trip["end_ns"] + window_ns
                      for e in bad),
          f"link bad must be declared in (or one window after) the trip phase only: {bad}")
    print(f"trip: {bad[0]['reason']}, {(bad[0]['stamp_ns'] - trip['start_ns']) / 1e6:.0f} ms "
          f"into BER 1e-3; {s['estops_sent']} ESTOPs sent, {b['estops']} received by the board; "
          f"max window ratio seen {s['link_quality']['max_ratio_seen']:.3f}")
    check(s["estops_sent"] >= 1 and b["estops"] >= 1, "no ESTOP reached the board")
    back = [e for e in events if e["event"] == "resume" and "link quality back" in e["reason"]]
    check(back and back[0]["stamp_ns"] > bad[0]["stamp_ns"], f"link bad never left: {events}")
    check(any(t > back[0]["stamp_ns"] for t in hs), "no handshake after the link-bad state")

    # The board's own timeout during the pause and the close, and its resumption.
    for name in ("pause", "close"):
        p = phase(r, name)
        check(any(x["event"] == "enter" and inside(x["stamp_ns"], p)
                  for x in b["safe_state_events"]), f"{name}: the board did not enter its safe state")
        check(any(x["event"] == "resume" and x["stamp_ns"] > p["end_ns"]
                  for x in b["safe_state_events"]), f"{name}: the board did not resume")

    # Tracking: the emulator's 0.5 s windows.
    windows = b["reported_error_windows"]

    def within(p):
        return [w for w in windows if w["start_ns"] >= p["start_ns"] and w["end_ns"] <= p["end_ns"]]

    def ok(w):
        return (w["e1_m"] < E12_MAX_M and w["e2_m"] < E12_MAX_M and w["e3_rad"] < E3_MAX_RAD)

    # The true along-track error e1 (Eq. (40) cannot see it) at the end of the settling: while
    # the robot keeps pace with the reference it stays there; a robot standing still falls behind
    # by nu_r = 7.5 mm/s, so a 2 mm band catches 0.27 s of standing.
    ref_e1 = [w for w in windows if w["end_ns"] <= phase(r, "settle")["end_ns"]][-1]["truth_e1_m"]
    for name in [f"ber-{x}" for x in BERS]:
        ws = within(phase(r, name))
        check(len(ws) >= 3, f"{name}: only {len(ws)} error windows")
        drift = max(abs(w["truth_e1_m"] - ref_e1) for w in ws)
        print(f"{name}: max |e2| {max(w['e2_m'] for w in ws) * 1e3:.4f} mm, max |e3| "
              f"{max(w['e3_rad'] for w in ws):.5f} rad reported; true e2 "
              f"{max(w['truth_e2_m'] for w in ws) * 1e3:.4f} mm, e1 drift {drift * 1e3:.3f} mm; "
              f"safe cycles {sum(w['safe_cycles'] for w in ws)}")
        check(all(ok(w) and w["truth_e2_m"] < E12_MAX_M for w in ws),
              f"{name}: tracking lost: {ws}")
        check(drift < E1_DRIFT_MAX_M, f"{name}: the robot fell {drift * 1e3:.2f} mm behind")
    for name in ("after-trip", "after-mute", "after-pause", "after-close"):
        ws = within(phase(r, name))
        check(len(ws) >= 2, f"{name}: only {len(ws)} error windows")
        last, prev = ws[-1], ws[-2]
        pace = abs(last["truth_e1_m"] - prev["truth_e1_m"])
        print(f"{name}: the outage left the robot {(last['truth_e1_m'] - ref_e1) * 1e3:.2f} mm "
              f"behind; last 0.5 s: e1 change {pace * 1e3:.3f} mm, reported |e2| "
              f"{last['e2_m'] * 1e3:.4f} mm, true |e2| {last['truth_e2_m'] * 1e3:.4f} mm")
        check(ok(last) and last["truth_e2_m"] < E12_MAX_M and last["safe_cycles"] == 0,
              f"{name}: tracking did not resume: {ws}")
        check(pace < 0.5e-3, f"{name}: the robot does not keep pace again: {ws}")
    fin = b["final_reported"]
    print(f"final reported errors: e1 {fin['e1_m'] * 1e3:.4f} mm, e2 {fin['e2_m'] * 1e3:.4f} mm, "
          f"e3 {fin['e3_rad']:.5f} rad")


if __name__ == "__main__":
    main(test)
