"""`ringguard kinematics` as a user runs it: JSON against the textbook slider-crank formula
(computed here in Python, independently of the C++), the table form, and clear errors."""
import json
import math
import subprocess
import sys

exe = sys.argv[1]
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)


out = subprocess.run([exe, "kinematics", "--json", "--step-deg", "15", "--speed-rpm", "1200"],
                     capture_output=True, text=True, check=True).stdout
doc = json.loads(out)
r, l = 0.045, 0.1692
omega = 1200 * 2 * math.pi / 60
check(len(doc["rows"]) == 49, f"49 rows expected, got {len(doc['rows'])}")
for row in doc["rows"]:
    t = math.radians(row["crank_deg"])
    root = math.sqrt(l * l - (r * math.sin(t)) ** 2)
    s = r * (1 - math.cos(t)) + l - root
    v = r * omega * math.sin(t) * (1 + r * math.cos(t) / root)
    check(abs(row["position_m"] - s) < 1e-9, f"position at {row['crank_deg']}")
    check(abs(row["velocity_m_per_s"] - v) < 1e-7, f"velocity at {row['crank_deg']}")

table = subprocess.run([exe, "kinematics"], capture_output=True, text=True, check=True).stdout
check("crank_deg" in table and "stroke 90.0000 mm" in table, "table header")

bad = subprocess.run([exe, "kinematics", "--stroke-m", "0.5", "--rod-m", "0.2"],
                     capture_output=True, text=True)
check(bad.returncode == 2 and "cannot turn" in bad.stderr, f"bad geometry: {bad.returncode} {bad.stderr!r}")
bad = subprocess.run([exe, "kinematics", "--speed-rpm", "-5"], capture_output=True, text=True)
check(bad.returncode != 0 and "speed-rpm" in (bad.stderr + bad.stdout), "negative speed refused")

if failures:
    print("FAILED:\n  " + "\n  ".join(failures))
    sys.exit(1)
print("cli kinematics: all checks passed")
