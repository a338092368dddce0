"""A plant with no controller fails with a clear message and exit code 3 instead of hanging."""
import time

from wmrtest import SOURCE, binary, check, main, run


def test(tmp):
    t0 = time.monotonic()
    r = run([binary("wmr-plant"), "--scenario", str(SOURCE / "scenarios/paper-controllable-sat.yaml"),
             "--domain", "212", "--pacing", "lockstep", "--startup-timeout", "2"], timeout=30)
    elapsed = time.monotonic() - t0
    check(r.returncode == 3, f"exit code {r.returncode}, want 3; stderr: {r.stderr}")
    check("no controller after 2.0 s" in r.stderr and "wmr/command has no writer" in r.stderr,
          f"unclear message: {r.stderr}")
    check(elapsed < 20, f"took {elapsed:.1f} s to give up")
    bad = run([binary("wmr-plant"), "--scenario", str(SOURCE / "scenarios/paper-controllable-sat.yaml"),
               "--set", "controller.gains.q1=-1", "--domain", "212"], timeout=30)
    check(bad.returncode == 2 and "controller.gains.q1" in bad.stderr,
          f"bad config: exit {bad.returncode}, stderr {bad.stderr}")


if __name__ == "__main__":
    main(test)
