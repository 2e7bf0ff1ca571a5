"""Every figure: the paper's from the runs of several designs, the study's and the sweeps'
(matplotlib, no pyplot: every figure is a `matplotlib.figure.Figure` drawn with the Agg
canvas, so nothing needs a display). Scenes are `isph.scene.Scene` objects.

- `plot_setups`: Fig. 1, the set-up of each design drawn from its scene (solids, porous
  zone, still water, paddle, gauges, probes, the overtopping line).
- `plot_field`: Figs. 2–10, particles coloured by |u| (m/s), p/(ρ0 g) (m) or ν_T/ν_0, at
  (a) wave interaction and (b) overtopping; the colour limits come from `colour_limits`
  over all designs and both instants, so that the figures of different designs compare.
- `plot_overtopping`: Fig. 11, the cumulative overtopping of every design with the
  increases over the baseline (ISPH with its 95 % interval, paper, Liu et al.), the
  per-wave volumes with the range of the repeats, and the increases' intervals as bands.
- `plot_gauges`, `plot_probes`: the gauge (η) and pressure-probe records.
- `pareto_figure`: the speed–accuracy study's errors against their cost, with the Pareto
  fronts (`isph.analysis.study`).
- `sweep_figure`: a parametric sweep's volumes against its first parameter, beside the
  compared design's and EurOtop's (`isph.analysis.sweep`).

Instants (`pick_instants`): within one wave (`choose_wave`: the wave period of the
analysis window with the largest overtopping volume summed over the designs), (b) is the
snapshot of the largest overtopping rate (the rate averaged over one snapshot interval
centred on the snapshot) and (a) the snapshot of the highest water level at the structure
(the largest z of fluid particles within 2 Δx of where the structure meets the still-water
line) in the half period before (b). A design that does not overtop in that wave gets (a)
at its highest water level at the structure and (b) a quarter period later.
"""

import math

import numpy as np
from matplotlib import colormaps
from matplotlib.cm import ScalarMappable
from matplotlib.colors import Normalize
from matplotlib.figure import Figure
from matplotlib.patches import Polygon, Rectangle

from ..particles import FLUID, LEFT_DOMAIN

QUANTITIES = {
    "velocity": {"label": "|u| (m/s)", "cmap": "viridis", "title": "velocity magnitude"},
    "pressure": {"label": "p/(ρ₀g) (m)", "cmap": "RdYlBu_r", "title": "pressure"},
    "turbulence": {"label": r"$\nu_T/\nu_0$", "cmap": "magma", "title": "eddy viscosity"},
}
PANELS = (("interaction", "(a) wave interaction"), ("overtopping", "(b) overtopping"))
SOLID_COLOUR, POROUS_COLOUR, WATER_COLOUR = "0.55", "#c8a165", "#cfe3f5"


def design_colours(names):
    """A fixed colour per design (tab10 in config order)."""
    cmap = colormaps["tab10"]
    return {name: cmap(i % 10) for i, name in enumerate(names)}


def save(fig, png_path, dpi=150):
    """Save ``fig`` as PNG at ``png_path`` and as PDF beside it (same stem)."""
    png_path = str(png_path)
    fig.savefig(png_path, dpi=dpi)
    fig.savefig(png_path[: -len(".png")] + ".pdf" if png_path.endswith(".png")
                else png_path + ".pdf")


# --- geometry ---------------------------------------------------------------------------

def still_water_crossing(scene, level=0.0):
    """The seaward-most x (m) at which a solid or porous polygon meets the still-water
    level z = ``level`` (where waves meet the structure), landward of the paddle; the
    overtopping line's x when no polygon crosses it."""
    x_paddle = scene.paddle.x if scene.paddle else scene.domain["xmin"]
    xs = []
    for pts in scene.solids + scene.porous_polygons:
        for (x0, z0), (x1, z1) in zip(pts, pts[1:] + pts[:1]):
            if (z0 - level) * (z1 - level) <= 0 and z0 != z1:
                x = x0 + (level - z0) * (x1 - x0) / (z1 - z0)
                if x > x_paddle:
                    xs.append(x)
    if xs:
        return float(min(xs))
    return float(scene.overtopping.x if scene.overtopping else scene.domain["xmax"])


def draw_geometry(ax, scene, gauges=True, probes=True, labels=False):
    """Draw a scene's (`isph.scene.Scene`) set-up on ``ax``: initial water, solids, porous
    zones, the still-water line, the paddle, gauges, probes and the overtopping line."""
    for x0, z0, x1, z1 in scene.fluid_regions:
        ax.add_patch(Rectangle((x0, z0), x1 - x0, z1 - z0, color=WATER_COLOUR, lw=0, zorder=0))
    for poly in scene.solids:
        ax.add_patch(Polygon(poly, closed=True, fc=SOLID_COLOUR, ec="0.25", lw=0.6, zorder=2))
    for poly in scene.porous_polygons:
        ax.add_patch(Polygon(poly, closed=True, fc=POROUS_COLOUR, ec="0.35", hatch="xx",
                             lw=0.6, alpha=0.8, zorder=2,
                             label="porous layer" if labels else None))
    dom = scene.domain
    paddle = scene.paddle
    x_start = paddle.x if paddle else dom["xmin"]
    ax.plot([x_start, still_water_crossing(scene)], [0.0, 0.0], color="tab:blue", lw=1.0,
            zorder=3, label="still water" if labels else None)
    if paddle:
        ax.plot([paddle.x, paddle.x], [-paddle.depth, 3.0 * paddle.height], color="k",
                lw=2.5, zorder=4, label="paddle" if labels else None)
    if gauges:
        for i, g in enumerate(scene.gauges):
            ax.axvline(g.x, color="tab:green", ls=":", lw=0.9, zorder=3,
                       label="wave gauges" if labels and i == 0 else None)
    if probes and scene.probes:
        ax.plot([p.x for p in scene.probes], [p.z for p in scene.probes], "o", ms=3,
                color="k", zorder=5, label="pressure probes" if labels else None)
    ot = scene.overtopping
    if ot:
        ax.plot([ot.x, ot.x], [ot.z_min, dom["zmax"]], color="tab:red", lw=1.5, zorder=5,
                label="overtopping line" if labels else None)


def plot_setups(scenes, window):
    """Fig. 1: one row per design (``scenes``: {name: Scene}), the whole flume on the
    left and the structure (``window``: {xmin, xmax, zmin, zmax}, m) on the right."""
    n = len(scenes)
    fig = Figure(figsize=(11, 1.9 * n + 0.8), layout="constrained")
    axes = np.atleast_2d(fig.subplots(n, 2, gridspec_kw={"width_ratios": [2.2, 1]}))
    for row, (name, sc) in enumerate(scenes.items()):
        dom = sc.domain
        full, zoom = axes[row]
        draw_geometry(full, sc, probes=False, labels=row == 0)
        full.set_xlim(dom["xmin"], dom["xmax"])
        full.set_ylim(dom["zmin"], dom["zmax"])
        full.set_ylabel("z (m)")
        full.set_title(f"{name}: flume", loc="left", fontsize=10)
        draw_geometry(zoom, sc, gauges=False)
        zoom.set_xlim(window["xmin"], window["xmax"])
        zoom.set_ylim(window["zmin"], window["zmax"])
        zoom.set_aspect("equal")
        zoom.set_title(f"{name}: structure", loc="left", fontsize=10)
    axes[-1, 0].set_xlabel("x (m)")
    axes[-1, 1].set_xlabel("x (m)")
    fig.legend(*axes[0, 0].get_legend_handles_labels(), loc="outside lower center",
               ncol=6, fontsize=8, frameon=False)
    return fig


# --- particle fields --------------------------------------------------------------------

def snapshot(particles, t):
    """The snapshot of ``particles`` (a particles.nc dataset) nearest to time ``t`` (s) as
    a dict of numpy arrays (x, z, u, w, p, nu_t, status, kind) and its time."""
    snap = particles[["x", "z", "u", "w", "p", "nu_t", "status"]].sel(time=t, method="nearest")
    out = {k: np.asarray(snap[k].values) for k in ("x", "z", "u", "w", "p", "nu_t", "status")}
    out["kind"] = np.asarray(particles["kind"].values)
    out["time"] = float(snap["time"].values)
    return out


def fluid_mask(snap):
    """Fluid particles still simulated in a snapshot: active ones and those that have
    overtopped but not yet landed (NaN positions mark particles no longer simulated)."""
    return (snap["kind"] == FLUID) & (snap["status"] != LEFT_DOMAIN) & np.isfinite(snap["x"])


def field_values(snap, quantity, rho0, g, nu0):
    """The plotted quantity of the snapshot's fluid particles: |u| (m/s), p/(ρ0 g) (m) or
    ν_T/ν_0 (ν_T/0 = 0 when ν_0 = 0)."""
    m = fluid_mask(snap)
    if quantity == "velocity":
        return np.hypot(snap["u"][m], snap["w"][m])
    if quantity == "pressure":
        return snap["p"][m] / (rho0 * abs(g))
    if quantity == "turbulence":
        return snap["nu_t"][m] / nu0 if nu0 > 0 else np.zeros(int(m.sum()))
    raise ValueError(f"unknown quantity '{quantity}' (one of {', '.join(QUANTITIES)})")


def _nice_ceiling(x):
    """x rounded up to two significant digits."""
    if x <= 0 or not np.isfinite(x):
        return 0.0
    scale = 10.0 ** (math.floor(math.log10(x)) - 1)
    return math.ceil(x / scale - 1e-9) * scale


def colour_limits(values, quantity):
    """Shared colour limits (lo, hi) of ``quantity`` over a list of value arrays (one per
    design and instant): hi is the median over the arrays of their 99th percentiles,
    rounded up to two digits; lo is 0, or for the pressure the median 1st percentile where
    that is negative; (0, 1) when everything is zero. The median keeps one noisy panel
    from washing out the others; values beyond the limits take the end colours (the
    colour bar shows arrows then)."""
    arrays = [np.asarray(v, float) for v in values if np.size(v)]
    arrays = [a[np.isfinite(a)] for a in arrays]
    arrays = [a for a in arrays if a.size]
    if not arrays:
        return 0.0, 1.0
    hi = _nice_ceiling(float(np.median([np.percentile(a, 99) for a in arrays])))
    lo = 0.0
    if quantity == "pressure":
        low = float(np.median([np.percentile(a, 1) for a in arrays]))
        lo = 0.0 - _nice_ceiling(-min(0.0, low))
    if hi <= lo:
        hi = lo + 1.0
    return float(lo), float(hi)


def colourbar_extend(values, limits):
    """'neither', 'min', 'max' or 'both': which ends of the colour bar values pass."""
    finite = [np.asarray(v)[np.isfinite(v)] for v in values if np.size(v)]
    finite = [v for v in finite if v.size]
    below = any(v.min() < limits[0] for v in finite)
    above = any(v.max() > limits[1] for v in finite)
    return {(False, False): "neither", (True, False): "min", (False, True): "max",
            (True, True): "both"}[(below, above)]


def structure_level(particles, scene, times):
    """Highest z (m) of fluid particles within 2 Δx of `still_water_crossing` at each
    of ``times`` (snapshot times, s); NaN where there is none."""
    x_c, dx = still_water_crossing(scene), scene.dx
    sub = particles[["x", "z", "status"]].sel(time=list(times)).load()
    fluid = np.asarray(particles["kind"].values) == FLUID
    x, z, st = sub["x"].values, sub["z"].values, sub["status"].values
    near = ((np.abs(x - x_c) <= 2.0 * dx) & (st != LEFT_DOMAIN) & fluid[None, :]
            & np.isfinite(z))
    level = np.where(near, z, -np.inf).max(axis=1)
    return np.where(np.isfinite(level), level, np.nan)


def snapshot_rates(t, volume, snap_times):
    """Overtopping rate (m²/s) at each snapshot time, averaged over one snapshot interval
    centred on it, from the cumulative volume record (t in s, volume in m²)."""
    snap_times = np.asarray(snap_times, float)
    step = np.median(np.diff(snap_times)) if len(snap_times) > 1 else 1.0
    v_hi = np.interp(snap_times + 0.5 * step, t, volume)
    v_lo = np.interp(snap_times - 0.5 * step, t, volume)
    return (v_hi - v_lo) / step


def choose_wave(waves, window):
    """(t0, t1), s: the wave period of the window with the largest volume summed over the
    designs (``waves``: the per-wave table of `overtopping.analyse`); the last wave when
    none overtops; the whole window when it holds no whole period."""
    if "repeat" in waves:  # the field figures show repeat 0
        waves = waves[waves["repeat"] == 0]
    if window.n_waves < 1 or waves.empty:
        return window.start, window.end
    total = waves.groupby("wave")["volume_m2"].sum()
    k = int(total.idxmax()) if total.max() > 0 else int(total.index.max())
    row = waves[waves["wave"] == k].iloc[0]
    return float(row["t_start_s"]), float(row["t_end_s"])


def pick_instants(particles, t, volume, scene, wave):
    """{"interaction": s, "overtopping": s, "overtopped": bool}: the two snapshot times of
    the field figures for one design within ``wave`` = (t0, t1) (module docstring).
    ``t``, ``volume``: the design's cumulative overtopping record (s, m²)."""
    period = scene.paddle.period if scene.paddle else wave[1] - wave[0]
    snaps = np.asarray(particles["time"].values, float)
    inside = snaps[(snaps >= wave[0] - 1e-9) & (snaps <= wave[1] + 1e-9)]
    if len(inside) == 0:
        inside = snaps[[int(np.argmin(np.abs(snaps - 0.5 * (wave[0] + wave[1]))))]]
    rates = snapshot_rates(t, volume, inside)
    if rates.max() > 0:
        t_b = float(inside[int(np.argmax(rates))])
        before = snaps[(snaps >= t_b - 0.5 * period - 1e-9) & (snaps < t_b - 1e-9)]
        if len(before) == 0:
            return {"interaction": t_b, "overtopping": t_b, "overtopped": True}
        level = structure_level(particles, scene, before)
        t_a = float(before[int(np.nanargmax(level))]) if np.isfinite(level).any() else float(before[0])
        return {"interaction": t_a, "overtopping": t_b, "overtopped": True}
    level = structure_level(particles, scene, inside)
    t_a = float(inside[int(np.nanargmax(level))]) if np.isfinite(level).any() else float(inside[0])
    t_b = float(snaps[int(np.argmin(np.abs(snaps - (t_a + 0.25 * period))))])
    return {"interaction": t_a, "overtopping": t_b, "overtopped": False}


def plot_field(snaps, quantity, limits, scene, window, title):
    """Figs. 2–10: one panel per entry of ``snaps`` ({"interaction": snap, "overtopping":
    snap}, from `snapshot`), fluid particles coloured by ``quantity`` within ``limits``,
    walls grey, the porous zone outlined and the overtopping line in red."""
    spec = QUANTITIES[quantity]
    width_m = window["xmax"] - window["xmin"]
    height_m = window["zmax"] - window["zmin"]
    panel_w = 6.4
    panel_h = panel_w * height_m / width_m
    fig = Figure(figsize=(panel_w + 1.4, len(snaps) * (panel_h + 0.45) + 0.5),
                 layout="constrained")
    axes = np.atleast_1d(fig.subplots(len(snaps), 1, sharex=True))
    points_per_m = panel_w * 72.0 / width_m
    size = (scene.dx * points_per_m) ** 2
    norm = Normalize(*limits)
    cmap = colormaps[spec["cmap"]]
    shown = []
    for ax, (key, panel_title) in zip(axes, [p for p in PANELS if p[0] in snaps]):
        snap = snaps[key]
        m = fluid_mask(snap)
        shown.append(field_values(snap, quantity, scene.rho0, scene.gravity, scene.nu))
        solid = (snap["kind"] != FLUID) & np.isfinite(snap["x"])
        for poly in scene.solids:  # the bodies, whose wall particles are a rim
            ax.add_patch(Polygon(poly, closed=True, fc="0.6", ec="none", zorder=0))
        ax.scatter(snap["x"][solid], snap["z"][solid], s=size, c="0.6", marker="s", lw=0,
                   rasterized=True)
        ax.scatter(snap["x"][m], snap["z"][m], s=size, c=shown[-1], cmap=cmap, norm=norm,
                   lw=0, rasterized=True)
        for poly in scene.porous_polygons:
            ax.add_patch(Polygon(poly, closed=True, fill=False, ec="k", ls="--", lw=0.8))
        ot = scene.overtopping
        if ot:
            ax.plot([ot.x, ot.x], [ot.z_min, window["zmax"]], color="tab:red", lw=1.0)
        ax.set_xlim(window["xmin"], window["xmax"])
        ax.set_ylim(window["zmin"], window["zmax"])
        ax.set_aspect("equal")
        ax.set_ylabel("z (m)")
        ax.set_title(f"{panel_title}, t = {snap['time']:.2f} s", loc="left", fontsize=10)
    axes[-1].set_xlabel("x (m)")
    fig.colorbar(ScalarMappable(norm=norm, cmap=cmap), ax=list(axes), label=spec["label"],
                 shrink=0.9, extend=colourbar_extend(shown, limits))
    fig.suptitle(title, fontsize=11)
    return fig


# --- time series ------------------------------------------------------------------------

def _pct(x):
    return "–" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:+.0f} %"


def _interval_text(r, column, low, high):
    from .overtopping import format_interval

    if low in r and high in r:
        return format_interval(r[column], r[low], r[high], "pct")
    return _pct(r[column])


def repeat_range(waves):
    """Per wave of one design's per-wave table (columns ``wave``, ``volume_m2``): the mean
    volume over the repeats and how far the smallest lies below it and the largest above
    it (m³/m, Series by wave), never negative: where the repeats agree to the bit (the
    same particles crossed), their mean can differ from them by a rounding, which a bar
    cannot draw."""
    per = waves.groupby("wave")["volume_m2"]
    mean = per.mean()
    return mean, (mean - per.min()).clip(lower=0.0), (per.max() - mean).clip(lower=0.0)


def plot_overtopping(records, summary, waves, window, baseline):
    """Fig. 11: (a) cumulative overtopping volume (m³/m) of every design (``records``:
    {name: (t, V)}, repeat 0) with the analysis window shaded and, per design, its increase
    over the baseline with its 95 % interval beside the paper's and Liu et al.'s; (b) the
    per-wave volumes, the mean over repeats with the range of the repeats as bars; (c) each
    design's increase with its 95 % interval as a band and the two references as
    markers."""
    names = list(records)
    colours = design_colours(names)
    rows = summary.set_index("design")
    n_rep = int(waves["repeat"].max()) + 1 if "repeat" in waves and len(waves) else 1
    fig = Figure(figsize=(8.5, 8.5), layout="constrained")
    ax, bx, cx = fig.subplots(3, 1, gridspec_kw={"height_ratios": [3, 2, 1.6]})
    ax.axvspan(window.start, window.end, color="0.92", zorder=0, label="analysis window")
    for name in names:
        t, v = records[name]
        r = rows.loc[name]
        if name == baseline:
            note = "baseline"
        else:
            rise = _interval_text(r, "increase_pct", "increase_ci_low_pct",
                                  "increase_ci_high_pct")
            note = (f"ISPH {rise}, paper {_pct(r['paper_increase_pct'])}, "
                    f"Liu et al. {_pct(r['liu_increase_pct'])}")
        ax.plot(t, v, color=colours[name], lw=1.6, label=f"{name}: {note}")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("overtopping volume (m³/m)")
    ax.set_title("(a) cumulative overtopping (repeat 0)", loc="left", fontsize=10)
    ax.legend(fontsize=8, loc="upper left",
              title="increase over the baseline [95 % interval]", title_fontsize=8)
    ax.margins(x=0.02)
    ax.set_ylim(bottom=0.0)
    width = 0.8 / max(1, len(names))
    for i, name in enumerate(names):
        mean, below, above = repeat_range(waves[waves["design"] == name])
        pos = mean.index.values + (i - (len(names) - 1) / 2) * width
        bars = {"yerr": np.vstack([below, above]), "capsize": 2,
                "error_kw": {"lw": 0.8}} if n_rep > 1 else {}
        bx.bar(pos, mean.values, width=width, color=colours[name], label=name, **bars)
    bx.set_xlabel(f"wave in the window (T = {window.period:g} s)")
    bx.set_ylabel("volume per wave (m³/m)")
    spread = f"mean of {n_rep} repeats, bars: their range" if n_rep > 1 else "one run"
    bx.set_title(f"(b) per-wave volumes ({spread})", loc="left", fontsize=10)
    bx.set_ylim(bottom=0.0)
    if window.n_waves:
        bx.set_xticks(range(1, window.n_waves + 1))
    bx.legend(fontsize=8)
    others = [n for n in names if n != baseline]
    for j, name in enumerate(others):
        r = rows.loc[name]
        low, high = r.get("increase_ci_low_pct", math.nan), r.get("increase_ci_high_pct",
                                                                   math.nan)
        if not (math.isnan(low) or math.isnan(high)):
            cx.fill_betweenx([j - 0.3, j + 0.3], low, high, color=colours[name], alpha=0.35,
                             lw=0)
        cx.plot([r["increase_pct"]] * 2, [j - 0.3, j + 0.3], color=colours[name], lw=2)
        for key, marker, label in (("paper_increase_pct", "v", "paper (ISPH)"),
                                   ("liu_increase_pct", "^", "Liu et al. (RANS)")):
            if not math.isnan(r[key]):
                cx.plot(r[key], j, marker, color="k", ms=6,
                        label=label if j == 0 else None)
    cx.set_yticks(range(len(others)), others)
    cx.set_ylim(-0.6, len(others) - 0.4)
    cx.axvline(0.0, color="0.6", lw=0.8)
    cx.set_xlabel(f"increase over {baseline} (%)")
    cx.set_title(f"(c) increase: ISPH (line) and its 95 % interval over "
                 f"{n_rep * window.n_waves} waves (band)", loc="left", fontsize=10)
    if others:
        cx.legend(fontsize=8, loc="lower right")
    return fig


def plot_gauges(gauges):
    """Free-surface elevation η (m) at each gauge (rows) for every design (``gauges``:
    {name: gauges.nc dataset}); rows follow the first design's gauges."""
    names = list(gauges)
    colours = design_colours(names)
    first = gauges[names[0]]
    n = max(1, first.sizes.get("gauge", 0))
    fig = Figure(figsize=(8.5, 1.6 * n + 0.8), layout="constrained")
    axes = np.atleast_1d(fig.subplots(n, 1, sharex=True))
    for i, ax in enumerate(axes):
        for name in names:
            ds = gauges[name]
            if ds.sizes.get("gauge", 0) > i:
                ax.plot(ds["time"].values, ds["eta"].isel(gauge=i).values, lw=1.0,
                        color=colours[name], label=name)
        if first.sizes.get("gauge", 0) > i:
            ax.set_title(f"{first['gauge_name'].values[i]} (x = {float(first['gauge_x'][i]):g} m)",
                         loc="left", fontsize=9)
        ax.set_ylabel("η (m)")
    axes[0].legend(fontsize=8, ncol=len(names))
    axes[-1].set_xlabel("t (s)")
    return fig


def plot_probes(gauges, rho0, g):
    """Pressure head p/(ρ0 g) (m) at each probe (rows, by index) for every design; each
    design's probe name is in the legend. ``rho0``: kg/m³; ``g``: m/s² (its sign is not
    used)."""
    names = list(gauges)
    colours = design_colours(names)
    n = max([1] + [ds.sizes.get("probe", 0) for ds in gauges.values()])
    fig = Figure(figsize=(8.5, 1.6 * n + 0.8), layout="constrained")
    axes = np.atleast_1d(fig.subplots(n, 1, sharex=True))
    for i, ax in enumerate(axes):
        for name in names:
            ds = gauges[name]
            if ds.sizes.get("probe", 0) > i:
                label = f"{name}: {ds['probe_name'].values[i]}"
                ax.plot(ds["time"].values, ds["p"].isel(probe=i).values / (rho0 * abs(g)),
                        lw=1.0, color=colours[name], label=label)
        ax.set_ylabel("p/(ρ₀g) (m)")
        ax.legend(fontsize=7, ncol=len(names), loc="upper left")
    axes[-1].set_xlabel("t (s)")
    return fig


def plot_incident_wave(gauges, scenes, reports):
    """The incident wave against Fenton's: for each design, the record of its ``level``
    gauge over the whole periods before the structure's reflection is back (``reports``:
    {name: row of `wave_report.report`}) folded onto one period, with its first harmonic's
    phase put at Fenton's crest, over Fenton's and linear theory's profiles. ``gauges``:
    {name: gauges.nc dataset}; ``scenes``: {name: Scene}."""
    from . import wave_report, waves

    names = list(gauges)
    colours = design_colours(names)
    fig = Figure(figsize=(8.5, 4.2), layout="constrained")
    ax = fig.subplots()
    pad, g = scenes[names[0]].paddle, abs(scenes[names[0]].gravity)
    H, T, d = pad.height, pad.period, pad.depth
    ref, lin = waves.fenton(H, T, d, g), waves.linear(H, T, d, g)
    phase = np.linspace(-math.pi, math.pi, 361)
    ax.plot(phase / (2 * math.pi), ref.eta(phase), color="k", lw=2.0,
            label=f"Fenton: H = {H:g} m, crest {ref.crest:+.3f} m, L = {ref.length:.3f} m")
    ax.plot(phase / (2 * math.pi), lin.eta(phase), color="k", lw=1.0, ls="--",
            label=f"linear: crest {lin.crest:+.3f} m, L = {lin.length:.3f} m")
    for name in names:
        r = reports[name]
        lv = wave_report.level_gauge(scenes[name])
        if lv is None or not np.isfinite(r["incident_window_start_s"]):
            continue
        ds = gauges[name]
        t = ds["time"].values
        m = (t >= r["incident_window_start_s"] - 1e-9) & (t < r["incident_window_end_s"] - 1e-9)
        eta = ds["eta"].isel(gauge=lv).values[m] - scenes[name].still_water_level
        ph, mean = waves.phase_average(t[m], eta, T)
        a1 = np.nansum(np.nan_to_num(mean) * np.exp(-1j * ph))  # crest of the 1st harmonic
        shifted = np.mod(ph + np.angle(a1) + math.pi, 2 * math.pi) - math.pi
        order = np.argsort(shifted)
        ax.plot(shifted[order] / (2 * math.pi), mean[order], color=colours[name], lw=1.3,
                marker=".", ms=3,
                label=(f"{name} at {r['level_gauge']}, {r['incident_window_start_s']:.1f}–"
                       f"{r['incident_window_end_s']:.1f} s: crest {r['gauge_crest_m']:+.3f} m,"
                       f" H {r['gauge_height_m']:.3f} m"))
    ax.axhline(0.0, color="0.6", lw=0.6)
    ax.set_xlabel("phase (kx − ωt)/2π, crest of the first harmonic at 0")
    ax.set_ylabel("η (m)")
    ax.set_title("Incident wave before the reflection returns, against Fenton's wave",
                 loc="left", fontsize=10)
    ax.legend(fontsize=7, loc="lower left")
    return fig


# --- the study and the sweeps -----------------------------------------------------------

def pareto_figure(table, baseline, title="Speed and accuracy"):
    """The speed–accuracy study's figure (``table`` from `isph.analysis.study.speed_accuracy`):
    (a) |volume error| (%) of each case and design against the CPU time of its run (s),
    (b) |increase error| (pp) of each case against the CPU time of all its designs (s);
    the Pareto fronts drawn as steps, the cases labelled."""
    from .study import COST, case_costs, pareto_front

    designs = list(dict.fromkeys(table["design"]))
    colours = design_colours(designs)
    markers = {"resolution": "o", "time_step": "s", "tolerance": "^"}
    fig = Figure(figsize=(11, 4.6), layout="constrained")
    ax_v, ax_i = fig.subplots(1, 2)

    def draw(ax, t, e, names, series, colour, label):
        t, e = np.asarray(t, float), np.abs(np.asarray(e, float))
        ok = np.isfinite(t) & np.isfinite(e)
        for s, m in markers.items():
            sel = ok & (np.asarray(series) == s)
            ax.scatter(t[sel], e[sel], marker=m, color=colour, s=36, zorder=3)
        for ti, ei, n in zip(t[ok], e[ok], np.asarray(names)[ok]):
            ax.annotate(n, (ti, ei), textcoords="offset points", xytext=(4, 4), fontsize=7)
        front = pareto_front(t, e)
        if front.any():
            order = np.argsort(t[front])
            ax.step(t[front][order], e[front][order], where="post", color=colour, lw=1.2,
                    label=f"{label}: Pareto front")
        return int(ok.sum())

    n_v = 0
    for d in designs:
        g = table[table["design"] == d]
        n_v += draw(ax_v, g[COST], g["volume_error_pct"], g["case"], g["series"],
                    colours[d], d)
    per_case = case_costs(table, baseline)
    n_i = draw(ax_i, per_case[COST], per_case["increase_error_pp"], per_case["case"],
               per_case["series"], "0.2", "increase")
    for s, m in markers.items():
        ax_v.scatter([], [], marker=m, color="0.5", label=s.replace("_", " "))
    for ax, n, ylabel, head in (
            (ax_v, n_v, "|volume error| (%)", "(a) overtopping volume, per design"),
            (ax_i, n_i, "|increase error| (percentage points)",
             f"(b) increase over {baseline}, per case")):
        ax.set_xlabel("CPU time of the run (s)")
        ax.set_ylabel(ylabel)
        ax.set_title(head, fontsize=10)
        ax.grid(True, alpha=0.3)
        if n:
            ax.set_xscale("log")
            ax.legend(fontsize=7)
        else:
            ax.text(0.5, 0.5, "no finite error: no reference value\n(no overtopping, or "
                    "see convergence.csv)", ha="center", va="center", transform=ax.transAxes)
    ax_i.set_xlabel("CPU time of all designs of the case (s)")
    fig.suptitle(f"{title}: error against the converged value vs. cost", fontsize=11)
    return fig


def sweep_figure(table, keys, eurotop_curve=None, title="Sweep"):
    """A parametric sweep's figure (``table`` from `isph.analysis.sweep.sweep_table`, its
    parameter ``keys`` in config order): the overtopping volume (m³/m) of every point
    against the first parameter, with its 95 % interval; one line per combination of the
    other parameters; the compared design's volume dashed; EurOtop's estimate (its q times
    the window length) as a thin line over ``eurotop_curve`` = (x values, volumes m³/m)
    where given, else at the points."""
    from .sweep import LENGTH_KEYS, value_label

    fig = Figure(figsize=(7.0, 4.5), layout="constrained")
    ax = fig.subplots()
    x_key = keys[0]
    others = keys[1:]
    groups = table.groupby(others) if others else [((), table)]
    for i, (label, g) in enumerate(groups):
        g = g.sort_values(x_key)
        colour = f"C{i % 10}"
        x = g[x_key].to_numpy(float)
        v = g["overtopping_volume_m2"].to_numpy(float)
        lo = v - g["volume_ci_low_m2"].to_numpy(float)
        hi = g["volume_ci_high_m2"].to_numpy(float) - v
        err = np.vstack([np.nan_to_num(lo), np.nan_to_num(hi)])
        tag = ", ".join(f"{k}={value_label(val)}" for k, val in
                        zip(others, label if isinstance(label, tuple) else (label,)))
        ax.errorbar(x, v, yerr=err, color=colour, marker="o", capsize=3,
                    label=f"{g['design'].iloc[0]} (ISPH){', ' + tag if tag else ''}")
        compared = g["compare_with"].str.split("@").str[0].iloc[0]
        ax.plot(x, g["compare_volume_m2"].to_numpy(float), color=colour, ls="--",
                marker="s", ms=4, label=f"{compared} (compared, ISPH)")
        window = (g["window_end_s"] - g["window_start_s"]).to_numpy(float)
        if eurotop_curve is None or others:
            ax.plot(x, g["eurotop_q_m2_s"].to_numpy(float) * window, color=colour, lw=0.8,
                    ls=":", label="EurOtop (q × window)")
    if eurotop_curve is not None and not others:
        ax.plot(*eurotop_curve, color="k", lw=0.8, ls=":", label="EurOtop (q × window)")
    ax.set_xlabel(f"{x_key} (m)" if x_key.split(".")[-1] in LENGTH_KEYS else x_key)
    ax.set_ylabel("overtopping volume over the window (m³/m)")
    ax.set_ylim(bottom=0.0)
    ax.set_title(title, loc="left", fontsize=10)
    ax.legend(fontsize=8)
    return fig
