"""`ringguard contact` as a user runs it: JSON values against an evaluation written here in
pure Python, independently of the C++ (math.erfc closed form of F_2 from PHYSICS.md; F_5/2
and F_1 by an exp-sinh (double-exponential) quadrature; eqs. (11)-(12) by hand), the text
form, --help, and clear errors with exit code 2."""
import json
import math
import subprocess
import sys

exe = sys.argv[1]
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)


def close(a, b, rel, abs_=0.0):
    return abs(a - b) <= max(abs_, rel * abs(b))


def phi(x):
    return math.exp(-0.5 * x * x) / math.sqrt(2 * math.pi)


def f2_closed(lam):
    # PHYSICS.md: F_2 = ½(1 + λ²) erfc(λ/√2) − λ e^{−λ²/2}/√(2π)
    return 0.5 * (1 + lam * lam) * math.erfc(lam / math.sqrt(2)) - lam * phi(lam)


def f_quad(n, lam):
    """F_n(λ) = (2π)^-1/2 ∫_0^∞ t^n e^{−(t+λ)²/2} dt by the exp-sinh rule t = exp(π/2 sinh x):
    the transformed integrand decays double-exponentially at both ends, so the trapezoidal
    rule in x with step 1/64 over |x| ≤ 5 is accurate to ~1e-14 relative. For λ ≥ 0 the
    factor e^{−λ²/2} is taken out to keep relative accuracy at large λ."""
    h = 1.0 / 64
    total = 0.0
    for k in range(-320, 321):
        x = k * h
        t = math.exp(0.5 * math.pi * math.sinh(x))
        if t == 0.0 or t > 1e3:
            continue
        dt = t * 0.5 * math.pi * math.cosh(x)
        if lam >= 0:
            e = -(lam * t + 0.5 * t * t)
        else:
            e = -0.5 * (t + lam) ** 2
        total += t ** n * math.exp(e) * dt
    total *= h
    return phi(lam) * total if lam >= 0 else total / math.sqrt(2 * math.pi)


def run_json(*args):
    out = subprocess.run([exe, "contact", "--json", *args], capture_output=True, text=True,
                         check=True).stdout
    return json.loads(out)


# Defaults: σ = 0.2 µm, σβη = 0.04, σ/β = 1e-3, steel (210 GPa, 0.3) on sapphire (345 GPa, 0.27).
e_comp = 1.0 / ((1 - 0.3 ** 2) / 210e9 + (1 - 0.27 ** 2) / 345e9)  # eq. (12), no factor 2
gt_const = 16 * math.sqrt(2) * math.pi / 15


def coefficient(sbe, sob, e):
    return gt_const * sbe ** 2 * e * math.sqrt(sob)  # eq. (11)


# Self-check of the Python quadrature against the closed form before trusting it for F_5/2.
for lam in (-1.0, 0.0, 0.7, 2.0, 4.0):
    check(close(f_quad(2, lam), f2_closed(lam), 1e-12), f"python quadrature self-check at {lam}")

for lam in (-1.0, -0.25, 0.0, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 7.5, 10.0):
    doc = run_json("--lambda", repr(lam))
    check(doc["lambda"] == lam, f"lambda echoed at {lam}")
    check(close(doc["composite_modulus_Pa"], e_comp, 1e-14), f"E' default at {lam}")
    # The closed form cancels at large λ (~λ⁴/2 ulp), so compare there with the quadrature.
    f2_ref = f2_closed(lam) if lam <= 3 else f_quad(2, lam)
    f52_ref = f_quad(2.5, lam)
    check(close(doc["F2"], f2_ref, 1e-11), f"F2 at {lam}: {doc['F2']} vs {f2_ref}")
    check(close(doc["F52"], f52_ref, 1e-11), f"F52 at {lam}: {doc['F52']} vs {f52_ref}")
    check(close(doc["F1"], f_quad(1, lam), 1e-11), f"F1 at {lam}")
    check(close(doc["F32"], f_quad(1.5, lam), 1e-11), f"F32 at {lam}")
    # RT table: ≤ 2e-9 documented (the brief asks ≤ 1e-6); derivative −n F_{n−1}.
    check(close(doc["F2_fast"], f2_ref, 2e-9), f"F2_fast at {lam}")
    check(close(doc["F52_fast"], f52_ref, 2e-9), f"F52_fast at {lam}")
    check(close(doc["dF52_dlambda_fast"], -2.5 * f_quad(1.5, lam), 5e-8), f"dF52 at {lam}")
    check(close(doc["dF2_dlambda_fast"], -2.0 * f_quad(1, lam), 5e-8), f"dF2 at {lam}")
    k = coefficient(0.04, 1e-3, e_comp)
    check(close(doc["asperity_coefficient_Pa"], k, 1e-14), f"K at {lam}")
    check(close(doc["asperity_pressure_Pa"], k * f52_ref, 1e-11), f"p_a at {lam}")
    check(close(doc["asperity_pressure_fast_Pa"], k * f52_ref, 2e-9), f"p_a fast at {lam}")
    check(close(doc["d_asperity_pressure_dh_Pa_per_m"], -2.5 * k * f_quad(1.5, lam) / 0.2e-6,
                5e-8), f"dp_a/dh at {lam}")
    check(close(doc["h_m"], lam * 0.2e-6, 1e-15), f"h_m at {lam}")

# F_2(0) = 1/2 and F_5/2(0) = 2^{5/4} Γ(7/4)/(2√π) (Gaussian moment).
doc = run_json("--lambda", "0")
check(close(doc["F2"], 0.5, 1e-15), "F2(0) = 1/2")
check(close(doc["F52"], 2 ** 1.25 * math.gamma(1.75) / (2 * math.sqrt(math.pi)), 1e-14),
      "F52(0) moment")

# Custom roughness and a given E'.
doc = run_json("--lambda", "1.2", "--sigma-m", "0.33e-6", "--sigma-beta-eta", "0.055",
               "--sigma-over-beta", "5e-3", "--modulus-Pa", "1.2e11")
check(doc["composite_modulus_Pa"] == 1.2e11, "E' given")
check(close(doc["asperity_pressure_Pa"], coefficient(0.055, 5e-3, 1.2e11) * f_quad(2.5, 1.2),
            1e-11), "p_a custom roughness")
check(close(doc["h_m"], 1.2 * 0.33e-6, 1e-15), "h_m custom")

# Materials given: identical steel on steel is E/(2(1 − ν²)).
doc = run_json("--lambda", "1", "--e1-Pa", "210e9", "--nu1", "0.3", "--e2-Pa", "210e9",
               "--nu2", "0.3")
check(close(doc["composite_modulus_Pa"], 210e9 / (2 * 0.91), 1e-14), "E' identical materials")

# Smooth surfaces: no asperity load.
doc = run_json("--lambda", "0.5", "--sigma-m", "0")
check(doc["asperity_pressure_Pa"] == 0.0 and doc["asperity_pressure_fast_Pa"] == 0.0,
      "smooth gives zero pressure")

# Text form and help.
text = subprocess.run([exe, "contact", "--lambda", "1.5"], capture_output=True, text=True,
                      check=True).stdout
check("F_5/2" in text and "F_2" in text and "p_a" in text and "142.438 GPa" in text,
      f"text output: {text!r}")
helptext = subprocess.run([exe, "contact", "--help"], capture_output=True, text=True).stdout
for needle in ("--lambda", "(m)", "(Pa)", "dimensionless", "-100 … 100", "0 < σβη ≤ 1",
               "-1 < ν ≤ 0.5", "--json"):
    check(needle in helptext, f"--help mentions {needle!r}")

# Errors: exit code 2 and a message naming the option and the accepted range.
for args, needle in (
        (["--lambda", "200"], "accepted: -100 … 100"),
        (["--lambda", "abc"], "not a finite number"),
        (["--lambda", "nan"], "not a finite number"),
        ([], "--lambda is required"),
        (["--lambda", "1", "--sigma-m", "-1e-7"], "--sigma-m"),
        (["--lambda", "1", "--sigma-beta-eta", "0"], "0 < σβη ≤ 1"),
        (["--lambda", "1", "--sigma-over-beta", "2"], "0 < σ/β ≤ 1"),
        (["--lambda", "1", "--nu2", "0.6"], "-1 < ν ≤ 0.5"),
        (["--lambda", "1", "--e1-Pa", "-5"], "0 < E ≤ 1e13 Pa"),
        (["--lambda", "1", "--modulus-Pa", "0"], "--modulus-Pa"),
        (["--lambda", "1", "--modulus-Pa", "1e11", "--nu1", "0.3"], "not both"),
):
    bad = subprocess.run([exe, "contact", *args], capture_output=True, text=True)
    check(bad.returncode == 2 and needle in bad.stderr,
          f"bad input {args}: rc {bad.returncode}, stderr {bad.stderr!r}")

if failures:
    print("FAILED:\n  " + "\n  ".join(failures))
    sys.exit(1)
print("cli contact: all checks passed")
