#!/usr/bin/python3
"""`ringguard thermal` and `ringguard plot` on its file, as an engineer runs them.

Usage: test_cli_thermal.py <ringguard> <source dir>
Runs the shipped optical-engine configuration on a coarse ring grid and a coarse sapphire mesh
with a scuffing-level friction (x 20) and checks:
 - the HDF5 file (schema, units on every dataset, config hash, shapes) against the --json
   summary;
 - the friction heat against an independent path: `ringguard cycle --json` on the same
   configuration gives the mean friction power, x sapphire.friction_to_bore_fraction x scale
   must be the heat the scenario puts into the bore;
 - the reduced model against the FE: the reduction error (reduced vs the FE fed the same
   zone-mean friction) below 3 % of the temperature rise plus 0.2 K, and the total difference
   within the sum of its two parts (zone projection + reduction) — the split is consistent;
 - the FE time-step error (Richardson change) small against the rise;
 - `ringguard plot` writes the four thermal figures;
 - the error paths: a configuration without [sapphire], a --interval that is not a whole
   number of thermal steps, an unwritable output: clear message, exit code, no file left.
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


def coarse_config(tmp):
    return cli_common.coarse_config(SRC, tmp, {"mesh_n_theta": "24", "mesh_n_z": "20",
                                              "mesh_n_r": "3", "thermal_time_step_s": "1.0"})


with tempfile.TemporaryDirectory() as tmp:
    cfg = coarse_config(tmp)
    out = os.path.join(tmp, "thermal.h5")
    scale = 20.0
    p = subprocess.run([RG, "thermal", "-c", cfg, "-o", out, "--duration", "20", "--interval", "2",
                        "--friction-scale", str(scale), "--json"], capture_output=True, text=True)
    check(p.returncode == 0, "thermal exit code %d: %s" % (p.returncode, p.stderr[-600:]))
    s = json.loads(p.stdout)
    check("full FE" in p.stderr and "100%" in p.stderr, "progress on stderr")
    check(not os.path.exists(out + ".partial"), "no .partial file left")

    # Independent path for the heat: the cycle solve's own friction power.
    c = subprocess.run([RG, "cycle", "-c", cfg, "-o", os.path.join(tmp, "cycle.h5"), "--json", "-q"],
                       capture_output=True, text=True)
    check(c.returncode in (0, 1), "cycle exit code %d" % c.returncode)
    cyc = json.loads(c.stdout)
    expect = cyc["mean_friction_power_W"] * 0.45 * scale
    check(abs(s["friction_power_W"] - expect) <= 1e-6 * expect,
          "friction heat into the bore %.6g W = cycle %.6g W x 0.45 x %g" %
          (s["friction_power_W"], cyc["mean_friction_power_W"], scale))

    with h5py.File(out, "r") as f:
        check(text(f.attrs["schema"]) == "ringguard.thermal/1", "schema attribute")
        check(text(f.attrs["config_hash"]) == s["config_hash"], "config hash in file and JSON")
        missing = []
        f.visititems(lambda n, o: missing.append(n)
                     if isinstance(o, h5py.Dataset) and "units" not in o.attrs else None)
        check(not missing, "units on every dataset: missing on %s" % missing)
        t = f["history/time_s"][:]
        check(t.shape == (11,) and abs(t[-1] - 20.0) < 1e-12, "11 output times to 20 s")
        check(f["final/fe_bore_K"].shape == (21, 24), "bore map 21 x 24")
        fe = f["history/fe_max_bore_K"][:]
        check(abs(fe[-1] - s["fe"]["final_max_bore_K"]) < 2e-6, "final max bore T file = JSON")
        rise = s["fe"]["peak_rise_K"]
        check(rise > 3.0, "a scuffing-level friction heats the bore by > 3 K (%.2f K)" % rise)
        red = f["history/reduction_error_K"][:]
        tot = f["history/bore_error_K"][:]
        proj = f["history/zone_projection_K"][:]
        check(np.max(red) <= 0.03 * rise + 0.2,
              "reduction error %.3f K within 3 %% of the %.2f K rise + 0.2 K" % (np.max(red), rise))
        check(np.all(tot <= proj + red + 0.1),
              "total difference within zone projection + reduction (+ the FE's dt error)")
        rich = f["history/richardson_change_K"][:]
        check(np.max(rich) < 0.05 * rise, "FE time-step error %.3f K < 5 %% of the rise" % np.max(rich))
        pts = f["points/fe_principal_Pa"][:]
        check(pts.size == s["stress_points"] and np.all(pts >= 0), "principal stresses >= 0 per point")
        check(s["rom_order"] >= 20 and s["rom"]["final_risk_index"] > 0, "a reduced model was built")

    pd = os.path.join(tmp, "plots")
    p = subprocess.run([RG, "plot", out, "-o", pd], capture_output=True, text=True)
    check(p.returncode == 0, "plot exit %d: %s" % (p.returncode, p.stderr))
    for name in ("thermal_history", "thermal_bore_map", "thermal_wall_map", "thermal_stress_map"):
        fn = os.path.join(pd, name + ".png")
        check(os.path.exists(fn) and os.path.getsize(fn) > 20000, "figure %s written" % name)

    # Error paths.
    p = subprocess.run([RG, "thermal", "-c", os.path.join(SRC, "tools/configs/diesel_5p9_hotspot.toml"),
                        "-q"], capture_output=True, text=True)
    check(p.returncode == 2 and "no sapphire cylinder" in p.stderr, "iron-bore config refused: %s" % p.stderr)
    bad = os.path.join(tmp, "bad.h5")
    p = subprocess.run([RG, "thermal", "-c", cfg, "--interval", "0.3", "-o", bad, "-q"],
                       capture_output=True, text=True)
    check(p.returncode == 2 and "whole number" in p.stderr, "bad --interval refused: %s" % p.stderr)
    check(not os.path.exists(bad) and not os.path.exists(bad + ".partial"), "nothing left behind")
    p = subprocess.run([RG, "thermal", "-c", cfg, "-o", os.path.join(tmp, "no/such/x.h5"), "-q"],
                       capture_output=True, text=True)
    check(p.returncode == 3 and "cannot write" in p.stderr, "unwritable output: %s" % p.stderr)

print("FAILED: %d checks" % len(failures) if failures else "all checks passed")
sys.exit(1 if failures else 0)
