"""Swap mode: the recorded wmr/sensor of a lockstep session fed to a live wmr-controller. The same
controller answers with bit-identical commands (exit 0); one with k1 = 2.0 diverges (exit 1) at the
first sample where k1 changes the command, which wmr-sim with and without the override locates
independently (the first row whose applied torques differ)."""
import json

from rectest import (SCENARIO, binary, check, csv_rows, main, record_session, run,
                     start_controller, stop)

DOMAIN = 153


def swap(tmp, domain, extra, name):
    ctrl = start_controller(tmp, domain, "lockstep", extra, name=name)
    try:
        report = tmp / f"{name}.json"
        r = run([binary("wmr-replay"), str(tmp / "run.mcap"), "--swap-controller", "--domain",
                 str(domain), "--report", str(report)], 60)
        print(r.stdout)
    finally:
        stop(ctrl)
    return r, json.loads(report.read_text()) if report.exists() else None


def first_differing_row(tmp):
    for name, extra in (("sim_a", []), ("sim_b", ["--set", "controller.gains.k1=2.0"])):
        r = run([binary("wmr-sim"), SCENARIO, "--set", "duration_s=10", "--out",
                 str(tmp / name), "-q"] + extra, 60)
        check(r.returncode == 0, f"wmr-sim: {r.stderr}")
    _, a = csv_rows(tmp / "sim_a/samples.csv")
    _, b = csv_rows(tmp / "sim_b/samples.csv")
    for k, (x, y) in enumerate(zip(a, b)):
        if (x["tau_r"], x["tau_l"], x["ldot"]) != (y["tau_r"], y["tau_l"], y["ldot"]):
            return k
    return None


def test(tmp):
    record_session(tmp, DOMAIN, duration=10)
    r, same = swap(tmp, DOMAIN + 1, [], "same")
    check(r.returncode == 0, f"same controller: exit {r.returncode} {r.stderr[-1500:]}")
    check(same["identical"] and same["compared"] == 1001 and same["missing_live"] == 0,
          f"same controller: {same}")

    r, other = swap(tmp, DOMAIN + 2, ["--set", "controller.gains.k1=2.0"], "k1")
    check(r.returncode == 1, f"k1=2.0: exit {r.returncode} {r.stderr[-1500:]}")
    check(not other["identical"], "k1=2.0 reported identical")
    expected = first_differing_row(tmp)
    print(f"k1=2.0: first divergent seq {other['first_divergent_seq']}; wmr-sim's first differing "
          f"row {expected}")
    check(other["first_divergent_seq"] == expected,
          f"first divergent seq {other['first_divergent_seq']}, wmr-sim says {expected}")
    check(other["fields"]["tau_rw_nm"]["max_abs_diff"] > 0, "no torque difference reported")


if __name__ == "__main__":
    main(test)
