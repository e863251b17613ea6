#!/usr/bin/python3
"""hil.vm_vcan: SocketCAN inside the microVM, checked from the host.

One VM run: `ip -details` shows vcan0/vcan1 as vcan links and no other interface but lo;
can-utils `candump -L` on each interface records what `cansend` and python-can send into a
--share directory; python-can (socketcan) receives a frame that cansend sent and sends one
that candump records. The host then reads the shared files and checks the exact candump -L
line format `(1700000000.123456) vcan0 123#DEADBEEF` — can-utils and python-can are
independent of each other and of the harness.

usage: test_vm_vcan.py RUN_IN_VM
"""
import json
import os
import re
import sys
import tempfile
import time

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
from hil_common import Checks, run_vm

IN_VM_SH = r"""
set -eu
S=$1
ip -details link show vcan0 >"$S/ip-vcan0.txt"
ip -details link show vcan1 >"$S/ip-vcan1.txt"
ls /sys/class/net >"$S/netdevs.txt"
candump -L -n 5 vcan0 >"$S/candump-vcan0.log" &
dump0=$!
candump -L -n 1 vcan1 >"$S/candump-vcan1.log" &
dump1=$!
# Both candump sockets bound before anything is sent (one raw receiver per interface).
i=0
until [ "$(grep -cE '^ +vcan[01] ' /proc/net/can/rcvlist_all)" -ge 2 ]; do
  i=$((i + 1)); [ "$i" -le 200 ] || { echo "candump did not bind within 20 s"; exit 3; }
  sleep 0.1
done
cansend vcan0 123#DEADBEEF
cansend vcan0 1F334455#0102030405060708
cansend vcan0 1A0##311223344556677889900AABBCCDDEEFF
/usr/bin/python3 "$S/in_vm_pycan.py" "$S/pycan.json"
# Last, so a vcan0 frame leaking into vcan1 would be what candump -n 1 records there.
cansend vcan1 7FF#C0FFEE
wait "$dump0" "$dump1"
echo in-vm-done
"""

IN_VM_PY = r"""
import json, subprocess, sys
import can
out = {}
with can.interface.Bus(interface="socketcan", channel="vcan0") as rx, \
     can.interface.Bus(interface="socketcan", channel="vcan0") as tx:
    subprocess.run(["cansend", "vcan0", "5A5#A5"], check=True)
    m = rx.recv(timeout=10)
    out["from_cansend"] = None if m is None else [m.arbitration_id, m.is_extended_id, m.data.hex()]
    tx.send(can.Message(arbitration_id=0x321, data=b"\x01\x02\x03", is_extended_id=False))
    m = rx.recv(timeout=10)
    out["from_python_can"] = None if m is None else [m.arbitration_id, m.is_extended_id, m.data.hex()]
json.dump(out, open(sys.argv[1], "w"))
"""

LINE = re.compile(r"^\((\d{10})\.(\d{6})\) (vcan[01]) (\S+)$")


def read(path):
    try:
        with open(path) as f:
            return f.read()
    except OSError as e:
        return "<unreadable: %s>" % e


def check_ip(c, text, dev):
    lines = text.splitlines()
    c.check(bool(lines) and re.match(r"^\d+: %s: <[^>]*\bUP\b[^>]*>" % dev, lines[0]) is not None,
            "%s is up (ip link)" % dev, text)
    c.check(any(re.match(r"^\s+link/can\b", l) for l in lines), "%s is link/can" % dev, text)
    # -details prints the link kind at the start of its own line: "    vcan numtxqueues ..."
    c.check(any(re.match(r"^\s+vcan\s", l) for l in lines), "%s has kind vcan (ip -details)" % dev,
            text)


def check_dump(c, text, dev, expected):
    """candump -L lines: exact format, expected payloads in order, sane time stamps."""
    lines = text.splitlines()
    parsed = [LINE.match(l) for l in lines]
    c.check(all(parsed) and len(lines) > 0, "candump -L %s lines have the form "
            "'(1700000000.123456) %s ID#DATA'" % (dev, dev), text)
    got = [m.group(4) for m in parsed if m]
    c.check([m.group(3) for m in parsed if m] == [dev] * len(got), "candump %s names %s" % (dev, dev),
            text)
    c.check(got == expected, "candump %s recorded %s" % (dev, expected), "got %s" % got)
    stamps = [float(m.group(1) + "." + m.group(2)) for m in parsed if m]
    c.check(stamps == sorted(stamps), "candump %s time stamps do not decrease" % dev, text)
    # The guest clock starts from the emulated RTC (host time): plausibility only.
    c.check(all(abs(s - time.time()) < 3600 for s in stamps),
            "candump %s time stamps are Unix times near now" % dev, text)


def main():
    harness = sys.argv[1]
    c = Checks()
    with tempfile.TemporaryDirectory(prefix="rg-hil-vcan-") as share:
        with open(os.path.join(share, "in_vm.sh"), "w") as f:
            f.write(IN_VM_SH)
        with open(os.path.join(share, "in_vm_pycan.py"), "w") as f:
            f.write(IN_VM_PY)
        run = run_vm(harness, ["--timeout", "150", "--share", share, "--cwd", share, "--",
                               "/bin/sh", os.path.join(share, "in_vm.sh"), share])
        print("VM run: rc=%d, %.1f s" % (run.rc, run.elapsed_s))
        c.check(run.rc == 0 and run.out.rstrip("\n").endswith("in-vm-done"),
                "the in-VM script ran to the end", run.describe())

        check_ip(c, read(os.path.join(share, "ip-vcan0.txt")), "vcan0")
        check_ip(c, read(os.path.join(share, "ip-vcan1.txt")), "vcan1")
        netdevs = read(os.path.join(share, "netdevs.txt")).split()
        c.check(sorted(netdevs) == ["lo", "vcan0", "vcan1"],
                "no network interface but lo, vcan0, vcan1", "got %s" % netdevs)

        dump0 = read(os.path.join(share, "candump-vcan0.log"))
        c.check(re.search(r"^\(\d{10}\.\d{6}\) vcan0 123#DEADBEEF$", dump0, re.M) is not None,
                "candump -L vcan0 has '(<sec>.<usec>) vcan0 123#DEADBEEF'", dump0)
        # CAN FD: candump prints the flags nibble; the kernel may add CANFD_FDF (0x4) on receive.
        fd = [l for l in dump0.splitlines() if "##" in l]
        fd_ok = len(fd) == 1 and re.search(r" 1A0##([0-9A-F])11223344556677889900AABBCCDDEEFF$",
                                           fd[0]) is not None
        c.check(fd_ok and int(re.search(r"##([0-9A-F])", fd[0]).group(1), 16) & 0x3 == 0x3,
                "CAN FD frame with BRS|ESI recorded", dump0)
        fd_text = fd[0].split(" ")[-1] if fd_ok else "1A0##311223344556677889900AABBCCDDEEFF"
        check_dump(c, dump0, "vcan0", ["123#DEADBEEF", "1F334455#0102030405060708", fd_text,
                                       "5A5#A5", "321#010203"])
        check_dump(c, read(os.path.join(share, "candump-vcan1.log")), "vcan1", ["7FF#C0FFEE"])

        try:
            pycan = json.loads(read(os.path.join(share, "pycan.json")))
        except ValueError:
            pycan = {}
        c.check(pycan.get("from_cansend") == [0x5A5, False, "a5"],
                "python-can received the frame cansend sent", str(pycan))
        c.check(pycan.get("from_python_can") == [0x321, False, "010203"],
                "python-can received the frame python-can sent", str(pycan))
    c.finish()


if __name__ == "__main__":
    main()
