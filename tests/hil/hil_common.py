"""Shared by the hil tests: run tests/hil/run-in-vm and collect what it did."""
import os
import subprocess
import sys
import time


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
