#!/usr/bin/python3
"""The CAN codec (bus/can_codec) against bus/dbc/ringguard.dbc through an independent
decoder/encoder, python3-canmatrix, in both directions; the E2E counter and CRC against an
independent CRC-8 SAE J1850 written here bit by bit.

  1. C++ encodes: `ringguard_can_tool encode-vectors` writes every message with known
     physical values (candump log + JSON of the inputs). canmatrix decodes each frame from
     the DBC; every value must be the input clamped to the DBC signal's [min|max] within half
     a resolution step (factor/2); null inputs (NaN) must be the raw all-ones value; a code
     listed in a VAL_ table must be that raw value exactly. The encoder's "saturated" status
     must agree with the clamping. Every DBC message and signal must be covered.
  2. canmatrix encodes: random raw values for every signal (seeded), occasionally the
     invalid marker or a VAL_ code outside [min|max], packed by canmatrix from the DBC, the
     counter and CRC set here; `ringguard_can_tool decode-log` decodes them with our reader
     and decoder; physical values must equal canmatrix's raw2phys; corrupted frames (one bit
     flipped, wrong length) must be rejected with crc_mismatch / wrong_length.

usage: test_can_dbc_crosscheck.py TOOL DBC WORKDIR
"""
import decimal
import json
import logging
import os
import random
import re
import subprocess
import sys

logging.disable(logging.WARNING)  # canmatrix logs unsupported formats and range notes
import canmatrix  # noqa: E402
import canmatrix.formats  # noqa: E402

SEED = int(os.environ.get("RINGGUARD_TEST_SEED", "20261213"))
LINE = re.compile(r"^\((\d{10})\.(\d{6})\) (\S+) ([0-9A-F]{3})#([0-9A-F]*)$")


def crc8_sae_j1850(data):
    """Bit at a time, MSB first: poly 0x1D, init 0xFF, no reflection, xor-out 0xFF."""
    crc = 0xFF
    for byte in data:
        for bit in range(7, -1, -1):
            top = (crc >> 7) & 1
            crc = (crc << 1) & 0xFF
            if top ^ ((byte >> bit) & 1):
                crc ^= 0x1D
    return crc ^ 0xFF


def e2e_crc(can_id, payload7):
    return crc8_sae_j1850(bytes([can_id & 0xFF, (can_id >> 8) & 0xFF]) + bytes(payload7))


class Checks:
    def __init__(self):
        self.failures = []
        self.count = 0

    def check(self, ok, what):
        self.count += 1
        if not ok:
            self.failures.append(what)
            if len(self.failures) <= 40:
                print("FAIL " + what)

    def finish(self):
        print("%d checks, %d failed" % (self.count, len(self.failures)))
        sys.exit(1 if self.failures else 0)


def load_db(path):
    loaded = canmatrix.formats.loadp(path)
    assert len(loaded) == 1, loaded.keys()
    return list(loaded.values())[0]


def read_log_independently(path):
    """candump -L lines of classic standard data frames, parsed here with a regex."""
    frames = []
    with open(path) as f:
        for n, line in enumerate(f, 1):
            m = LINE.match(line.rstrip("\n"))
            if not m:
                raise SystemExit("%s:%d: not a classic candump -L line: %r" % (path, n, line))
            frames.append((int(m.group(4), 16), bytes.fromhex(m.group(5))))
    return frames


def raw_all_ones(sig):
    return (1 << sig.size) - 1


def raw_range(sig):
    lo = int((sig.min - sig.offset) / sig.factor)
    hi = int(((sig.max - sig.offset) / sig.factor).to_integral_value(decimal.ROUND_HALF_EVEN))
    return lo, hi


def has_invalid_marker(sig):
    """A value signal (no VAL_ table) whose all-ones raw lies beyond [min|max]: the DBC's
    "no valid value" (NaN) marker. Code signals (with a VAL_ table) name their special codes
    instead (e.g. FS_Regime 7 "invalid")."""
    return raw_all_ones(sig) > raw_range(sig)[1] and not sig.values


def frame_signals(frame, mux_value):
    """The signals of `frame` present for multiplexer value `mux_value`."""
    return [s for s in frame.signals if s.mux_val is None or s.is_multiplexer or s.mux_val == mux_value]


def is_e2e(sig):
    return sig.name.endswith("_Counter") or sig.name.endswith("_CRC")


def check_vector(db, vec, can_id, data, C, covered=None, where=None):
    """One frame our encoder made for vector `vec` (tool JSON), decoded by canmatrix from the
    DBC and checked against the inputs (rules in the module docstring). Returns the DBC frame."""
    where = where or "line %d (%s)" % (vec["line"], vec["message"])
    frame = db.frame_by_id(canmatrix.ArbitrationId(can_id))
    C.check(frame is not None, where + ": id 0x%03X is in the DBC" % can_id)
    if frame is None:
        return None
    C.check(frame.name == vec["message"], where + ": DBC name " + frame.name)
    C.check(len(data) == frame.size == 8, where + ": 8 bytes")
    if len(data) != 8:
        return frame
    C.check(data[7] == e2e_crc(can_id, data[:7]),
            where + ": CRC byte 7 0x%02X, independent CRC 0x%02X" % (data[7], e2e_crc(can_id, data[:7])))
    C.check(data[0] & 0x0F == vec["counter"], where + ": counter in byte 0 bits 0-3")
    decoded = frame.decode(data)
    prefix = frame.signals[0].name.split("_")[0]
    C.check(decoded[prefix + "_Counter"].raw_value == vec["counter"], where + ": canmatrix reads the counter")
    expect_saturated = False
    for name, value in vec["input"].items():
        sig = frame.signal_by_name(name)
        C.check(sig is not None, where + ": signal %s in the DBC" % name)
        if sig is None:
            continue
        if covered is not None:
            covered.add((frame.name, name))
        C.check(name in decoded, where + ": canmatrix decodes %s (mux group)" % name)
        if name not in decoded:
            continue
        d = decoded[name]
        step = float(sig.factor)
        if value is None:
            C.check(has_invalid_marker(sig), where + ": %s has an invalid marker" % name)
            C.check(d.raw_value == raw_all_ones(sig),
                    where + ": %s NaN -> raw all ones, got %s" % (name, d.raw_value))
            continue
        if isinstance(value, int) and value in sig.values:
            C.check(d.raw_value == value, where + ": %s code %d exact, got raw %s" % (name, value, d.raw_value))
            continue
        lo, hi = float(sig.min), float(sig.max)
        expected = min(max(float(value), lo), hi)
        if float(value) < lo - step / 2 or float(value) > hi + step / 2:
            expect_saturated = True
        phys = float(d.phys_value)
        C.check(abs(phys - expected) <= step / 2 * (1 + 1e-9) + 1e-12 * abs(expected),
                where + ": %s = %r, expected %r (input %r, step %g)" % (name, phys, expected, value, step))
    C.check((vec["encode_status"] == "saturated") == expect_saturated,
            where + ": encode status %s, clamping %s" % (vec["encode_status"], expect_saturated))
    return frame


def cpp_to_canmatrix(tool, db, work, C):
    log, js = os.path.join(work, "vectors.log"), os.path.join(work, "vectors.json")
    subprocess.run([tool, "encode-vectors", log, js], check=True)
    vectors = json.load(open(js))
    frames = read_log_independently(log)
    C.check(len(frames) == len(vectors), "one log line per vector")
    covered = set()
    covered_frames = set()
    for vec, (can_id, data) in zip(vectors, frames):
        frame = check_vector(db, vec, can_id, data, C, covered)
        if frame is not None:
            covered_frames.add(frame.name)
    for frame in db.frames:
        C.check(frame.name in covered_frames, "message %s covered by the vectors" % frame.name)
        for sig in frame.signals:
            if is_e2e(sig):
                continue
            C.check((frame.name, sig.name) in covered, "signal %s.%s covered" % (frame.name, sig.name))


def canmatrix_to_cpp(tool, db, work, C):
    rng = random.Random(SEED)
    lines, expectations = [], []
    t = 1700000000 * 1000000
    for frame in db.frames:
        can_id = frame.arbitration_id.id
        mux = next((s for s in frame.signals if s.is_multiplexer), None)
        mux_values = sorted(mux.values) if mux is not None else [None]
        for n in range(60):
            mux_value = mux_values[n % len(mux_values)]
            raws = {}
            for sig in frame_signals(frame, mux_value):
                if is_e2e(sig):
                    continue
                if sig.is_multiplexer:
                    raws[sig.name] = mux_value
                    continue
                lo, hi = raw_range(sig)
                r = rng.random()
                if r < 0.12 and has_invalid_marker(sig):
                    raws[sig.name] = raw_all_ones(sig)
                elif r < 0.24 and sig.values:
                    raws[sig.name] = rng.choice(sorted(sig.values))
                elif r < 0.30:
                    raws[sig.name] = rng.choice([lo, hi])
                else:
                    raws[sig.name] = rng.randint(lo, hi)
            counter = rng.randint(0, 15)
            raws[next(s.name for s in frame.signals if s.name.endswith("_Counter"))] = counter
            data = bytearray(frame.encode(raws))
            data[7] = e2e_crc(can_id, data[:7])
            expected = {}
            for sig in frame_signals(frame, mux_value):
                if is_e2e(sig):
                    continue
                raw = raws[sig.name]
                if raw == raw_all_ones(sig) and has_invalid_marker(sig):
                    expected[sig.name] = None
                else:
                    expected[sig.name] = float(sig.raw2phys(raw))
            lines.append("(%010d.%06d) vcan0 %03X#%s" % (t // 1000000, t % 1000000, can_id, data.hex().upper()))
            expectations.append(("ok", frame.name, counter, expected))
            t += 100
            if n % 10 == 0:  # a corrupted copy: one bit flipped in bytes 0..6, CRC kept
                bad = bytearray(data)
                bit = rng.randrange(56)
                bad[bit // 8] ^= 1 << (bit % 8)
                lines.append("(%010d.%06d) vcan0 %03X#%s" % (t // 1000000, t % 1000000, can_id, bad.hex().upper()))
                expectations.append(("crc_mismatch", frame.name, None, None))
                t += 100
                lines.append("(%010d.%06d) vcan0 %03X#%s" % (t // 1000000, t % 1000000, can_id, data[:7].hex().upper()))
                expectations.append(("wrong_length", frame.name, None, None))
                t += 100
    log, js = os.path.join(work, "canmatrix.log"), os.path.join(work, "canmatrix_decoded.json")
    with open(log, "w") as f:
        f.write("\n".join(lines) + "\n")
    subprocess.run([tool, "decode-log", log, js], check=True)
    decoded = json.load(open(js))
    C.check(len(decoded) == len(expectations), "C++ decoded every line (%d)" % len(expectations))
    for i, (rec, (status, name, counter, expected)) in enumerate(zip(decoded, expectations)):
        where = "canmatrix line %d (%s)" % (i + 1, name)
        got = rec["decoded"]
        C.check(got["status"] == status, where + ": status %s, expected %s" % (got["status"], status))
        if status != "ok":
            continue
        C.check(got["counter"] == counter, where + ": counter")
        for sig_name, value in expected.items():
            cpp = got["signals"].get(sig_name, "missing")
            if value is None:
                C.check(cpp is None, where + ": %s invalid → null, got %r" % (sig_name, cpp))
            else:
                ok = cpp not in (None, "missing") and abs(cpp - value) <= 1e-9 * abs(value) + 1e-300
                C.check(ok, where + ": %s = %r, canmatrix %r" % (sig_name, cpp, value))
        extra = set(got["signals"]) - set(expected)
        C.check(not extra, where + ": no signals beyond the DBC's " + ", ".join(sorted(extra)))


def main():
    if len(sys.argv) != 4:
        raise SystemExit(__doc__)
    tool, dbc, work = sys.argv[1:]
    os.makedirs(work, exist_ok=True)
    C = Checks()
    C.check(crc8_sae_j1850(b"123456789") == 0x4B, "independent CRC: check value 0x4B")
    C.check(crc8_sae_j1850(bytes([0xF2, 0x01, 0x83])) == 0x37, "independent CRC: AUTOSAR F2 01 83 → 37")
    db = load_db(dbc)
    for frame in db.frames:
        C.check(frame.size == 8 and not frame.arbitration_id.extended,
                "%s: classic 8 bytes, 11-bit id" % frame.name)
        for sig in frame.signals:
            C.check(sig.is_little_endian and not sig.is_signed, "%s.%s: Intel, unsigned" % (frame.name, sig.name))
        names = {s.name for s in frame.signals}
        prefix = frame.signals[0].name.split("_")[0]
        counter, crc = frame.signal_by_name(prefix + "_Counter"), frame.signal_by_name(prefix + "_CRC")
        C.check(counter is not None and counter.start_bit == 0 and counter.size == 4,
                "%s: counter in byte 0 bits 0-3" % frame.name)
        C.check(crc is not None and crc.start_bit == 56 and crc.size == 8, "%s: CRC in byte 7" % frame.name)
        C.check(len(names) == len(frame.signals), "%s: unique signal names" % frame.name)
    cpp_to_canmatrix(tool, db, work, C)
    canmatrix_to_cpp(tool, db, work, C)
    C.finish()


if __name__ == "__main__":
    main()
