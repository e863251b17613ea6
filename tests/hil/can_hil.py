#!/usr/bin/python3
"""hil.can — our SocketCAN transport on real SocketCAN (vcan0 in the QEMU microVM), in one
VM run, checked against can-utils' candump, canmatrix and our own reader.

Inside the VM (mode `vm`):
  - `candump -L vcan0,0:0,#FFFFFFFF` (every data frame and every error class) captures into
    the shared directory; a marker frame sent with cansend proves it is running before we
    start and that it has flushed everything when we stop;
  - `ringguard_can_tool hil vcan0 DIR` checks itself: every message sent and received
    unchanged with kernel timestamps, receive filters, the outbox on the socket, injected
    error frames (CAN_ERR_FLAG written by a raw socket) → controller state, error masks,
    a CAN FD frame (vcan0 has MTU 72).
On the host afterwards (mode `host`, the ctest entry):
  - the candump capture is read with our reader (`decode-log`): the message frames appear
    byte for byte as the tool sent them, and decode with our decoder;
  - the same frames decode with canmatrix from the DBC to the tool's inputs (the rules of
    tests/integration/test_can_dbc_crosscheck.py: clamped, within half a step, E2E CRC by an
    independent CRC-8);
  - the error frames appear in the capture as candump prints them (2xxxxxxx#...);
  - our receiver's log (ours.log) holds the same frames in the same order as candump's, and
    their receive timestamps agree within 1 ms (reported: identical or not).

usage: can_hil.py host RUN_IN_VM TOOL DBC OUTDIR
       can_hil.py vm TOOL OUTDIR          (run by host mode inside the VM)
"""
import json
import os
import shutil
import signal
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "integration"))
sys.path.insert(0, HERE)

START_MARK, END_MARK = "7FE", "7FD"
EXPECTED_ERROR_IDS = ["20000004", "20000004", "20000088", "20000040", "20000100", "20000200",
                      "20000004"]


def wait_for(path, needle, timeout_s, poke=None):
    t_end = time.monotonic() + timeout_s
    while time.monotonic() < t_end:
        if poke:
            poke()
        try:
            if needle in open(path).read():
                return True
        except FileNotFoundError:
            pass
        time.sleep(0.1)
    return False


def vm(tool, outdir):
    cap = os.path.join(outdir, "candump.log")
    dump = subprocess.Popen(["candump", "-L", "vcan0,0:0,#FFFFFFFF"], stdout=open(cap, "w"),
                            stderr=subprocess.STDOUT)
    started = wait_for(cap, START_MARK + "#", 10,
                       poke=lambda: subprocess.run(["cansend", "vcan0", START_MARK + "#01"]))
    print(("ok  " if started else "FAIL") + " candump -L is capturing", flush=True)
    rc = subprocess.run([tool, "hil", "vcan0", outdir]).returncode
    subprocess.run(["cansend", "vcan0", END_MARK + "#02"])
    flushed = wait_for(cap, END_MARK + "#", 5)
    print(("ok  " if flushed else "FAIL") + " candump flushed the capture", flush=True)
    dump.send_signal(signal.SIGINT)
    try:
        dump.wait(timeout=5)
    except subprocess.TimeoutExpired:
        dump.kill()
    return 0 if (rc == 0 and started and flushed) else 1


def host(run_in_vm, tool, dbc, outdir):
    from hil_common import Checks, run_vm
    import test_can_dbc_crosscheck as xc

    tool, outdir = os.path.abspath(tool), os.path.abspath(outdir)
    shutil.rmtree(outdir, ignore_errors=True)
    os.makedirs(outdir)
    run = run_vm(run_in_vm, ["--timeout", "200", "--share", outdir, "--",
                             "/usr/bin/python3", os.path.abspath(__file__), "vm", tool, outdir],
                 limit_s=400)
    print(run.out)
    C = Checks()
    C.check(run.rc == 0, "VM run: the tool's own checks and the capture (rc %d, %.0f s)"
            % (run.rc, run.elapsed_s), run.describe() if run.rc != 0 else "")
    cap, ours_log = os.path.join(outdir, "candump.log"), os.path.join(outdir, "ours.log")
    if not (os.path.exists(cap) and os.path.exists(os.path.join(outdir, "sent.json"))):
        C.check(False, "capture and sent.json exist")
        C.finish()
    sent = json.load(open(os.path.join(outdir, "sent.json")))

    decoded_js = os.path.join(outdir, "candump_decoded.json")
    r = subprocess.run([tool, "decode-log", cap, decoded_js], capture_output=True, text=True)
    C.check(r.returncode == 0, "our reader reads candump's capture", r.stderr)
    recs = json.load(open(decoded_js)) if r.returncode == 0 else []
    # Between the start marker and the end marker (cansend may have poked more than once).
    ids = ["%X" % rec["can_id"] for rec in recs]
    first = max(i for i, x in enumerate(ids) if x == START_MARK) + 1 if START_MARK in ids else 0
    last = ids.index(END_MARK) if END_MARK in ids else len(recs)
    body = recs[first:last]
    data_frames = [x for x in body if not x["error_frame"]]
    vectors = data_frames[:len(sent)]
    C.check(len(vectors) == len(sent), "capture holds the %d message frames" % len(sent))
    db = xc.load_db(dbc)

    class Counted:  # test_can_dbc_crosscheck's check() interface onto hil_common.Checks
        def __init__(self):
            self.bad = []

        def check(self, ok, what):
            if not ok:
                self.bad.append(what)

    xcc = Counted()
    same_bytes = 0
    ours_ok = 0
    for vec, rec in zip(sent, vectors):
        if rec["can_id"] == vec["id"] and rec["data"] == vec["data"]:
            same_bytes += 1
        if rec["decoded"]["status"] == "ok":
            ours_ok += 1
        xc.check_vector(db, vec, rec["can_id"], bytes.fromhex(rec["data"]), xcc,
                        where="capture %s #%d" % (vec["message"], vec["line"]))
    C.check(same_bytes == len(sent), "captured frames equal the sent ones byte for byte (%d/%d)"
            % (same_bytes, len(sent)))
    C.check(ours_ok == len(sent), "our decoder accepts every captured message frame (%d/%d)"
            % (ours_ok, len(sent)))
    C.check(not xcc.bad, "canmatrix decodes the capture to the sent values (%d signals checked)"
            % sum(len(v["input"]) for v in sent), "\n".join(xcc.bad[:20]))

    guard = [x for x in data_frames[len(sent):] if x["can_id"] == 0x0A0]
    C.check([g["decoded"]["counter"] for g in guard] == list(range(10)),
            "outbox guard frames in the capture carry counters 0..9")
    errors = ["%08X" % x["can_id"] for x in body if x["error_frame"]]
    C.check(errors == EXPECTED_ERROR_IDS, "candump captured the injected error frames: %s" % errors)
    fd = [x for x in body if x["fd"]]
    # BRS (1); kernels that set CANFD_FDF (4) on delivered FD frames make candump print ##5.
    C.check(len(fd) <= 1 and all(x["can_id"] == 0x1F0 and x["len"] == 64 and x["fd_flags"] & 3 == 1 for x in fd),
            "FD frame captured as 1F0##1 (or ##5) with 64 bytes (%d found: %s)"
            % (len(fd), ",".join("flags %d" % x["fd_flags"] for x in fd)))

    try:
        import can
        msgs = list(can.LogReader(cap))
        C.check(len(msgs) == len(recs) and all(
            m.is_error_frame or m.arbitration_id == r["can_id"] & 0x1FFFFFFF for m, r in zip(msgs, recs)),
            "python-can reads the capture: %d frames, same identifiers as our reader" % len(msgs))
    except ImportError:
        C.check(False, "python3-can installed")

    if os.path.exists(ours_log):
        r = subprocess.run([tool, "decode-log", ours_log, os.path.join(outdir, "ours.json")],
                           capture_output=True, text=True)
        mine = json.load(open(os.path.join(outdir, "ours.json"))) if r.returncode == 0 else []
        theirs = [x for x in body]
        key = lambda x: (x["can_id"], x["fd"], x["fd_flags"], x["data"])
        C.check([key(x) for x in mine] == [key(x) for x in theirs],
                "our receiver saw the same %d frames in the same order as candump" % len(theirs))
        dts = [abs(a["time_ns"] // 1000 - b["time_ns"] // 1000) for a, b in zip(mine, theirs)]
        C.check(dts and max(dts) <= 1000, "receive timestamps agree with candump's within 1 ms")
        print("timestamps vs candump: %s (max |dt| %d us)"
              % ("identical to the microsecond" if dts and max(dts) == 0 else "differ", max(dts or [0])))
    else:
        C.check(False, "ours.log exists")
    C.finish()


def main():
    if len(sys.argv) == 6 and sys.argv[1] == "host":
        host(*sys.argv[2:])
    elif len(sys.argv) == 4 and sys.argv[1] == "vm":
        sys.exit(vm(*sys.argv[2:]))
    else:
        raise SystemExit(__doc__)


if __name__ == "__main__":
    main()
