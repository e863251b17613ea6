#!/usr/bin/python3
"""The session report of a ringguardd run: reads the session record folder that
`ringguardd --record DIR` writes (one sub-folder per run) and writes into OUTDIR

  report.md          the summary: run length, steps, overruns, loop latency / compute time,
                     final guard level, every guard event, the extremes of film ratio,
                     asperity share, wear, sapphire temperature and risk, inputs rejected,
                     records dropped, wear-state saves
  guard_timeline     every guard quantity's level over time (status.csv), events as ticks
  film_and_contact   film ratio h_min/sigma, asperity share, speed vs time (telemetry.csv)
  sapphire           surface temperature, through-wall dT, risk index vs time
  wear               bore wear rate and accumulated bore wear vs time
  loop_health        wake-up latency and compute time (p99, max), overruns (health.csv)
  inputs             the input samples played into the loop (inputs.log, subsampled)

and prints a short summary and one line per figure on stdout.

Formats: tools/ringguardd/session_record.hpp, rt/src/record_csv.cpp (the CSVs),
rt/include/ringguard/rt/session_log.hpp (inputs.log), tools/ringguardd/daemon.cpp
(session.json). Runs with Debian's /usr/bin/python3 (python3-numpy, python3-matplotlib) on
the Agg backend. Non-finite values are masked, never plotted. Errors (bad usage, missing
folder, a required CSV missing or malformed) print one line on stderr and exit with status 2.
"""
import json
import math
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_cli  # noqa: E402 - the one-line error contract, same folder

PROG = "session_report"
FIGURES = ("guard_timeline", "film_and_contact", "sapphire", "wear", "loop_health", "inputs")

# Guard levels (rt/src/guard.cpp guard_level_name), lowest first, with their colours.
LEVELS = ("OK", "WARN", "ALARM", "SHUTDOWN")
LEVEL_RANK = {name: i for i, name in enumerate(LEVELS)}
LEVEL_COLOR = {"OK": "#66bb6a", "WARN": "#fdd835", "ALARM": "#fb8c00", "SHUTDOWN": "#c62828"}
# Lines on white (thresholds, event marks): WARN darker than its fill, else the same.
LINE_COLOR = dict(LEVEL_COLOR, WARN="#b59a00", ALARM="#ef6c00", OK="#2e7d32")
# Threshold lines: a dash pattern per level besides the colour (WARN and ALARM look alike
# on some screens and in grey print).
LEVEL_DASH = {"WARN": (0, (6, 3)), "ALARM": (0, (8, 2, 2, 2)), "SHUTDOWN": (0, (3, 1.5))}
# Guard quantities (rt/src/guard.cpp quantity_name), in index order: the status.csv columns.
ANALOG = ("film_ratio", "asperity_share", "wear_rate", "surface_temperature",
          "through_wall_delta", "stress_ratio", "heating_rate")
CHANNEL_STATUS = ("valid", "off", "absent", "never_received", "stale", "not_finite",
                  "out_of_range", "rate_exceeded", "bad_timestamp", "bad_count",
                  "tracker_invalid")  # rt/src/inputs.cpp channel_status_name, by value
BUS_STATE = {2: "error-passive", 3: "bus-off"}
KELVIN_0C = 273.15
# models::LoopConfig::step_period_s default, used when the configuration has no [loop] value.
DEFAULT_STEP_PERIOD_S = 100e-6

# The CSV columns read, with their type: i integer, f number (nan/inf allowed), s word,
# L guard level name. Files may carry more columns (ignored); these must be there.
TELEMETRY = (("step", "i"), ("time_s", "f"), ("crank_deg", "f"), ("speed_rpm", "f"),
             ("tracker", "s"), ("estimate", "s"), ("pressure_source", "s"),
             ("cylinder_pressure_Pa", "f"), ("film_ratio_min", "f"), ("film_ratio_node", "i"),
             ("asperity_share", "f"), ("friction_power_W", "f"),
             ("wear_rate_max_m_per_s", "f"), ("bore_wear_max_m", "f"),
             ("surface_temperature_max_K", "f"), ("through_wall_delta_K", "f"),
             ("stress_ratio", "f"), ("heating_rate_K_per_s", "f"), ("risk_index", "f"),
             ("guard_level", "L"))
EVENTS = (("sequence", "i"), ("time_s", "f"), ("crank_deg", "f"), ("quantity", "s"),
          ("from", "L"), ("to", "L"), ("reason", "s"), ("detail", "i"), ("value", "f"),
          ("threshold", "f"))
HEALTH = (("step", "i"), ("time_s", "f"), ("steps", "i"), ("overruns", "i"),
          ("skipped_periods", "i"), ("latency_p50_s", "f"), ("latency_p99_s", "f"),
          ("latency_max_s", "f"), ("compute_p50_s", "f"), ("compute_p99_s", "f"),
          ("compute_max_s", "f"), ("telemetry_dropped", "i"), ("status_dropped", "i"),
          ("health_dropped", "i"), ("events_dropped", "i"), ("inputs_rejected", "i"),
          ("commands_missed", "i"), ("escalated", "i"))
STATUS_FIXED = (("step", "i"), ("time_s", "f"), ("overall", "L"), ("changed", "i"))

INT_RE = re.compile(r"^-?[0-9]+$")
WORD_RE = re.compile(r"^[A-Za-z0-9_.?+-]+$")
MAX_EVENT_ROWS = 200        # events listed in report.md (the rest: see events.csv)
MAX_INPUT_POINTS = 20000    # per channel in the inputs figure (stride-decimated)


ReportError = plot_cli.UserError  # printed as one line, exit status 2


def parse_args(argv):
    p = plot_cli.parser(
        PROG,
        prog="session_report.py",
        description="Summarise a ringguardd session record folder (ringguardd --record): "
                    "report.md plus the figures guard_timeline, film_and_contact, sapphire, "
                    "wear, loop_health and inputs in OUTDIR. Prints a short summary and one "
                    "line per written file. Errors (missing folder, a required CSV missing or "
                    "malformed) print one line on stderr and exit 2.")
    p.add_argument("record", metavar="RECORD_DIR",
                   help="one run's session record folder (holds telemetry.csv, status.csv, "
                        "events.csv, health.csv, session.json, inputs.log)")
    p.add_argument("-o", "--outdir", required=True,
                   help="output directory (created if missing; existing files are overwritten)")
    p.add_argument("--format", default="png", choices=("png", "svg", "pdf"),
                   help="figure file format (default: png)")
    p.add_argument("--dpi", type=float, default=120.0,
                   help="raster resolution, 10-1200 (default: 120)")
    p.add_argument("--config", metavar="TOML", default=None,
                   help="the daemon's configuration, for the guard thresholds and the step "
                        "period in the figures (default: the file session.json names, when "
                        "it can be read)")
    p.add_argument("--no-inputs", action="store_true",
                   help="do not read inputs.log (large for long runs); the inputs figure "
                        "then says so")
    a = p.parse_args(argv)
    if not (math.isfinite(a.dpi) and 10.0 <= a.dpi <= 1200.0):
        p.error(f"--dpi {a.dpi:g} is outside 10-1200")
    return a


# ----------------------------------------------------------------------------- reading

class Table:
    """Columns of a CSV as lists (numbers as floats/ints, words as str)."""

    def __init__(self, name, columns):
        self.name = name
        self.cols = {c: [] for c in columns}
        self.notes = []

    def __len__(self):
        return len(next(iter(self.cols.values()))) if self.cols else 0

    def __getitem__(self, key):
        return self.cols[key]


def _convert(kind, text):
    if kind == "f":
        t = text.strip()
        if not t or "_" in t:
            raise ValueError("is not a number")
        return float(t)  # accepts nan, -nan, inf, -inf as printf writes them
    if kind == "i":
        if not INT_RE.match(text):
            raise ValueError("is not an integer")
        return int(text)
    if kind == "L":
        if text not in LEVEL_RANK:
            raise ValueError("is not a guard level (%s)" % "/".join(LEVELS))
        return text
    if not WORD_RE.match(text):
        raise ValueError("is not a name")
    return text


def _read_lines(path, name):
    """(lines, ended_with_newline) of a text file; ReportError when it cannot be read."""
    try:
        with open(path, "r", encoding="utf-8", newline="") as fh:
            text = fh.read()
    except FileNotFoundError:
        raise ReportError(f"{path}: missing (a session record folder holds {name})")
    except IsADirectoryError:
        raise ReportError(f"{path}: is a directory, expected the CSV file {name}")
    except UnicodeDecodeError as e:
        raise ReportError(f"{path}: not a text file (byte {e.start} is not UTF-8)")
    except OSError as e:
        raise ReportError(f"{path}: cannot read: {e.strerror or e}")
    if text == "":
        return [], True
    ended = text.endswith("\n")
    lines = text.split("\n")
    if ended:
        lines.pop()
    return [ln[:-1] if ln.endswith("\r") else ln for ln in lines], ended


def read_csv(folder, name, spec, extra_header=None, convert=None):
    """Reads folder/name. spec: the (column, type) pairs that must be in the header.
    extra_header(header) -> list of (column, type) for further columns (status.csv).
    A 0-byte file (the header was never flushed: a crash at start) gives an empty table with
    a note; so does a last line that was cut off (no newline at the end and not parseable).
    Anything else that does not parse is a ReportError naming the file and line.
    convert(kind, text) parses one cell (default _convert)."""
    convert = convert or _convert
    path = os.path.join(folder, name)
    lines, ended = _read_lines(path, name)
    if not lines:
        t = Table(name, [c for c, _ in spec])
        t.notes.append(f"{name} is empty (not even its header: the daemon probably stopped "
                       f"before its first flush)")
        return t
    header = lines[0].split(",")
    if len(set(header)) != len(header):
        raise ReportError(f"{path}:1: header repeats a column name")
    missing = [c for c, _ in spec if c not in header]
    if missing:
        raise ReportError(f"{path}:1: header lacks column(s) {', '.join(missing)} "
                          f"(not a ringguardd {name}?)")
    full = list(spec) + (extra_header(header, path) if extra_header else [])
    index = [(c, k, header.index(c)) for c, k in full]
    t = Table(name, [c for c, _ in full])
    t.header = header
    n = len(header)
    for lineno, line in enumerate(lines[1:], start=2):
        if line.strip() == "":
            continue
        fields = line.split(",")
        last = lineno == len(lines)
        try:
            if len(fields) != n:
                raise ReportError(f"{path}:{lineno}: {len(fields)} fields, expected {n} "
                                  f"(the header's columns)")
            row = []
            for c, k, i in index:
                try:
                    row.append(convert(k, fields[i]))
                except ValueError as e:
                    shown = fields[i] if len(fields[i]) <= 40 else fields[i][:40] + "…"
                    raise ReportError(f"{path}:{lineno}: column {c}: {shown!r} {e}")
        except ReportError:
            if last and not ended:
                t.notes.append(f"{name}: its last line ({lineno}) was cut off (no newline at "
                               f"the end: the record stopped mid-write) and is ignored")
                break
            raise
        for (c, _, _), v in zip(index, row):
            t.cols[c].append(v)
    return t


def _status_columns(header, path):
    fixed = [c for c, _ in STATUS_FIXED]
    if header[:4] != fixed:
        raise ReportError(f"{path}:1: header must begin with {','.join(fixed)}")
    quantities = header[4:]
    if not quantities:
        raise ReportError(f"{path}:1: header has no guard quantity columns after "
                          f"{','.join(fixed)}")
    return [(q, "Q") for q in quantities]


def _convert_status_cell(text):
    latched = text.endswith("*")
    level = text[:-1] if latched else text
    if level not in LEVEL_RANK:
        raise ValueError("is not a guard level (%s, '*' when latched)" % "/".join(LEVELS))
    return (level, latched)


def read_status(folder):
    def conv(kind, text):  # the quantity cells: LEVEL, or LEVEL* when latched
        return _convert_status_cell(text) if kind == "Q" else _convert(kind, text)

    t = read_csv(folder, "status.csv", STATUS_FIXED, _status_columns, conv)
    t.quantities = [c for c in t.cols if c not in dict(STATUS_FIXED)]
    return t


def read_session_json(folder):
    """(dict or None, note or None)."""
    path = os.path.join(folder, "session.json")
    if not os.path.exists(path):
        return None, ("session.json is missing: the daemon did not stop cleanly (crash, kill "
                      "or power loss); the figures and numbers come from the CSVs as far as "
                      "they were flushed (at most the last second is lost)")
    try:
        with open(path, "r", encoding="utf-8") as fh:
            d = json.load(fh)
    except (OSError, UnicodeDecodeError, ValueError) as e:
        msg = str(e).splitlines()[0] if str(e) else type(e).__name__
        return None, f"session.json cannot be read ({msg}); it is ignored"
    if not isinstance(d, dict):
        return None, "session.json is not a JSON object; it is ignored"
    return d, None


def read_config(path):
    """Guard thresholds {quantity: [(level, threshold in the quantity's unit)]} and loop
    settings from a ringguard TOML configuration. ReportError when it cannot be read."""
    try:
        import tomllib
    except ImportError:  # Python < 3.11
        raise ReportError(f"{path}: reading a configuration needs Python 3.11 (tomllib)")
    try:
        with open(path, "rb") as fh:
            cfg = tomllib.load(fh)
    except OSError as e:
        raise ReportError(f"{path}: cannot read the configuration: {e.strerror or e}")
    except tomllib.TOMLDecodeError as e:
        raise ReportError(f"{path}: not a valid TOML configuration: {str(e).splitlines()[0]}")
    thresholds = {}
    guard = cfg.get("guard", {}) if isinstance(cfg.get("guard", {}), dict) else {}
    for q in ANALOG:
        qc = guard.get(q)
        if not isinstance(qc, dict):
            continue
        for level in ("warn", "alarm", "shutdown"):
            lc = qc.get(level)
            if not isinstance(lc, dict) or lc.get("enabled", True) is False:
                continue
            value = None
            for key, v in lc.items():
                if not key.startswith("threshold") or not isinstance(v, (int, float)):
                    continue
                value = float(v) + KELVIN_0C if key == "threshold_C" else float(v)
            if value is not None and math.isfinite(value):
                thresholds.setdefault(q, []).append((level.upper(), value))
    loop = cfg.get("loop", {}) if isinstance(cfg.get("loop", {}), dict) else {}
    period = loop.get("step_period_s", DEFAULT_STEP_PERIOD_S)
    tel = loop.get("telemetry_period_s")
    return {
        "path": path,
        "thresholds": thresholds,
        "step_period_s": float(period) if isinstance(period, (int, float)) else None,
        "step_period_default": "step_period_s" not in loop,
        "telemetry_period_s": float(tel) if isinstance(tel, (int, float)) else None,
    }


class Decimator:
    """Keeps at most ~2*limit evenly strided (time, value) samples of a long stream."""

    def __init__(self, limit=MAX_INPUT_POINTS):
        self.limit, self.stride, self.n = limit, 1, 0
        self.t, self.v = [], []
        self.count = 0
        self.nonfinite = []  # times of non-finite samples (every one, up to a bound)
        self.nonfinite_count = 0
        self.t_last = 0.0

    def add(self, t, v):
        self.count += 1
        if math.isfinite(t):
            self.t_last = max(self.t_last, t)
        if not math.isfinite(v):
            self.nonfinite_count += 1
            if len(self.nonfinite) < 5000:
                self.nonfinite.append(t)
        if self.n % self.stride == 0:
            self.t.append(t)
            self.v.append(v)
            if len(self.t) >= 2 * self.limit:
                self.t, self.v = self.t[::2], self.v[::2]
                self.stride *= 2
        self.n += 1


def read_inputs(folder):
    """The scalar channels of inputs.log (streamed, subsampled). Returns (dict or None, notes).
    Never raises for bad content: inputs.log is not required for the report."""
    path = os.path.join(folder, "inputs.log")
    if not os.path.exists(path):
        return None, ["inputs.log is missing: no inputs figure"]
    chans = {c: Decimator() for c in ("speed", "oil", "coolant", "film")}
    counts = {"crank": 0, "pressure": 0, "ir": 0, "command": 0}
    commands = []
    bad = 0
    first_bad = None
    notes = []
    try:
        with open(path, "rb") as fh:
            head = fh.readline()
            if head.strip() != b"ringguard-session 1":
                return None, ["inputs.log does not start with 'ringguard-session 1': not read"]
            for lineno, raw in enumerate(fh, start=2):
                if b" crank " in raw:  # the 10 kHz encoder stream: only counted
                    counts["crank"] += 1
                    continue
                s = raw.strip()
                if not s or s.startswith(b"#"):
                    continue
                parts = s.split()
                try:
                    t = float(parts[0])
                    ch = parts[1].decode("ascii")
                    if ch in chans:
                        if len(parts) != 3:
                            raise ValueError
                        chans[ch].add(t, float(parts[2]))
                    elif ch in counts:
                        counts[ch] += 1
                        if ch == "command":
                            commands.append(t)
                    else:
                        raise ValueError
                except (ValueError, IndexError, UnicodeDecodeError):
                    bad += 1
                    if first_bad is None:
                        first_bad = lineno
    except OSError as e:
        return None, [f"inputs.log cannot be read ({e.strerror or e}): no inputs figure"]
    if bad:
        notes.append(f"inputs.log: {bad} line(s) not understood (first: line {first_bad}), "
                     f"left out")
    return {"chans": chans, "counts": counts, "commands": commands}, notes


# ----------------------------------------------------------------------------- numbers

def fnum(v, fmt="%.4g"):
    if v is None:
        return "—"
    if isinstance(v, float) and not math.isfinite(v):
        return str(v)
    return fmt % v


def arr(col):
    import numpy as np
    return np.asarray(col, dtype=float)


def finite_extreme(t, v, which="max"):
    """(index, value) of the finite max/min of v, or (None, None)."""
    import numpy as np
    a = arr(v)
    ok = np.isfinite(a) & np.isfinite(arr(t)) if len(a) else np.zeros(0, bool)
    if not ok.any():
        return None, None
    idx = np.flatnonzero(ok)
    j = idx[np.argmax(a[idx])] if which == "max" else idx[np.argmin(a[idx])]
    return int(j), float(a[j])


def status_segments(times, values, t_end):
    """Merged [(t0, t1, value)] from a sampled state: each value holds until the next row."""
    segs = []
    for i, (t, v) in enumerate(zip(times, values)):
        if not math.isfinite(t):
            continue
        t1 = times[i + 1] if i + 1 < len(times) else t_end
        if not math.isfinite(t1) or t1 < t:
            t1 = t
        if segs and segs[-1][2] == v and abs(segs[-1][1] - t) < 1e-12:
            segs[-1] = (segs[-1][0], t1, v)
        else:
            segs.append((t, t1, v))
    return segs


def event_detail(reason, detail):
    if reason == "input_invalid" and 0 <= detail < len(CHANNEL_STATUS):
        return CHANNEL_STATUS[detail]
    if reason == "bus_fault":
        return BUS_STATE.get(detail, f"state {detail}")
    return None


class Session:
    """Everything read from one record folder, plus the derived numbers."""

    def __init__(self, folder, config_path=None, read_inputs_log=True):
        if not os.path.exists(folder):
            raise ReportError(f"{folder}: no such folder")
        if not os.path.isdir(folder):
            raise ReportError(f"{folder}: not a folder (expected a ringguardd session record "
                              f"folder)")
        self.folder = folder
        self.name = os.path.basename(os.path.normpath(os.path.abspath(folder)))
        self.notes = []
        self.tel = read_csv(folder, "telemetry.csv", TELEMETRY)
        self.status = read_status(folder)
        self.events = read_csv(folder, "events.csv", EVENTS)
        self.health = read_csv(folder, "health.csv", HEALTH)
        for t in (self.tel, self.status, self.events, self.health):
            self.notes += t.notes
        self.json, note = read_session_json(folder)
        self.crashed = self.json is None and note is not None and "missing" in note
        if note:
            self.notes.insert(0, note)
        self.config = None
        self.config_note = None
        if config_path is not None:
            self.config = read_config(config_path)  # asked for: errors are errors
        else:
            named = (self.json or {}).get("configuration")
            if isinstance(named, str) and named and os.path.isfile(named):
                try:
                    self.config = read_config(named)
                except ReportError as e:
                    self.config_note = f"configuration {named} not used ({e})"
            elif isinstance(named, str) and named:
                self.config_note = (f"configuration {named} is not a file here: no guard "
                                    f"thresholds or step period in the figures (--config "
                                    f"FILE gives them)")
            else:
                self.config_note = ("no configuration known: no guard thresholds or step "
                                    "period in the figures (--config FILE gives them)")
        if read_inputs_log:
            self.inputs, notes = read_inputs(folder)
            self.notes += notes
        else:
            self.inputs = None
            self.notes.append("inputs.log not read (--no-inputs)")
        times = []
        for t in (self.tel, self.status, self.events, self.health):
            times += [x for x in t["time_s"] if math.isfinite(x)]
        if self.inputs:  # the inputs figure shares the time axis
            times += [d.t_last for d in self.inputs["chans"].values() if d.count]
            times += [t for t in self.inputs["commands"] if math.isfinite(t)]
        self.t_end = max(times) if times else 0.0
        self.has_any_time = bool(times)

    # The key numbers (None when unknown).
    def j(self, key, kind=(int, float)):
        v = (self.json or {}).get(key)
        return v if isinstance(v, kind) and not isinstance(v, bool) else None

    def last_health(self, key):
        col = self.health[key]
        return col[-1] if col else None

    def steps(self):
        s = self.j("steps", int)
        if s is not None:
            return s, "session.json"
        if len(self.health):
            return self.last_health("steps"), "last health record"
        last = [t["step"][-1] for t in (self.tel, self.status) if len(t)]
        if last:  # a crash before the first health record: at least this many
            return max(last), "at least: the last telemetry/status record's step"
        return None, None

    def overruns(self):
        s = self.j("overruns", int)
        return (s, "session.json") if s is not None else (self.last_health("overruns"),
                                                          "last health record")

    def final_level(self):
        v = self.j("final_guard_level", str)
        if v is not None:
            return v, "session.json"
        if self.status["overall"]:
            return self.status["overall"][-1], (
                "last status record, t = %.3f s" % self.status["time_s"][-1])
        return None, None

    def thresholds(self, q):
        return (self.config or {}).get("thresholds", {}).get(q, [])

    def step_period_s(self):
        v = self.j("step_period_s", float)
        if v is not None:
            return v
        return (self.config or {}).get("step_period_s")


# ----------------------------------------------------------------------------- report.md

def pct(a, b):
    if a is None or not b:
        return "—"
    return "%.3g %%" % (100.0 * a / b)


def us(v):
    return "—" if v is None else ("%.1f µs" % (v * 1e6) if math.isfinite(v) else str(v))


def build_report(s, figures):
    """(markdown text, short stdout lines)."""
    L, short = [], []
    add = L.append
    add(f"# Session report: {s.name}")
    add("")
    add(f"Record folder: `{os.path.abspath(s.folder)}`")
    add("")
    if s.notes or s.config_note:
        add("## Notes")
        add("")
        for n in s.notes + ([s.config_note] if s.config_note else []):
            add(f"- {n}")
        add("")

    add("## Run")
    add("")
    add("| item | value |")
    add("|---|---|")
    if s.json:
        for key in ("configuration", "config_hash", "artefact", "input", "stopped_by"):
            if isinstance(s.json.get(key), str):
                add(f"| {key.replace('_', ' ')} | `{s.json[key]}` |")
    if s.config:
        add(f"| thresholds and step period from | `{s.config['path']}` |")
    span = "%.3f s" % s.t_end if s.has_any_time else "— (no records)"
    add(f"| recorded span (last record time) | {span} |")
    steps, steps_src = s.steps()
    over, over_src = s.overruns()
    add(f"| steps | {fnum(steps, '%d')} ({steps_src}) |" if steps is not None
        else "| steps | — (no health record, no session.json) |")
    add(f"| overruns | {fnum(over, '%d')} = {pct(over, steps)} of the steps ({over_src}) |"
        if over is not None else "| overruns | — (no health record, no session.json) |")
    sk = s.j("skipped_periods", int)
    if sk is None:
        sk = s.last_health("skipped_periods")
    add(f"| skipped periods | {fnum(sk, '%d')} |")
    period = s.step_period_s()
    if period is not None:
        dflt = " (configuration default)" if (s.config or {}).get("step_period_default") else ""
        add(f"| step period | {period * 1e6:.1f} µs{dflt} |")
    lvl, lvl_src = s.final_level()
    add(f"| final overall guard level | **{lvl}** ({lvl_src}) |" if lvl
        else "| final overall guard level | — (no status record, no session.json) |")
    rh = s.j("running_hours")
    if rh is not None:
        add(f"| engine running time (restored + this run) | {rh * 3600:.3f} s "
            f"({rh:.6f} h) |")
    for key, label in (("samples_played", "input samples played"),
                       ("telemetry_records", "telemetry records"),
                       ("status_records", "status records"), ("events", "guard events made"),
                       ("stop_seconds", "stop took (s)")):
        v = s.j(key)
        if v is not None:
            add(f"| {label} | {fnum(v, '%d' if isinstance(v, int) else '%.3f')} |")
    add(f"| rows in the CSVs | telemetry {len(s.tel)}, status {len(s.status)}, events "
        f"{len(s.events)}, health {len(s.health)} |")
    add("")
    short.append(f"session {s.name}: span {span}, steps {fnum(steps, '%d')}, overruns "
                 f"{fnum(over, '%d')} ({pct(over, steps)}), final guard level {lvl or '—'}")

    # Loop health.
    add("## Loop health")
    add("")
    if len(s.health):
        t_h = s.health["time_s"][-1]
        add(f"From the last health record (t = {t_h:.3f} s, step "
            f"{s.health['step'][-1]}); percentiles over every step since the start "
            f"(conservative histogram bounds).")
        add("")
        add("| | p50 | p99 | max |")
        add("|---|---|---|---|")
        for what in ("latency", "compute"):
            row = [us(s.last_health(f"{what}_{p}_s")) for p in ("p50", "p99", "max")]
            label = "wake-up latency" if what == "latency" else "compute time"
            add(f"| {label} | {row[0]} | {row[1]} | {row[2]} |")
        add("")
        short.append("loop: latency p50/p99/max %s / %s / %s, compute %s / %s / %s" % tuple(
            us(s.last_health(f"{w}_{p}_s")) for w in ("latency", "compute")
            for p in ("p50", "p99", "max")))
        esc = s.last_health("escalated")
        esc_rows = sum(1 for e in s.health["escalated"] if e)
        add(f"- loop health escalated (overrun policy) at the last record: "
            f"{'yes' if esc else 'no'}; in {esc_rows} of {len(s.health)} health records")
    else:
        add("No health record (the run was shorter than one health period, or the record "
            "was cut off).")
        short.append("loop: no health record")
    rej = s.last_health("inputs_rejected")
    add(f"- inputs rejected: {fnum(rej, '%d')}")
    drops = {k: s.last_health(k) for k in ("telemetry_dropped", "status_dropped",
                                           "health_dropped", "events_dropped")}
    add("- records dropped (full queues): " + ", ".join(
        f"{k.split('_')[0]} {fnum(v, '%d')}" for k, v in drops.items()))
    ctd = s.j("can_telemetry_dropped", int)
    if ctd:
        add(f"- CAN telemetry frames dropped: {ctd}")
    add(f"- operator commands missed: {fnum(s.last_health('commands_missed'), '%d')}")
    saves = s.j("state_saves", int)
    fails = s.j("state_save_failures", int)
    if saves is not None or fails is not None:
        add(f"- wear-state saves: {fnum(saves, '%d')}, failures: {fnum(fails, '%d')}")
    else:
        add("- wear-state saves: — (not in the record: session.json missing or unreadable)")
    add("")
    short.append(f"inputs rejected {fnum(rej, '%d')}, telemetry dropped "
                 f"{fnum(drops['telemetry_dropped'], '%d')}, wear-state saves "
                 f"{fnum(saves, '%d')}")

    # Guard events.
    add("## Guard events")
    add("")
    n_ev = len(s.events)
    if n_ev == 0:
        add("No guard event in events.csv.")
    else:
        seq = s.events["sequence"]
        gaps = sum(max(0, b - a - 1) for a, b in zip(seq, seq[1:]))
        add(f"{n_ev} event(s)" + (f"; {gaps} sequence number(s) missing (dropped events)"
                                   if gaps else "") + ".")
        add("")
        add("| # | time (s) | crank (deg) | quantity | from → to | reason | value | threshold |")
        add("|---|---|---|---|---|---|---|---|")
        ev = s.events
        for i in range(min(n_ev, MAX_EVENT_ROWS)):
            reason = ev["reason"][i]
            det = event_detail(reason, ev["detail"][i])
            r = reason + (f" ({det})" if det else "")
            add(f"| {ev['sequence'][i]} | {ev['time_s'][i]:.4f} | {ev['crank_deg'][i]:.1f} | "
                f"{ev['quantity'][i]} | {ev['from'][i]} → {ev['to'][i]} | {r} | "
                f"{fnum(ev['value'][i])} | "
                f"{fnum(ev['threshold'][i]) if math.isfinite(ev['threshold'][i]) else '—'} |")
        if n_ev > MAX_EVENT_ROWS:
            add(f"| … | | | {n_ev - MAX_EVENT_ROWS} more: see events.csv | | | | |")
    add("")
    short.append(f"guard events: {n_ev}" + (
        " (" + "; ".join(f"{ev_s:.4f} s {q} {a}->{b}" for ev_s, q, a, b in list(zip(
            s.events["time_s"], s.events["quantity"], s.events["from"],
            s.events["to"]))[:5]) + (" …" if n_ev > 5 else "") + ")" if n_ev else ""))

    # Time at each overall level.
    if len(s.status):
        segs = status_segments(s.status["time_s"], s.status["overall"], s.t_end)
        share = {}
        for a, b, v in segs:
            share[v] = share.get(v, 0.0) + (b - a)
        covered = sum(share.values())
        if covered > 0:
            add("Time at each overall level (from the status records, "
                f"{s.status['time_s'][0]:.3f}–{s.t_end:.3f} s): " + ", ".join(
                    f"{v} {share[v]:.3f} s" for v in LEVELS if v in share) + ".")
            add("")

    # Telemetry extremes.
    add("## Telemetry extremes")
    add("")
    tel = s.tel
    tel_period = (s.config or {}).get("telemetry_period_s")
    add("Over the telemetry records (decimated" + (
        f": one every {tel_period * 1e3:g} ms" if tel_period else "") +
        "; a shorter excursion between records is not seen here — the guard saw every step).")
    add("")
    if len(tel) == 0:
        add("No telemetry record.")
        add("")
        short.append("telemetry: no record")
    else:
        T = tel["time_s"]
        add("| quantity | extreme | at time (s) | crank (deg) | where / note |")
        add("|---|---|---|---|---|")
        items = (("film ratio h_min/σ (min)", "film_ratio_min", "min", "%.4g", 1.0, ""),
                 ("asperity share (max)", "asperity_share", "max", "%.4g", 1.0, ""),
                 ("bore wear rate (max)", "wear_rate_max_m_per_s", "max", "%.4g", 1.0, " m/s"),
                 ("bore wear, accumulated (max)", "bore_wear_max_m", "max", "%.4g", 1.0, " m"),
                 ("sapphire surface temperature (max)", "surface_temperature_max_K", "max",
                  "%.2f", 1.0, " K"),
                 ("through-wall ΔT (max)", "through_wall_delta_K", "max", "%.3g", 1.0, " K"),
                 ("thermal stress ratio (max)", "stress_ratio", "max", "%.4g", 1.0, ""),
                 ("heating rate (max)", "heating_rate_K_per_s", "max", "%.4g", 1.0, " K/s"),
                 ("sapphire risk index (max)", "risk_index", "max", "%.4g", 1.0, ""),
                 ("friction power (max)", "friction_power_W", "max", "%.4g", 1.0, " W"))
        found = {}
        for label, col, which, fmt, _, unit in items:
            j, v = finite_extreme(T, tel[col], which)
            found[col] = (j, v)
            nonfin = sum(1 for x in tel[col] if not math.isfinite(x))
            note = []
            if col == "film_ratio_min" and j is not None:
                note.append(f"node {tel['film_ratio_node'][j]}")
            if col == "surface_temperature_max_K" and v is not None:
                note.append(f"{v - KELVIN_0C:.2f} °C")
            if nonfin:
                note.append(f"{nonfin} non-finite record(s) left out")
            if j is None:
                add(f"| {label} | — (no finite value) | | | {'; '.join(note)} |")
            else:
                add(f"| {label} | {fmt % v}{unit} | {T[j]:.3f} | {tel['crank_deg'][j]:.1f} | "
                    f"{'; '.join(note)} |")
        add("")
        j, v = found["film_ratio_min"]
        if j is not None:
            short.append(f"film ratio min {v:.4g} at {T[j]:.3f} s node "
                         f"{tel['film_ratio_node'][j]}; asperity share max "
                         f"{fnum(found['asperity_share'][1])}; wear rate max "
                         f"{fnum(found['wear_rate_max_m_per_s'][1])} m/s")
        else:
            short.append("film ratio: no finite value")
        short.append(f"sapphire: surface max {fnum(found['surface_temperature_max_K'][1], '%.2f')}"
                     f" K, risk index max {fnum(found['risk_index'][1])}")
        counts = {}
        for e in tel["estimate"]:
            counts[e] = counts.get(e, 0) + 1
        add("- estimate status of the records: " + ", ".join(
            f"{k} {v}" for k, v in sorted(counts.items(), key=lambda kv: -kv[1])))
        tcounts = {}
        for e in tel["tracker"]:
            tcounts[e] = tcounts.get(e, 0) + 1
        add("- crank tracker status of the records: " + ", ".join(
            f"{k} {v}" for k, v in sorted(tcounts.items(), key=lambda kv: -kv[1])))
        meas = sum(1 for p in tel["pressure_source"] if p == "measured")
        add(f"- cylinder pressure measured in {meas} of {len(tel)} records (else modelled)")
        add("")

    add("## Figures")
    add("")
    for path, what in figures:
        add(f"- `{os.path.basename(path)}`: {what}")
    add("")
    return "\n".join(L), short


# ----------------------------------------------------------------------------- figures

def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def no_data(ax, text, empty=False, ylabel=None):
    """A "no data" note in the panel; empty: nothing else in it (no meaningless y ticks)."""
    if empty:
        ax.set_yticks([])
    if ylabel:
        ax.set_ylabel(ylabel)
    ax.text(0.5, 0.5, text, transform=ax.transAxes, ha="center", va="center", fontsize=10,
            color="0.3", bbox=dict(boxstyle="round", fc="0.96", ec="0.7"))


def set_time_axis(ax, s, label=True):
    hi = s.t_end if s.t_end > 0 else 1.0
    ax.set_xlim(0.0, hi * 1.01)
    if label:
        ax.set_xlabel("time since the daemon's start (s)")


def masked(t, v, scale=1.0, offset=0.0):
    """(t, v) with non-finite values as NaN (gaps in a line, never plotted as numbers)."""
    import numpy as np
    tt, vv = arr(t), arr(v)
    vv = np.where(np.isfinite(vv), vv * scale + offset, np.nan)
    ok = np.isfinite(tt)
    return tt[ok], vv[ok]


def mark_nonfinite(ax, t, v, label="non-finite value (masked)"):
    """Grey ticks at the bottom of the panel where a value is NaN/inf. True if any."""
    import numpy as np
    tt, vv = arr(t), arr(v)
    bad = np.isfinite(tt) & ~np.isfinite(vv)
    if not bad.any():
        return False
    ax.plot(tt[bad], np.zeros(int(bad.sum())), "|", color="0.35", ms=10, mew=1.2,
            transform=ax.get_xaxis_transform(), label=label, clip_on=False)
    return True


def shade_held(axes, s):
    """Grey bands where the estimate was held / refused (values not computed)."""
    tel = s.tel
    if not len(tel):
        return False
    flags = [e in ("held", "estimator_error") for e in tel["estimate"]]
    segs = [(a, b) for a, b, v in status_segments(tel["time_s"], flags, s.t_end) if v]
    for ax in axes:
        for k, (a, b) in enumerate(segs):
            ax.axvspan(a, b if b > a else a + 1e-9, color="0.85", zorder=0,
                       label="estimate held (tracker invalid)" if (k == 0 and ax is axes[0])
                       else None)
    return bool(segs)


def threshold_lines(ax, s, q, scale=1.0, offset=0.0):
    for level, v in s.thresholds(q):
        shown = v * scale + offset
        ax.axhline(shown, color=LINE_COLOR[level], ls=LEVEL_DASH[level], lw=1.2,
                   label=f"{level} threshold {shown:.4g}", zorder=1)


def event_marks(ax, s, q):
    """Dotted vertical lines at the guard events of quantity q, coloured by the new level."""
    ev = s.events
    seen = set()
    for t, qq, to in zip(ev["time_s"], ev["quantity"], ev["to"]):
        if qq != q or not math.isfinite(t):
            continue
        ax.axvline(t, color=LINE_COLOR[to], ls=":", lw=1.4, zorder=2,
                   label=None if to in seen else f"{q} event → {to}")
        seen.add(to)


def plain_log_labels(ax):
    """Log y axis labelled 0.5, 1, 2 … instead of 5×10⁻¹ when it spans few decades."""
    from matplotlib import ticker
    lo, hi = ax.get_ylim()
    if lo > 0 and hi / lo < 300 and 1e-3 <= lo and hi <= 1e4:
        fmt = ticker.FuncFormatter(lambda v, _: f"{v:g}")
        ax.yaxis.set_major_formatter(fmt)
        ax.yaxis.set_minor_locator(ticker.LogLocator(subs=(2.0, 3.0, 5.0)))
        ax.yaxis.set_minor_formatter(fmt)


def finish_time_axes(axes, s):
    """Grid, legend and the shared time axis on every panel; the time label on the last."""
    for ax in axes:
        ax.grid(color="0.9", lw=0.6)
        legend(ax)
        set_time_axis(ax, s, label=ax is axes[-1])


def legend(ax, **kw):
    h, lab = ax.get_legend_handles_labels()
    if h:
        ax.legend(loc=kw.pop("loc", "upper left"), bbox_to_anchor=kw.pop("anchor", (1.01, 1.0)),
                  fontsize=8, framealpha=0.9, borderaxespad=0.0, **kw)


def save(fig, plt, outdir, name, fmt, dpi):
    path = os.path.join(outdir, f"{name}.{fmt}")
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path


def fig_guard_timeline(s, plt, outdir, fmt, dpi):
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    st = s.status
    quantities = list(getattr(st, "quantities", []))
    if not quantities:  # header-less file: the names guard.hpp gives, in index order
        quantities = list(ANALOG) + ["input." + c for c in (
            "crank_angle", "speed", "cylinder_pressure", "oil_temperature",
            "coolant_temperature", "ir_zones", "supplied_film")] + ["loop_health"]
    rows = ["overall"] + quantities
    ypos = {name: (0 if name == "overall" else i + 0.6) for i, name in enumerate(rows)}
    h = 0.8
    fig, ax = plt.subplots(figsize=(11.0, 1.6 + 0.33 * len(rows)), layout="constrained")
    any_latched = False
    if len(st):
        for name in rows:
            if name == "overall":
                vals = [(lv, False) for lv in st["overall"]]
            else:
                vals = st[name]
            segs = status_segments(st["time_s"], vals, s.t_end)
            groups = {}
            for a, b, v in segs:
                groups.setdefault(v, []).append((a, max(b - a, 1e-9)))
            for (lv, latched), xr in groups.items():
                any_latched |= latched
                ax.broken_barh(xr, (ypos[name] - h / 2, h), facecolors=LEVEL_COLOR[lv],
                               edgecolor="k" if latched else "none",
                               hatch="////" if latched else None, linewidth=0.0)
    else:
        no_data(ax, "no data: status.csv has no status record")
        ax.set_yticks([ypos[r] for r in rows])  # the rows stay labelled
    ev = s.events
    n_ev = len(ev)
    for i in range(n_ev):
        t = ev["time_s"][i]
        q = ev["quantity"][i]
        if not math.isfinite(t):
            continue
        for name in (q, "overall"):
            if name in ypos:
                ax.plot([t, t], [ypos[name] - h / 2 - 0.08, ypos[name] + h / 2 + 0.08],
                        color="k", lw=1.0, zorder=3)
    ax.set_yticks([ypos[r] for r in rows])
    ax.set_yticklabels(["OVERALL"] + quantities, fontsize=8.5)
    ax.get_yticklabels()[0].set_fontweight("bold")
    ax.set_ylim(ypos[rows[-1]] + 0.7, -0.7)
    ax.axhline(0.8, color="0.5", lw=0.8)
    set_time_axis(ax, s)
    ax.grid(axis="x", color="0.85", lw=0.6)
    ax.set_axisbelow(True)
    handles = [Patch(facecolor=LEVEL_COLOR[lv], label=lv) for lv in LEVELS]
    handles.append(Patch(facecolor="w", edgecolor="k", hatch="////",
                         label="latched (SHUTDOWN held until reset)"))
    handles.append(Line2D([], [], color="k", lw=1.0, label=f"guard event ({n_ev})"))
    handles.append(Patch(facecolor="w", edgecolor="0.6", label="no status record yet"))
    fig_h = 1.6 + 0.33 * len(rows)
    ax.legend(handles=handles, loc="upper center", ncol=len(handles), fontsize=8,
              frameon=False, bbox_to_anchor=(0.5, -0.5 / (fig_h - 1.3)))  # under the x label
    sub = (f"{len(st)} status records, {n_ev} events")
    ax.set_title(f"Guard levels per quantity — session {s.name}\n({sub}; each status record "
                 f"holds until the next)", fontsize=10)
    if len(st):
        desc = f"{len(rows) - 1} quantities + overall over {len(st)} status records, {n_ev} events"
    else:
        desc = f"no data (status.csv has no record); {n_ev} events"
    return save(fig, plt, outdir, "guard_timeline", fmt, dpi), desc


def fig_film_and_contact(s, plt, outdir, fmt, dpi):
    import numpy as np
    tel = s.tel
    fig, axes = plt.subplots(3, 1, figsize=(11.0, 8.0), sharex=True, layout="constrained",
                             gridspec_kw=dict(height_ratios=(1.4, 1.0, 0.8)))
    fig.suptitle(f"Film and contact — session {s.name}", fontsize=11)
    ax1, ax2, ax3 = axes
    desc = "no data (telemetry.csv has no record)"
    if len(tel) == 0:
        for ax, yl in zip(axes, ("film ratio h_min/σ", "asperity share", "speed (rpm)")):
            no_data(ax, "no data: telemetry.csv has no record", True, yl)
    else:
        shade_held(axes, s)
        t, v = masked(tel["time_s"], tel["film_ratio_min"])
        fin = v[np.isfinite(v)]
        ax1.plot(t, v, color="#1f4e9c", lw=1.0, label="film ratio min over the ring")
        threshold_lines(ax1, s, "film_ratio")
        event_marks(ax1, s, "film_ratio")
        ax1.margins(y=0.12)
        if fin.size and (fin > 0).all():
            ax1.set_yscale("log")
        elif fin.size:
            ax1.text(0.01, 0.97, "linear axis: some values ≤ 0", transform=ax1.transAxes,
                     fontsize=8, va="top", color="0.3")
        j, vmin = finite_extreme(tel["time_s"], tel["film_ratio_min"], "min")
        if j is not None:
            tj = tel["time_s"][j]
            ax1.plot([tj], [vmin], "v", color="#c62828", ms=8, zorder=4,
                     label=f"min {vmin:.4g} at {tj:.3f} s, node {tel['film_ratio_node'][j]}")
            desc = f"min film ratio {vmin:.4g} at {tj:.3f} s node {tel['film_ratio_node'][j]}"
        else:
            no_data(ax1, "no finite film ratio in telemetry.csv", not s.thresholds("film_ratio"))
            desc = "no finite film ratio"
        mark_nonfinite(ax1, tel["time_s"], tel["film_ratio_min"])
        ax1.set_ylabel("film ratio h_min/σ")
        if ax1.get_yscale() == "log":
            plain_log_labels(ax1)
        t2, a = masked(tel["time_s"], tel["asperity_share"])
        ax2.plot(t2, a, color="#e0861a", lw=1.0, label="asperity share of the ring load")
        threshold_lines(ax2, s, "asperity_share")
        event_marks(ax2, s, "asperity_share")
        mark_nonfinite(ax2, tel["time_s"], tel["asperity_share"])
        if not np.isfinite(a).any():
            no_data(ax2, "no finite asperity share in telemetry.csv")
        ax2.set_ylabel("asperity share")
        ax2.set_ylim(-0.03, 1.03)
        t3, sp = masked(tel["time_s"], tel["speed_rpm"])
        ax3.plot(t3, sp, color="0.2", lw=1.0, label="engine speed (tracker)")
        mark_nonfinite(ax3, tel["time_s"], tel["speed_rpm"])
        if not np.isfinite(sp).any():
            no_data(ax3, "no finite speed in telemetry.csv", True)
        ax3.set_ylabel("speed (rpm)")
        if np.isfinite(sp).any():
            lo, hi = np.nanmin(sp), np.nanmax(sp)
            pad = max(0.05 * (hi - lo), 10.0)
            ax3.set_ylim(lo - pad, hi + pad)
        if not s.thresholds("film_ratio") and s.config is None:
            ax1.text(0.99, 0.03, "guard thresholds not shown: configuration not available",
                     transform=ax1.transAxes, ha="right", fontsize=7.5, color="0.4")
    finish_time_axes(axes, s)
    return save(fig, plt, outdir, "film_and_contact", fmt, dpi), desc


def fig_sapphire(s, plt, outdir, fmt, dpi):
    import numpy as np
    tel = s.tel
    fig, axes = plt.subplots(3, 1, figsize=(11.0, 7.5), sharex=True, layout="constrained")
    fig.suptitle(f"Sapphire cylinder — session {s.name}", fontsize=11)
    desc = "no data (telemetry.csv has no record)"
    panels = (("surface_temperature_max_K", "surface_temperature", "surface temp. max (°C)",
               1.0, -KELVIN_0C, "#1565c0", "hottest bore surface (reduced model)"),
              ("through_wall_delta_K", "through_wall_delta", "through-wall ΔT (K)", 1.0, 0.0,
               "#6a1b9a", "largest through-wall |ΔT|"),
              ("risk_index", None, "risk index", 1.0, 0.0, "k",
               "risk index (1 = a limit reached)"))
    if len(tel) == 0:
        for ax, p in zip(axes, panels):
            no_data(ax, "no data: telemetry.csv has no record", True, p[2])
    else:
        shade_held(axes, s)
        for ax, (col, q, ylabel, sc, off, color, label) in zip(axes, panels):
            t, v = masked(tel["time_s"], tel[col], sc, off)
            ax.plot(t, v, color=color, lw=1.1, label=label)
            if q:
                threshold_lines(ax, s, q, sc, off)
                event_marks(ax, s, q)
            mark_nonfinite(ax, tel["time_s"], tel[col])
            if not np.isfinite(v).any():
                no_data(ax, f"no finite {col} in telemetry.csv", not (q and s.thresholds(q)))
            ax.set_ylabel(ylabel)
        axes[2].axhline(1.0, color=LEVEL_COLOR["SHUTDOWN"], ls=":", lw=1.0,
                        label="risk 1: a limit reached")
        j, tmax = finite_extreme(tel["time_s"], tel["surface_temperature_max_K"], "max")
        jr, rmax = finite_extreme(tel["time_s"], tel["risk_index"], "max")
        desc = (f"surface max {fnum(tmax, '%.2f')} K, risk index max {fnum(rmax)}")
    finish_time_axes(axes, s)
    return save(fig, plt, outdir, "sapphire", fmt, dpi), desc


def _length_unit(vmax):
    """A unit in which vmax reads ≥ 1; plain m (with the axis' exponent) below 1 pm."""
    for unit, f in (("m", 1.0), ("mm", 1e3), ("µm", 1e6), ("nm", 1e9), ("pm", 1e12)):
        if vmax * f >= 1.0:
            return unit, f
    return "m", 1.0


def fig_wear(s, plt, outdir, fmt, dpi):
    import numpy as np
    tel = s.tel
    fig, axes = plt.subplots(2, 1, figsize=(11.0, 6.0), sharex=True, layout="constrained")
    fig.suptitle(f"Bore wear — session {s.name}", fontsize=11)
    ax1, ax2 = axes
    desc = "no data (telemetry.csv has no record)"
    if len(tel) == 0:
        for ax, yl in zip(axes, ("wear rate max (m/s)", "bore wear max")):
            no_data(ax, "no data: telemetry.csv has no record", True, yl)
    else:
        shade_held(axes, s)
        t, w = masked(tel["time_s"], tel["wear_rate_max_m_per_s"])
        fin = w[np.isfinite(w)]
        n_zero = int((fin <= 0).sum())
        floor = None
        if (fin > 0).any():
            # Log axis down to six decades below the peak value (or to the smallest value):
            # the rate is 0 or tiny much of the cycle (no contact); those records are drawn
            # at that floor so the curve stays whole.
            peak = float(fin.max())
            top = max([peak] + [v for _, v in s.thresholds("wear_rate")])
            floor = max(float(fin[fin > 0].min()), peak * 1e-6)
            n_low = int((fin < floor).sum())
            w = np.where(np.isfinite(w), np.maximum(w, floor), np.nan)
            ax1.set_yscale("log")
            ax1.set_ylim(floor / 1.5, top * 2.0)
        ax1.plot(t, w, color="#8d6e63", lw=1.0, label="highest bore wear depth rate")
        threshold_lines(ax1, s, "wear_rate")
        event_marks(ax1, s, "wear_rate")
        mark_nonfinite(ax1, tel["time_s"], tel["wear_rate_max_m_per_s"])
        if fin.size and n_zero == fin.size:
            ax1.text(0.01, 0.95, "no wear (rate 0 throughout)", transform=ax1.transAxes,
                     va="top", fontsize=8, color="0.3")
        elif floor is not None and n_low:
            ax1.plot([], [], " ", label=f"{n_low} record(s) below {floor:.2g} m/s\n"
                                        f"({n_zero} of them 0) drawn at that floor")
        if not fin.size:
            no_data(ax1, "no finite wear rate in telemetry.csv", not s.thresholds("wear_rate"))
        ax1.set_ylabel("wear rate max (m/s)")
        tb, b = masked(tel["time_s"], tel["bore_wear_max_m"])
        finb = b[np.isfinite(b)]
        unit, f = _length_unit(float(np.max(np.abs(finb))) if finb.size and np.max(
            np.abs(finb)) > 0 else 1e-9)
        ax2.plot(tb, b * f, color="#4e342e", lw=1.2, label="highest accumulated bore wear "
                                                          "(since start)")
        mark_nonfinite(ax2, tel["time_s"], tel["bore_wear_max_m"])
        if not finb.size:
            no_data(ax2, "no finite bore wear in telemetry.csv", True)
        ax2.set_ylabel(f"bore wear max ({unit})")
        _, wmax = finite_extreme(tel["time_s"], tel["wear_rate_max_m_per_s"], "max")
        _, bmax = finite_extreme(tel["time_s"], tel["bore_wear_max_m"], "max")
        desc = f"wear rate max {fnum(wmax)} m/s, bore wear max {fnum(bmax)} m"
    finish_time_axes(axes, s)
    return save(fig, plt, outdir, "wear", fmt, dpi), desc


def fig_loop_health(s, plt, outdir, fmt, dpi):
    import numpy as np
    hl = s.health
    fig, axes = plt.subplots(3, 1, figsize=(11.0, 7.5), sharex=True, layout="constrained")
    fig.suptitle(f"Loop health — session {s.name}\n(percentiles over every step since the "
                 f"start, as of each health record)", fontsize=11)
    period = s.step_period_s()
    desc = "no data (health.csv has no record)"
    if len(hl) == 0:
        for ax, yl in zip(axes, ("wake-up latency (µs)", "compute time (µs)", "count")):
            no_data(ax, "no data: health.csv has no record (run shorter than one health "
                        "period?)", True, yl)
    else:
        t = arr(hl["time_s"])
        for ax, what, label in ((axes[0], "latency", "wake-up latency (µs)"),
                                (axes[1], "compute", "compute time (µs)")):
            vals = []
            for p, style, color in (("p99", "o-", "#1565c0"), ("max", "s--", "#c62828")):
                _, v = masked(hl["time_s"], hl[f"{what}_{p}_s"], 1e6)
                vals.append(v)
                ax.plot(t[np.isfinite(t)], v, style, color=color, ms=4, lw=1.2,
                        label=f"{what} {p}")
            if period is not None:
                ax.axhline(period * 1e6, color="0.3", ls=":", lw=1.2,
                           label=f"step period {period * 1e6:g} µs")
            allv = np.concatenate(vals)
            fin = allv[np.isfinite(allv)]
            if fin.size and (fin > 0).all() and fin.max() / fin.min() > 30:
                ax.set_yscale("log")
            elif fin.size:
                ax.set_ylim(bottom=0)
            else:
                no_data(ax, f"no finite {what} values in health.csv")
            ax.set_ylabel(label)
        ov = arr(hl["overruns"])
        sk = arr(hl["skipped_periods"])
        ok = np.isfinite(t)
        axes[2].step(t[ok], ov[ok], where="post", color="#c62828", lw=1.4, marker="o", ms=4,
                     label="overruns (cumulative)")
        axes[2].step(t[ok], sk[ok], where="post", color="0.45", lw=1.0, ls="--",
                     label="skipped periods (cumulative)")
        esc = [tt for tt, e in zip(hl["time_s"], hl["escalated"]) if e]
        if esc:
            axes[2].plot(esc, [ov[list(hl["time_s"]).index(x)] for x in esc], "^",
                         color="k", ms=7, label="loop health escalated")
        axes[2].set_ylim(bottom=0)
        axes[2].set_ylabel("count")
        lat = s.last_health("latency_max_s")
        desc = (f"{len(hl)} health records; last latency p99 {us(s.last_health('latency_p99_s'))}"
                f", max {us(lat)}; overruns {s.last_health('overruns')}"
                + (f"; step period {period * 1e6:g} µs" if period else ""))
    finish_time_axes(axes, s)
    return save(fig, plt, outdir, "loop_health", fmt, dpi), desc


def fig_inputs(s, plt, outdir, fmt, dpi):
    import numpy as np
    fig, axes = plt.subplots(3, 1, figsize=(11.0, 7.0), sharex=True, layout="constrained")
    fig.suptitle(f"Inputs played into the loop (inputs.log) — session {s.name}", fontsize=11)
    inp = s.inputs
    desc = "no data (inputs.log not read)"
    if inp is None:
        why = [n for n in s.notes if n.startswith("inputs.log")]
        for ax, yl in zip(axes, ("speed (rpm)", "supplied film (µm)", "temperature (°C)")):
            no_data(ax, "no data: " + (why[0] if why else "inputs.log not read"), True, yl)
        if why:
            desc = f"no data ({why[0]})"
    else:
        ch = inp["chans"]
        panels = ((axes[0], (("speed", "speed", 1.0, 0.0, "0.2"),), "speed (rpm)"),
                  (axes[1], (("film", "supplied film (measured)", 1e6, 0.0, "#1f4e9c"),),
                   "supplied film (µm)"),
                  (axes[2], (("oil", "oil gallery", 1.0, -KELVIN_0C, "#e0861a"),
                             ("coolant", "coolant", 1.0, -KELVIN_0C, "#00838f")),
                   "temperature (°C)"))
        for ax, series, ylabel in panels:
            drawn = False
            for key, label, sc, off, color in series:
                d = ch[key]
                if not d.count:
                    continue
                t, v = masked(d.t, d.v, sc, off)
                extra = f", every {d.stride}th drawn" if d.stride > 1 else ""
                ax.plot(t, v, color=color, lw=1.0, label=f"{label} ({d.count} samples{extra})")
                if d.nonfinite:
                    ax.plot(d.nonfinite, np.zeros(len(d.nonfinite)), "|", color="#c62828",
                            ms=12, mew=1.2, transform=ax.get_xaxis_transform(), clip_on=False,
                            label=f"{label}: non-finite sample ({d.nonfinite_count})")
                drawn = True
            if not drawn:
                no_data(ax, "no data: no " + " / ".join(k for k, *_ in series) +
                        " samples in inputs.log", True)
            ax.set_ylabel(ylabel)
        for k, tc in enumerate(inp["commands"]):
            for ax in axes:
                ax.axvline(tc, color="#6a1b9a", ls="-.", lw=1.0,
                           label="operator reset command" if (k == 0) else None)
        c = inp["counts"]
        desc = ("" if any(d.count for d in ch.values()) else "no data (no scalar samples); ") + (
                "speed %d, film %d, oil %d, coolant %d samples; crank %d, pressure %d, ir %d, "
                "commands %d" % (ch["speed"].count, ch["film"].count, ch["oil"].count,
                                 ch["coolant"].count, c["crank"], c["pressure"], c["ir"],
                                 c["command"]))
        axes[0].set_title("other channels in the log (not drawn): crank %d, pressure %d, IR %d "
                          "samples" % (c["crank"], c["pressure"], c["ir"]), fontsize=8.5,
                          loc="right", color="0.3")
    finish_time_axes(axes, s)
    return save(fig, plt, outdir, "inputs", fmt, dpi), desc


# ----------------------------------------------------------------------------- main

def run(args):
    s = Session(args.record, args.config, read_inputs_log=not args.no_inputs)
    try:
        os.makedirs(args.outdir, exist_ok=True)
    except OSError as e:
        raise ReportError(f"{args.outdir}: cannot create the output folder: {e.strerror or e}")
    if not os.path.isdir(args.outdir):
        raise ReportError(f"{args.outdir}: not a folder")
    plt = _plt()
    plt.rcParams.update({"font.size": 9, "axes.titlesize": 10, "hatch.linewidth": 0.8})
    figures = []
    for fn in (fig_guard_timeline, fig_film_and_contact, fig_sapphire, fig_wear,
               fig_loop_health, fig_inputs):
        figures.append(fn(s, plt, args.outdir, args.format, args.dpi))
    text, short = build_report(s, figures)
    rpath = os.path.join(args.outdir, "report.md")
    try:
        with open(rpath, "w", encoding="utf-8") as fh:
            fh.write(text)
    except OSError as e:
        raise ReportError(f"{rpath}: cannot write: {e.strerror or e}")
    for n in s.notes:
        print(f"note: {n}")
    for line in short:
        print(line)
    print(f"wrote {rpath}")
    for path, what in figures:
        print(f"wrote {path}: {what}")


def main(argv=None):
    return plot_cli.main(PROG, parse_args, run, argv, lambda args: args.record)


if __name__ == "__main__":
    sys.exit(main())
