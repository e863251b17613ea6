"""tools/plot/ringguard_plot.py as a user runs it, on a synthetic `ringguard cycle` result
whose content is known here: a film with its cycle minimum 0.5 µm at crank 372°, φ 90°; a
regime pattern (1-4 by stroke, a boundary patch early in the expansion stroke); bore wear in
the nm range; non-finite values that must be masked. Checks the five PNGs, what the script
reports (minimum location, regime shares, wear units, --crank-deg step selection) and the
error path (exit 2, one line on stderr, no traceback).

Run: /usr/bin/python3 tests/integration/test_plot.py tools/plot/ringguard_plot.py"""
import os
import struct
import subprocess
import sys
import tempfile

import h5py
import numpy as np

script = sys.argv[1]
failures = []
FIGS = ("film_vs_crank", "film_around_ring", "regime_map", "bore_wear_map", "bore_film_trr")


def check(cond, what):
    if not cond:
        failures.append(what)


def run(*args):
    return subprocess.run(["/usr/bin/python3", script, *args], capture_output=True, text=True)


def ds(f, name, data, units):
    f.create_dataset(name, data=data).attrs["units"] = units


def write_result(path, schema="ringguard.cycle/1", drop=()):
    S, N, M = 180, 24, 40                        # 4° steps, 15° nodes, 2 mm bore cells
    crank = 4.0 * np.arange(S)
    phi = 2 * np.pi * np.arange(N) / N
    z = 0.004 + 0.002 * np.arange(M)
    cr, ph = np.meshgrid(crank, phi, indexing="ij")
    # Minimum film 0.5 µm exactly at (372°, 90°) = (step 93, node 6); 2 µm far from it.
    h = 2e-6 - 1.5e-6 * np.exp(-((cr - 372.0) / 40.0) ** 2) * (0.6 + 0.4 * np.cos(ph - np.pi / 2))
    h[10, 3] = np.nan                            # non-finite values are masked, not plotted
    h[11, 4] = np.inf
    regime = np.empty((S, N), np.uint8)
    for s in range(4):                           # 1 intake, 2 compression, 3 expansion, 4 exhaust
        regime[45 * s:45 * (s + 1)] = s + 1
    regime[90:100, 5:8] = 5                      # 30 boundary cells: 360-396°, φ 75-105°
    converged = np.ones(S, np.uint8)
    converged[[20, 21, 150]] = 0
    wear = 40e-9 * np.exp(-((z[None, :] - 0.006) / 0.003) ** 2) * (1 + 0.25 * np.cos(phi))[:, None]
    trr = 0.5e-6 * (1 + 0.3 * np.cos(ph)) * (cr < 360)
    trr[5, :] = np.nan
    ring_z = 0.005 + 0.045 * (1 - np.cos(np.radians(crank)))
    with h5py.File(path, "w") as f:
        attrs = dict(schema=schema, program="ringguard cycle", program_version="test",
                     config_name="synthetic", config_hash="0123456789abcdef0123", config_file="x",
                     cycles_run=3.0, crank_step_deg=4.0, ring_axial_width_m=1.2e-3)
        for k, v in attrs.items():
            f.attrs[k] = np.bytes_(v) if isinstance(v, str) else v
        items = {
            "/step/crank_deg": (crank, "deg"), "/step/converged": (converged, "1"),
            "/step/ring_z_m": (ring_z, "m"), "/step/time_s": (crank / 9000.0, "s"),
            "/node/phi_rad": (phi, "rad"), "/film/h_min_m": (h, "m"),
            "/film/regime": (regime, "1"), "/film/status": (np.zeros((S, N), np.uint8), "1"),
            "/bore/phi_rad": (phi, "rad"), "/bore/z_m": (z, "m"), "/bore/wear_m": (wear, "m"),
            "/bore/temperature_K": (np.full((N, M), 340.0), "K"), "/bore/film_at_trr_m": (trr, "m"),
        }
        for name, (data, units) in items.items():
            if name not in drop:
                ds(f, name, data, units)


def png_size(path):
    with open(path, "rb") as fh:
        head = fh.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        return None
    return struct.unpack(">II", head[16:24])


with tempfile.TemporaryDirectory() as tmp:
    good = os.path.join(tmp, "cycle.h5")
    write_result(good)

    p = run("--help")
    check(p.returncode == 0 and "--crank-deg" in p.stdout and "--format" in p.stdout
          and "-o OUTDIR" in p.stdout, f"--help: {p.returncode} {p.stdout!r}")

    out = os.path.join(tmp, "figs")
    p = run(good, "-o", out)
    check(p.returncode == 0, f"default run: exit {p.returncode}: {p.stderr}")
    check("Traceback" not in p.stderr, f"default run stderr: {p.stderr!r}")
    lines = p.stdout.splitlines()
    check(len(lines) == 5 and all(ln.startswith("wrote ") for ln in lines),
          f"one line per written file: {lines}")
    for name in FIGS:
        path = os.path.join(out, name + ".png")
        check(any(path in ln for ln in lines), f"{name}.png reported")
        if not os.path.isfile(path):
            failures.append(f"{name}.png not written")
            continue
        wh = png_size(path)
        check(wh is not None, f"{name}.png is not a valid PNG")
        if wh:
            check(600 <= wh[0] <= 3000 and 400 <= wh[1] <= 2000, f"{name}.png size {wh}")
        check(os.path.getsize(path) > 15000, f"{name}.png only {os.path.getsize(path)} bytes")
    by = {n: next((ln for ln in lines if f"/{n}.png" in ln), "") for n in FIGS}
    check("cycle minimum 0.5 µm at crank 372 deg, phi 90.0 deg" in by["film_vs_crank"],
          f"cycle minimum location: {by['film_vs_crank']!r}")
    check("crank 372 deg (expansion; crank of the cycle minimum film)" in by["film_around_ring"]
          and "min 0.5 µm at phi 90.0 deg" in by["film_around_ring"],
          f"default --crank-deg is the cycle minimum: {by['film_around_ring']!r}")
    check("1:25%, 2:25%, 3:24%, 4:25%, 5:1%" in by["regime_map"],
          f"regime shares of the known pattern: {by['regime_map']!r}")
    check("max wear 50 nm" in by["bore_wear_map"] and "phi 0 deg, z = 6.0 mm" in by["bore_wear_map"],
          f"wear max, unit and location: {by['bore_wear_map']!r}")
    check("max 0.65 µm" in by["bore_film_trr"], f"film at TRR: {by['bore_film_trr']!r}")

    for req, want in [("97", "crank 96 deg (intake; nearest step to requested 97 deg)"),
                      ("200", "crank 200 deg (compression; requested 200 deg)"),
                      ("719", "crank 0 deg (intake; nearest step to requested 719 deg)"),
                      ("720", "crank 0 deg (intake; nearest step to requested 720 deg)")]:
        p = run(good, "-o", out, "--crank-deg", req)
        line = next((ln for ln in p.stdout.splitlines() if "film_around_ring" in ln), "")
        check(p.returncode == 0 and want in line, f"--crank-deg {req}: {line!r} {p.stderr!r}")

    p = run(good, "-o", os.path.join(tmp, "svg"), "--format", "svg")
    check(p.returncode == 0 and all(os.path.isfile(os.path.join(tmp, "svg", n + ".svg"))
                                    for n in FIGS), f"--format svg: {p.stderr!r}")

    # Errors: exit 2, one clear line on stderr, no traceback, nothing on stdout.
    other = os.path.join(tmp, "other.h5")
    write_result(other, schema="someone.else/2")
    text = os.path.join(tmp, "notes.txt")
    with open(text, "w") as fh:
        fh.write("not hdf5\n")
    nofilm = os.path.join(tmp, "nofilm.h5")
    write_result(nofilm, drop=("/bore/film_at_trr_m",))
    for args, needle in [
        ([other], "not a ringguard cycle file"),
        ([other], "ringguard.cycle/1"),
        ([text], "not an HDF5 file"),
        ([os.path.join(tmp, "missing.h5")], "no such file"),
        ([nofilm], "missing dataset /bore/film_at_trr_m"),
        ([good, "--crank-deg", "800"], "out of range"),
    ]:
        p = run(*args, "-o", os.path.join(tmp, "err"))
        err = p.stderr.strip()
        check(p.returncode == 2 and needle in err and len(err.splitlines()) == 1
              and "Traceback" not in err and p.stdout == "",
              f"{args}: exit {p.returncode}, stderr {p.stderr!r}")

if failures:
    print("FAILED:\n  " + "\n  ".join(failures))
    sys.exit(1)
print("plot: all checks passed")
