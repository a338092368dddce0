#!/usr/bin/env python3
"""What a SIGKILL of wmr-record costs, over several kills: each run records a 10 s real-time
session (tests/recorder/record_sigkill.py's set-up: plant, controller, recorder on the shipped
loopback profile) and SIGKILLs the recorder at a random time between 2 and 7 s; the loss is the
time between the last message the independent reader (@mcap/core) finds in the file and the kill
(CLOCK_REALTIME, the clock of the messages' log_time). The recorder closes a chunk every
--flush-interval (1 s), so the loss should stay near or under 1 s; a host stall adds to it.

    bench/sigkill_loss.py [N]        (default 5 runs, ~12 s each; DDS domain 197)

Needs build/ (WMR_BUILD_DIR) and tests/mcap-js/node_modules (scripts/setup.sh or CI)."""
import random
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "recorder"))
from rectest import verify_js  # noqa: E402
from record_sigkill import kill_mid_session  # noqa: E402

DOMAIN = 197


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    rng = random.Random(11)
    losses = []
    for i in range(n):
        after = rng.uniform(2.0, 7.0)
        with tempfile.TemporaryDirectory(prefix="wmr-sigkill.") as tmp:
            out, killed_ns = kill_mid_session(Path(tmp), DOMAIN, after)
            js = verify_js(out)
        lost = (killed_ns - int(js["last_log_time"])) / 1e9
        losses.append(lost)
        print(f"run {i + 1}: killed {after:.2f} s in, last kept message {lost:.3f} s before the "
              f"kill, {js['messages_per_topic'].get('wmr/ground_truth')} ground-truth samples kept",
              flush=True)
    s = sorted(losses)
    print(f"SIGKILL_LOSS runs={n} p50_s={s[(n - 1) // 2]:.3f} max_s={s[-1]:.3f} "
          f"min_s={s[0]:.3f} flush_interval_s=1.0")


if __name__ == "__main__":
    main()
