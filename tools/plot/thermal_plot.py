"""Figures of a `ringguard thermal` file (schema ringguard.thermal/1), called by
ringguard_plot.py when the file's schema says so. Four figures:

  thermal_history     FE vs reduced model over time: max bore temperature, max through-wall
                      dT, max principal stress at the points, risk index; and the bore
                      difference with its split (zone projection / reduction)
  thermal_bore_map    bore temperature at the end, FE and reduced, and their difference,
                      over angle x axial position
  thermal_wall_map    through-wall dT (bore - outer) at the end, FE
  thermal_stress_map  largest principal stress at the end on the bore and on the outside (FE),
                      with the stress points and the reduced model's value there
"""
import os

SCHEMA = "ringguard.thermal/1"
FIGURES = ("thermal_history", "thermal_bore_map", "thermal_wall_map", "thermal_stress_map")
CRITERIA = {0: "surface T", 1: "stress", 2: "wall dT", 3: "heating rate", 4: "none"}

REQUIRED = {
    "/mesh/theta_rad": "rad", "/mesh/z_m": "m",
    "/history/time_s": "s", "/history/fe_max_bore_K": "K", "/history/rom_max_bore_K": "K",
    "/history/fe_max_wall_dT_K": "K", "/history/rom_max_wall_dT_K": "K",
    "/history/fe_max_principal_Pa": "Pa", "/history/rom_max_principal_Pa": "Pa",
    "/history/fe_risk_index": "1", "/history/rom_risk_index": "1",
    "/history/bore_error_K": "K", "/history/zone_projection_K": "K",
    "/history/reduction_error_K": "K",
    "/final/fe_bore_K": "K", "/final/rom_bore_K": "K", "/final/fe_outer_K": "K",
    "/final/fe_bore_principal_Pa": "Pa", "/final/fe_outer_principal_Pa": "Pa",
    "/points/theta_rad": "rad", "/points/z_m": "m", "/points/outer": "1",
    "/points/fe_principal_Pa": "Pa", "/points/rom_principal_Pa": "Pa",
}


def load(path, error, text):
    """Reads and checks the datasets; `error` builds the exception, `text` decodes attributes."""
    import h5py
    import numpy as np
    with h5py.File(path, "r") as f:
        attrs = {k: f.attrs[k] for k in f.attrs}
        d = {}
        for name, unit in REQUIRED.items():
            if name not in f or not isinstance(f[name], h5py.Dataset):
                raise error(f"{path}: missing dataset {name}")
            ds = f[name]
            got = text(ds.attrs["units"]) if "units" in ds.attrs else None
            if got is not None and got != unit:
                raise error(f"{path}: dataset {name} has units '{got}', expected '{unit}'")
            d[name] = np.asarray(ds[()])
    nt, nz = d["/mesh/theta_rad"].size, d["/mesh/z_m"].size
    k = d["/history/time_s"].size
    for name in REQUIRED:
        if name.startswith("/final/") and d[name].shape != (nz, nt):
            raise error(f"{path}: dataset {name} has shape {d[name].shape}, expected ({nz}, {nt})")
        if name.startswith("/history/") and d[name].shape != (k,):
            raise error(f"{path}: dataset {name} has shape {d[name].shape}, expected ({k},)")
    if k < 1 or nt < 1 or nz < 1:
        raise error(f"{path}: empty history or mesh")
    for name in ("/mesh/theta_rad", "/mesh/z_m", "/history/time_s"):
        a = d[name].astype(float)
        if not np.all(np.isfinite(a)) or (a.size > 1 and not np.all(np.diff(a) > 0)):
            raise error(f"{path}: coordinate dataset {name} is not finite and strictly increasing")
    return attrs, d


def _edges(c):
    import numpy as np
    c = np.asarray(c, float)
    if c.size == 1:
        return np.array([c[0] - 0.5, c[0] + 0.5])
    mid = 0.5 * (c[1:] + c[:-1])
    return np.concatenate(([c[0] - (mid[0] - c[0])], mid, [c[-1] + (c[-1] - mid[-1])]))


def _closed(theta_rad, field):
    """Angle edges 0..360 deg for a periodic mesh (node cells centred on the nodes)."""
    import numpy as np
    deg = np.degrees(theta_rad)
    return _edges(deg), field


def _map(ax, plt, d, field, label, cmap, meta_title, symmetric=False):
    import numpy as np
    th_e, f = _closed(d["/mesh/theta_rad"], field)
    z_e = _edges(d["/mesh/z_m"] * 1e3)
    kw = {}
    if symmetric:
        v = float(np.nanmax(np.abs(f))) or 1.0
        kw = {"vmin": -v, "vmax": v}
    m = ax.pcolormesh(th_e, z_e, f, cmap=cmap, shading="flat", rasterized=True, **kw)
    ax.set_xlim(th_e[0], th_e[-1])
    ax.set_ylim(z_e[-1], z_e[0])  # z down from the top end, as the bore hangs
    ax.set_xlabel("angle from the thrust side (deg)")
    ax.set_ylabel("z from the top end (mm)")
    ax.set_title(meta_title, fontsize=9)
    plt.colorbar(m, ax=ax, label=label)
    return m


def figures(plt, d, meta):
    """Yields (name, fig, one-line summary)."""
    import numpy as np
    t = d["/history/time_s"]
    fig, axs = plt.subplots(3, 2, figsize=(11, 9.5), layout="constrained")
    pairs = (("/history/fe_max_bore_K", "/history/rom_max_bore_K", -273.15, "max bore T (°C)"),
             ("/history/fe_max_wall_dT_K", "/history/rom_max_wall_dT_K", 0.0,
              "max through-wall dT (K)"),
             ("/history/fe_max_principal_Pa", "/history/rom_max_principal_Pa", 0.0,
              "max principal stress (MPa)"),
             ("/history/fe_risk_index", "/history/rom_risk_index", 0.0, "risk index (-)"))
    for ax, (a, b, off, lab) in zip(axs.flat, pairs):
        scale = 1e-6 if lab.endswith("(MPa)") else 1.0
        ax.plot(t, (d[a] + off) * scale, color="#1f4e9c", lw=1.6, label="full FE")
        ax.plot(t, (d[b] + off) * scale, color="#e0861a", lw=1.2, ls="--", label="reduced model")
        ax.set_xlabel("time since friction on (s)")
        ax.set_ylabel(lab)
        ax.grid(True, color="0.9", lw=0.6)
        ax.legend(fontsize=8)
    ax = axs.flat[4]
    ax.plot(t, d["/history/bore_error_K"], color="k", lw=1.4, label="reduced − FE (total)")
    ax.plot(t, d["/history/zone_projection_K"], color="#c0272d", lw=1.1,
            label="friction as zone means (FE − FE)")
    ax.plot(t, d["/history/reduction_error_K"], color="#2a9d8f", lw=1.1, ls="--",
            label="reduction (reduced − zone FE)")
    ax.set_xlabel("time since friction on (s)")
    ax.set_ylabel("max |difference| on the grid (K)")
    ax.grid(True, color="0.9", lw=0.6)
    ax.legend(fontsize=8)
    ax = axs.flat[5]
    crit = {}
    for key, lab in (("/history/fe_risk_index", "FE"), ("/history/rom_risk_index", "reduced")):
        crit[lab] = d[key]
    ax.axis("off")
    rise = float(np.max(d["/history/fe_max_bore_K"]) - d["/history/fe_max_bore_K"][0])
    lines = [f"end of scenario t = {t[-1]:g} s",
             f"max bore T  FE {d['/history/fe_max_bore_K'][-1] - 273.15:.2f} °C, "
             f"reduced {d['/history/rom_max_bore_K'][-1] - 273.15:.2f} °C",
             f"hottest-node rise {rise:.2f} K",
             f"largest bore difference {np.max(d['/history/bore_error_K']):.3f} K",
             f"  of which zone projection {np.max(d['/history/zone_projection_K']):.3f} K,",
             f"  reduction {np.max(d['/history/reduction_error_K']):.3f} K",
             f"risk index end: FE {d['/history/fe_risk_index'][-1]:.3f}, "
             f"reduced {d['/history/rom_risk_index'][-1]:.3f}"]
    ax.text(0.02, 0.98, "\n".join(lines), va="top", ha="left", fontsize=9, family="monospace",
            transform=ax.transAxes)
    fig.suptitle(f"Sapphire cylinder: full FE vs reduced model\n{meta}", fontsize=10)
    yield "thermal_history", fig, (f"end max bore T FE {d['/history/fe_max_bore_K'][-1]:.2f} K, "
                                   f"reduced {d['/history/rom_max_bore_K'][-1]:.2f} K; largest "
                                   f"difference {np.max(d['/history/bore_error_K']):.3f} K")

    fe, rom = d["/final/fe_bore_K"] - 273.15, d["/final/rom_bore_K"] - 273.15
    fig, axs = plt.subplots(1, 3, figsize=(15, 4.8), layout="constrained")
    lo, hi = float(min(fe.min(), rom.min())), float(max(fe.max(), rom.max()))
    for ax, f, what in ((axs[0], fe, "full FE"), (axs[1], rom, "reduced model (field)")):
        m = _map(ax, plt, d, f, "bore temperature (°C)", "inferno", f"bore T at the end, {what}")
        m.set_clim(lo, hi)
    _map(axs[2], plt, d, rom - fe, "reduced − FE (K)", "RdBu_r", "difference", symmetric=True)
    fig.suptitle(f"Bore temperature at t = {t[-1]:g} s\n{meta}", fontsize=10)
    yield "thermal_bore_map", fig, (f"bore {fe.min():.2f} … {fe.max():.2f} °C (FE); max "
                                    f"|reduced − FE| {np.max(np.abs(rom - fe)):.3f} K")

    wall = d["/final/fe_bore_K"] - d["/final/fe_outer_K"]
    fig, ax = plt.subplots(figsize=(8, 5), layout="constrained")
    _map(ax, plt, d, wall, "T_bore − T_outer (K)", "RdBu_r", "through-wall dT at the end (FE)",
         symmetric=True)
    fig.suptitle(meta, fontsize=9)
    yield "thermal_wall_map", fig, f"through-wall dT {wall.min():.3f} … {wall.max():.3f} K"

    fig, axs = plt.subplots(1, 2, figsize=(13, 5), layout="constrained")
    pts_outer = d["/points/outer"].astype(bool)
    for ax, key, outer, what in ((axs[0], "/final/fe_bore_principal_Pa", False, "bore"),
                                 (axs[1], "/final/fe_outer_principal_Pa", True, "outside")):
        s = d[key] * 1e-6
        _map(ax, plt, d, s, "largest principal stress (MPa)", "viridis",
             f"{what}: largest principal stress at the end (FE)")
        sel = pts_outer == outer
        if sel.any():
            ax.scatter(np.degrees(d["/points/theta_rad"][sel]), d["/points/z_m"][sel] * 1e3,
                       c=d["/points/rom_principal_Pa"][sel] * 1e-6, cmap="viridis",
                       vmin=float(s.min()), vmax=float(s.max()), edgecolor="w", s=36, lw=0.8,
                       label="stress points (fill: reduced model)")
            ax.legend(fontsize=8, loc="lower right")
    fig.suptitle(f"Thermal stress at t = {t[-1]:g} s\n{meta}", fontsize=10)
    smax = max(float(d["/final/fe_bore_principal_Pa"].max()),
               float(d["/final/fe_outer_principal_Pa"].max())) * 1e-6
    yield "thermal_stress_map", fig, f"largest principal stress {smax:.3f} MPa (FE)"


def run(args, error, text):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    attrs, d = load(args.result, error, text)
    name = text(attrs.get("config_name", "?"))
    chash = text(attrs.get("config_hash", "?"))
    version = text(attrs.get("program_version", "?"))
    try:
        scale = float(np.asarray(attrs["friction_scale"]).reshape(-1)[0])
    except (KeyError, ValueError, TypeError, IndexError):
        scale = float("nan")
    meta = (f"config '{name}'  ·  hash {chash[:16]}  ·  ringguard {version}  ·  friction × "
            f"{scale:g}")
    os.makedirs(args.outdir, exist_ok=True)
    for fname, fig, summary in figures(plt, d, meta):
        out = os.path.join(args.outdir, f"{fname}.{args.format}")
        fig.savefig(out, dpi=args.dpi)
        plt.close(fig)
        print(f"wrote {out}: {summary}")
