#!/usr/bin/env python3
"""wmr-sweep against wmr-sim: every row of a 2 x 2 grid (controllable torch) and of a 3-sample
random sweep (fixed-torch-e2) equals, figure for figure and to the last bit, the summary.json of
a separate `wmr-sim --set ...` process run with the row's own parameter values (the independent
check: wmr-sim shares the loop but not the sweep's expansion, scenario building, thread pool or
table writer). 1 thread and 2 threads write the same table byte for byte. A bad sweep file exits
2 with a message naming the file and the key, and writes nothing.

Usage: sweep_cli_test.py WMR_SWEEP WMR_SIM SOURCE_DIR
"""
import csv
import json
import os
import subprocess
import sys
import tempfile

sweep_exe, sim_exe, src = sys.argv[1:4]
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL:", what)


def run(*args):
    return subprocess.run(list(args), capture_output=True, text=True, timeout=600)


def same(a, b):
    """Both absent, or the same double (the table and summary.json print shortest round trips)."""
    if a in ("", None) or b in ("", None):
        return a in ("", None) and b in ("", None)
    return float(a) == float(b)


def compare_with_sim(tmp, table, scenario, keys):
    with open(table, newline="") as f:
        rows = list(csv.DictReader(f))
    for row in rows:
        out = os.path.join(tmp, "sim-" + os.path.basename(os.path.dirname(table)) + "-" + row["run"])
        sets = []
        for k in keys:
            sets += ["--set", f"{k}={row[k]}"]
        r = run(sim_exe, scenario, "--out", out, "-q", *sets)
        check(r.returncode == 0, f"wmr-sim {sets}: exit {r.returncode}: {r.stderr}")
        if r.returncode != 0:
            continue
        with open(os.path.join(out, "summary.json")) as f:
            s = json.load(f)
        t = s["convergence_time_s"]
        after = s["max_abs_error_after_convergence"] or {}
        changes = s["wheel_sign_changes_after_convergence"]
        expected = {
            "converged": "1" if t is not None else "0",
            "convergence_time_s": t,
            "max_e1_mm": after.get("e1_mm"),
            "max_e2_mm": after.get("e2_mm"),
            "max_e3_deg": after.get("e3_deg"),
            "welding_speed_rms_error_mm_s": s["welding_speed_rms_error_mm_s"],
            "final_e1_mm": s["final_error"]["e1_mm"],
            "final_e2_mm": s["final_error"]["e2_mm"],
            "final_e3_deg": s["final_error"]["e3_deg"],
            "wheel_sign_changes_after": None if t is None else changes["right"] + changes["left"],
            "peak_torque_nm": max(s["peak_torque_nm"]["right"], s["peak_torque_nm"]["left"]),
            "rejected_commands": s["runner"]["rejected_commands"],
        }
        for k, v in expected.items():
            if k == "converged":
                check(row[k] == v, f"{table} run {row['run']}: converged {row[k]} vs wmr-sim {v}")
            else:
                check(same(row[k], v), f"{table} run {row['run']}: {k} {row[k]!r} vs wmr-sim {v!r}")
    return rows


with tempfile.TemporaryDirectory() as tmp:
    scen = os.path.join(src, "scenarios")
    grid = os.path.join(tmp, "grid.yaml")
    with open(grid, "w") as f:
        f.write(f"name: grid\nscenario: {scen}/paper-controllable-sat.yaml\nmode: grid\n"
                "parameters:\n"
                "  - {key: controller.gains.k1, scale: [0.5, 2], count: 2}\n"
                "  - {key: controller.gains.k22, scale: [0.25, 4], count: 2}\n")
    rand = os.path.join(tmp, "random.yaml")
    with open(rand, "w") as f:
        f.write(f"name: random\nscenario: {scen}/fixed-e2-sat.yaml\nmode: random\nsamples: 3\n"
                "seed: 4\nparameters:\n"
                "  - {key: controller.gains.k3, scale: [0.25, 4]}\n"
                "  - {key: controller.gains.k4, scale: [0.25, 4]}\n"
                "  - {key: controller.boundary_layer, range: [0.05, 0.2], spacing: linear}\n")

    for threads in ("1", "2"):
        r = run(sweep_exe, grid, "--out", os.path.join(tmp, "grid" + threads), "--threads", threads)
        check(r.returncode == 0, f"wmr-sweep grid --threads {threads}: exit {r.returncode}: {r.stderr}")
    a = open(os.path.join(tmp, "grid1", "sweep.csv"), "rb").read()
    b = open(os.path.join(tmp, "grid2", "sweep.csv"), "rb").read()
    check(a == b, "sweep.csv differs between 1 and 2 threads")
    rows = compare_with_sim(tmp, os.path.join(tmp, "grid1", "sweep.csv"),
                            os.path.join(scen, "paper-controllable-sat.yaml"),
                            ["controller.gains.k1", "controller.gains.k22"])
    check(len(rows) == 4, f"grid: {len(rows)} rows, want 4")
    check(len({(r["controller.gains.k1"], r["controller.gains.k22"]) for r in rows}) == 4,
          "grid: the 4 rows are not 4 distinct parameter sets")
    for png in ("heatmap_convergence_time.png", "heatmap_max_e2_after_convergence.png",
                "heatmap_welding_speed_error.png"):
        p = os.path.join(tmp, "grid1", png)
        check(os.path.isfile(p) and os.path.getsize(p) > 1000, f"heat map {png} missing or empty")
    stats = json.load(open(os.path.join(tmp, "grid1", "sweep.json")))
    conv = sum(r["converged"] == "1" for r in rows)
    check(stats["runs"] == 4 and stats["converged"] == conv,
          f"sweep.json runs/converged {stats['runs']}/{stats['converged']} vs table 4/{conv}")

    r = run(sweep_exe, rand, "--out", os.path.join(tmp, "random"), "-q")
    check(r.returncode == 0, f"wmr-sweep random: exit {r.returncode}: {r.stderr}")
    rows = compare_with_sim(tmp, os.path.join(tmp, "random", "sweep.csv"),
                            os.path.join(scen, "fixed-e2-sat.yaml"),
                            ["controller.gains.k3", "controller.gains.k4",
                             "controller.boundary_layer"])
    check(len(rows) == 3, f"random: {len(rows)} rows, want 3")

    bad = os.path.join(tmp, "bad.yaml")
    with open(bad, "w") as f:
        f.write(f"name: bad\nscenario: {scen}/fixed-e2-sat.yaml\nmode: grid\nparameters:\n"
                "  - {key: controller.gains.k3, scale: [0.25, 4], count: 2, colour: red}\n")
    out = os.path.join(tmp, "bad-out")
    r = run(sweep_exe, bad, "--out", out)
    check(r.returncode == 2, f"bad sweep: exit {r.returncode}, want 2")
    check(bad in r.stderr and "parameters[0].colour" in r.stderr,
          f"bad sweep: message does not name the file and the key: {r.stderr!r}")
    check(not os.path.exists(out), "bad sweep: created its output folder")

if failures:
    sys.exit(1)
print("wmr-sweep against wmr-sim: all checks passed")
