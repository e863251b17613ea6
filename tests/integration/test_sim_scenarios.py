#!/usr/bin/env python3
"""cli.sim_scenarios: `ringguard sim` scenarios through the real-time loop (`ringguard replay`).

Each scenario's session log is replayed step-locked (deterministic) on the coarse
change-indication engine and the guard's reaction is checked against what the scenario does,
with bounds computed here from the scenario's own definition and the configuration (not from
the code under test):

  sessions    the crank angle is the exact integral of the speed profile (closed form here),
              the cylinder pressure equals the intake pressure on the intake stroke and
              p_int * CR^n at TDC (motored polytropic, from the configuration's values);
  warmup      no WARN or worse once the tracker has acquired (first 10 ms);
  boost8      no WARN or worse;
  starvation  a film quantity reaches SHUTDOWN after the supply collapses, the SHUTDOWN comes
              exactly its on-delay (+ 2 steps) after the first step whose instantaneous value
              passes the threshold (the guard judges the cycle envelope, which passes at the
              same step), it stays latched (`SHUTDOWN*` in every status row), a reset while
              the cause persists is refused, and a reset once the supply is back releases it;
  hotspot     the FE truth heats the hot zone by > 20 K; heating_rate is OK just before the
              hot spot and reaches WARN or worse after it;
  dropout     in_oil_temperature ALARM at the last frame + stale_after_s (+ 2 steps);
  nan, range  in_oil_temperature ALARM within one oil frame period (+ 2 steps) of the event;
  slip        in_crank_angle ALARM within 0.1 s of the slip (8 % vs the 5 % tolerance,
              20 ms filter);
  frozen      in_crank_angle ALARM when the ramp's true speed is 5 % below the frozen reading
              (closed form, +/- 0.1 s for the slip filter);
  bus-lost    in_crank_angle ALARM during the 30 ms outage; no SHUTDOWN;
  bus-late    no SHUTDOWN; late samples are seen (in_crank_angle leaves OK);
  bus-duplicate  no WARN or worse;
and the candump output: every frame decodes with canmatrix from the DBC, its CRC-8 SAE J1850
(computed here) is right, the alive counters advance by one except where the summary says
frames were lost (gaps) or duplicated (repeats).
Usage: test_sim_scenarios.py <ringguard> <source dir> <work dir>
"""
import csv
import json
import math
import os
import re
import shutil
import subprocess
import sys

import canmatrix
import canmatrix.formats

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "hil"))
import hil_common  # noqa: E402

FAILS = []


def check(ok, what, detail=""):
    print(("ok   " if ok else "FAIL ") + what + ("" if ok or not detail else "\n     " + detail))
    if not ok:
        FAILS.append(what)


crc8_j1850 = hil_common.crc8_j1850  # bitwise CRC-8 SAE J1850, independent of bus/e2e
STEP = 1e-4
LEVEL = {"OK": 0, "WARN": 1, "ALARM": 2, "SHUTDOWN": 3}


def events(d):
    return list(csv.DictReader(open(os.path.join(d, "events.csv"))))


def status(d):
    return list(csv.DictReader(open(os.path.join(d, "status.csv"))))


def raised(evs, quantity=None, at_least="WARN", after=0.0):
    return [e for e in evs if (quantity is None or e["quantity"] == quantity) and
            LEVEL[e["to"]] >= LEVEL[at_least] and LEVEL[e["to"]] > LEVEL[e["from"]] and
            float(e["time_s"]) >= after]


def main():
    cli, src, work = (os.path.abspath(a) for a in sys.argv[1:4])
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    text = open(os.path.join(src, "tests/data/change_indication/engine.toml")).read()
    text, n = re.subn(r"(?m)^telemetry_period_s = .*$", "telemetry_period_s = 1e-4", text)
    assert n == 1
    cfg = os.path.join(work, "engine.toml")
    open(cfg, "w").write(text)
    value = lambda key: float(re.search(r"(?m)^%s = ([0-9.eE+-]+)" % key, text).group(1))
    art = os.path.join(work, "engine.h5")
    subprocess.run([cli, "tables", "-c", cfg, "-o", art, "--grid", "24,9,6,4", "-q"], check=True)

    def run(name, *extra):
        d = os.path.join(work, name)
        log, summ = d + ".log", d + ".json"
        r = subprocess.run([cli, "sim", "-s", name, "-c", cfg, "-o", log, "--summary", summ,
                            "-q"] + list(extra), capture_output=True, text=True)
        check(r.returncode == 0, "%s: ringguard sim exit 0" % name, r.stderr)
        r = subprocess.run([cli, "replay", "-i", log, "-a", art, "-c", cfg, "-o", d + ".h5",
                            "--csv", d, "-q"], capture_output=True, text=True)
        check(r.returncode == 0, "%s: ringguard replay exit 0" % name, r.stderr)
        return d, json.load(open(summ))

    # --- the sessions themselves (warm-up: speed 500 until 2 s, linear to 1500 at 17 s) ---
    d, s = run("warmup")

    def angle(t):  # closed-form integral of 6 n(t) (deg) plus the start at 30 deg
        a = 6 * 500 * min(t, 2.0)
        if t > 2.0:
            u = min(t, 17.0) - 2.0
            a += 6 * (500 * u + 0.5 * (1000 / 15.0) * u * u)
        if t > 17.0:
            a += 6 * 1500 * (t - 17.0)
        return (30.0 + a) % 720.0
    worst, p_intake, p_max = 0.0, [], 0.0
    for line in open(d + ".log"):
        f = line.split()
        if len(f) >= 3 and f[1] == "crank":
            e = abs(float(f[2]) - angle(float(f[0])))
            worst = max(worst, min(e, 720.0 - e))
        elif len(f) >= 4 and f[1] == "pressure":
            th, p = float(f[2]), float(f[3])
            if th < 180.0:
                p_intake.append(p)
            p_max = max(p_max, p)
    check(worst < 1e-6, "warmup: crank angle = the integral of the speed ramp (worst %.2e deg)"
          % worst)
    p_int = 101325.0 + 2.0 * 6894.757
    check(p_intake and max(abs(p - p_int) for p in p_intake) < 1e-3,
          "warmup: cylinder pressure on the intake stroke = 2 PSI boost (%.1f Pa)" % p_int)
    p_tdc = p_int * value("compression_ratio") ** value("polytropic_index")
    check(0.98 * p_tdc < p_max <= p_tdc * (1 + 1e-9),
          "warmup: peak pressure %.4g Pa vs p_int CR^n = %.4g Pa" % (p_max, p_tdc))
    evs = events(d)
    check(not raised(evs, after=0.01), "warmup: no WARN or worse after acquisition (%d events)"
          % len(raised(evs, after=0.01)), str(raised(evs, after=0.01)[:3]))

    d, s = run("boost8")
    check(not raised(events(d), after=0.01), "boost8: no WARN or worse after acquisition")

    # --- starvation: supply gone at 2.5 s, back at 4.0 s; resets at 3.5 s and 5.0 s ---
    d, s = run("starvation", "--reset-at", "3.5", "--reset-at", "5.0")
    ev = s["event_s"]
    evs = events(d)
    shut = [e for e in raised(evs, at_least="SHUTDOWN", after=ev)
            if e["quantity"] in ("film_ratio", "asperity_share", "wear_rate")]
    check(shut, "starvation: a film quantity reaches SHUTDOWN", str(evs[-6:]))
    if shut:
        q, t_shut = shut[0]["quantity"], float(shut[0]["time_s"])
        col = {"film_ratio": "film_ratio_min", "asperity_share": "asperity_share",
               "wear_rate": "wear_rate_max_m_per_s"}[q]
        key = q
        thr = value_threshold(text, q, "shutdown")
        low = q == "film_ratio"
        t_first = None
        for row in csv.DictReader(open(os.path.join(d, "telemetry.csv"))):
            t, v = float(row["time_s"]), float(row[col])
            if t >= ev and (v < thr if low else v > thr):
                t_first = t
                break
        delay = value_threshold(text, q, "shutdown", "on_delay_s")
        check(t_first is not None and delay - STEP <= t_shut - t_first <= delay + 2 * STEP,
              "starvation: %s SHUTDOWN at %.4f s, %.4f s after it first passed %.3g (on-delay "
              "%.3f s + 2 steps)" % (q, t_shut, t_shut - (t_first or 0.0), thr, delay))
        check(ev < t_shut < ev + 0.5, "starvation: SHUTDOWN %.3f s after the supply collapsed"
              % (t_shut - ev))
        rows = [r for r in status(d) if t_shut < float(r["time_s"]) < 5.0]
        check(rows and all(r[key] == "SHUTDOWN*" for r in rows),
              "starvation: %s latched (SHUTDOWN*) in all %d status rows until the reset" %
              (q, len(rows)))
        refused = [e for e in evs if e["reason"] == "reset_refused" and e["quantity"] == q]
        check(refused and abs(float(refused[0]["time_s"]) - 3.5) < 0.01,
              "starvation: the reset at 3.5 s (supply still gone) is refused")
        released = [e for e in evs if e["reason"] == "reset" and e["quantity"] == q]
        check(released and abs(float(released[0]["time_s"]) - 5.0) < 0.01 and
              released[0]["to"] == "OK", "starvation: the reset at 5.0 s (supply back) releases")

    # --- hotspot (the IR camera on the full FE) ---
    d, s = run("hotspot")
    ev = s["event_s"]
    rise = s["hot_zone_at_end_K"] - s["hot_zone_at_event_K"]
    check(rise > 20.0, "hotspot: the FE truth heats zone %d by %.1f K" % (s["hotspot_zone"], rise))
    rows = status(d)
    before = [r for r in rows if ev - 0.5 < float(r["time_s"]) < ev]
    check(before and all(r["heating_rate"] == "OK" for r in before),
          "hotspot: heating_rate OK in the 0.5 s before the hot spot")
    after = raised(events(d), "heating_rate", "WARN", after=ev) + \
        raised(events(d), "surface_temperature", "WARN", after=ev)
    check(after, "hotspot: a sapphire quantity rises to WARN or worse after the hot spot (%s)" %
          ", ".join("%s %s at %.2f s" % (e["quantity"], e["to"], float(e["time_s"]))
                    for e in after[:2]))

    # --- sensor faults ---
    stale_oil = value_after(text, "inputs.oil_temperature", "stale_after_s")
    for name, lo, hi in (("dropout", None, None), ("nan", 0.0, 0.1 + 2 * STEP),
                         ("range", 0.0, 0.1 + 2 * STEP)):
        d, s = run(name)
        ev = s["event_s"]
        if name == "dropout":  # the last oil frame is at ev - 0.1 (10 Hz)
            lo, hi = stale_oil - 0.1 - STEP, stale_oil + 2 * STEP
        r = raised(events(d), "input.oil_temperature", "ALARM", after=ev - 0.2)
        check(r and lo <= float(r[0]["time_s"]) - ev <= hi,
              "%s: in_oil_temperature ALARM %.4f s after the event (expected %.3f ... %.3f)" %
              (name, float(r[0]["time_s"]) - ev if r else math.nan, lo, hi))
    d, s = run("slip")
    r = raised(events(d), "input.crank_angle", "ALARM", after=s["event_s"])
    check(r and float(r[0]["time_s"]) - s["event_s"] < 0.1,
          "slip: in_crank_angle ALARM %.3f s after the slip" %
          (float(r[0]["time_s"]) - s["event_s"] if r else math.nan))
    d, s = run("frozen")
    # Frozen at 2 s on the ramp 1500 -> 1000 rpm over 1 ... 7 s: reading 1500 - 500/6 rpm;
    # the encoder's speed is 5 % below it when n = reading / 1.05.
    reading = 1500.0 - 500.0 / 6.0
    t_detect = 1.0 + (1500.0 - reading / 1.05) / (500.0 / 6.0)
    r = raised(events(d), "input.crank_angle", "ALARM", after=s["event_s"])
    check(r and abs(float(r[0]["time_s"]) - t_detect) < 0.1,
          "frozen: in_crank_angle ALARM at %.3f s (closed form %.3f s)" %
          (float(r[0]["time_s"]) if r else math.nan, t_detect))

    # --- bus faults ---
    d, s = run("bus-lost")
    ev = s["event_s"]
    evs = events(d)
    r = raised(evs, "input.crank_angle", "ALARM", after=ev + 1.5)
    check(r and float(r[0]["time_s"]) < ev + 1.53 + 2 * STEP,
          "bus-lost: in_crank_angle ALARM in the 30 ms outage (at %.4f s)" %
          (float(r[0]["time_s"]) if r else math.nan))
    check(not raised(evs, at_least="SHUTDOWN"), "bus-lost: no SHUTDOWN")
    check(s["lost"] > 0, "bus-lost: %d of %d frames lost" % (s["lost"], s["frames"]))
    d, s = run("bus-late")
    evs = events(d)
    check(not raised(evs, at_least="SHUTDOWN"), "bus-late: no SHUTDOWN (%d late)" % s["late"])
    check(raised(evs, "input.crank_angle", "ALARM", after=s["event_s"]),
          "bus-late: late crank samples are seen (in_crank_angle leaves OK)")
    d, s = run("bus-duplicate")
    check(not raised(events(d), after=0.01), "bus-duplicate: no WARN or worse (%d duplicated)" %
          s["duplicated"])

    # --- candump output: canmatrix, CRC, counters ---
    db = list(canmatrix.formats.loadp(os.path.join(src, "bus/dbc/ringguard.dbc")).values())[0]
    for name in ("starvation", "bus-lost", "bus-duplicate"):
        can = os.path.join(work, name + ".can")
        summ = os.path.join(work, name + "-can.json")
        r = subprocess.run([cli, "sim", "-s", name, "-c", cfg, "--candump", can, "--summary", summ,
                            "--encoder-hz", "1000", "-q"], capture_output=True, text=True)
        check(r.returncode == 0, "%s: candump written" % name, r.stderr)
        s = json.load(open(summ))
        frames, bad_crc, undecodable = [], 0, 0
        captured, bad_lines = hil_common.read_capture(can)
        for _, fid, data in captured:
            if len(data) != 8 or crc8_j1850(bytes([fid & 0xFF, fid >> 8]) + data[:7]) != data[7]:
                bad_crc += 1
            try:
                db.frame_by_id(canmatrix.ArbitrationId(fid)).decode(data)
            except Exception:  # noqa: BLE001 - any failure is a finding
                undecodable += 1
            frames.append((fid, data[0] & 0x0F, data))
        check(frames and not bad_lines and bad_crc == 0 and undecodable == 0,
              "%s: %d frames, every CRC right and every frame decoded by canmatrix" %
              (name, len(frames)))
        gaps = repeats = 0
        for fid in set(f[0] for f in frames):
            ctr = [f[1] for f in frames if f[0] == fid]
            for a, b in zip(ctr, ctr[1:]):
                step = (b - a) % 16
                repeats += step == 0
                gaps += step - 1 if step > 1 else 0
        # A run of 16 or more lost frames hides whole counter turns: gaps <= lost.
        check(repeats == s["duplicated"] and gaps <= s["lost"] and (s["lost"] == 0) == (gaps == 0),
              "%s: counters advance by 1 except %d repeats (%d duplicated) and %d gaps (%d lost)"
              % (name, repeats, s["duplicated"], gaps, s["lost"]))
    print("%d failure(s)" % len(FAILS))
    sys.exit(1 if FAILS else 0)


def value_threshold(text, quantity, level, key=None):
    """[guard.<quantity>] <level> = { threshold... = X, on_delay_s = Y } from the TOML."""
    block = re.search(r"(?ms)^\[guard\.%s\]\n(.*?)(?=^\[)" % quantity, text).group(1)
    line = re.search(r"(?m)^%s = \{(.*)\}" % level, block).group(1)
    if key is None:
        return float(re.search(r"threshold[a-zA-Z_]* = ([0-9.eE+-]+)", line).group(1))
    return float(re.search(r"%s = ([0-9.eE+-]+)" % key, line).group(1))


def value_after(text, table, key):
    block = re.search(r"(?ms)^\[%s\]\n(.*?)(?=^\[)" % re.escape(table), text).group(1)
    return float(re.search(r"(?m)^%s = ([0-9.eE+-]+)" % key, block).group(1))


if __name__ == "__main__":
    main()
