#!/usr/bin/env python3
"""Change indication (issue 7): replays the committed session through the real-time loop and
compares every output with the committed CSVs in tests/data/change_indication/. Any
difference fails, naming the file, the first differing line and both versions; a change
meant to alter the outputs regenerates them with tools/update-change-indication.

The artefact is made here from tests/data/change_indication/engine.toml on the goldens'
grid (--grid 24,9,6,4, a few seconds). A second replay must give byte-identical CSVs
(determinism).

usage: test_change_indication.py <ringguard> <source dir>
"""
import os
import subprocess
import sys
import tempfile


def main():
    exe, src = sys.argv[1], sys.argv[2]
    d = os.path.join(src, "tests", "data", "change_indication")
    cfg = os.path.join(d, "engine.toml")
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        art = os.path.join(tmp, "engine.h5")
        subprocess.run([exe, "tables", "-c", cfg, "-o", art, "--grid", "24,9,6,4", "-q"],
                       check=True, stdout=subprocess.DEVNULL)
        outs = []
        for run in ("a", "b"):
            csv = os.path.join(tmp, "csv_" + run)
            r = subprocess.run([exe, "replay", "-i", os.path.join(d, "session.log"), "-a", art,
                                "-c", cfg, "-o", os.path.join(tmp, run + ".h5"), "--csv", csv,
                                "-q"], capture_output=True, text=True)
            if r.returncode != 0:
                print(r.stdout, r.stderr)
                print("FAIL: replay exit code %d" % r.returncode)
                return 1
            outs.append(csv)
        for name in ("telemetry.csv", "status.csv", "events.csv"):
            a = open(os.path.join(outs[0], name)).read()
            b = open(os.path.join(outs[1], name)).read()
            if a != b:
                failures.append("%s differs between two replays (not deterministic)" % name)
            golden = open(os.path.join(d, name)).read()
            if a != golden:
                ga, gg = a.splitlines(), golden.splitlines()
                k = next((i for i in range(min(len(ga), len(gg))) if ga[i] != gg[i]),
                         min(len(ga), len(gg)))
                failures.append(
                    "%s differs from tests/data/change_indication/%s (%d lines now, %d "
                    "committed) first at line %d:\n  committed: %s\n  now:       %s" %
                    (name, name, len(ga), len(gg), k + 1, gg[k] if k < len(gg) else "<end>",
                     ga[k] if k < len(ga) else "<end>"))
            else:
                print("ok: %s identical to the committed golden (%d lines)" %
                      (name, len(golden.splitlines())))
    for f in failures:
        print("FAIL: " + f)
    if failures:
        print("If the change is intended: tools/update-change-indication, review the diff, "
              "commit the new goldens with the change.")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
