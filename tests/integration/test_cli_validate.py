#!/usr/bin/python3
"""`ringguard validate` as an engineer runs it, on the coarse optical-engine grid.

Usage: test_cli_validate.py <ringguard> <source dir>
Checks:
 - the JSON report: every point's statistics are ordered (median <= p95 <= max), counted, and
   the verdict `targets_met` and the exit code (0 met, 1 missed) follow from the printed
   figures and the printed targets — recomputed here, not trusted;
 - a grid study: the same point on a much coarser ring table grid is less accurate (median
   film error), so the command really compares the reduced model with the full solve;
 - the text report names every point and quantity;
 - --thermal: the full FE's peak temperature rise equals what `ringguard thermal` reports
   for the same scenario, and the relative difference printed is recomputed;
 - the error paths: --only outside the set, a malformed --table-grid, --thermal on a
   configuration without [sapphire], a --thermal-duration that is not a whole number of
   intervals (refused before any solve): a message naming the problem, exit code 2.
"""
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cli_common  # noqa: E402

RG, SRC = sys.argv[1], sys.argv[2]
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def run(args):
    r = subprocess.run([RG, "validate"] + args, capture_output=True, text=True, timeout=900)
    return r.returncode, r.stdout, r.stderr


with tempfile.TemporaryDirectory() as tmp:
    cfg = cli_common.coarse_config(SRC, tmp)
    reports = {}
    for grid in ("24,9,6,4", "8,3,2,1"):
        rc, out, err = run(["-c", cfg, "--points", "quick", "--only", "2", "--table-grid", grid,
                            "--json", "-q"])
        check(rc in (0, 1), "grid %s: exit %d (stderr: %s)" % (grid, rc, err.strip()[-300:]))
        if rc not in (0, 1):
            continue
        rep = json.loads(out)
        reports[grid] = rep
        t = rep["targets"]
        check(len(rep["points"]) == 1, "one point with --only 2")
        met = True
        for p in rep["points"]:
            check(p["label"].startswith("1730 rpm"), "--only 2 runs the second point")
            check(p["cycles"] >= 1, "cycles run")
            for key in ("h_min", "h_min_dead_centres", "friction_step", "film_left", "supply"):
                s = p[key]
                if s["count"] > 0:
                    check(0 <= s["median"] <= s["p95"] <= s["max"], "%s ordered" % key)
            check(p["h_min"]["count"] > 0, "film compared away from the dead centres")
            check(p["h_min_dead_centres"]["count"] > 0, "film compared at the dead centres")
            check(0.0 <= p["regime_agreement"] <= 1.0, "regime agreement is a share")
            met = met and p["h_min"]["median"] <= t["h_min_median"] and \
                p["h_min"]["p95"] <= t["h_min_p95"] and \
                p["friction_mean_rel"] <= t["friction_mean"] and \
                p["wear_cycle_rel"] <= t["wear_cycle"]
        check(rep["targets_met"] == met, "targets_met follows from the figures (grid %s)" % grid)
        check(rc == (0 if met else 1), "exit code follows the verdict (grid %s)" % grid)
        check(t["h_min_median"] == 0.02 and t["h_min_p95"] == 0.05, "issue-6 film targets")
    if len(reports) == 2:
        fine = reports["24,9,6,4"]["points"][0]["h_min"]["median"]
        coarse = reports["8,3,2,1"]["points"][0]["h_min"]["median"]
        print("median film error: grid 24,9,6,4 %.4f %%, grid 8,3,2,1 %.4f %%"
              % (100 * fine, 100 * coarse))
        check(coarse > fine, "a coarser table grid is less accurate")

    rc, out, err = run(["-c", cfg, "--points", "quick", "--only", "1", "--table-grid",
                        "8,3,2,1", "-q"])
    check(rc in (0, 1), "text report runs (exit %d: %s)" % (rc, err.strip()[-300:]))
    for word in ("point 1:", "h_min away from dead centres", "h_min at dead centres",
                 "cycle-mean friction", "wear per cycle", "upstroke supply", "targets"):
        check(word in out, "text report shows '%s'" % word)

    # --thermal: the peak rise of the full FE must be what `ringguard thermal` reports for the
    # same scenario (a second path), and the verdict must follow |rise_rom - rise_fe|/rise_fe.
    tcfg = cli_common.coarse_config(SRC, tmp, {"mesh_n_theta": "24", "mesh_n_z": "20",
                                               "mesh_n_r": "3", "thermal_time_step_s": "1.0"},
                                    name="thermal.toml")
    rc, out, err = run(["-c", tcfg, "--points", "quick", "--only", "2", "--table-grid",
                        "8,3,2,1", "--thermal", "--thermal-duration", "10",
                        "--friction-scale", "10", "--json", "-q"])
    check(rc in (0, 1), "--thermal runs (exit %d: %s)" % (rc, err.strip()[-300:]))
    if rc in (0, 1):
        th = json.loads(out)["thermal"]
        t = subprocess.run([RG, "thermal", "-c", tcfg, "--duration", "10", "--interval", "1",
                            "--friction-scale", "10", "--json", "-q"], capture_output=True,
                           text=True, timeout=600)
        check(t.returncode == 0, "ringguard thermal on the same scenario")
        if t.returncode == 0:
            fe = json.loads(t.stdout)["fe"]["peak_rise_K"]
            print("peak rise: validate FE %.4f K, reduced %.4f K; thermal FE %.4f K"
                  % (th["fe_peak_rise_K"], th["rom_peak_rise_K"], fe))
            check(abs(th["fe_peak_rise_K"] - fe) <= 1e-5 * fe + 1e-6,
                  "FE peak rise equals ringguard thermal's")
        check(th["fe_peak_rise_K"] > 0.1, "friction x 10 heats the bore")
        rel = abs(th["rom_peak_rise_K"] - th["fe_peak_rise_K"]) / th["fe_peak_rise_K"]
        check(abs(th["peak_rise_rel"] - rel) <= 1e-6 + 1e-4 * rel, "peak_rise_rel recomputed")
    rc, _, err = run(["-c", tcfg, "--thermal", "--thermal-duration", "3.3"])
    check(rc == 2 and "duration" in err, "--thermal-duration not a whole interval: exit 2 at once")

    rc, _, err = run(["-c", cfg, "--points", "quick", "--only", "3"])
    check(rc == 2 and "--only 3" in err, "--only outside the set: exit 2 naming it")
    rc, _, err = run(["-c", cfg, "--table-grid", "8,3,x"])
    check(rc == 2 and "--table-grid" in err, "malformed --table-grid: exit 2 naming it")
    nosap = cli_common.coarse_config(SRC, tmp, {"enabled": "false"}, name="nosap.toml")
    rc, _, err = run(["-c", nosap, "--thermal"])
    check(rc == 2 and "[sapphire]" in err, "--thermal without [sapphire]: exit 2")

if failures:
    print("%d check(s) failed" % len(failures))
    sys.exit(1)
print("all checks passed")
