#!/usr/bin/python3
"""Figures of the dissertation studies from `ringguard cycle` results (dissertation-studies).

Usage: summarize.py <dir> <case> [<case> ...]  — reads <dir>/<case>.h5 and .json.
Per case: cycles run, steps not converged, cycle minimum film (converged steps), friction
power, the regime shares around the ring at 348° CA (§3.6 Table 1), the bore wear along the
axial row of deepest wear at the five hot spots (35°, 105°, 180°, 250°, 325°) against the
other nodes (§4.4), and the bore film at top-ring reversal.
"""
import json
import sys

import h5py
import numpy as np

NAMES = {1: "FF-HD", 2: "PF-HD", 3: "FF-mixed", 4: "PF-mixed", 5: "boundary"}
HOT_DEG = (35, 105, 180, 250, 325)


def main(folder, cases):
    for c in cases:
        d = json.load(open(f"{folder}/{c}.json"))
        with h5py.File(f"{folder}/{c}.h5", "r") as f:
            crank = f["step/crank_deg"][:]
            regime = f["film/regime"][:]
            phi = np.degrees(f["node/phi_rad"][:])
            wear = f["bore/wear_m"][:]
            z = f["bore/z_m"][:]
            trr = f["bore/film_at_trr_m"][:]
        s = int(np.argmin(abs(crank - 348.0)))
        shares = " ".join(f"{NAMES[g]} {100 * np.mean(regime[s] == g):.0f}%" for g in range(1, 6))
        k = int(np.argmax(wear.max(0)))
        row = wear[:, k]
        hot = sorted({int(np.argmin(abs(((phi - a + 180) % 360) - 180))) for a in HOT_DEG})
        cold = [i for i in range(len(phi)) if i not in hot]
        print(f"{c}: {d['cycles_run']} cycles (repeated: {d['repeated']}), "
              f"{d['nonconverged_steps']} of {d['steps']} steps not converged")
        print(f"  min film {d['min_film_m'] * 1e6:.3f} um at {d['min_film_crank_deg']:.0f} deg, "
              f"friction power {d['mean_friction_power_W']:.1f} W")
        print(f"  348 deg CA: {shares}")
        print(f"  bore wear per cycle at z = {z[k] * 1e3:.1f} mm: hot spots {row[hot].mean():.3e} m, "
              f"elsewhere {row[cold].mean():.3e} m (ratio {row[hot].mean() / max(row[cold].mean(), 1e-300):.2f})")
        print(f"  bore film at TRR: mean {np.nanmean(trr) * 1e6:.3f} um, "
              f"evaporated {d['mass_balance']['evaporated_m3']:.3e} m^3/cycle")


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2:])
