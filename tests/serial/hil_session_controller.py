"""HIL session, controller role, through wmr-hil: sessions/hil-controller-emulated.yaml (wmr-plant
in real time + wmr-board-sim --role controller behind a pty + wmr-serial-bridge --role
controller), 15 s. The board's fixed-point law keeps the paper's convergence: in summary.json the
observable errors e2, e3 converge in under 3 s (e1 is not observable through the potentiometers,
Eq. (40), so convergence_time_s stays null, as in the SIL run of the same scenario), e2 and e3
end converged. The fixed-point law's agreement with the float law is checked by an independent
observer in hil_controller.py; here the board's own comparison is only printed.
Safe-state entries and late commands are printed, not checked: on a loaded VM a 50 ms host stall
of the emulator is a link loss by design (and then e1, which nothing observes, drifts)."""
import subprocess
import time

from serialtest import SOURCE, binary, check, main, read_json

DOMAIN = "125"


def test(tmp):
    t0 = time.monotonic()
    p = subprocess.run([binary("wmr-hil"), "run", str(SOURCE / "sessions/hil-controller-emulated.yaml"),
                        "--out", str(tmp / "hil"), "--domain", DOMAIN, "--quiet"],
                       capture_output=True, text=True, timeout=55)
    print(f"HIL session: exit {p.returncode} in {time.monotonic() - t0:.1f} s")
    check(p.returncode == 0, f"wmr-hil exit {p.returncode}: {p.stderr[-3000:]}")
    s = read_json(tmp / "hil/summary.json")
    procs = s["processes"]
    check(set(procs) >= {"plant", "controller.board", "controller.bridge"},
          f"processes {list(procs)}")
    for name in ("plant", "controller.board", "controller.bridge"):
        check(procs[name]["exit_code"] == 0, f"{name} exit {procs[name]['exit_code']}")
    check(s["ground_truth_source"] == "simulator", s["ground_truth_source"])
    conv = s["convergence_observable"]
    d = procs["controller.board"]["stats"]["fixed_vs_float_max_abs"]
    dds = s["dds"]
    print(f"convergence (e2, e3): {conv['time_s']} s; convergence (e1, e2, e3): "
          f"{s['convergence_time_s']}; final error {s['final_error']}; "
          f"{dds['ground_truth_received']}/{dds['ground_truth_expected']} ground truth; "
          f"safe-state entries {dds['safe_state_entries']}; late commands {dds['late_commands']}; "
          f"fixed vs float {d}")
    check(conv["time_s"] is not None and conv["time_s"] < 3.0,
          f"e2, e3 did not converge within 3 s: {conv}")
    check(abs(s["final_error"]["e2_mm"]) < 0.5, f"final e2: {s['final_error']}")
    check(dds["ground_truth_received"] >= 1400, f"too few ground-truth samples: {dds}")
    check(abs(s["final_error"]["e3_deg"]) < 0.5, f"final e3: {s['final_error']}")


if __name__ == "__main__":
    main(test)
