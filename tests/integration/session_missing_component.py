"""A session whose controller is missing fails with a clear message instead of hanging."""
import time

from wmrtest import SOURCE, binary, check, main, run


def test(tmp):
    session = tmp / "no-controller.yaml"
    session.write_text(f"""base: {SOURCE}/sessions/paper-controllable-sat-lockstep.yaml
name: no-controller
startup_timeout_s: 2
components:
  controller: {{kind: none}}
""")
    t0 = time.monotonic()
    r = run([binary("wmr-hil"), "run", str(session), "--out", str(tmp / "out"), "--domain", "215",
             "--quiet"], timeout=90)
    elapsed = time.monotonic() - t0
    print(r.stderr[-1500:])
    check(r.returncode != 0, "the session succeeded without a controller")
    check("wmr/command has no writer" in r.stderr or "no controller" in r.stderr,
          "the message does not say that the controller is missing")
    check(elapsed < 60, f"took {elapsed:.0f} s to fail")


if __name__ == "__main__":
    main(test)
