"""Shared by the hil tests: run tests/hil/run-in-vm and collect what it did."""
import os
import re
import subprocess
import sys
import time

import canmatrix


class VmRun:
    """One finished run-in-vm: exit status, stdout, stderr (text) and wall time (s)."""

    def __init__(self, rc, out, err, elapsed_s):
        self.rc, self.out, self.err, self.elapsed_s = rc, out, err, elapsed_s

    def describe(self):
        return "rc=%d after %.1f s\n--- stdout ---\n%s\n--- stderr ---\n%s" % (
            self.rc, self.elapsed_s, self.out, self.err)


def start_vm(harness, args, env=None):
    """Starts `harness ARGS` (non-blocking); pass the result to finish_vm."""
    full_env = dict(os.environ)
    full_env.update(env or {})
    t0 = time.monotonic()
    proc = subprocess.Popen([harness] + list(args), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, env=full_env)
    return proc, t0


def finish_vm(started, limit_s=600):
    proc, t0 = started
    out, err = proc.communicate(timeout=limit_s)
    return VmRun(proc.returncode, out.decode("utf-8", "replace"),
                 err.decode("utf-8", "replace"), time.monotonic() - t0)


def run_vm(harness, args, env=None, limit_s=600):
    return finish_vm(start_vm(harness, args, env), limit_s)


class Checks:
    """Collects failed checks so one VM run reports everything that is wrong at once."""

    def __init__(self):
        self.failures = []

    def check(self, ok, what, detail=""):
        if not ok:
            self.failures.append(what + (("\n" + detail) if detail else ""))
        print(("ok   " if ok else "FAIL ") + what, flush=True)

    def finish(self):
        if self.failures:
            print("\n%d check(s) failed:\n%s" % (len(self.failures),
                                                 "\n\n".join(self.failures)), file=sys.stderr)
            sys.exit(1)
        print("all checks passed")


# ---- candump -L captures of the guard's bus (shared by the daemon tests) ----
CANDUMP_LINE = re.compile(r"^\((\d+)\.(\d{6})\) (\S+) ([0-9A-F]{3})#([0-9A-F]*)$")
RINGGUARD_IDS = {0x0A0, 0x0A1, 0x180, 0x181, 0x182, 0x183}


def crc8_j1850(data):
    """CRC-8 SAE J1850 (poly 0x1D, init and xor-out 0xFF), bitwise: independent of bus/e2e."""
    crc = 0xFF
    for byte in data:
        crc ^= byte
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc ^ 0xFF


assert crc8_j1850(b"123456789") == 0x4B


def read_capture(path):
    """[(time_s, id, data)] and the lines that are not classic candump -L frames."""
    frames, bad = [], []
    for n, line in enumerate(open(path) if os.path.exists(path) else [], 1):
        m = CANDUMP_LINE.match(line.rstrip("\n"))
        if m is None:
            bad.append((n, line))
        else:
            frames.append((int(m.group(1)) + int(m.group(2)) * 1e-6, int(m.group(4), 16),
                           bytes.fromhex(m.group(5))))
    return frames, bad


def decode_ringguard(db, frames):
    """{id: [(time_s, {signal: value})]} of the ringguard frames, the count canmatrix could not
    decode and the count with a wrong CRC-8."""
    decoded, undecodable, bad_crc = {}, 0, 0
    for t, fid, data in frames:
        if fid not in RINGGUARD_IDS:
            continue
        if len(data) != 8 or crc8_j1850(bytes([fid & 0xFF, fid >> 8]) + data[:7]) != data[7]:
            bad_crc += 1
        try:
            fr = db.frame_by_id(canmatrix.ArbitrationId(fid))
            sig = {k: float(v.phys_value) for k, v in fr.decode(data).items()}
        except Exception:  # noqa: BLE001 - any failure is a finding
            undecodable += 1
            continue
        decoded.setdefault(fid, []).append((t, sig))
    return decoded, undecodable, bad_crc
