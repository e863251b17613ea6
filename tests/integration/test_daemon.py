#!/usr/bin/env python3
"""ringguardd end to end on the host (issue 9): the daemon run as systemd would run it, on the
coarse change-indication engine (tests/data/change_indication/engine.toml) and a generated
nominal session at 1500 rpm.

Checks, each against something outside the daemon:
  - SIGTERM: exit 0, the daemon's own stop time < 1 s (session.json) and the process gone
    within 5 s; the final wear state is written and sound — its CRC-64/XZ recomputed here by
    an independent bitwise implementation, its layout parsed here;
  - the session record: inputs.log holds exactly the samples that were played (parsed and
    compared with the generated session), and `ringguard replay` accepts it;
  - kill -9: the state file left behind is sound and its running time is no more than one
    save interval (plus the output thread's 10 ms and one snapshot) behind the time the
    engine had run when it was killed; a restart restores it;
  - a corrupt, truncated or foreign state file is reported, set aside (*.corrupt-*) and
    never trusted: the new run starts from zero wear;
  - SIGHUP re-checks the configuration and the daemon keeps running;
  - the systemd protocol: READY=1, WATCHDOG=1 (with $WATCHDOG_USEC), STATUS=…, STOPPING=1 on
    a datagram socket given as $NOTIFY_SOCKET.
Usage: test_daemon.py <ringguardd> <ringguard> <source dir>
"""
import glob
import json
import os
import signal
import socket
import struct
import subprocess
import sys
import tempfile
import time

RPM = 1500.0


def crc64_xz(data):
    """CRC-64/XZ, bitwise (reflected ECMA-182), independent of the C++ table code."""
    crc = 0xFFFFFFFFFFFFFFFF
    for byte in data:
        crc ^= byte
        for _ in range(8):
            crc = (crc >> 1) ^ (0xC96C5795D7870F42 if crc & 1 else 0)
    return crc ^ 0xFFFFFFFFFFFFFFFF


assert crc64_xz(b"123456789") == 0x995DC9BBDF1939FA


def read_state(path):
    b = open(path, "rb").read()
    assert b[:8] == b"RGWEAR\0\1", "magic"
    nodes, cells = struct.unpack_from("<II", b, 8)
    running_s, steps, saved = struct.unpack_from("<dQq", b, 16)
    (hash_len,) = struct.unpack_from("<I", b, 40)
    at = 44
    h = b[at:at + hash_len].decode()
    at += hash_len
    n = nodes * cells + nodes
    assert len(b) == at + 8 * n + 8, "size"
    values = struct.unpack_from("<%dd" % n, b, at)
    (crc,) = struct.unpack_from("<Q", b, at + 8 * n)
    assert crc == crc64_xz(b[:at + 8 * n]), "crc"
    return {"nodes": nodes, "cells": cells, "running_s": running_s, "steps": steps,
            "hash": h, "bore": values[:nodes * cells], "ring": values[nodes * cells:]}


def make_session(path, seconds):
    out = ["ringguard-session 1", "# nominal 1500 rpm, motored (test_daemon.py)"]
    lines = []
    for k in range(int(round(seconds / 1e-4)) + 1):
        t = k * 1e-4
        out.append("%.4f crank %.6f" % (t, (6.0 * RPM * t + 30.0) % 720.0))
        lines.append((t, "crank", (6.0 * RPM * t + 30.0) % 720.0))
        if k % 10 == 0:
            out.append("%.4f speed %.1f" % (t, RPM))
            out.append("%.4f oil 353.15" % t)
            out.append("%.4f coolant 343.15" % t)
    open(path, "w").write("\n".join(out) + "\n")


def parse_log(path):
    rows = []
    for line in open(path):
        line = line.strip()
        if not line or line.startswith("#") or line.startswith("ringguard-session"):
            continue
        f = line.split()
        rows.append((float(f[0]), f[1], tuple(float(x) for x in f[2:] if x != "reset")))
    return rows


class Daemon:
    def __init__(self, exe, args, env=None):
        self.p = subprocess.Popen([exe] + args, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                  text=True, env=env)

    def wait(self, timeout):
        out, err = self.p.communicate(timeout=timeout)
        return self.p.returncode, out, err


def check(cond, what):
    if not cond:
        raise AssertionError(what)
    print("ok:", what)


def main():
    daemon, cli, src = sys.argv[1:4]
    cfg = os.path.join(src, "tests/data/change_indication/engine.toml")
    with tempfile.TemporaryDirectory() as d:
        art = os.path.join(d, "engine.h5")
        subprocess.run([cli, "tables", "-c", cfg, "-o", art, "--grid", "24,9,6,4", "-q"],
                       check=True)
        session = os.path.join(d, "nominal.log")
        make_session(session, 6.0)
        state = os.path.join(d, "state.bin")
        rec = os.path.join(d, "rec")
        base = ["-c", cfg, "-a", art, "--state", state, "--record", rec, "-i", session]

        # 1. SIGTERM, with the systemd protocol on a socket of ours.
        sock_path = os.path.join(d, "notify.sock")
        sock = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
        sock.bind(sock_path)
        sock.settimeout(0.2)
        env = dict(os.environ, NOTIFY_SOCKET=sock_path, WATCHDOG_USEC="200000")
        dm = Daemon(daemon, base + ["--state-interval", "0.5"], env)
        messages = []
        t0 = time.monotonic()
        while time.monotonic() - t0 < 2.5:
            try:
                messages.append(sock.recv(4096).decode())
            except socket.timeout:
                pass
        dm.p.send_signal(signal.SIGTERM)
        t_sig = time.monotonic()
        rc, _, err = dm.wait(10)
        gone = time.monotonic() - t_sig
        try:
            while True:
                messages.append(sock.recv(4096).decode())
        except socket.timeout:
            pass
        sock.close()
        check(rc == 0, "SIGTERM: exit 0 (stderr: %s)" % err[-400:])
        check(gone < 5.0, "SIGTERM: process gone %.2f s after the signal" % gone)
        folders = sorted(glob.glob(os.path.join(rec, "*")))
        check(len(folders) == 1, "one session record folder")
        summary = json.load(open(os.path.join(folders[0], "session.json")))
        check(summary["stopped_by"] == "SIGTERM", "session.json says SIGTERM")
        check(summary["stop_seconds"] < 1.0,
              "clean stop within 1 s (%.3f s)" % summary["stop_seconds"])
        text = "\n".join(messages)
        check("READY=1" in text, "sd_notify READY=1")
        check(text.count("WATCHDOG=1") >= 3,
              "sd_notify WATCHDOG=1 (%d pings in 2.5 s)" % text.count("WATCHDOG=1"))
        check("STATUS=guard" in text, "sd_notify STATUS")
        check("STOPPING=1" in text, "sd_notify STOPPING=1")
        st = read_state(state)
        check(st["nodes"] == 31 and st["cells"] == 60, "state grid 31 × 60")
        check(1.5 < st["running_s"] < 3.0,
              "final running time %.3f s for a 2.5 s run" % st["running_s"])
        check(max(st["bore"]) >= 0.0 and min(st["bore"]) >= 0.0, "bore wear ≥ 0")
        # The record: exactly the samples that were played, and replayable.
        played = parse_log(os.path.join(folders[0], "inputs.log"))
        original = parse_log(session)
        check(len(played) > 1000 and played == original[:len(played)],
              "inputs.log = the first %d samples of the session, exactly" % len(played))
        r = subprocess.run([cli, "replay", "-i", os.path.join(folders[0], "inputs.log"), "-a",
                            art, "-c", cfg, "-o", os.path.join(d, "replay.h5"), "-q"],
                           capture_output=True, text=True)
        check(r.returncode == 0, "ringguard replay accepts the record (%s)" % r.stderr[-300:])

        # 2. kill -9: nothing older than one interval lost; a restart restores it.
        os.remove(state)
        dm = Daemon(daemon, base + ["--state-interval", "0.5", "--no-record"])
        time.sleep(3.0)
        t_kill = 3.0
        dm.p.send_signal(signal.SIGKILL)
        dm.wait(10)
        st = read_state(state)
        # The engine runs from the first samples (daemon start + its start-up, < 0.5 s).
        check(st["running_s"] >= t_kill - 0.5 - 0.5 - 0.2,
              "after kill -9 the state holds %.3f s of running (killed at %.1f s, interval 0.5)"
              % (st["running_s"], t_kill))
        dm = Daemon(daemon, base + ["--duration", "0.5", "--no-record"])
        rc, _, err = dm.wait(20)
        check(rc == 0 and "restored" in err, "restart restores the state")
        st2 = read_state(state)
        check(st2["running_s"] >= st["running_s"],
              "running time carried on (%.3f → %.3f s)" % (st["running_s"], st2["running_s"]))
        check(all(b2 >= b1 for b1, b2 in zip(st["bore"], st2["bore"])),
              "restored wear only grows")

        # 3. Corrupt, truncated, foreign: reported, set aside, never trusted.
        good = open(state, "rb").read()
        cases = {
            "corrupt": good[:100] + bytes([good[100] ^ 0x40]) + good[101:],
            "truncated": good[:len(good) // 2],
            "foreign": good.replace(st2["hash"].encode(), b"0123456789abcdef"),
        }
        for name, data in cases.items():
            for f in glob.glob(state + ".corrupt-*"):
                os.remove(f)
            open(state, "wb").write(data)
            dm = Daemon(daemon, base + ["--duration", "0.3", "--no-record"])
            rc, _, err = dm.wait(20)
            aside = glob.glob(state + ".corrupt-*")
            said = [line for line in err.splitlines() if "set aside" in line]
            check(rc == 0 and said and len(aside) == 1,
                  "%s state: reported and set aside (%s)" % (name, said[0] if said else err))
            check(open(aside[0], "rb").read() == data, "%s state kept as it was" % name)
            fresh = read_state(state)
            check(fresh["running_s"] < 0.3 + 0.05,
                  "%s state: the new run started from zero (%.3f s)" % (name, fresh["running_s"]))

        # 4. SIGHUP: re-checked, still running.
        dm = Daemon(daemon, base + ["--duration", "1.5", "--no-record"])
        time.sleep(0.7)
        dm.p.send_signal(signal.SIGHUP)
        rc, _, err = dm.wait(20)
        check(rc == 0 and "SIGHUP" in err and "is valid" in err and "end of --duration" in err,
              "SIGHUP re-checks the configuration and the daemon runs on")
    print("test_daemon: all checks passed")


if __name__ == "__main__":
    main()
