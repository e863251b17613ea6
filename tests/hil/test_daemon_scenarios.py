#!/usr/bin/env python3
"""hil.daemon_scenarios: the simulator's sessions replayed on real SocketCAN into ringguardd.

On the host, `ringguard sim` writes each scenario's input frames (TC_EngineState 1 kHz,
TC_OilFilm 100 Hz (no TC_Pressures: the loop models the pressure), TC_Temperatures with the IR camera's zones from the
full 3-D FE for the hot spot, operator commands) as a candump -L log. In the microVM each
scenario gets a fresh `ringguardd --can vcan0` on the coarse engine (1 ms loop, the VM
tolerances of hil.daemon_can), the log is played with its original timing
(`ringguard_can_tool play`: bus/can_replay's absolute deadlines) and candump captures the bus.
Checked on the host from the capture and the daemon's session record:

  every scenario  canmatrix decodes every ringguard frame, its CRC-8 SAE J1850 (computed
                  here) is right, RG_GuardState's and RG_Heartbeat's alive counters advance by
                  1 (2: the outbox's deferral), the daemon exits 0 on SIGTERM;
  warmup          no quantity passes a threshold (500 -> 1500 rpm, 2 PSI; the crank channel's
                  fail-safe ALARMs in the emulated CPU's stalls are counted); the latency from
                  each TC_OperatorCommand keep-alive (20 Hz) to the first RG_GuardState that
                  echoes its sequence, both as candump saw them on vcan0: printed, p99 < 50 ms;
  starvation      SHUTDOWN of a film quantity within 0.5 s of the collapse, the guard's on-delay
                  (+ 2 steps) after its first exceedance in the record; latched in every guard
                  frame until the reset; the reset while starving is answered "cause persists",
                  the one after the supply is back releases it;
  hotspot         the guard's surface maximum (RG_SapphireThermal) rises > 5 K after the hot spot
                  (printed beside the FE's zone rise); heating rate or surface temperature WARN
                  or worse after it;
  nan, dropout    in_oil_temperature ALARM (the configured invalid level): at the first NaN frame
                  (+ latency, printed) / at the last oil frame + stale_after_s;
  bus-duplicate   the daemon accepts every frame once and refuses exactly the duplicates (its
                  session.json against the simulator's count), no SHUTDOWN;
  bus-lost        in_crank_angle ALARM during a 0.3 s outage (stale: 0.1 s in the VM); every
                  frame that was not lost accepted; no SHUTDOWN;
  replay          the starvation and nan records replay identically twice with `ringguard
                  replay` and reach the decisive transition (SHUTDOWN / the oil ALARM) of the
                  same quantity within 20 ms of the live one (a live run's step times and
                  mailbox races are not in the record: no bit-for-bit equality with it).
Usage: test_daemon_scenarios.py <run-in-vm> <ringguardd> <ringguard> <can_tool> <source dir>
                                <work dir>
"""
import csv
import json
import os
import re
import statistics
import subprocess
import sys

import canmatrix
import canmatrix.formats

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hil_common  # noqa: E402

GUARD, HEARTBEAT, COMMAND, ENGINE, TEMPS = 0x0A0, 0x0A1, 0x0A8, 0x100, 0x110
SCENARIOS = [  # name, extra sim options
    ("warmup", ["--keepalive-hz", "20"]),
    ("starvation", ["--reset-at", "3.5", "--reset-at", "5.0"]),
    ("hotspot", []),
    ("nan", []),
    ("dropout", []),
    ("bus-duplicate", []),
    ("bus-lost", ["--outage-s", "0.3"]),
]


def decisive(events, level, quantity, after):
    """Time of the first raise to `level` (of `quantity`, or of any) after `after` s."""
    for e in events:
        if (float(e["time_s"]) >= after and e["to"] == level and e["from"] != level and
                (quantity is None or e["quantity"] == quantity)):
            return float(e["time_s"])
    return None


def main():
    harness, daemon, cli, tool, src, work = (os.path.abspath(a) for a in sys.argv[1:7])
    C = hil_common.Checks()

    # The emulated CPU stalls for up to ~40 ms and then delivers the frames queued meanwhile
    # within microseconds (seen in the captures). The guard stamps CAN inputs with their
    # receive time, so a burst looks like a sensor that jumped (rate checks: a 0.05 K step in
    # 10 µs is 5000 K/s) and like an encoder that stood still and then leapt (tracker). Here,
    # and only here: the crank and speed channels go stale after 0.1 s (the bus-lost outage is
    # made 0.3 s to match), the tracker (jumps up to 90° as in hil.daemon_can) averages its slip check
    # over 0.2 s, and the rate-of-change checks are off. The host's cli.sim_scenarios checks
    # the shipped tolerances on exact timing.
    def vm_tolerances(text):
        text, n = re.subn(r"(?m)^telemetry_period_s = .*$", "telemetry_period_s = 1e-3", text)
        assert n == 1
        for pat, rep, count in (
                (r"(?m)^stale_after_s = 0.02$", "stale_after_s = 0.1", 1),
                (r"(?m)^stale_after_s = 0.020 (.*)$", r"stale_after_s = 0.1 \1", 1),
                (r"(?m)^slip_time_constant_s = .*$", "slip_time_constant_s = 0.2", 1),
                (r"(?m)^max_rate_(rpm|K)_per_s = .*$", r"max_rate_\1_per_s = 0.0", 4)):
            text, n = re.subn(pat, rep, text)
            assert n == count, (pat, n)
        return text

    cfg, art = hil_common.daemon_vm_engine(cli, src, work, vm_tolerances)
    summary = {}
    for name, extra in SCENARIOS:
        # hil.daemon_can's traffic (≈ 1.1 k frames/s): no measured cylinder pressure (the
        # loop models it); twice that overloads candump and the daemon under emulation.
        r = subprocess.run([cli, "sim", "-s", name, "-c", cfg, "--encoder-hz", "1000",
                            "--pressure-hz", "0",
                            "--candump", os.path.join(work, name + ".can"), "--summary",
                            os.path.join(work, name + ".json"), "-q"] + extra,
                           capture_output=True, text=True)
        C.check(r.returncode == 0, "%s: ringguard sim wrote the frames" % name, r.stderr)
        summary[name] = json.load(open(os.path.join(work, name + ".json")))
    # The capture and the record go to the VM's own tmpfs while the scenario runs (writing
    # them through 9p slows the emulated CPU) and are copied to the share afterwards. The
    # player runs SCHED_FIFO 90, above the daemon's RT thread (80): a test cell's sender is its
    # own machine, and a player preempted by the emulated loop sends its frames in bursts.
    script = "L=/var/tmp/rg; mkdir -p $L\n" + "".join(
        "candump -L vcan0 > $L/{s}.cap & CD=$!\n"
        "{d} -c {cfg} -a {art} --can vcan0 --no-state --record $L/rec-{s} --duration 300 "
        "2> $L/{s}.err & D=$!\n"
        "sleep 1.5\n"
        "chrt -f 90 {tool} play {w}/{s}.can vcan0 > $L/{s}.play\n"
        "sleep 1.0\n"
        "kill -TERM $D; wait $D; echo {s} daemon_exit=$?\n"
        "sleep 0.3; kill $CD; wait $CD\n"
        "cp -r $L/{s}.cap $L/{s}.err $L/{s}.play $L/rec-{s} {w}/ && rm -rf $L/*\n".format(
            w=work, s=name, d=daemon, cfg=cfg, art=art, tool=tool)
        for name, _ in SCENARIOS)
    run = hil_common.run_vm(harness, ["--timeout", "600", "--smp", "2", "--share", work, "--",
                                      "sh", "-c", script], limit_s=700)
    C.check(run.rc == 0, "the VM ran every scenario", run.describe())
    db = list(canmatrix.formats.loadp(os.path.join(src, "bus/dbc/ringguard.dbc")).values())[0]
    figures = {}
    for name, _ in SCENARIOS:
        s = summary[name]
        C.check("%s daemon_exit=0" % name in run.out, "%s: the daemon exited 0 on SIGTERM" % name,
                open(os.path.join(work, name + ".err")).read()[-2000:]
                if os.path.exists(os.path.join(work, name + ".err")) else "")
        frames, bad = hil_common.read_capture(os.path.join(work, name + ".cap"))
        decoded, undecodable, bad_crc = hil_common.decode_ringguard(db, frames)
        C.check(frames and not bad and undecodable == 0 and bad_crc == 0,
                "%s: %d frames captured; every ringguard frame decodes (canmatrix) with a right "
                "CRC" % (name, len(frames)), "%d bad lines, %d undecodable, %d bad CRC" %
                (len(bad), undecodable, bad_crc))
        for fid, label, ctr in ((GUARD, "RG_GuardState", "GS_Counter"),
                                (HEARTBEAT, "RG_Heartbeat", "HB_Counter")):
            rows = decoded.get(fid, [])
            steps = [(int(b[1][ctr]) - int(a[1][ctr])) % 16 for a, b in zip(rows, rows[1:])]
            C.check(rows and all(x in (1, 2) for x in steps),
                    "%s: %s alive counter continuous over %d frames" % (name, label, len(rows)))
        cell = [f for f in frames if f[1] == ENGINE]
        if not cell:
            C.check(False, "%s: the test cell's frames were captured" % name)
            continue
        t0, t_end = cell[0][0], cell[-1][0]
        gs = decoded.get(GUARD, [])
        live = [(t - t0, g) for t, g in gs if t0 + 1.0 < t < t_end]
        rec = [os.path.join(work, "rec-" + name, d) for d in os.listdir(
            os.path.join(work, "rec-" + name))] if os.path.isdir(
            os.path.join(work, "rec-" + name)) else []
        rec = rec[0] if rec else ""
        ev = s["event_s"]
        if name == "warmup" and rec:
            # No quantity passes a threshold on the nominal ramp. The emulated CPU stalls now
            # and then for 10-40 ms (the player's frames then arrive in a burst, their angles
            # a stroke behind the track): the crank channel's tracker rightly refuses them and
            # the guard fails safe (ALARM, reason input_invalid) for a few ms. Those are
            # counted and printed here; cli.sim_scenarios checks "no WARN or worse at all" on
            # exact timing.
            # While the stream flows (the record's own clock: its first and last crank sample).
            cranks = [float(line.split()[0]) for line in open(os.path.join(rec, "inputs.log"))
                      if " crank " in line]
            t_in0, t_in1 = (cranks[0], cranks[-1]) if cranks else (0.0, 0.0)
            evs = [e for e in csv.DictReader(open(os.path.join(rec, "events.csv")))
                   if t_in0 + 1.0 < float(e["time_s"]) <= t_in1 and e["to"] != "OK" and
                   e["from"] != e["to"]]
            exceeded = [e for e in evs if e["reason"] == "exceeded"]
            failsafe = [e for e in evs if e["quantity"] == "input.crank_angle"]
            others = [e for e in evs if e["reason"] != "exceeded" and
                      e["quantity"] not in ("input.crank_angle", "film_ratio", "asperity_share",
                                            "wear_rate")]
            gaps = sorted(b[0] - a[0] for a, b in zip(cell, cell[1:]))
            C.check(not exceeded and not others,
                    "warmup: no quantity passes a threshold on the ramp (%d crank fail-safe "
                    "ALARMs in VM stalls; longest frame gap %.1f ms)" %
                    (len(failsafe), 1e3 * gaps[-1] if gaps else -1),
                    str([(e["time_s"], e["quantity"], e["to"], e["reason"])
                         for e in exceeded + others][:5]))
        if name in ("bus-duplicate", "bus-lost") and rec:
            # bus-duplicate: every frame accepted once, exactly the duplicates refused (repeated
            # alive counter). bus-lost: every frame that arrived is accounted for — accepted, or
            # refused after a gap of more than the tolerated 2 counter steps.
            sj = json.load(open(os.path.join(rec, "session.json")))
            acc, rej = sj["can_frames_accepted"], sj["can_frames_rejected"]
            if name == "bus-duplicate":
                ok = acc == s["frames"] and rej == s["duplicated"]
            else:
                ok = acc + rej == s["frames"] - s["lost"] and 0 < rej < s["lost"]
            C.check(ok, "%s: the daemon accepted %d and refused %d frames (%d sent, %d lost, %d "
                    "duplicated)" % (name, acc, rej, s["frames"], s["lost"], s["duplicated"]))
            C.check(not any(int(g["GS_Level"]) == 3 for t, g in live),
                    "%s: no SHUTDOWN" % name)
        if name == "warmup":
            cmds = [(t, data) for t, fid, data in frames if fid == COMMAND]
            lat = []
            for t, data in cmds:
                seq = int.from_bytes(data[2:6], "little") & 0xFF
                echo = next((tg for tg, g in gs if tg >= t and int(g["GS_CommandSeq"]) == seq),
                            None)
                if echo is not None and echo - t < 1.0:
                    lat.append(echo - t)
            lat.sort()
            if lat:
                p99 = lat[min(len(lat) - 1, int(0.99 * len(lat)))]
                figures["command_to_guard_frame_ms"] = {
                    "n": len(lat), "median": 1e3 * statistics.median(lat), "p99": 1e3 * p99,
                    "max": 1e3 * lat[-1]}
            C.check(len(lat) >= 0.9 * len(cmds) and lat and p99 < 0.05,
                    "warmup: %d of %d keep-alive commands echoed in RG_GuardState; latency "
                    "input frame -> guard frame median %.2f ms, p99 %.2f ms, max %.2f ms" %
                    (len(lat), len(cmds), 1e3 * statistics.median(lat) if lat else -1,
                     1e3 * p99 if lat else -1, 1e3 * lat[-1] if lat else -1))
        if name == "starvation":
            cols = ("GS_L_AsperityShare", "GS_L_FilmRatio", "GS_L_WearRate")
            on_bus = next(((t, c) for t, g in live for c in cols if int(g[c]) == 3), None)
            C.check(on_bus is not None and ev < on_bus[0] < ev + 0.5,
                    "starvation: %s SHUTDOWN on the bus %.3f s after the supply collapsed" %
                    ((on_bus[1], on_bus[0] - ev) if on_bus else ("nothing", -1)))
            if on_bus:
                t_sd, col = on_bus
                held = [(t, g) for t, g in live if t_sd <= t < 4.99]
                C.check(held and all(int(g[col]) == 3 and int(g["GS_Latched"]) == 1
                                     for t, g in held),
                        "starvation: %s SHUTDOWN latched in all %d guard frames until the reset"
                        % (col, len(held)))
                refused = [g for t, g in live if 3.6 < t < 4.9]
                C.check(refused and all(int(g["GS_ResetStatus"]) == 2 for g in refused),
                        "starvation: the reset at 3.5 s answered 'cause persists'")
                done = [g for t, g in live if t > 5.1]
                C.check(done and int(done[-1]["GS_ResetStatus"]) == 0 and int(done[-1][col]) == 0,
                        "starvation: the reset at 5.0 s accepted, %s OK again" % col)
            if rec:  # the on-delay, from the record (every step in telemetry.csv)
                q = {"GS_L_AsperityShare": "asperity_share", "GS_L_FilmRatio": "film_ratio",
                     "GS_L_WearRate": "wear_rate"}[on_bus[1]] if on_bus else "asperity_share"
                evs = [e for e in csv.DictReader(open(os.path.join(rec, "events.csv")))
                       if e["quantity"] == q and e["to"] == "SHUTDOWN" and e["from"] != "SHUTDOWN"]
                col, thr, low = {"asperity_share": ("asperity_share", 0.7, False),
                                 "film_ratio": ("film_ratio_min", 0.5, True),
                                 "wear_rate": ("wear_rate_max_m_per_s", 5e-11, False)}[q]
                steps = [(int(r["step"]), float(r["time_s"]), float(r[col])) for r in
                         csv.DictReader(open(os.path.join(rec, "telemetry.csv")))]
                if evs:
                    t_s = float(evs[0]["time_s"])
                    # The envelope passes the threshold at the first step whose instantaneous
                    # value does (after the collapse); the on-delay (80 ms) then runs: SHUTDOWN
                    # at most 80 steps + 2 later (fewer steps if deadlines were skipped).
                    first = next((x for x in steps if x[1] >= ev and
                                  ((x[2] < thr) if low else (x[2] > thr))), None)
                    at = max((x for x in steps if x[1] <= t_s), default=None)
                    n_steps = at[0] - first[0] if first and at else -1
                    C.check(first is not None and 0 < n_steps <= 80 + 2 and
                            t_s - first[1] >= 0.08 - 1e-3,
                            "starvation: SHUTDOWN %d steps (%.4f s) after %s first passed %g "
                            "(on-delay 0.08 s: at most 80 steps + 2)" %
                            (n_steps, t_s - (first[1] if first else 0.0), q, thr))
                else:
                    C.check(False, "starvation: the record holds the SHUTDOWN event")
        if name == "hotspot":
            # The hot spot as the guard estimates it: RG_SapphireThermal's surface maximum in
            # the last second against the second before the hot spot, next to the FE's zone.
            st = [(t - t0, g) for t, g in decoded.get(0x182, []) if t0 < t < t_end]
            before = [g["ST_SurfaceTempMax"] for t, g in st if ev - 1.0 < t < ev]
            end = [g["ST_SurfaceTempMax"] for t, g in st if t > s["duration_s"] - 1.0]
            rise = statistics.mean(end) - statistics.mean(before) if before and end else -1.0
            fe_rise = s["hot_zone_at_end_K"] - s["hot_zone_at_event_K"]
            figures["hotspot_rise_K"] = {"fe_zone": fe_rise, "guard_surface_max": rise}
            C.check(rise > 5.0, "hotspot: the guard's surface maximum rises %.1f K after the hot "
                    "spot (FE zone mean +%.1f K)" % (rise, fe_rise))
            cols = ("GS_L_HeatingRate", "GS_L_SurfaceTemperature")
            after = [(t, g) for t, g in live if t > ev and any(int(g[c]) >= 1 for c in cols)]
            C.check(after, "hotspot: heating rate or surface temperature WARN or worse after the "
                    "hot spot")
        if name in ("nan", "dropout"):
            oil = [(t - t0, data) for t, fid, data in frames if fid == TEMPS and
                   (data[0] >> 4) == 0]
            alarm = next((t for t, g in live if int(g["GS_L_InOilTemperature"]) == 2), None)
            if name == "nan":
                t_in = next((t for t, data in oil if data[1:3] == b"\xff\xff"), None)
                ok = t_in is not None and alarm is not None and 0 <= alarm - t_in < 0.05
                if ok:
                    figures["nan_frame_to_guard_frame_ms"] = 1e3 * (alarm - t_in)
                C.check(ok, "nan: in_oil_temperature ALARM %.2f ms after the first NaN frame" %
                        (1e3 * (alarm - t_in) if ok else -1))
            else:
                last = max(t for t, data in oil)
                C.check(alarm is not None and 0.9 < alarm - last < 1.1,
                        "dropout: in_oil_temperature ALARM %.3f s after the last oil frame "
                        "(stale_after_s 1.0)" % ((alarm - last) if alarm else -1))
        if name == "bus-lost":
            # The 0.3 s outage against the VM's 0.1 s stale limit.
            out = [t for t, g in live if int(g["GS_L_InCrankAngle"]) == 2 and
                   ev + 1.5 + 0.1 <= t <= ev + 1.5 + 0.3 + 0.1]
            C.check(out, "bus-lost: in_crank_angle ALARM in the 0.3 s outage (first %.3f s after "
                    "it began)" % ((out[0] - ev - 1.5) if out else -1))
        if name in ("starvation", "nan") and rec:
            # A live run cannot be replayed bit for bit: the loop's step times and which input
            # had reached the mailbox by each step are not in the record, and under emulation
            # the loop overruns (half of its 1 ms steps here), so a channel can go stale live
            # that never does in replay. What must hold: the replay is deterministic (twice,
            # identical), and it reaches the scenario's decisive transition — the SHUTDOWN /
            # the oil ALARM — on the same quantity within 20 ms of the live one.
            outs = []
            for k in (1, 2):
                out = os.path.join(work, "replay-%s-%d" % (name, k))
                r = subprocess.run([cli, "replay", "-i", os.path.join(rec, "inputs.log"), "-a",
                                    art, "-c", cfg, "-o", out + ".h5", "--csv", out, "-q"],
                                   capture_output=True, text=True)
                C.check(r.returncode == 0, "%s: ringguard replay of the record (run %d)" %
                        (name, k), r.stderr)
                outs.append(out)
            same = all(open(os.path.join(outs[0], f)).read() ==
                       open(os.path.join(outs[1], f)).read()
                       for f in ("telemetry.csv", "status.csv", "events.csv"))
            C.check(same, "%s: the record replays identically twice" % name)
            live_e = list(csv.DictReader(open(os.path.join(rec, "events.csv"))))
            rep_e = list(csv.DictReader(open(os.path.join(outs[0], "events.csv"))))
            if name == "starvation":
                key = ("SHUTDOWN", {"GS_L_AsperityShare": "asperity_share",
                                    "GS_L_FilmRatio": "film_ratio",
                                    "GS_L_WearRate": "wear_rate"}[on_bus[1]] if on_bus else None)
            else:
                key = ("ALARM", "input.oil_temperature")
            tl = decisive(live_e, *key, after=ev)
            tr = decisive(rep_e, *key, after=ev)
            C.check(tl is not None and tr is not None and abs(tl - tr) < 0.02,
                    "%s: %s %s live at %.4f s, replayed at %.4f s" %
                    (name, key[1], key[0], tl if tl else -1, tr if tr else -1))
    print("figures: " + json.dumps(figures))
    C.finish()


if __name__ == "__main__":
    main()
