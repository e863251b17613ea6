"""Shared by the hil tests: run tests/hil/run-in-vm and collect what it did."""
import os
import re
import shutil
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


def daemon_vm_config(src, dst, edit=None):
    """The coarse engine with a 1 ms loop and a crank-angle channel for the VM's timing.

    Under TCG the frames' kernel receive times jitter by milliseconds (the sender and the
    emulated CPU are both bursty), i.e. by tens of degrees at 1500 rpm: the tracker's jump
    tolerance is widened to 90 deg and its slip check to 50 %; a real test cell sends with
    microsecond timing and keeps the shipped tolerances."""
    text = open(src).read()
    text, n1 = re.subn(r"(?m)^step_period_s = .*$", "step_period_s = 1e-3", text)
    text, n2 = re.subn(r"(?m)^telemetry_period_s = .*$", "telemetry_period_s = 0.01", text)
    text, n3 = re.subn(r"(?m)^status_period_s = .*$", "status_period_s = 0.1", text)
    text, n4 = re.subn(r"(?m)^stale_after_s = 0.002 .*$", "stale_after_s = 0.02", text)
    text, n5 = re.subn(r"(?m)^jump_tolerance_deg = .*$", "jump_tolerance_deg = 90.0", text)
    text, n6 = re.subn(r"(?m)^slip_tolerance = .*$", "slip_tolerance = 0.5", text)
    # Overruns under emulation must not hold loop health at ALARM: the bus-off check needs it.
    text, n7 = re.subn(r"(?m)^overrun_escalate_count = .*$", "overrun_escalate_count = 10000",
                       text)
    assert (n1, n2, n3, n4, n5, n6, n7) == (1,) * 7, (n1, n2, n3, n4, n5, n6, n7)
    if edit is not None:
        text = edit(text)
    open(dst, "w").write(text)


def daemon_vm_engine(cli, src, work, edit=None):
    """A fresh work folder with the daemon tests' VM configuration of the coarse
    change-indication engine (daemon_vm_config, then `edit(text)` if given) and its artefact
    (`ringguard tables`, the coarse grid): returns (config path, artefact path)."""
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    cfg = os.path.join(work, "vm.toml")
    daemon_vm_config(os.path.join(src, "tests/data/change_indication/engine.toml"), cfg, edit)
    art = os.path.join(work, "engine.h5")
    subprocess.run([cli, "tables", "-c", cfg, "-o", art, "--grid", "24,9,6,4", "-q"], check=True)
    return cfg, art
