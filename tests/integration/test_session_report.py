"""tools/plot/session_report.py as a user runs it, on synthetic ringguardd session records
whose content is known here (independent of the script's code):

  - a full record: film ratio minimum 0.42 at t = 1.234 s on node 17 (NaN / inf rows around
    it that must not count), asperity share max 0.615 at 1.5 s, wear rate max 3.5e-11 m/s at
    1.8 s (a -inf row beside it), surface temperature max 401.25 K at 2.1 s (an inf row), risk
    index max 0.8125, two guard events, five health rows (overruns 0, 1, 3, 3, 7; the last
    with latency p50/p99/max 3 / 12 / 87 µs and compute 21 / 44 / 93 µs, 4 telemetry records
    dropped, 12 inputs rejected), a session.json (25012 steps, 7 overruns, final SHUTDOWN,
    3 wear-state saves) naming a configuration with guard thresholds, and an inputs.log;
  - the same without session.json and with a cut-off last telemetry line (a crash), and
    without session.json with a 0-byte health.csv (a crash before the first flush);
  - a header-only record (every CSV just its header): exit 0, "no data" for every figure;
  - a malformed CSV, a missing CSV, a missing folder, bad usage: exit 2, one line on stderr
    naming the file (and line), no traceback;
  - with RINGGUARD_RECORD_DIR set to a real daemon record: the report of it, its numbers
    checked against the CSVs read here.

Run: /usr/bin/python3 tests/integration/test_session_report.py [tools/plot/session_report.py]
Exit 0 on pass; otherwise every failed check is printed and the exit status is 1."""
import csv
import json
import math
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
script = (sys.argv[1] if len(sys.argv) > 1 else
          os.path.join(HERE, "..", "..", "tools", "plot", "session_report.py"))
failures = []
FIGS = ("guard_timeline", "film_and_contact", "sapphire", "wear", "loop_health", "inputs")
QUANTITIES = ("film_ratio", "asperity_share", "wear_rate", "surface_temperature",
              "through_wall_delta", "stress_ratio", "heating_rate", "input.crank_angle",
              "input.speed", "input.cylinder_pressure", "input.oil_temperature",
              "input.coolant_temperature", "input.ir_zones", "input.supplied_film",
              "loop_health")
TEL_HEADER = ("step,time_s,crank_deg,speed_rpm,tracker,estimate,pressure_source,"
              "cylinder_pressure_Pa,film_ratio_min,film_ratio_node,asperity_share,"
              "friction_power_W,wear_rate_max_m_per_s,bore_wear_max_m,surface_temperature_max_K,"
              "through_wall_delta_K,stress_ratio,heating_rate_K_per_s,risk_index,guard_level")
STATUS_HEADER = "step,time_s,overall,changed," + ",".join(QUANTITIES)
EVENTS_HEADER = "sequence,time_s,crank_deg,quantity,from,to,reason,detail,value,threshold"
HEALTH_HEADER = ("step,time_s,steps,overruns,skipped_periods,latency_p50_s,latency_p99_s,"
                 "latency_max_s,compute_p50_s,compute_p99_s,compute_max_s,telemetry_dropped,"
                 "status_dropped,health_dropped,events_dropped,inputs_rejected,commands_missed,"
                 "escalated")


def check(cond, what):
    if not cond:
        failures.append(what)
    return cond


def run(*args):
    return subprocess.run(["/usr/bin/python3", script, *args], capture_output=True, text=True,
                          env=dict(os.environ, MPLBACKEND="Agg"))


def png_size(path):
    try:
        with open(path, "rb") as fh:
            head = fh.read(24)
    except OSError:
        return None
    if head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        return None
    return struct.unpack(">II", head[16:24])


def write(path, text):
    with open(path, "w") as fh:
        fh.write(text)


def g9(v):
    return "%.9g" % v


# ----------------------------------------------------------------------------- the record

def make_record(folder, with_json=True, with_inputs=True, config=None):
    os.makedirs(folder, exist_ok=True)
    # Telemetry at 100 Hz, 0 … 2.5 s, plus the row of the minimum at 1.234 s.
    rows = []
    times = [round(0.01 * k, 6) for k in range(251)] + [1.234]
    times.sort()
    for i, t in enumerate(times):
        film = 1.2 + 0.3 * math.cos(2 * math.pi * t)        # ≥ 0.9 everywhere …
        node = 3
        if t == 1.234:
            film, node = 0.42, 17                            # … but here
        asp = 0.1 + 0.2 * (t / 2.5)                          # ≤ 0.3 …
        if t == 1.5:
            asp = 0.615                                      # … but here
        wear_rate = 1e-12 * (1 + t)                          # ≤ 3.5e-12 …
        if t == 1.8:
            wear_rate = 3.5e-11                              # … but here
        bore_wear = 1.1e-9 * t                               # grows to 2.75e-9 at 2.5 s
        surf = 360.0 + 10.0 * t                              # ≤ 385 K …
        risk = 0.3 + 0.1 * t                                 # ≤ 0.55 …
        if t == 2.1:
            surf, risk = 401.25, 0.8125                      # … but here
        dT = 20.0 + t
        est, tracker = "ok", "tracking"
        film_s, asp_s, wear_s, surf_s = g9(film), g9(asp), g9(wear_rate), g9(surf)
        if t == 0.5:                                         # invalid values: masked,
            film_s, asp_s, est = "nan", "inf", "held"        # never an extreme
            tracker = "lost"
        if t == 1.79:
            wear_s = "-inf"
        if t == 2.09:
            surf_s = "inf"
        if t == 0.0:
            film_s = "-nan"
        level = "OK" if t < 1.25 else ("WARN" if t < 1.5 else "SHUTDOWN")
        rows.append(",".join([
            str(i * 100), g9(t), g9((9000 * t + 30) % 720), "1500", tracker, est, "modelled",
            g9(2e5), film_s, str(node), asp_s, g9(25.0), wear_s, g9(bore_wear), surf_s, g9(dT),
            g9(0.2), g9(0.5), g9(risk), level]))
    write(os.path.join(folder, "telemetry.csv"), TEL_HEADER + "\n" + "\n".join(rows) + "\n")

    # Status every 0.1 s: film ratio WARN from 1.25 s, asperity share latched SHUTDOWN from 1.5.
    srows = []
    st_times = sorted(set([round(0.1 * k, 6) for k in range(26)] + [1.25, 1.5]))
    for k, t in enumerate(st_times):
        lv = {q: "OK" for q in QUANTITIES}
        if t >= 1.25:
            lv["film_ratio"] = "WARN"
        if t >= 1.5:
            lv["asperity_share"] = "SHUTDOWN*"
        overall = "SHUTDOWN" if t >= 1.5 else ("WARN" if t >= 1.25 else "OK")
        changed = "1" if t in (1.25, 1.5) else "0"
        srows.append(",".join([str(k * 1000), g9(t), overall, changed] +
                              [lv[q] for q in QUANTITIES]))
    write(os.path.join(folder, "status.csv"), STATUS_HEADER + "\n" + "\n".join(srows) + "\n")

    write(os.path.join(folder, "events.csv"), EVENTS_HEADER + "\n" +
          "1,1.25,195,film_ratio,OK,WARN,exceeded,0,0.42,1\n"
          "2,1.5,420,asperity_share,OK,SHUTDOWN,exceeded,0,0.615,0.6\n")

    hrows = []
    overruns = (0, 1, 3, 3, 7)
    for k in range(5):
        t = 0.5 * (k + 1)
        last = k == 4
        hrows.append(",".join(str(x) for x in [
            5000 * (k + 1), g9(t), 5000 * (k + 1), overruns[k], overruns[k],
            g9(3e-6 if last else 2e-6), g9(12e-6 if last else 9e-6),
            g9(87e-6 if last else 40e-6), g9(21e-6), g9(44e-6), g9(93e-6 if last else 50e-6),
            4 if last else k, 0, 0, 0, 12 if last else k, 0, 0]))
    write(os.path.join(folder, "health.csv"), HEALTH_HEADER + "\n" + "\n".join(hrows) + "\n")

    if with_json:
        write(os.path.join(folder, "session.json"), json.dumps({
            "configuration": config or "<embedded optical_engine.toml>",
            "config_hash": "0123456789abcdef", "artefact": "/tmp/engine.h5",
            "input": "session.log", "stopped_by": "end of --duration", "steps": 25012,
            "overruns": 7, "skipped_periods": 7, "samples_played": 1234,
            "telemetry_records": 252, "status_records": 28, "events": 2,
            "final_guard_level": "SHUTDOWN", "running_hours": 0.000694444,
            "state_saves": 3, "can_frames_accepted": 0, "can_frames_rejected": 0,
            "can_guard_frames_sent": 0, "can_telemetry_dropped": 0, "dds_inputs_received": 0,
            "dds_command_acks": 0, "state_save_failures": 0, "stop_seconds": 0.012}, indent=2))
    if with_inputs:
        lines = ["ringguard-session 1", "# recorded by ringguardd; times from the daemon's start"]
        for k in range(2501):
            t = k * 1e-3
            lines.append("%.4f crank %.6f" % (t, (9000 * t + 30) % 720))
            if k % 10 == 0:
                lines += ["%.4f speed 1500" % t,
                          "%.4f oil %s" % (t, "nan" if k == 1200 else "353.15"),
                          "%.4f coolant 343.15" % t,
                          "%.4f film %.3e" % (t, 0.3e-6 if t < 1.2 else 0.02e-6)]
        lines.append("1.8000 command 1 reset")
        write(os.path.join(folder, "inputs.log"), "\n".join(lines) + "\n")


def header_only(folder):
    os.makedirs(folder, exist_ok=True)
    for name, h in (("telemetry.csv", TEL_HEADER), ("status.csv", STATUS_HEADER),
                    ("events.csv", EVENTS_HEADER), ("health.csv", HEALTH_HEADER)):
        write(os.path.join(folder, name), h + "\n")
    write(os.path.join(folder, "inputs.log"),
          "ringguard-session 1\n# recorded by ringguardd; times from the daemon's start\n")


# ----------------------------------------------------------------------------- checks

def table_row(md, first_cell_prefix):
    """Cells of the first markdown table row whose first cell starts with the prefix."""
    for line in md.splitlines():
        if line.startswith("|"):
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if cells and cells[0].startswith(first_cell_prefix):
                return cells
    return None


def numbers(text):
    return [float(x) for x in re.findall(r"[-+]?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?", text)]


def num(text, k=0):
    """The k-th number in a cell, or None (a cell holding 'inf' or '—' has none)."""
    n = numbers(text)
    return n[k] if len(n) > k else None


def close(a, b, rel=1e-6):
    return a is not None and abs(a - b) <= rel * max(abs(b), 1e-300)


def check_figures(out, stdout, tag, fmt="png"):
    for name in FIGS:
        path = os.path.join(out, f"{name}.{fmt}")
        if not check(os.path.isfile(path), f"{tag}: {name}.{fmt} written"):
            continue
        if fmt == "png":
            size = png_size(path)
            check(size is not None, f"{tag}: {name}.png is a valid PNG")
            if size:
                check(size[0] >= 600 and size[1] >= 400 and size[0] <= 4000 and size[1] <= 4000,
                      f"{tag}: {name}.png has a sensible size ({size[0]}x{size[1]})")
            check(os.path.getsize(path) > 10000, f"{tag}: {name}.png is not near-empty "
                  f"({os.path.getsize(path)} bytes)")
        check(re.search(r"^wrote .*%s\.%s" % (re.escape(name), fmt), stdout, re.M) is not None,
              f"{tag}: stdout has a 'wrote' line for {name}")
    check(os.path.isfile(os.path.join(out, "report.md")), f"{tag}: report.md written")


def check_error(r, tag, *must_contain):
    err = r.stderr.strip()
    check(r.returncode == 2, f"{tag}: exit 2 (got {r.returncode}; stderr {err[-300:]!r})")
    check("Traceback" not in r.stderr, f"{tag}: no traceback")
    check(len(err.splitlines()) == 1, f"{tag}: one line on stderr (got {err!r})")
    for m in must_contain:
        check(m in err, f"{tag}: stderr names {m!r} (got {err!r})")


def check_full(md, stdout, tag, with_json=True):
    # Film ratio minimum: value, time, node; the NaN / -nan rows must not count.
    row = table_row(md, "film ratio")
    if check(row is not None, f"{tag}: film ratio row in report.md"):
        check(numbers(row[1])[:1] == [0.42], f"{tag}: film ratio min 0.42 (row {row})")
        check(numbers(row[2])[:1] == [1.234], f"{tag}: film ratio min at 1.234 s (row {row})")
        check("node 17" in row[4], f"{tag}: film ratio min on node 17 (row {row})")
    row = table_row(md, "asperity share")
    if check(row is not None, f"{tag}: asperity share row"):
        check(close(num(row[1]), 0.615) and num(row[2]) == 1.5,
              f"{tag}: asperity share max 0.615 at 1.5 s, the inf row left out (row {row})")
    row = table_row(md, "bore wear rate")
    if check(row is not None, f"{tag}: wear rate row"):
        check(close(num(row[1]), 3.5e-11) and num(row[2]) == 1.8,
              f"{tag}: wear rate max 3.5e-11 m/s at 1.8 s (row {row})")
    row = table_row(md, "bore wear, accumulated")
    if check(row is not None, f"{tag}: bore wear row"):
        check(close(num(row[1]), 2.75e-9), f"{tag}: bore wear max 2.75e-9 m (row {row})")
    row = table_row(md, "sapphire surface temperature")
    if check(row is not None, f"{tag}: surface temperature row"):
        check(close(num(row[1]), 401.25) and num(row[2]) == 2.1,
              f"{tag}: surface temperature max 401.25 K at 2.1 s, inf left out (row {row})")
    row = table_row(md, "sapphire risk index")
    if check(row is not None, f"{tag}: risk index row"):
        check(close(num(row[1]), 0.8125), f"{tag}: risk index max 0.8125 (row {row})")
    check("inf" not in " ".join(table_row(md, "sapphire surface temperature") or []),
          f"{tag}: no inf as an extreme")

    # Steps and overruns: session.json (25012, 7) or, without it, the last health row
    # (25000, 7).
    steps = 25012 if with_json else 25000
    row = table_row(md, "steps")
    if check(row is not None, f"{tag}: steps row"):
        check(numbers(row[1])[:1] == [steps], f"{tag}: steps {steps} (row {row})")
    row = table_row(md, "overruns")
    if check(row is not None, f"{tag}: overruns row"):
        n = numbers(row[1])
        check(n[:1] == [7], f"{tag}: 7 overruns (row {row})")
        check(len(n) > 1 and close(n[1], 100.0 * 7 / steps, 2e-3),
              f"{tag}: overruns {100.0 * 7 / steps:.3g} % of the steps (row {row})")
    row = table_row(md, "final overall guard level")
    check(row is not None and "SHUTDOWN" in row[1], f"{tag}: final level SHUTDOWN ({row})")
    row = table_row(md, "wake-up latency")
    if check(row is not None, f"{tag}: latency row"):
        check([num(c) for c in row[1:4]] == [3.0, 12.0, 87.0],
              f"{tag}: latency p50/p99/max 3/12/87 µs from the last health row ({row})")
    row = table_row(md, "compute time")
    if check(row is not None, f"{tag}: compute row"):
        check([num(c) for c in row[1:4]] == [21.0, 44.0, 93.0],
              f"{tag}: compute p50/p99/max 21/44/93 µs ({row})")
    check(re.search(r"inputs rejected: 12\b", md) is not None, f"{tag}: inputs rejected 12")
    check(re.search(r"telemetry 4\b", md) is not None, f"{tag}: telemetry dropped 4")
    if with_json:
        check(re.search(r"wear-state saves: 3\b", md) is not None, f"{tag}: 3 wear-state saves")
    else:
        check("session.json is missing" in md, f"{tag}: report says session.json is missing")
        check("session.json is missing" in stdout, f"{tag}: stdout says session.json is missing")

    # Events: two table rows, in order, with from → to, reason, value and threshold.
    ev = [r for r in (
        [c.strip() for c in line.strip().strip("|").split("|")] for line in md.splitlines()
        if line.startswith("| ") and re.match(r"^\| \d+ \|", line)) if len(r) == 8]
    check(len(ev) == 2, f"{tag}: two event rows in report.md (got {len(ev)})")
    if len(ev) == 2:
        a, b = ev
        check(num(a[1]) == 1.25 and a[3] == "film_ratio" and "OK → WARN" in a[4]
              and a[5].startswith("exceeded") and num(a[6]) == 0.42
              and num(a[7]) == 1.0, f"{tag}: event 1 row ({a})")
        check(num(b[1]) == 1.5 and b[3] == "asperity_share"
              and "OK → SHUTDOWN" in b[4] and close(num(b[6]), 0.615)
              and close(num(b[7]), 0.6), f"{tag}: event 2 row ({b})")
    check("guard events: 2" in stdout, f"{tag}: stdout counts 2 guard events")
    check("0.42" in stdout and "1.234" in stdout, f"{tag}: stdout gives the film minimum")


def main():
    if not os.path.isfile(script):
        print(f"FAIL: {script} not found")
        return 1
    tmp = tempfile.mkdtemp(prefix="rg-session-report-")
    try:
        # A configuration with the guard thresholds (the figures draw them).
        cfg = os.path.join(tmp, "engine.toml")
        write(cfg, "[loop]\nstep_period_s = 100e-6\ntelemetry_period_s = 0.01\n"
                   "[guard.film_ratio]\nwarn = { threshold = 1.0, deadband = 0.2 }\n"
                   "alarm = { threshold = 0.7 }\nshutdown = { threshold = 0.5 }\n"
                   "[guard.asperity_share]\nwarn = { threshold = 0.3 }\n"
                   "shutdown = { threshold = 0.6 }\n"
                   "[guard.surface_temperature]\nwarn = { threshold_C = 130.0 }\n"
                   "[guard.wear_rate]\nwarn = { threshold_m_per_s = 2e-12 }\n")

        # 1. The full record.
        rec = os.path.join(tmp, "20240501T101500Z")
        make_record(rec, config=cfg)
        out = os.path.join(tmp, "out")
        r = run(rec, "-o", out)
        if check(r.returncode == 0, f"full: exit 0 (got {r.returncode}: {r.stderr[-500:]})"):
            check_figures(out, r.stdout, "full")
            md = open(os.path.join(out, "report.md"), encoding="utf-8").read()
            check_full(md, r.stdout, "full")
            check("20240501T101500Z" in md.splitlines()[0], "full: title has the folder name")
            check("step period | 100.0 µs" in md, "full: step period from the configuration")
            check("Traceback" not in r.stderr, "full: no traceback")

        # 1b. The same as SVG (no PNG check, the files only).
        r = run(rec, "-o", os.path.join(tmp, "out_svg"), "--format", "svg", "--dpi", "80")
        if check(r.returncode == 0, f"svg: exit 0 ({r.stderr[-300:]})"):
            check_figures(os.path.join(tmp, "out_svg"), r.stdout, "svg", fmt="svg")

        # 2. A crash: no session.json, the last telemetry line cut off mid-write.
        crash = os.path.join(tmp, "crash")
        make_record(crash, with_json=False)
        with open(os.path.join(crash, "telemetry.csv"), "a") as fh:
            fh.write("25100,2.51,30,1500,track")
        out2 = os.path.join(tmp, "out_crash")
        r = run(crash, "-o", out2)
        if check(r.returncode == 0, f"crash: exit 0 (got {r.returncode}: {r.stderr[-500:]})"):
            check_figures(out2, r.stdout, "crash")
            md = open(os.path.join(out2, "report.md"), encoding="utf-8").read()
            check_full(md, r.stdout, "crash", with_json=False)
            check("cut off" in md, "crash: report notes the cut-off last line")

        # 2b. A crash in the first second: health.csv still 0 bytes (its header was never
        # flushed), no session.json: exit 0, the rest reported, a note on health.csv.
        crash0 = os.path.join(tmp, "crash0")
        make_record(crash0, with_json=False)
        write(os.path.join(crash0, "health.csv"), "")
        out2b = os.path.join(tmp, "out_crash0")
        r = run(crash0, "-o", out2b)
        if check(r.returncode == 0, f"crash0: exit 0 (got {r.returncode}: {r.stderr[-500:]})"):
            check_figures(out2b, r.stdout, "crash0")
            md = open(os.path.join(out2b, "report.md"), encoding="utf-8").read()
            check("health.csv is empty" in md, "crash0: report notes the empty health.csv")
            check("No health record" in md, "crash0: report says no health record")
            row = table_row(md, "film ratio")
            check(row is not None and num(row[1]) == 0.42, f"crash0: film minimum ({row})")
            m = re.search(r"^wrote .*loop_health\.png: (.*)$", r.stdout, re.M)
            check(m is not None and "no data" in m.group(1), "crash0: loop_health 'no data'")

        # 3. Header-only record (a very short run): exit 0, every figure says "no data".
        empty = os.path.join(tmp, "empty")
        header_only(empty)
        out3 = os.path.join(tmp, "out_empty")
        r = run(empty, "-o", out3)
        if check(r.returncode == 0, f"empty: exit 0 (got {r.returncode}: {r.stderr[-500:]})"):
            check_figures(out3, r.stdout, "empty")
            for name in FIGS:
                m = re.search(r"^wrote .*%s\.png: (.*)$" % name, r.stdout, re.M)
                check(m is not None and "no data" in m.group(1),
                      f"empty: {name} reported as 'no data' ({m.group(1) if m else None!r})")
            md = open(os.path.join(out3, "report.md"), encoding="utf-8").read()
            check("No telemetry record" in md, "empty: report says no telemetry record")
            check("No guard event" in md, "empty: report says no guard event")
            check("session.json is missing" in md, "empty: report says session.json is missing")

        # 4. Errors: exit 2, one line, the file (and line) named, no traceback, nothing half.
        bad = os.path.join(tmp, "bad")
        make_record(bad)
        lines = open(os.path.join(bad, "telemetry.csv")).read().splitlines()
        f = lines[5].split(",")
        f[1] = "0.0x4"                                   # line 6: time not a number
        lines[5] = ",".join(f)
        write(os.path.join(bad, "telemetry.csv"), "\n".join(lines) + "\n")
        r = run(bad, "-o", os.path.join(tmp, "out_bad"))
        check_error(r, "malformed telemetry", "telemetry.csv:6", "time_s")

        bad2 = os.path.join(tmp, "bad2")
        make_record(bad2)
        with open(os.path.join(bad2, "health.csv"), "a") as fh:
            fh.write("1,2,3\n")                          # line 7: too few fields
        r = run(bad2, "-o", os.path.join(tmp, "out_bad2"))
        check_error(r, "malformed health", "health.csv:7")

        bad3 = os.path.join(tmp, "bad3")
        make_record(bad3)
        text = open(os.path.join(bad3, "status.csv")).read().replace("SHUTDOWN*", "SHUTDWN*", 1)
        write(os.path.join(bad3, "status.csv"), text)
        r = run(bad3, "-o", os.path.join(tmp, "out_bad3"))
        check_error(r, "bad level in status", "status.csv:")

        bad4 = os.path.join(tmp, "bad4")
        make_record(bad4)
        write(os.path.join(bad4, "events.csv"), "sequence,when,what\n1,2,3\n")
        r = run(bad4, "-o", os.path.join(tmp, "out_bad4"))
        check_error(r, "wrong events header", "events.csv:1")

        nocsv = os.path.join(tmp, "nocsv")
        make_record(nocsv)
        os.remove(os.path.join(nocsv, "events.csv"))
        r = run(nocsv, "-o", os.path.join(tmp, "out_nocsv"))
        check_error(r, "missing events.csv", "events.csv", "missing")

        r = run(os.path.join(tmp, "no-such-folder"), "-o", os.path.join(tmp, "out_missing"))
        check_error(r, "missing folder", "no-such-folder")
        check(not os.path.exists(os.path.join(tmp, "out_missing")),
              "missing folder: no output folder made")

        r = run(rec)                                     # no -o
        check_error(r, "bad usage (no -o)")
        r = run(rec, "-o", os.path.join(tmp, "o"), "--format", "gif")
        check_error(r, "bad usage (--format gif)", "gif")
        r = run(rec, "-o", os.path.join(tmp, "o"), "--dpi", "5")
        check_error(r, "bad usage (--dpi 5)", "dpi")

        # 5. A real daemon record, when given.
        real = os.environ.get("RINGGUARD_RECORD_DIR")
        if real:
            check_real(real, tmp)
        else:
            print("note: RINGGUARD_RECORD_DIR not set: no real daemon record checked")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    if failures:
        for f in failures:
            print("FAIL:", f)
        print(f"{len(failures)} check(s) failed")
        return 1
    print("test_session_report: all checks passed")
    return 0


def check_real(real, tmp):
    """The report of a real record, its numbers checked against the CSVs read here."""
    out = os.path.join(tmp, "out_real")
    r = run(real, "-o", out)
    if not check(r.returncode == 0, f"real record {real}: exit 0 (got {r.returncode}: "
                                    f"{r.stderr[-500:]})"):
        return
    check_figures(out, r.stdout, "real")
    md = open(os.path.join(out, "report.md"), encoding="utf-8").read()
    with open(os.path.join(real, "telemetry.csv"), newline="") as fh:
        tel = list(csv.DictReader(fh))
    film = [(float(x["film_ratio_min"]), float(x["time_s"]), x["film_ratio_node"]) for x in tel
            if math.isfinite(float(x["film_ratio_min"]))]
    row = table_row(md, "film ratio")
    if film and check(row is not None, "real: film ratio row"):
        v, t, node = min(film, key=lambda f: f[0])
        check(close(num(row[1]), v, 1e-3), f"real: film ratio min {v} ({row})")
        check(num(row[2]) is not None and abs(num(row[2]) - t) < 1.5e-3,
              f"real: film ratio min at {t} s ({row})")
        check(f"node {node}" in row[4], f"real: film ratio min on node {node} ({row})")
    js = os.path.join(real, "session.json")
    if os.path.isfile(js):
        try:
            d = json.load(open(js))
        except ValueError:
            d = None
        if d:
            row = table_row(md, "steps")
            check(row is not None and numbers(row[1])[:1] == [d["steps"]],
                  f"real: steps {d['steps']} ({row})")
            row = table_row(md, "final overall guard level")
            check(row is not None and d["final_guard_level"] in row[1],
                  f"real: final level {d['final_guard_level']} ({row})")
    with open(os.path.join(real, "events.csv"), newline="") as fh:
        n_ev = len(list(csv.DictReader(fh)))
    check(f"guard events: {n_ev}" in r.stdout, f"real: {n_ev} guard events on stdout")
    print(f"note: real record {real} checked ({len(tel)} telemetry rows, {n_ev} events)")


if __name__ == "__main__":
    sys.exit(main())
