"""Helpers for the cross-process tests: start wmr-hil processes, read their outputs.

Every process these tests start uses the shipped loopback-only profiles (the default); each
test uses its own DDS domain so tests can run side by side.
"""
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

SOURCE = Path(__file__).resolve().parents[2]


class TestFailure(Exception):
    pass


def check(condition, message):
    if not condition:
        raise TestFailure(message)


def build_dir():
    return Path(os.environ.get("WMR_BUILD_DIR", SOURCE / "build"))


def binary(name):
    b = build_dir()
    for sub in ("plant_server", "controller", "sim", "launcher", "recorder", "serial_bridge",
                "tests"):
        p = b / sub / name
        if p.exists():
            return str(p)
    raise TestFailure(f"{name} not found under {b}")


def non_loopback_tx_packets():
    """Sum of tx_packets over every interface but lo."""
    total = 0
    for iface in Path("/sys/class/net").iterdir():
        if iface.name == "lo":
            continue
        try:
            total += int((iface / "statistics" / "tx_packets").read_text())
        except OSError:
            pass
    return total


def run(args, timeout, **kw):
    return subprocess.run(args, capture_output=True, text=True, timeout=timeout, **kw)


def read_json(path):
    with open(path) as f:
        return json.load(f)


def main(test):
    """Runs test(tmpdir) and prints a closing line ctest's log shows."""
    import tempfile
    with tempfile.TemporaryDirectory(prefix="wmr-it-") as tmp:
        try:
            test(Path(tmp))
        except TestFailure as e:
            print(f"FAIL: {e}")
            print("0 passed, 1 failed")
            sys.exit(1)
    print("1 passed, 0 failed")
