#!/usr/bin/python3
"""hil.vm_exit_codes: run-in-vm's contract — exit status, output, options, failure codes.

Without a VM: --help, usage errors and a missing qemu give the documented status (0, 125).
Three VM runs (the first two at the same time, so parallel VMs are exercised too):
  A  `exit 7` → 7; stdout is exactly the command's stdout+stderr (no kernel noise, no marker,
     LF line ends, a last line without newline kept as is, a marker-like line printed by
     the command passed through); --env, --cwd, --share (a file written inside appears on
     the host), the root is read-only, /tmp writable.
  B  the command resets the VM (sysrq) → 126 "no exit status", its output so far shown.
  C  `sleep 1000` with a short --timeout → 124 within the timeout plus the kill grace, after
     the command had started (its first line is printed).
Every run uses a private TMPDIR, which must be empty afterwards (job files cleaned up).

usage: test_vm_exit_codes.py RUN_IN_VM
"""
import math
import os
import sys
import tempfile

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
from hil_common import Checks, finish_vm, run_vm, start_vm

KILL_GRACE_S = 15  # run-in-vm: TERM, up to 5 s, KILL; plus Python and scheduling slack


def main():
    harness = sys.argv[1]
    c = Checks()
    with tempfile.TemporaryDirectory(prefix="rg-hil-exit-") as top:
        tmpdir = os.path.join(top, "tmp")
        share = os.path.join(top, "share")
        os.mkdir(tmpdir)
        os.mkdir(share)
        env = {"TMPDIR": tmpdir}

        def tmp_clean(what):
            left = os.listdir(tmpdir)
            c.check(left == [], "%s: no job files left in TMPDIR" % what, str(left))

        # --- no VM needed ---
        r = run_vm(harness, ["--help"], env)
        c.check(r.rc == 0 and all(("%d" % n) in r.out for n in (124, 125, 126)),
                "--help exits 0 and documents 124/125/126", r.describe())
        r = run_vm(harness, ["--timeout", "soon", "--", "true"], env)
        c.check(r.rc == 125 and "--timeout" in r.err and len(r.err.splitlines()) == 1,
                "bad --timeout: 125 with a one-line message", r.describe())
        r = run_vm(harness, ["--share", os.path.join(top, "missing"), "--", "true"], env)
        c.check(r.rc == 125 and "not an existing directory" in r.err,
                "missing --share dir: 125", r.describe())
        r = run_vm(harness, ["--", "true"], dict(env, RINGGUARD_HIL_QEMU="/nonexistent/qemu"))
        c.check(r.rc == 125 and "qemu-system-x86" in r.err,
                "qemu missing: 125 naming package qemu-system-x86", r.describe())
        tmp_clean("usage errors")

        # --- A and B at the same time ---
        script_a = ("printf 'out-1\\n'; printf 'err-1\\n' >&2; echo 'RINGGUARD-VM-EXIT 0';"
                    " echo \"FOO=$FOO\"; pwd; echo written >result.txt;"
                    " if touch /etc/rg-hil-probe 2>/dev/null; then echo root-writable; fi;"
                    " echo tmp >/tmp/probe && echo tmp-writable;"
                    " printf 'last-no-newline'; exit 7")
        foo = "x y'z \"q\" $HOME"
        started_a = start_vm(harness, ["--share", share, "--cwd", share, "--env", "FOO=" + foo,
                                       "--", "sh", "-c", script_a], env)
        started_b = start_vm(harness, ["--", "sh", "-c", "echo before-reset;"
                                       " echo b >/proc/sysrq-trigger; sleep 100"], env)
        a = finish_vm(started_a)
        b = finish_vm(started_b)
        print("VM run A: rc=%d, %.1f s; B: rc=%d, %.1f s" % (a.rc, a.elapsed_s, b.rc, b.elapsed_s))

        c.check(a.rc == 7, "A: exit 7 inside → 7", a.describe())
        expected = ("out-1\nerr-1\nRINGGUARD-VM-EXIT 0\nFOO=%s\n%s\ntmp-writable\n"
                    "last-no-newline" % (foo, share))
        c.check(a.out == expected, "A: stdout is exactly the command's output",
                "expected %r\ngot      %r" % (expected, a.out))
        c.check(a.err == "", "A: nothing from the harness on stderr", a.err)
        try:
            result = open(os.path.join(share, "result.txt")).read()
        except OSError as e:
            result = str(e)
        c.check(result == "written\n", "A: file written in the --share dir is on the host", result)

        c.check(b.rc == 126, "B: VM reset by the command → 126", b.describe())
        c.check(b.out == "before-reset\n", "B: output before the reset shown", repr(b.out))
        c.check("without reporting" in b.err, "B: message says no exit status was reported", b.err)
        tmp_clean("A and B")

        # --- C: timeout. The limit leaves the command ~10 s of sleep after a boot as slow
        # as A's (measured now, on this machine, under its current load).
        limit = max(20, int(math.ceil(1.5 * a.elapsed_s)) + 10)
        r = run_vm(harness, ["--timeout", str(limit), "--", "sh", "-c",
                             "echo started; exec sleep 1000"], env)
        print("VM run C: --timeout %d → rc=%d after %.1f s" % (limit, r.rc, r.elapsed_s))
        c.check(r.rc == 124, "C: hanging command → 124", r.describe())
        c.check(r.out.startswith("started"), "C: the command had started before the kill",
                r.describe())
        c.check(r.elapsed_s <= limit + KILL_GRACE_S,
                "C: ended within --timeout %d s + %d s grace" % (limit, KILL_GRACE_S), r.describe())
        c.check("timed out" in r.err, "C: message says timed out", r.err)
        tmp_clean("C")
    c.finish()


if __name__ == "__main__":
    main()
