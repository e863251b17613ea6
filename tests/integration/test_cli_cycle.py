#!/usr/bin/python3
"""`ringguard cycle` and `ringguard plot` as an engineer runs them.

Usage: test_cli_cycle.py <ringguard> <source dir>
Runs the shipped optical-engine configuration on a coarse grid, checks the HDF5 result
(layout, units on every dataset, config hash, mass balance, symmetry of the round bore), the
--json summary against the file, the figures, and the error paths (bad config, unwritable
output: clear message, exit code, no half-written file left behind).
"""
import json
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cli_common  # noqa: E402

RG, SRC = sys.argv[1], sys.argv[2]
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def text(x):
    return x.decode() if isinstance(x, bytes) else str(x)


def coarse_config(tmp, extra=None, name="coarse.toml"):
    return cli_common.coarse_config(SRC, tmp, extra, name)


with tempfile.TemporaryDirectory() as tmp:
    cfg = coarse_config(tmp)
    out = os.path.join(tmp, "result.h5")
    p = subprocess.run([RG, "cycle", "-c", cfg, "-o", out, "--json"], capture_output=True, text=True)
    check(p.returncode in (0, 1), "cycle exit code %d: %s" % (p.returncode, p.stderr[-400:]))
    summary = json.loads(p.stdout)
    check("cycle 1" in p.stderr and "100%" in p.stderr, "progress bar on stderr")
    check(not os.path.exists(out + ".partial"), "no .partial file left")
    with h5py.File(out, "r") as f:
        check(text(f.attrs["schema"]) == "ringguard.cycle/1", "schema attribute")
        check(text(f.attrs["config_hash"]) == summary["config_hash"], "config hash in file and JSON")
        check(len(text(f.attrs["config_hash"])) == 16, "config hash is 16 hex digits")
        missing = []

        def visit(name, obj):
            if isinstance(obj, h5py.Dataset) and "units" not in obj.attrs:
                missing.append(name)
        f.visititems(visit)
        check(not missing, "units attribute on every dataset: missing on %s" % missing)
        steps, nodes = summary["steps"], summary["nodes_around"]
        check(steps == 180 and nodes == 21, "steps/nodes %d/%d" % (steps, nodes))
        h = f["film/h_min_m"][:]
        check(h.shape == (180, 21), "h_min shape %s" % (h.shape,))
        check(f["ring/compliance_m_per_N_per_m"].shape == (21, 21), "compliance 21x21")
        c = f["ring/compliance_m_per_N_per_m"][:]
        check(np.allclose(c, c.T, rtol=0, atol=1e-12 * abs(c).max()), "compliance symmetric")
        check(f["bore/wear_m"].shape == (21, 40), "bore wear grid 21x40")
        check(np.all(np.isfinite(h)) and np.all(h > 0), "films finite and positive")
        spread = np.max((h.max(1) - h.min(1)) / h.mean(1))
        check(spread < 1e-7, "round bore: nodes identical (spread %.1e)" % spread)
        check(summary["min_film_uniform"] is True and f.attrs["min_film_uniform"] == 1.0,
              "round bore: the minimum film is reported as uniform round the ring")
        conv = f["step/converged"][:] != 0
        hc = h[conv] if conv.any() else h
        check(abs(hc.min() - summary["min_film_m"]) <= 1e-6 * hc.min(),
              "JSON min film = file (converged steps)")
        reg = f["film/regime"][:]
        frac = [float(np.mean(reg == g)) for g in range(1, 6)]
        check(abs(sum(summary["regime_fraction"].values()) - 1) < 1e-5, "regime shares sum 1 (JSON has 6 decimals)")
        check(all(abs(a - b) < 1e-6 for a, b in zip(frac, summary["regime_fraction"].values())),
              "regime shares = file")
        res = f["mass_balance/residual_rel"][:]
        check(np.all(res <= 1e-9), "mass balance closes: %s" % res)

    plots = os.path.join(tmp, "plots")
    p = subprocess.run([RG, "plot", out, "-o", plots], capture_output=True, text=True)
    check(p.returncode == 0, "plot exit %d: %s" % (p.returncode, p.stderr[-300:]))
    for name in ("film_vs_crank", "film_around_ring", "regime_map", "bore_wear_map",
                 "bore_film_trr"):
        path = os.path.join(plots, name + ".png")
        check(os.path.exists(path) and open(path, "rb").read(8) == b"\x89PNG\r\n\x1a\n",
              "figure %s.png" % name)

    # Bad input: an out-of-range value names file, line, key, value and range; exit 2.
    bad = coarse_config(tmp, {"nodes_across": "3"}, name="bad.toml")
    p = subprocess.run([RG, "cycle", "-c", bad, "-o", os.path.join(tmp, "bad.h5")],
                       capture_output=True, text=True)
    check(p.returncode == 2, "bad config exit code %d" % p.returncode)
    check("bad.toml:" in p.stderr and "nodes_across" in p.stderr and "3" in p.stderr,
          "bad config message: %s" % p.stderr.strip())
    check(not os.path.exists(os.path.join(tmp, "bad.h5")), "no output for a bad config")
    # A config that does not exist: exit 2 (as for every bad option).
    p = subprocess.run([RG, "cycle", "-c", os.path.join(tmp, "none.toml"), "-o", out],
                       capture_output=True, text=True)
    check(p.returncode == 2 and "none.toml" in p.stderr, "missing config: %d %s" % (p.returncode, p.stderr))
    # Unwritable output: exit 3 before any solving.
    p = subprocess.run([RG, "cycle", "-c", cfg, "-o", os.path.join(tmp, "no/such/dir/r.h5")],
                       capture_output=True, text=True)
    check(p.returncode == 3 and "cannot write" in p.stderr, "unwritable output: %s" % p.stderr)

if failures:
    print("%d failure(s)" % len(failures))
    sys.exit(1)
print("cli.cycle: all checks passed")
