#!/usr/bin/python3
"""Plot the HDF5 result of `ringguard cycle` (schema ringguard.cycle/1) or of
`ringguard thermal` (schema ringguard.thermal/1: four figures, see thermal_plot.py).

For a cycle result, writes five figures into the output directory:

  film_vs_crank      minimum film thickness vs crank angle (min/mean/max over the ring nodes)
  film_around_ring   h_min around the ring at one crank angle (--crank-deg)
  regime_map         lubrication regime over crank angle x ring node angle
  bore_wear_map      bore wear depth over ring angle x axial position (z down from the bore top)
  bore_film_trr      bore oil film at top-ring reversal vs crank angle (min/mean/max over nodes)

Runs with Debian's /usr/bin/python3 (python3-h5py, python3-numpy, python3-matplotlib) on the
Agg backend. Non-finite values are masked, never plotted. Errors print one line on stderr and
exit with status 2.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_cli  # noqa: E402 - the one-line error contract, same folder
import thermal_plot  # noqa: E402 - figures of `ringguard thermal` files, same folder

SCHEMA = "ringguard.cycle/1"
PROG = "ringguard_plot"
FIGURES = ("film_vs_crank", "film_around_ring", "regime_map", "bore_wear_map", "bore_film_trr")
REGIMES = {
    1: ("FF hydrodynamic", "#1f4e9c"),
    2: ("PF hydrodynamic", "#86b8e8"),
    3: ("FF mixed", "#e0861a"),
    4: ("PF mixed", "#f5d76e"),
    5: ("boundary", "#c0272d"),
}
STROKES = ((0, 180, "intake"), (180, 360, "compression"), (360, 540, "expansion"),
           (540, 720, "exhaust"))
NONCONV_COLOR = "0.45"
UNIFORM_REL = 1e-9  # h_min spread around the ring below this (relative) counts as uniform

# Datasets read, with the units they must carry (a missing "units" attribute is accepted)
# and their shape in terms of S steps, N ring nodes, M bore axial cells.
REQUIRED = {
    "/step/crank_deg": ("deg", ("S",)),
    "/step/converged": ("1", ("S",)),
    "/step/ring_z_m": ("m", ("S",)),
    "/node/phi_rad": ("rad", ("N",)),
    "/film/h_min_m": ("m", ("S", "N")),
    "/film/regime": ("1", ("S", "N")),
    "/bore/phi_rad": ("rad", ("N",)),
    "/bore/z_m": ("m", ("M",)),
    "/bore/wear_m": ("m", ("N", "M")),
    "/bore/film_at_trr_m": ("m", ("S", "N")),
}


PlotError = plot_cli.UserError  # printed as one line, exit status 2


def parse_args(argv):
    p = plot_cli.parser(
        PROG,
        prog="ringguard_plot.py",
        description="Plot the HDF5 result of `ringguard cycle` (schema %s): "
                    "film_vs_crank, film_around_ring, regime_map, bore_wear_map and "
                    "bore_film_trr, one file each in OUTDIR; or of `ringguard thermal` "
                    "(ringguard.thermal/1): thermal_history, thermal_bore_map, "
                    "thermal_wall_map, thermal_stress_map. Prints one line per written file. "
                    "Errors (missing file, not a ringguard cycle file, missing dataset) print "
                    "one line on stderr and exit 2." % SCHEMA)
    p.add_argument("result", help="result file written by `ringguard cycle` (HDF5)")
    p.add_argument("-o", "--outdir", required=True,
                   help="output directory (created if missing; existing figures are overwritten)")
    p.add_argument("--crank-deg", type=float, default=None, metavar="DEG",
                   help="crank angle for film_around_ring, 0-720 deg (0 = TDC intake); the "
                        "nearest step is used (angles wrap at 720). Default: the crank angle "
                        "of the cycle minimum film")
    p.add_argument("--format", default="png", choices=("png", "svg", "pdf"),
                   help="figure file format (default: png)")
    p.add_argument("--dpi", type=float, default=120.0, help="raster resolution (default: 120)")
    return p.parse_args(argv)


# ----------------------------------------------------------------------------- reading

def _text(v):
    if isinstance(v, bytes):
        return v.decode("utf-8", "replace")
    if hasattr(v, "shape") and getattr(v, "shape", ()) != () and len(v) == 1:
        return _text(v[0])
    return str(v)


def file_schema(path):
    """The root `schema` attribute of an HDF5 file, or None (load() reports why)."""
    import h5py
    try:
        if not (os.path.isfile(path) and h5py.is_hdf5(path)):
            return None
        with h5py.File(path, "r") as f:
            return _text(f.attrs["schema"]) if "schema" in f.attrs else None
    except OSError:
        return None


def load(path):
    import h5py
    import numpy as np

    if not os.path.exists(path):
        raise PlotError(f"{path}: no such file")
    if os.path.isdir(path):
        raise PlotError(f"{path}: is a directory, expected a ringguard cycle result file")
    try:
        is_h5 = h5py.is_hdf5(path)
    except OSError as e:
        raise PlotError(f"{path}: cannot read: {e.strerror or e}")
    if not is_h5:
        raise PlotError(f"{path}: not an HDF5 file, expected a `ringguard cycle` result "
                        f"(schema {SCHEMA})")
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        raise PlotError(f"{path}: cannot open as HDF5: {e}")
    with f:
        schema = _text(f.attrs["schema"]) if "schema" in f.attrs else None
        if schema != SCHEMA:
            got = "missing" if schema is None else repr(schema)
            raise PlotError(f"{path}: not a ringguard cycle file (root attribute schema is "
                            f"{got}, expected '{SCHEMA}')")
        attrs = {k: f.attrs[k] for k in f.attrs}
        data, units = {}, {}
        for name, (unit, _) in REQUIRED.items():
            if name not in f or not isinstance(f[name], h5py.Dataset):
                raise PlotError(f"{path}: missing dataset {name}")
            ds = f[name]
            got = _text(ds.attrs["units"]) if "units" in ds.attrs else None
            if got is not None and got != unit:
                raise PlotError(f"{path}: dataset {name} has units '{got}', expected '{unit}'")
            try:
                data[name] = np.asarray(ds[()])
            except (OSError, ValueError, TypeError) as e:
                raise PlotError(f"{path}: cannot read dataset {name}: {e}")
            units[name] = got
    sizes = {"S": data["/step/crank_deg"].shape[0] if data["/step/crank_deg"].ndim == 1 else -1,
             "N": data["/node/phi_rad"].shape[0] if data["/node/phi_rad"].ndim == 1 else -1,
             "M": data["/bore/z_m"].shape[0] if data["/bore/z_m"].ndim == 1 else -1}
    for name, (_, dims) in REQUIRED.items():
        want = tuple(sizes[d] for d in dims)
        if data[name].shape != want:
            raise PlotError(f"{path}: dataset {name} has shape {data[name].shape}, expected "
                            f"{want} ({' x '.join(dims)}; S={sizes['S']} steps, "
                            f"N={sizes['N']} ring nodes, M={sizes['M']} bore axial cells)")
    for d, n in sizes.items():
        if n < 1:
            raise PlotError(f"{path}: empty grid ({d} = {n})")
    for name in ("/step/crank_deg", "/node/phi_rad", "/bore/phi_rad", "/bore/z_m"):
        a = data[name].astype(float)
        if not np.all(np.isfinite(a)):
            raise PlotError(f"{path}: coordinate dataset {name} has non-finite values")
        if a.size > 1 and not np.all(np.diff(a) > 0):
            raise PlotError(f"{path}: coordinate dataset {name} is not strictly increasing")
        data[name] = a
    for name in ("/film/h_min_m", "/bore/wear_m", "/bore/film_at_trr_m", "/step/ring_z_m"):
        data[name] = np.ma.masked_invalid(data[name].astype(float))
    return attrs, data


# ----------------------------------------------------------------------------- helpers

def edges(c):
    """Cell edges around increasing cell centres c."""
    import numpy as np
    c = np.asarray(c, float)
    if c.size == 1:
        return np.array([c[0] - 0.5, c[0] + 0.5])
    mid = 0.5 * (c[1:] + c[:-1])
    return np.concatenate(([c[0] - (mid[0] - c[0])], mid, [c[-1] + (c[-1] - mid[-1])]))


def node_stats(a):
    """min/mean/max over axis 1 of a masked [S x N] array -> float arrays with NaN gaps."""
    import numpy as np
    return tuple(np.ma.filled(np.ma.masked_array(f(a, axis=1), dtype=float), np.nan)
                 for f in (np.ma.min, np.ma.mean, np.ma.max))


def node_band(ax, x, lo, mean, hi, fill, line, mean_lw, min_lw, max_label):
    """The min-max band over the ring nodes with its mean, min (red) and max lines."""
    ax.fill_between(x, lo, hi, color=fill[0], alpha=fill[1], lw=0, label="min–max over nodes")
    ax.plot(x, mean, color=line, lw=mean_lw, label="mean over nodes")
    ax.plot(x, lo, color="#c0272d", lw=min_lw, label="min over nodes")
    ax.plot(x, hi, color=line, lw=0.6, alpha=0.7, **({"label": max_label} if max_label else {}))


def length_unit(maxabs):
    """(scale, label) for lengths of magnitude maxabs metres."""
    if maxabs >= 0.9995e-6:
        return 1e6, "µm"
    if maxabs >= 1e-12:
        return 1e9, "nm"
    return 1.0, "m"


def stroke_of(crank):
    c = crank % 720.0
    for a, b, name in STROKES:
        if a <= c < b:
            return name
    return STROKES[-1][2]


def title(ax, what, meta):
    ax.set_title(f"{what}\n{meta}", fontsize=10)


def crank_axis(ax):
    """Crank angle axis 0-720 deg: ticks every 90 deg, TDC/BDC lines, stroke names on top."""
    from matplotlib.ticker import FixedFormatter, FixedLocator, MultipleLocator
    ax.set_xlim(0, 720)
    ax.xaxis.set_major_locator(MultipleLocator(90))
    ax.xaxis.set_minor_locator(MultipleLocator(30))
    ax.set_xlabel("crank angle (deg, 0 = TDC intake, 360 = firing TDC)")
    for x in (0, 180, 360, 540, 720):
        ax.axvline(x, color="0.6", lw=0.8, ls="-" if x % 360 == 0 else "--", zorder=0.5)
    top = ax.secondary_xaxis("top")
    top.xaxis.set_major_locator(FixedLocator([0, 180, 360, 540, 720]))
    top.set_xticklabels(["TDC", "BDC", "TDC", "BDC", "TDC"], fontsize=8)
    top.xaxis.set_minor_locator(FixedLocator([(a + b) / 2 for a, b, _ in STROKES]))
    top.xaxis.set_minor_formatter(FixedFormatter([name for _, _, name in STROKES]))
    top.tick_params(axis="x", which="minor", length=0, labelsize=9, labelcolor="0.2")
    return top


def mark_nonconverged(ax, crank, converged, step_deg):
    import numpy as np
    bad = crank[np.asarray(converged) == 0]
    if bad.size == 0:
        return None
    for x in bad:
        ax.axvspan(x - step_deg / 2, x + step_deg / 2, color="0.85", lw=0, zorder=0.2)
    return ax.vlines(bad, 0.0, 0.05, transform=ax.get_xaxis_transform(), color=NONCONV_COLOR,
                     lw=1.2, zorder=3,
                     label=f"non-converged step ({bad.size} of {crank.size})")


def legend_below(ax):
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=3, fontsize=8,
              frameon=False)


def log_axis_um(ax):
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter
    ax.set_yscale("log")
    ax.yaxis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
    ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    ax.yaxis.set_minor_locator(LogLocator(base=10, subs=tuple(range(1, 10))))
    ax.yaxis.set_minor_formatter(NullFormatter())


def phi_axis(axis, label):
    from matplotlib.ticker import MultipleLocator
    axis.set_major_locator(MultipleLocator(90))
    axis.set_minor_locator(MultipleLocator(30))
    axis.set_label_text(label)


# ----------------------------------------------------------------------------- figures

def fig_film_vs_crank(plt, d, meta, sel, step_deg):
    import numpy as np
    crank = d["/step/crank_deg"]
    h = d["/film/h_min_m"] * 1e6
    nonpos = int(np.ma.count(np.ma.masked_greater(h, 0.0)))
    lo, mean, hi = node_stats(h)
    fig, ax = plt.subplots(figsize=(10, 5.2), layout="constrained")
    crank_axis(ax)
    node_band(ax, crank, lo, mean, hi, fill=("#86b8e8", 0.55), line="#1f4e9c", mean_lw=1.2,
              min_lw=1.4, max_label=None)
    mark_nonconverged(ax, crank, d["/step/converged"], step_deg)
    if np.ma.count(h):
        k, i = np.unravel_index(np.ma.argmin(h), h.shape)
        hmin = float(h[k, i])
        phi = np.degrees(d["/node/phi_rad"][i])
        row = h[k].compressed()
        if float(row.max() - row.min()) <= UNIFORM_REL * abs(float(row.max())):
            at, at_txt = "uniform in φ", "uniform around the ring"
        else:
            at, at_txt = f"φ = {phi:.0f}°", f"phi {phi:.1f} deg"
        ax.plot(crank[k], hmin, "v", color="#c0272d", ms=8, zorder=4, clip_on=False,
                label=f"cycle minimum {hmin:.3g} µm at {crank[k]:g}°, {at}")
        ylo, yhi = float(np.nanmin(lo)), float(np.nanmax(hi))
        extra = f"cycle minimum {hmin:.4g} µm at crank {crank[k]:g} deg, {at_txt}"
        if nonpos == 0:
            log_axis_um(ax)
            ax.set_ylim(ylo / 1.6, yhi * 1.6)
        else:  # a log axis would hide them: linear, with a zero line
            ax.axhline(0.0, color="k", lw=0.8)
            pad = 0.05 * max(yhi - ylo, 1e-3)
            ax.set_ylim(ylo - pad, yhi + pad)
            extra += f"; {nonpos} values <= 0 (linear axis)"
    else:
        ax.text(0.5, 0.5, "no finite film values", transform=ax.transAxes,
                ha="center", va="center", color="0.4")
        extra = "no finite film values"
    ax.axvline(crank[sel], color="k", ls=":", lw=1.0, zorder=1,
               label=f"film_around_ring crank {crank[sel]:g}°")
    ax.set_ylabel("minimum film thickness h_min (µm)")
    ax.grid(True, which="major", axis="y", color="0.9", lw=0.6)
    legend_below(ax)
    title(ax, "Top-ring minimum film thickness vs crank angle", meta)
    return fig, extra


def fig_film_around_ring(plt, d, meta, sel, requested):
    import numpy as np
    crank = d["/step/crank_deg"]
    phi = np.degrees(d["/node/phi_rad"])
    h = d["/film/h_min_m"][sel] * 1e6
    reg = np.asarray(d["/film/regime"][sel]).astype(int)
    fig, ax = plt.subplots(figsize=(9, 4.8), layout="constrained")
    # Close the ring: phi = 360 deg is node 0 again (only when the grid starts at 0 deg).
    closes = abs(phi[0]) < 1e-9
    px = np.append(phi, 360.0) if closes else phi
    py = np.ma.append(h, h[0]) if closes else h
    ax.plot(px, np.ma.filled(py.astype(float), np.nan), color="0.35", lw=1.2, zorder=2)
    for g, (name, color) in REGIMES.items():
        m = (reg == g) & ~np.ma.getmaskarray(h)
        if m.any():
            ax.scatter(phi[m], np.ma.filled(h[m], np.nan), s=28, color=color, edgecolor="k",
                       lw=0.4, zorder=3, label=f"{g} {name}")
    m = ~np.isin(reg, list(REGIMES)) & ~np.ma.getmaskarray(h)
    if m.any():
        ax.scatter(phi[m], np.ma.filled(h[m], np.nan), s=28, color="white", edgecolor="k",
                   lw=0.6, zorder=3, label="regime not 1–5")
    ax.set_xlim(0, 360)
    phi_axis(ax.xaxis, "ring node angle φ from the thrust side (deg; 180 = anti-thrust)")
    ax.set_ylabel("minimum film thickness h_min (µm)")
    ax.grid(True, color="0.9", lw=0.6)
    c = crank[sel]
    if requested is None:
        why = "crank of the cycle minimum film"
    elif abs(c - requested) < 1e-9:
        why = f"requested {requested:g}°"
    else:
        why = f"nearest step to requested {requested:g}°"
    where = f"crank {c:g}° ({stroke_of(c)}; {why})"
    if np.ma.count(h):
        i = int(np.ma.argmin(h))
        hmin = float(h[i])
        finite = h.compressed()
        if float(finite.max() - finite.min()) <= UNIFORM_REL * abs(float(finite.max())):
            at = "uniform around the ring"
        else:
            ax.plot(phi[i], hmin, "v", color="#c0272d", ms=10, zorder=4, mfc="none", mew=1.5,
                    label=f"ring minimum, φ = {phi[i]:.1f}°")
            at = f"at φ = {phi[i]:.1f}°"
        what = f"min {hmin:.4g} µm {at}, max {float(finite.max()):.4g} µm"
        pad = 0.08 * max(float(finite.max() - finite.min()), 0.05 * abs(float(finite.max())),
                         1e-3)
        ax.set_ylim(max(0.0, float(finite.min()) - pad), float(finite.max()) + pad)
    else:
        what = "no finite film values"
        ax.text(0.5, 0.5, "no finite film values at this step", transform=ax.transAxes,
                ha="center", va="center", color="0.4")
    if not int(d["/step/converged"][sel]):
        what += " — step NOT converged"
    head = f"h_min around the ring at {where}\n{what}"
    extra = f"{where}; {what}".replace("°", " deg").replace("φ = ", "phi ").replace(" — ", "; ")
    if ax.get_legend_handles_labels()[0]:
        ax.legend(title="node regime", loc="upper left", bbox_to_anchor=(1.01, 1.0),
                  fontsize=8, title_fontsize=8)
    title(ax, head, meta)
    return fig, extra


def fig_regime_map(plt, d, meta):
    import numpy as np
    from matplotlib.colors import BoundaryNorm, ListedColormap
    from matplotlib.patches import Patch
    crank = d["/step/crank_deg"]
    phi = np.degrees(d["/node/phi_rad"])
    reg = np.asarray(d["/film/regime"]).astype(int)
    valid = np.isin(reg, list(REGIMES))
    shown = np.ma.masked_array(reg, mask=~valid)
    cmap = ListedColormap([REGIMES[g][1] for g in sorted(REGIMES)])
    cmap.set_bad("white")
    norm = BoundaryNorm(np.arange(0.5, 6.0, 1.0), cmap.N)
    fig, ax = plt.subplots(figsize=(10, 5.2), layout="constrained")
    ax.pcolormesh(edges(crank), edges(phi), shown.T, cmap=cmap, norm=norm, shading="flat",
                  rasterized=True)
    crank_axis(ax)
    for x in (180, 360, 540):
        ax.axvline(x, color="k", lw=0.6, ls="--" if x % 360 else "-", alpha=0.6)
    pe = edges(phi)
    ax.set_ylim(pe[0], pe[-1])
    phi_axis(ax.yaxis, "ring node angle φ from thrust side (deg)")
    total = reg.size
    handles = [Patch(facecolor=REGIMES[g][1], edgecolor="k", lw=0.4,
                     label=f"{g} {REGIMES[g][0]} ({100.0 * np.count_nonzero(reg == g) / total:.1f}%)")
               for g in sorted(REGIMES)]
    bad = int(np.count_nonzero(~valid))
    if bad:
        handles.append(Patch(facecolor="white", edgecolor="k", lw=0.4,
                             label=f"not 1–5 ({100.0 * bad / total:.1f}%)"))
    ax.legend(handles=handles, title="regime (share of step × node)", loc="upper left",
              bbox_to_anchor=(1.01, 1.0), fontsize=8, title_fontsize=8)
    title(ax, "Lubrication regime of the top ring over crank angle and ring angle", meta)
    frac = ", ".join(f"{g}:{100.0 * np.count_nonzero(reg == g) / total:.0f}%"
                     for g in sorted(REGIMES))
    return fig, f"regime shares {frac}" + (f", {bad} cells not 1-5" if bad else "")


def fig_bore_wear_map(plt, d, meta, ring_width_m):
    import numpy as np
    from matplotlib.ticker import LogLocator, NullFormatter
    phi = np.degrees(d["/bore/phi_rad"])
    z_mm = d["/bore/z_m"] * 1e3
    w = d["/bore/wear_m"]
    maxabs = float(np.ma.max(np.ma.abs(w))) if np.ma.count(w) else 0.0
    scale, unit = length_unit(maxabs)
    ws = w * scale
    fig, (ax, axp) = plt.subplots(1, 2, sharey=True, figsize=(10.5, 6.4), layout="constrained",
                                  width_ratios=(4.0, 1.4))
    cmap = plt.get_cmap("magma_r").copy()
    cmap.set_bad("0.75")
    vmin = min(0.0, float(ws.min())) if np.ma.count(ws) else 0.0
    vmax = float(ws.max()) if np.ma.count(ws) else 1.0
    if not vmax > vmin:
        vmax = vmin + 1.0
    pe, ze = edges(phi), edges(z_mm)
    mesh = ax.pcolormesh(pe, ze, ws.T, cmap=cmap, vmin=vmin, vmax=vmax, shading="flat",
                         rasterized=True)
    cb = fig.colorbar(mesh, ax=ax, location="bottom", shrink=0.8, aspect=40, pad=0.01)
    cb.set_label(f"bore wear depth over the last cycle ({unit}, linear)")
    if unit == "m":
        cb.formatter.set_powerlimits((-2, 3))
        cb.update_ticks()
    ax.set_ylim(ze[-1], ze[0])  # z grows downward
    ax.set_xlim(pe[0], pe[-1])
    phi_axis(ax.xaxis, "bore angle φ from the thrust side (deg)")
    ax.set_ylabel("axial position z below the bore top (mm)")
    ax.set_title("wear depth map", fontsize=9)

    # Axial profile: max and mean over the bore angle, log scale (wear is usually
    # concentrated near the reversal points, which a linear map shows as a thin band).
    pmax = np.ma.filled(np.ma.masked_array(np.ma.max(ws, axis=0), dtype=float), np.nan)
    pmean = np.ma.filled(np.ma.masked_array(np.ma.mean(ws, axis=0), dtype=float), np.nan)
    pos = pmax[np.isfinite(pmax) & (pmax > 0)]
    if pos.size:
        axp.set_xscale("log")
        floor = max(float(pos.min()), float(pos.max()) * 1e-4)  # show four decades
        for prof, lab, col, lw in ((pmax, "max over φ", "#c0272d", 1.4),
                                   (pmean, "mean over φ", "#1f4e9c", 1.0)):
            y = np.where(np.isfinite(prof) & (prof > 0), prof, np.nan)
            axp.step(y, z_mm, where="mid", color=col, lw=lw, label=lab)
        axp.set_xlim(floor / 2, float(pos.max()) * 2)
        axp.xaxis.set_major_locator(LogLocator(base=10, numticks=5))
        axp.xaxis.set_minor_formatter(NullFormatter())
        axp.legend(loc="lower right", fontsize=7, frameon=False)
    else:
        axp.text(0.5, 0.5, "no wear\nrecorded", transform=axp.transAxes, ha="center",
                 va="center", color="0.4")
        axp.set_xticks([])
    axp.set_xlabel(f"wear depth ({unit}, log)")
    axp.set_title("axial profile", fontsize=9)
    axp.grid(True, color="0.9", lw=0.6)
    axp.tick_params(labelleft=False)

    rz = d["/step/ring_z_m"]
    if np.ma.count(rz):
        top = float(rz.min()) * 1e3
        bot = float(rz.max()) * 1e3 + (ring_width_m * 1e3 if np.isfinite(ring_width_m) else 0)
        for y, lab, va in ((top, "ring top edge at TDC", "top"),
                           (bot, "ring bottom edge at BDC", "bottom")):
            if not (min(ze[0], ze[-1]) <= y <= max(ze[0], ze[-1])):
                continue  # outside the bore grid
            for a in (ax, axp):
                a.axhline(y, color="#1f4e9c", lw=1.0, ls="--", zorder=3)
            ax.text(pe[0] + 0.01 * (pe[-1] - pe[0]), y + (0.6 if va == "top" else -0.6), lab,
                    color="#1f4e9c", fontsize=8, ha="left", va=va,
                    bbox=dict(facecolor="white", edgecolor="none", alpha=0.75, pad=1.0))
    where = " (no finite values)"
    if np.ma.count(w):
        i, j = np.unravel_index(np.ma.argmax(w), w.shape)
        col = w[:, j].compressed()
        if float(col.max() - col.min()) <= UNIFORM_REL * abs(float(col.max())):
            where = f" at z = {z_mm[j]:.1f} mm (uniform in φ)"
        else:
            where = f" at φ = {phi[i]:.0f}°, z = {z_mm[j]:.1f} mm"
        if maxabs == 0.0:
            where = " (no wear recorded)"
    fig.suptitle(f"Bore wear depth, max {maxabs * scale:.3g} {unit}{where}\n{meta}",
                 fontsize=10)
    return fig, f"max wear {maxabs * scale:.3g} {unit}{where.replace('°', ' deg').replace('φ = ', 'phi ').replace('φ', 'phi')}"


def fig_bore_film_trr(plt, d, meta, step_deg):
    import numpy as np
    crank = d["/step/crank_deg"]
    f = d["/bore/film_at_trr_m"] * 1e6
    lo, mean, hi = node_stats(f)
    fig, ax = plt.subplots(figsize=(10, 5.2), layout="constrained")
    crank_axis(ax)
    node_band(ax, crank, lo, mean, hi, fill=("#f5d76e", 0.6), line="#a05a00", mean_lw=1.3,
              min_lw=1.0, max_label="max over nodes")
    mark_nonconverged(ax, crank, d["/step/converged"], step_deg)
    ax.set_ylabel("bore oil film at top-ring reversal (µm)")
    if np.ma.count(f):
        ax.set_ylim(min(0.0, float(np.nanmin(lo))), float(np.nanmax(hi)) * 1.12 or 1.0)
        extra = (f"film at TRR min {np.nanmin(lo):.3g} / mean {np.nanmean(mean):.3g} / "
                 f"max {np.nanmax(hi):.3g} µm")
    else:
        ax.text(0.5, 0.5, "no finite values", transform=ax.transAxes, ha="center",
                va="center", color="0.4")
        extra = "no finite values"
    ax.grid(True, axis="y", color="0.9", lw=0.6)
    legend_below(ax)
    title(ax, "Bore oil film at top-ring reversal vs crank angle", meta)
    return fig, extra


# ----------------------------------------------------------------------------- main

def select_step(crank, requested, h):
    """Index of the step for film_around_ring."""
    import numpy as np
    if requested is None:
        if np.ma.count(h) == 0:
            return 0
        return int(np.unravel_index(np.ma.argmin(h), h.shape)[0])
    dist = np.abs((crank - requested + 360.0) % 720.0 - 360.0)  # circular, period 720
    return int(np.argmin(dist))


def run(args):
    import numpy as np
    if args.crank_deg is not None and not (0.0 <= args.crank_deg <= 720.0):
        raise PlotError(f"--crank-deg {args.crank_deg:g}: out of range (accepted: 0 to 720 deg)")
    if not (10.0 <= args.dpi <= 1200.0):
        raise PlotError(f"--dpi {args.dpi:g}: out of range (accepted: 10 to 1200)")
    if file_schema(args.result) == thermal_plot.SCHEMA:
        thermal_plot.run(args, PlotError, _text)
        return
    attrs, d = load(args.result)

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    def num(key, default=float("nan")):
        try:
            return float(np.asarray(attrs[key]).reshape(-1)[0])
        except (KeyError, ValueError, TypeError, IndexError):
            return default

    name = _text(attrs.get("config_name", "?"))
    chash = _text(attrs.get("config_hash", "?"))
    version = _text(attrs.get("program_version", "?"))
    cycles = num("cycles_run")
    meta = f"config '{name}'  ·  hash {chash[:16]}  ·  ringguard {version}"
    if np.isfinite(cycles):
        meta += f"  ·  {cycles:g} cycle{'' if cycles == 1 else 's'} run"
    crank = d["/step/crank_deg"]
    step_deg = num("crank_step_deg")
    if not (np.isfinite(step_deg) and step_deg > 0):
        step_deg = float(np.median(np.diff(crank))) if crank.size > 1 else 1.0
    sel = select_step(crank, args.crank_deg, d["/film/h_min_m"])

    try:
        os.makedirs(args.outdir, exist_ok=True)
    except OSError as e:
        raise PlotError(f"{args.outdir}: cannot create output directory: {e.strerror or e}")
    if not os.path.isdir(args.outdir):
        raise PlotError(f"{args.outdir}: not a directory")

    plt.rcParams.update({"font.size": 9, "axes.titlesize": 10, "savefig.dpi": args.dpi})
    builders = {
        "film_vs_crank": lambda: fig_film_vs_crank(plt, d, meta, sel, step_deg),
        "film_around_ring": lambda: fig_film_around_ring(plt, d, meta, sel, args.crank_deg),
        "regime_map": lambda: fig_regime_map(plt, d, meta),
        "bore_wear_map": lambda: fig_bore_wear_map(plt, d, meta, num("ring_axial_width_m")),
        "bore_film_trr": lambda: fig_bore_film_trr(plt, d, meta, step_deg),
    }
    for key in FIGURES:
        fig, extra = builders[key]()
        out = os.path.join(args.outdir, f"{key}.{args.format}")
        try:
            fig.savefig(out, dpi=args.dpi, bbox_inches="tight", pad_inches=0.1)
        except OSError as e:
            raise PlotError(f"{out}: cannot write: {e.strerror or e}")
        finally:
            plt.close(fig)
        print(f"wrote {out}: {extra}", flush=True)


def main(argv=None):
    return plot_cli.main(PROG, parse_args, run, argv, lambda args: args.result)


if __name__ == "__main__":
    sys.exit(main())
