"""A bad PKI stops a secured session before any process starts, with a message that says what
to fix (exit 2): no such folder; a PKI without the launcher's identity; a launcher certificate
issued by another CA; a recorder whose certificate file is missing (the recorder exits at once,
the run fails naming it, and its log names the file). Then the recorder's certificate is issued
again with the same CAs (a rotation) and the session runs. Each message is checked for the file and the reason."""
import shutil

from wmrtest import SOURCE, binary, check, main, make_pki, run

SESSION = str(SOURCE / "sessions/paper-controllable-sat-lockstep.yaml")


def hil(tmp, name, pki, timeout=60):
    return run([binary("wmr-hil"), "run", SESSION, "--out", str(tmp / name), "--domain", "232",
                "--duration", "1", "--security", str(pki)], timeout=timeout)


def test(tmp):
    r = hil(tmp, "none", tmp / "nowhere")
    check(r.returncode == 2 and "no such folder" in r.stderr and "make-pki.sh" in r.stderr,
          f"missing PKI folder: exit {r.returncode}: {r.stderr[-1500:]}")

    pki = make_pki(tmp / "pki", ["plant", "controller"])
    r = hil(tmp, "nolauncher", pki)
    want = f"has no identity 'launcher' (no folder {pki / 'launcher'})"
    check(r.returncode == 2 and want in r.stderr,
          f"PKI without the launcher's identity: exit {r.returncode}: {r.stderr[-1500:]}")

    other = make_pki(tmp / "other", ["launcher"])
    (pki / "launcher").mkdir()
    for f in ("cert.pem", "key.pem", "permissions.p7s"):
        shutil.copy(other / "launcher" / f, pki / "launcher")
    r = hil(tmp, "otherca", pki)
    check(r.returncode == 2 and "does not verify against the identity CA" in r.stderr and
          "another CA" in r.stderr,
          f"launcher certificate of another CA: exit {r.returncode}: {r.stderr[-1500:]}")

    # The launcher's identity is good now, the recorder's certificate is missing: the recorder
    # exits at once and the run fails naming it.
    shutil.rmtree(pki / "launcher")
    make_pki(pki, ["launcher", "recorder"])
    (pki / "recorder" / "cert.pem").unlink()
    r = hil(tmp, "norecorder", pki, timeout=90)
    log = (tmp / "norecorder" / "recorder.log").read_text()
    check(r.returncode == 1 and "recorder" in r.stderr,
          f"PKI without the recorder's identity: exit {r.returncode}: {r.stderr[-1500:]}")
    check(f"'{pki / 'recorder' / 'cert.pem'}' does not exist" in log,
          f"recorder.log does not say which file is missing:\n{log[-1500:]}")
    # Rotation (docs/SECURITY.md): the recorder's certificate issued again with the same CAs,
    # every other identity keeping its own: the session runs.
    old_plant = (pki / "plant" / "cert.pem").read_bytes()
    make_pki(pki, ["recorder"])
    check((pki / "plant" / "cert.pem").read_bytes() == old_plant, "rotation touched the plant")
    r = hil(tmp, "rotated", pki, timeout=90)
    check(r.returncode == 0, f"after rotating the recorder: exit {r.returncode}: {r.stderr[-1500:]}")
    print("bad PKIs refused with the file and the reason; a rotated certificate joins")


if __name__ == "__main__":
    main(test)
