"""wmr-export, wmr-replay and wmr-plot on input that is not a good recording (missing, empty, not
MCAP, truncated, bit-flipped): exit 2 with a message naming the problem, never a crash."""
from rectest import binary, check, main, run, start_recorder, stop

DOMAIN = 156


def test(tmp):
    # A short recording: with nobody else on the domain the recorder records its own wmr/health.
    good = tmp / "good.mcap"
    rec = start_recorder(tmp, DOMAIN, good, extra=["--duration", "2.5"])
    check(rec.wait(20) == 0, f"wmr-record exit {rec.returncode}")
    r = run([binary("wmr-export"), str(good), "--topic", "wmr/health"], 30)
    check(r.returncode == 0 and r.stdout.startswith("robot_id,process,"),
          f"good file: exit {r.returncode} {r.stderr}")
    data = good.read_bytes()

    cases = {
        "missing": (tmp / "nope.mcap", None, "cannot read"),
        "empty": (tmp / "empty.mcap", b"", "not a readable MCAP"),
        "text": (tmp / "text.mcap", b"hello, this is not MCAP\n" * 20, "not a readable MCAP"),
        "truncated": (tmp / "truncated.mcap", data[: len(data) * 2 // 3], "incomplete"),
    }
    flipped = bytearray(data)
    flipped[len(data) // 3] ^= 0x10
    # One bit flipped a third of the way in: inside a chunk or the data section, so a CRC
    # (chunk or data section) no longer matches, and the message must say so.
    cases["flipped"] = (tmp / "flipped.mcap", bytes(flipped), "CRC mismatch")
    for name, (path, content, message) in cases.items():
        if content is not None:
            path.write_bytes(content)
        for tool, args in (("wmr-export", ["--topic", "wmr/health"]),
                           ("wmr-replay", ["--domain", str(DOMAIN), "--rate", "0"]),
                           ("wmr-plot", ["--out", str(tmp / "plot")])):
            r = run([binary(tool), str(path)] + args, 30)
            print(f"{name:9} {tool:10} exit {r.returncode}: {r.stderr.strip().splitlines()[-1:]}")
            check(r.returncode == 2, f"{tool} on {name} input: exit {r.returncode}: {r.stderr}")
            check(message in r.stderr and str(path.name) in r.stderr,
                  f"{tool} on {name}: unclear message: {r.stderr}")


if __name__ == "__main__":
    main(test)
