"""A 10 s real-time session: no safe-state entry, under 1 % of cycles late, and the host's
packets off loopback during it no more than 10 above an idle window of the same length measured
in the same run. That counter is host-wide (other processes of this machine send through eth0 as
well), so this bound is a smoke check only; the exact claim, 0 packets off loopback, is checked
where nothing else can send: tests/integration/loopback_only_netns.py, in a namespace of its own.
Lateness is counted in the plant's own cycles: slots it slept through (a host stall) published
no sample, so they are `slept_cycles`, neither late nor towards the command timeout
(tests/integration/host_stall.py checks that rule)."""
import time

from wmrtest import SOURCE, binary, check, main, non_loopback_tx_packets, read_json, run


def test(tmp):
    out = tmp / "rt"
    before = non_loopback_tx_packets()
    t0 = time.monotonic()
    r = run([binary("wmr-hil"), "run", str(SOURCE / "sessions/paper-controllable-sat-realtime.yaml"),
             "--out", str(out), "--domain", "214", "--duration", "10", "--quiet"], timeout=120)
    busy = time.monotonic() - t0
    during = non_loopback_tx_packets() - before
    check(r.returncode == 0, f"wmr-hil failed ({r.returncode}): {r.stderr[-2000:]}")
    idle_start = non_loopback_tx_packets()
    time.sleep(min(busy, 15.0))
    idle = non_loopback_tx_packets() - idle_start
    print(f"packets sent off loopback: {during} during the session, {idle} in an idle window")
    check(during <= idle + 10, f"{during} packets left loopback during the session ({idle} idle)")

    s = read_json(out / "summary.json")
    plant = s["processes"]["plant"]["stats"]
    cycles = plant["cycles"]
    late = plant["late_commands"]
    print(f"{cycles} cycles ({plant['slept_cycles']} slept through), {late} late commands, "
          f"{plant['safe_state_entries']} safe-state entries, "
          f"loop latency {plant.get('loop_latency_us')}")
    check(cycles == 1001, f"{cycles} cycles, want 1001")
    check(plant["safe_state_entries"] == 0, f"safe state entered: {plant['safe_state_events']}")
    check(late < 0.01 * cycles, f"{late} of {cycles} cycles late (limit 1 %)")
    check(s["convergence_time_s"] is not None and s["convergence_time_s"] < 3.0,
          f"did not converge like the paper: {s['convergence_time_s']}")


if __name__ == "__main__":
    main(test)
