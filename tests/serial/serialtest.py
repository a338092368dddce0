"""Helpers for the serial-bridge tests: the integration helpers plus waiting for a pty link."""
import os
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "integration"))
from wmrtest import SOURCE, TestFailure, binary, check, main, read_json  # noqa: E402,F401

POT_SCENARIO = str(SOURCE / "scenarios/paper-controllable-sat-potentiometer.yaml")


def wait_for_link(path, timeout=10.0):
    """Waits until the symlink `path` (a board emulator's or relay's pty) exists."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if os.path.islink(path) and os.path.exists(path):
            return
        time.sleep(0.05)
    raise TestFailure(f"{path} did not appear within {timeout} s")


def stop(*procs, timeout=10):
    """SIGTERM, then wait; kill what does not stop. Returns the exit codes."""
    for p in procs:
        if p.poll() is None:
            p.terminate()
    codes = []
    for p in procs:
        try:
            codes.append(p.wait(timeout))
        except Exception:
            p.kill()
            codes.append(p.wait())
    return codes
