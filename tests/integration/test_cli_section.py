"""`ringguard section` as a user runs it: required JSON keys, the prescribed-film and
prescribed-load modes inverting each other through the CLI, a smooth flat face against the
Couette closed forms (friction μUb/h, film left h/2) computed here, TOML input, and clear
errors that name the flag or file:line and the accepted range."""
import json
import os
import subprocess
import sys
import tempfile

exe = sys.argv[1]
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)


def run(*args):
    return subprocess.run([exe, "section", *args], capture_output=True, text=True)


def js(*args):
    p = run(*args, "--json")
    if p.returncode != 0:
        failures.append(f"{args}: exit {p.returncode}: {p.stderr}")
        return None
    return json.loads(p.stdout)


required = ["h_min_m", "load_hydro_N_per_m", "load_asperity_N_per_m", "friction_N_per_m",
            "x1_over_b", "regime", "h0_m", "iterations", "x_m", "pressure_Pa"]
doc = js("--h-min-m", "0.6e-6", "--speed-m-per-s", "2", "--p-top-Pa", "2e5")
if doc:
    for k in required:
        check(k in doc, f"missing key {k}")
    check(len(doc["x_m"]) == 101 and len(doc["pressure_Pa"]) == 101, "101-node arrays")
    check(all(a < b for a, b in zip(doc["x_m"], doc["x_m"][1:])), "x_m ascending")
    check(abs(doc["pressure_Pa"][0] - 2e5) < 1e-6 * 2e5, "leading edge at p_top on an upstroke")
    load = doc["load_hydro_N_per_m"] + doc["load_asperity_N_per_m"]
    back = js("--load-N-per-m", repr(load), "--speed-m-per-s", "2", "--p-top-Pa", "2e5")
    if back:
        check(abs(back["h_min_m"] - 0.6e-6) < 1e-5 * 0.6e-6,
              f"load→film inverts film→load: {back['h_min_m']}")
        check(back["status"] == "converged", "converged")

# Smooth flat face, no edge pressure: p = 0, τ = μU/h, film left h/2 (Couette).
mu, u, b, h = 0.02, 3.0, 1.2e-3, 2e-6
doc = js("--h-min-m", repr(h), "--crown-m", "0", "--sigma-m", "0", "--viscosity-Pa-s", repr(mu),
         "--speed-m-per-s", repr(u), "--width-m", repr(b), "--direction", "down")
if doc:
    check(abs(doc["friction_N_per_m"] - mu * u * b / h) < 1e-9 * mu * u * b / h, "Couette friction")
    check(abs(doc["film_left_m"] - h / 2) < 1e-12, "Couette film left")
    check(doc["regime"] == "fully_flooded_hydrodynamic", "regime of a smooth flooded film")

# Readable summary.
p = run("--load-N-per-m", "400")
check(p.returncode == 0 and "regime" in p.stdout and "h_min" in p.stdout, "summary printed")

# TOML input, overridden by a flag; errors with file:line.
with tempfile.TemporaryDirectory() as d:
    good = os.path.join(d, "s.toml")
    with open(good, "w") as f:
        f.write('# a section\nwidth_m = 1.5e-3\ncrown_m = 8e-6\nboundary = "reynolds"\n'
                'load_N_per_m = 300.0\n')
    doc = js("--config", good)
    doc2 = js("--config", good, "--crown-m", "4e-6")
    if doc and doc2:
        check(abs(doc["x_m"][-1] - 1.5e-3) < 1e-15, "width from TOML")
        check(doc2["h_min_m"] != doc["h_min_m"], "flag overrides TOML")
    bad = os.path.join(d, "bad.toml")
    with open(bad, "w") as f:
        f.write('width_m = 1.5e-3\n\nnodes = 1000\n')
    p = run("--config", bad, "--load-N-per-m", "100")
    check(p.returncode == 2 and "bad.toml:3" in p.stderr and "nodes" in p.stderr
          and "accepted" in p.stderr, f"TOML range error: {p.stderr!r}")
    with open(bad, "w") as f:
        f.write('width_m = 1.5e-3\nspeed = 3\n')
    p = run("--config", bad, "--load-N-per-m", "100")
    check(p.returncode == 2 and "unknown key 'speed'" in p.stderr, f"unknown key: {p.stderr!r}")
    with open(bad, "w") as f:
        f.write('width_m = = 3\n')
    p = run("--config", bad, "--load-N-per-m", "100")
    check(p.returncode == 2 and "bad.toml:1" in p.stderr, f"TOML syntax error: {p.stderr!r}")

for args, needle in [
    (["--load-N-per-m", "-3"], "out of range"),
    (["--load-N-per-m", "nan"], "not a finite number"),
    (["--load-N-per-m", "100", "--h-min-m", "1e-6"], "exactly one"),
    ([], "exactly one"),
    (["--load-N-per-m", "100", "--boundary", "sommerfeld"], "accepted: half-sommerfeld"),
    (["--load-N-per-m", "100", "--crown-offset-m", "0.9e-3"], "width/2"),
    (["--load-N-per-m", "100", "--nodes", "50.5"], "whole number"),
]:
    p = run(*args)
    check(p.returncode == 2 and needle in p.stderr, f"{args}: exit {p.returncode} {p.stderr!r}")

if failures:
    print("FAILED:\n  " + "\n  ".join(failures))
    sys.exit(1)
print("cli section: all checks passed")
