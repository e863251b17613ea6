#!/usr/bin/env python3
"""hil.daemon_can: the real ringguardd binary on real SocketCAN (vcan0 in the microVM).

The test cell's stream (TC_EngineState every 1 ms at 1500 rpm, TC_Temperatures every 10 ms,
4 s; written on the host by `ringguard_can_tool inputs` with alive counters and CRCs) is
played onto vcan0 with its original timing by bus/can_replay (absolute monotonic deadlines;
can-utils' canplayer paces too coarsely under the VM's emulated CPU), the daemon runs with
--can vcan0 on the coarse change-indication engine, and can-utils' candump captures the bus.
The loop runs at 1 ms in the VM (its CPU is emulated, ~10x slower than the host); the
artefact is the same ([loop] and [inputs] are not part of the configuration hash).

Checked on the host, from the capture, independently of the C++ codec: every ringguard frame
decodes with canmatrix from bus/dbc/ringguard.dbc; its CRC-8 SAE J1850 (computed here) is
right; the alive counters of RG_GuardState and RG_Heartbeat advance by 1 (2 allowed: the
outbox's deferral); heartbeats every ~100 ms with the loop active; the crank-angle input OK
while the stream flows and ALARM (stale, fail-safe) after it ends; the daemon stops cleanly on
SIGTERM; film summaries with a
node of the engine's 31; the daemon exits 0 on SIGTERM; its session record holds the CAN inputs and
`ringguard replay` accepts it.
Usage: test_daemon_can.py <run-in-vm> <ringguardd> <ringguard> <can_tool> <source dir> <work dir>
"""
import os
import subprocess
import sys

import canmatrix
import canmatrix.formats

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hil_common  # noqa: E402

GUARD, HEARTBEAT, FILM = 0x0A0, 0x0A1, 0x180
RINGGUARD_IDS = hil_common.RINGGUARD_IDS


def main():
    harness, daemon, cli, tool, src, work = (os.path.abspath(a) for a in sys.argv[1:7])
    C = hil_common.Checks()
    cfg, art = hil_common.daemon_vm_engine(cli, src, work)
    inputs = os.path.join(work, "inputs.log")
    subprocess.run([tool, "inputs", inputs, "4"], check=True)
    capture = os.path.join(work, "capture.log")
    rec = os.path.join(work, "rec")
    script = (
        "candump -L vcan0 > {cap} & CD=$!\n"
        "{d} -c {cfg} -a {art} --can vcan0 --no-state --record {rec} --duration 120 "
        "2> {w}/daemon.err & D=$!\n"
        "sleep 1.5\n"
        "{tool} play {inp} vcan0\n"
        "sleep 1.0\n"
        "kill -TERM $D; wait $D; echo daemon_exit=$?\n"
        "sleep 0.3; kill $CD\n").format(cap=capture, d=daemon, cfg=cfg, art=art, rec=rec,
                                         w=work, inp=inputs, tool=tool)
    # Two vCPUs: the loop's SCHED_FIFO thread has one, the bus and output threads the other
    # (with one, an overrunning RT thread under emulation starves them).
    run = hil_common.run_vm(harness, ["--timeout", "240", "--smp", "2", "--share", work, "--",
                                      "sh", "-c", script])
    C.check(run.rc == 0 and "daemon_exit=0" in run.out,
            "the daemon ran and exited 0 on SIGTERM in the VM",
            run.describe() + "\n--- daemon.err ---\n" +
            (open(os.path.join(work, "daemon.err")).read()
             if os.path.exists(os.path.join(work, "daemon.err")) else ""))

    db = list(canmatrix.formats.loadp(os.path.join(src, "bus/dbc/ringguard.dbc")).values())[0]
    frames, bad_lines = hil_common.read_capture(capture)
    C.check(frames and not bad_lines, "%d capture lines, all classic candump -L lines" % len(frames),
            repr(bad_lines[:3]))
    ours = [f for f in frames if f[1] in RINGGUARD_IDS]
    C.check(len(ours) > 100, "the capture holds %d ringguard frames" % len(ours))
    decoded, undecodable, bad_crc = hil_common.decode_ringguard(db, ours)
    C.check(not bad_crc, "every ringguard frame's CRC-8 J1850 is right (%d bad)" % bad_crc)
    C.check(undecodable == 0, "canmatrix decodes every ringguard frame (%d failed)" % undecodable)
    for fid, name, ctr in ((GUARD, "RG_GuardState", "GS_Counter"),
                           (HEARTBEAT, "RG_Heartbeat", "HB_Counter")):
        rows = decoded.get(fid, [])
        steps = [(int(b[1][ctr]) - int(a[1][ctr])) % 16 for a, b in zip(rows, rows[1:])]
        C.check(rows and all(s in (1, 2) for s in steps),
                "%s: %d frames, alive counter continuous (steps %s)" %
                (name, len(rows), sorted(set(steps))))
    hb = decoded.get(HEARTBEAT, [])
    span = hb[-1][0] - hb[0][0] if len(hb) > 1 else 0.0
    C.check(len(hb) > 1 and 0.05 < span / (len(hb) - 1) < 0.2,
            "heartbeat period %.3f s" % (span / max(len(hb) - 1, 1)))
    C.check(any(int(s["HB_LoopState"]) == 2 for _, s in hb), "heartbeat: loop active")
    # The test cell's stream: its first and last frame in the capture.
    cell = [f for f in frames if f[1] == 0x100]
    # candump may lose frames on a loaded host (its socket buffer): 95 % are required.
    C.check(len(cell) >= 0.95 * 4001, "the capture holds %d of 4001 TC_EngineState frames" %
            len(cell))
    if cell:
        start, end = cell[0][0], cell[-1][0]
        gs = decoded.get(GUARD, [])
        during = [s for t, s in gs if start + 1.0 < t < end]
        after = [s for t, s in gs if t > end + 0.5]
        C.check(during and any(int(s["GS_L_InCrankAngle"]) == 0 for s in during),
                "crank-angle input OK while the stream flows")
        C.check(after and int(after[-1]["GS_L_InCrankAngle"]) == 2,
                "crank-angle input ALARM (stale) after the stream ends")
        film = [s for t, s in decoded.get(FILM, []) if start + 1.0 < t < end]
        nodes = [int(s["FS_FilmNode"]) for s in film]
        valid = [n for n in nodes if n != 127]  # 127: no node (estimate held a moment)
        C.check(valid and all(n < 31 for n in valid),
                "film summaries during the stream name one of the 31 nodes (%d of %d frames)"
                % (len(valid), len(nodes)))
        # The injected bus-off (0.3 s after the stream) and restart (0.8 s after).
        off = [s for t, s in gs if end + 0.35 < t < end + 0.75]
        back = [s for t, s in gs if t > end + 1.0]
        C.check(off and any(int(s["GS_L_LoopHealth"]) == 2 for s in off),
                "loop health ALARM while the controller is bus-off")
        C.check(back and int(back[-1]["GS_L_LoopHealth"]) == 0,
                "loop health OK again after the controller restarted")
    # The session record: the CAN inputs, replayable.
    recs = [os.path.join(rec, d) for d in os.listdir(rec)] if os.path.isdir(rec) else []
    log = os.path.join(recs[0], "inputs.log") if recs else ""
    cranks = sum(1 for line in open(log) if " crank " in line) if log else 0
    C.check(cranks >= 0.95 * 4001,
            "the session record holds %d of 4001 crank samples received on CAN" % cranks)
    if log:
        r = subprocess.run([cli, "replay", "-i", log, "-a", art, "-c", cfg, "-o",
                            os.path.join(work, "replay.h5"), "-q"], capture_output=True,
                           text=True)
        C.check(r.returncode == 0, "ringguard replay accepts the record", r.stderr)
    C.finish()


if __name__ == "__main__":
    main()
