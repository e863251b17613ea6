#!/usr/bin/python3
"""Our candump -L logs against python-can's independent reader (python3-can,
can.io.CanutilsLogReader via can.LogReader), and python-can's writer against our reader.

  1. `ringguard_can_tool copy-log` reads the fixture (every frame kind: standard, extended,
     remote with and without length, error frames, CAN FD with flags, candump -x R/T
     suffixes) and writes it back with our writer; the copy must equal the fixture byte for
     byte. `ringguard_can_tool encode-vectors` writes every ringguard message.
  2. python-can reads both files; every message must equal the frame our reader reports for
     the same line (`decode-log`): timestamp, channel, identifier, extended / remote / FD /
     BRS / ESI flags, length, data, rx/tx.
     python-can turns an error frame into is_error_frame only when CAN_ERR_BUSERROR (0x80) is
     set; other error frames it reads as extended frames with id & 0x1FFFFFFF — that is its
     behaviour, checked as such.
  3. python-can's CanutilsLogWriter writes the messages it read; our reader reads that file
     and must see the same frames.

usage: test_can_python_can.py TOOL FIXTURE.log WORKDIR
"""
import json
import os
import subprocess
import sys

import can

CAN_EFF_FLAG, CAN_RTR_FLAG, CAN_ERR_FLAG = 0x80000000, 0x40000000, 0x20000000
CAN_ERR_BUSERROR = 0x80

failures = []
count = 0


def check(ok, what):
    global count
    count += 1
    if not ok:
        failures.append(what)
        print("FAIL " + what)


def ours(tool, log, work, name):
    js = os.path.join(work, name + ".json")
    subprocess.run([tool, "decode-log", log, js], check=True)
    return json.load(open(js))


def compare(msgs, recs, where, exact_rtr_len=True, error_details=True):
    check(len(msgs) == len(recs), "%s: python-can read %d messages, ours %d" % (where, len(msgs), len(recs)))
    for i, (m, r) in enumerate(zip(msgs, recs)):
        w = "%s line %d" % (where, i + 1)
        cid = r["can_id"]
        check(abs(m.timestamp - r["time_ns"] / 1e9) < 1e-6, w + ": timestamp %r vs %d ns" % (m.timestamp, r["time_ns"]))
        if cid & CAN_ERR_FLAG:
            if cid & CAN_ERR_BUSERROR:
                check(m.is_error_frame, w + ": bus-error frame is an error frame for python-can")
            else:
                check(not m.is_error_frame and m.arbitration_id == cid & 0x1FFFFFFF,
                      w + ": python-can reads a non-bus-error error frame as id & 0x1FFFFFFF")
            if error_details and not m.is_error_frame:
                check(bytes(m.data).hex().upper() == r["data"], w + ": error frame data")
            continue
        check(m.channel == r["interface"], w + ": channel %r vs %r" % (m.channel, r["interface"]))
        check(m.arbitration_id == cid & 0x1FFFFFFF, w + ": id 0x%X vs 0x%X" % (m.arbitration_id, cid & 0x1FFFFFFF))
        check(m.is_extended_id == bool(cid & CAN_EFF_FLAG), w + ": extended flag")
        check(m.is_remote_frame == bool(cid & CAN_RTR_FLAG), w + ": remote flag")
        check(m.is_fd == bool(r["fd"]), w + ": FD flag")
        check(m.bitrate_switch == bool(r["fd_flags"] & 1), w + ": BRS")
        check(m.error_state_indicator == bool(r["fd_flags"] & 2), w + ": ESI")
        if m.is_remote_frame:
            if exact_rtr_len:
                check(m.dlc == r["len"], w + ": RTR length %d vs %d" % (m.dlc, r["len"]))
        else:
            check(m.dlc == r["len"], w + ": length %d vs %d" % (m.dlc, r["len"]))
            check(bytes(m.data).hex().upper() == r["data"], w + ": data %s vs %s" % (bytes(m.data).hex(), r["data"]))
        check(m.is_rx == (r["direction"] != "T"), w + ": rx/tx")


def main():
    if len(sys.argv) != 4:
        raise SystemExit(__doc__)
    tool, fixture, work = sys.argv[1:]
    os.makedirs(work, exist_ok=True)
    copy = os.path.join(work, "copy.log")
    subprocess.run([tool, "copy-log", fixture, copy], check=True)
    check(open(copy, "rb").read() == open(fixture, "rb").read(), "our writer reproduces the fixture byte for byte")
    vectors_log = os.path.join(work, "vectors.log")
    subprocess.run([tool, "encode-vectors", vectors_log, os.path.join(work, "vectors.json")], check=True)

    for name, path in (("fixture copy", copy), ("message vectors", vectors_log)):
        recs = ours(tool, path, work, os.path.basename(path))
        msgs = list(can.LogReader(path))
        check(all(isinstance(r, can.io.CanutilsLogReader) for r in [can.LogReader(path)]),
              name + ": can.LogReader picks CanutilsLogReader for .log")
        compare(msgs, recs, name)
        # 3. python-can writes; we read.
        back = os.path.join(work, os.path.basename(path) + ".python-can.log")
        with can.io.CanutilsLogWriter(back) as w:
            for m in msgs:
                w.on_message_received(m)
        recs_back = ours(tool, back, work, os.path.basename(back))
        # python-can writes RTR frames without their length and error frames without data.
        compare(msgs, recs_back, name + " (python-can writer → our reader)", exact_rtr_len=False,
                error_details=False)

    print("%d checks, %d failed" % (count, len(failures)))
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
