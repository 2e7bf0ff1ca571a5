"""Speed–accuracy study: the same designs over a resolution series, time-step factors and
pressure-solver tolerances, what each run costs and how far its answer is from the
converged one (plain numpy/pandas/xarray, no Snakemake; its figure is
`isph.analysis.figures.pareto_figure`).

Cases (`plan`). Every case is the selected preset's scene of each design with a few keys
replaced:

- resolution series ``dx<Δx>`` (e.g. ``dx0.02``): ``dx`` = Δx (m), everything else the
  preset's; at least three spacings;
- time-step series ``dt<f>`` (e.g. ``dt0.5``): at the coarsest spacing, the time-step factor
  f multiplies the scene's ``time_step.cfl``, ``time_step.force_factor`` and
  ``time_step.dt_max`` together (f < 1: smaller steps); f = 1 is the coarsest resolution
  case, which every series shares;
- tolerance series ``tol<ε>`` (e.g. ``tol1e-04``): at the coarsest spacing,
  ``pressure_solver.tolerance`` = ε; the scene's own tolerance is again the coarsest
  resolution case.

Window. The overtopping volume of every case and design is taken over one window, the same
for all of them (`isph.analysis.overtopping.records_window` over all runs together): from
half a wave period before the first overtopping among all cases and designs, over the whole
wave periods that fit in every record. The same waves are counted in every case, so the
cases differ only by what the numerics do to them.

Convergence (`convergence_row`). From the three finest spacings of the resolution series,
for each design's volume and each non-baseline design's increase over the baseline: the
observed order p, the Richardson-extrapolated value φ_ext and Roache's fine-grid GCI
(F_s = 1.25) with `isph.analysis.convergence`. A series that does not converge
monotonically (oscillatory or divergent, or two spacings giving the same value) has no
order, extrapolation or GCI: those are NaN, with a note, and the errors of that quantity
are measured against the finest case instead of the extrapolated value (column
``reference``). A monotonic series whose observed order lies outside `ORDER_RANGE`
(0.5–3; the discretisation is nominally of order 1–2) gets a note that its GCI is rough.

Errors. ``volume_error_pct`` = 100 (V − V_ref)/V_ref of each case and design;
``increase_error_pp`` = I − I_ref in percentage points of the increase I (V/V_base − 1)
·100 %. The Pareto front (`pareto_front`) are the cases that no other case beats in both
wall time and |error|.
"""

import math
from dataclasses import asdict, dataclass

import numpy as np
import pandas as pd

from . import convergence, markdown, overtopping, uncertainty

SERIES = ("resolution", "time_step", "tolerance")

TABLE_COLUMNS = (
    "case", "series", "design", "dx_m", "time_step_factor", "tolerance",
    "cpu_time_s", "wall_time_s", "solver_wall_time_s", "max_rss_mb", "n_steps", "particles",
    "overtopping_volume_m2", "volume_error_pct", "increase_pct", "increase_error_pp",
    "on_volume_front", "on_increase_front", "window_start_s", "window_end_s", "n_waves",
)

CONVERGENCE_COLUMNS = (
    "quantity", "design", "dx_fine_m", "dx_medium_m", "dx_coarse_m", "phi_fine",
    "phi_medium", "phi_coarse", "r21", "r32", "ratio", "convergence", "order",
    "extrapolated", "approx_error_pct", "extrapolated_error_pct", "gci_fine_pct",
    "uncertainty", "fine_ci_low", "fine_ci_high", "reference", "reference_value", "note",
)

# observed orders outside this range get a note: the ISPH discretisation is nominally of
# order 1–2, and an order far from that says the spacings are not in the asymptotic range
ORDER_RANGE = (0.5, 3.0)

# the cost on the fronts: the CPU time of a simulation job (one thread), which, unlike its
# wall time, does not grow when other jobs share the machine
COST = "cpu_time_s"

QUANTITY_UNITS = {"overtopping_volume_m2": "m³/m", "increase_pct": "%"}


# --- the plan ---------------------------------------------------------------------------

@dataclass(frozen=True)
class Case:
    """One case of the study: its name (a folder name), the series it belongs to, the
    particle spacing dx (m), the time-step factor, the PPE tolerance and the config entry
    it comes from (e.g. ``time_step_factors[0]``)."""

    name: str
    series: str
    dx: float
    time_step_factor: float
    tolerance: float
    source: str

    def overrides(self, time_step):
        """The scene keys this case replaces, given the scene's ``time_step``
        (`isph.sections.TimeStep`: its cfl, force_factor and dt_max are multiplied by the
        factor)."""
        out = {"dx": self.dx}
        if self.series == "time_step":
            out["time_step"] = {key: _round(self.time_step_factor * getattr(time_step, key))
                                for key in ("cfl", "force_factor", "dt_max")}
        elif self.series == "tolerance":
            out["pressure_solver"] = {"tolerance": self.tolerance}
        return out

    def to_dict(self):
        return asdict(self)


def _round(x):
    """``x`` to 12 significant digits (0.5 × 0.002 is 0.001, not 0.0010000000000000002)."""
    return float(f"{x:.12g}")


def _number(x):
    """The shortest decimal form of ``x`` that reads back as ``x``: 0.02, 2, 0.5."""
    text = f"{x:g}"
    return text if float(text) == x else repr(float(x))


def _exponent(x):
    """``x`` in exponent form with the fewest digits that read back as ``x``: 1e-04."""
    for digits in range(16):
        text = f"{x:.{digits}e}"
        if float(text) == x:
            return text
    return repr(float(x))


def case_name(series, value):
    """The folder name of a case: ``dx0.015``, ``dt2``, ``tol1e-08``."""
    if series == "resolution":
        return f"dx{_number(value)}"
    if series == "time_step":
        return f"dt{_number(value)}"
    if series == "tolerance":
        return f"tol{_exponent(value)}"
    raise ValueError(f"unknown series '{series}' (one of {', '.join(SERIES)})")


def plan(resolutions, time_step_factors, tolerances, base_tolerance):
    """The cases of a study (a list of `Case`): the resolution series from coarse to fine,
    then the time-step factors other than 1 (ascending) and the tolerances other than
    ``base_tolerance`` (the scene's own; loose to tight), both at the coarsest spacing.
    Raises ValueError naming the config key of a bad entry."""
    for key, values in (("resolutions", resolutions), ("time_step_factors", time_step_factors),
                        ("tolerances", tolerances)):
        values = list(values)
        for i, x in enumerate(values):
            if isinstance(x, bool) or not (isinstance(x, (int, float)) and math.isfinite(x)
                                           and x > 0):
                raise ValueError(f"{key}[{i}]: {x!r} is not a positive number")
            if x in values[:i]:
                raise ValueError(f"{key}[{i}]: {x!r} is listed twice")
    res = [float(x) for x in resolutions]
    if len(res) < 3:
        raise ValueError(f"resolutions: {list(resolutions)} has fewer than three spacings "
                         "(the convergence study needs three)")
    coarse = max(res)
    base_tolerance = float(base_tolerance)
    cases = []
    for dx in sorted(res, reverse=True):
        cases.append(Case(case_name("resolution", dx), "resolution", dx, 1.0, base_tolerance,
                          f"resolutions[{res.index(dx)}]"))
    factors = [float(f) for f in time_step_factors]
    for f in sorted(factors):
        if f != 1.0:
            cases.append(Case(case_name("time_step", f), "time_step", coarse, f,
                              base_tolerance, f"time_step_factors[{factors.index(f)}]"))
    tols = [float(t) for t in tolerances]
    for t in sorted(tols, reverse=True):
        if t != base_tolerance:
            cases.append(Case(case_name("tolerance", t), "tolerance", coarse, 1.0, t,
                              f"tolerances[{tols.index(t)}]"))
    names = [c.name for c in cases]
    for i, name in enumerate(names):
        if name in names[:i]:
            raise ValueError(f"{cases[i].source}: gives the case name '{name}' twice")
    return cases


# --- reading a run ----------------------------------------------------------------------

def read_benchmark(path):
    """Snakemake's benchmark of a job (``benchmark.tsv``): ``{"cpu_time_s": cpu_time,
    "wall_time_s": s, "max_rss_mb": max_rss}`` of its last line (NaN where Snakemake
    wrote none)."""
    bench = pd.read_csv(path, sep="\t")
    if bench.empty:
        return {"cpu_time_s": math.nan, "wall_time_s": math.nan, "max_rss_mb": math.nan}
    last = bench.iloc[-1]

    def number(column):
        return float(pd.to_numeric(last.get(column), errors="coerce"))

    return {"cpu_time_s": number("cpu_time"), "wall_time_s": number("s"),
            "max_rss_mb": number("max_rss")}


def read_run(particles_path):
    """What a run records about itself in ``particles.nc``: ``{"n_steps", "particles",
    "solver_wall_time_s"}`` (global attributes n_steps and wall_time_s; the size of the
    particle dimension)."""
    from isph.io import open_dataset

    with open_dataset(particles_path) as ds:
        return {"n_steps": int(ds.attrs["n_steps"]),
                "particles": int(ds.sizes["particle"]),
                "solver_wall_time_s": float(ds.attrs["wall_time_s"])}


def read_volume(gauges_path):
    """``(t, V)``: the times (s) and the cumulative overtopping volume (m²) of a run's
    ``gauges.nc``."""
    from isph.io import open_dataset

    with open_dataset(gauges_path) as ds:
        return ds["time"].values.astype(float), ds["overtopping_volume"].values.astype(float)


# --- the volumes over the window --------------------------------------------------------

def window_volumes(records, window):
    """{key: volume (m²) over ``window``} of the runs ``records`` ({key: (t, V)})."""
    return {k: overtopping.window_volume(t, v, window) for k, (t, v) in records.items()}


# --- convergence ------------------------------------------------------------------------

def convergence_row(quantity, design, dx, values):
    """The three-grid study of one quantity (a dict of `CONVERGENCE_COLUMNS`) from its
    values on the resolution series ``dx`` (any order; the three finest are used).
    An observed order outside `ORDER_RANGE` is reported, with a note.

    Monotonic convergence gives the order, the extrapolated value, the GCI of the finest
    (fraction × 100, %) and the uncertainty GCI·|φ_fine| (unit of the quantity), and errors
    are measured against the extrapolated value. Otherwise these are NaN, the note says
    why, and the reference is the finest case's value."""
    pairs = sorted(zip((float(h) for h in dx), (float(v) for v in values)))[:3]
    (h1, p1), (h2, p2), (h3, p3) = pairs
    row = {c: math.nan for c in CONVERGENCE_COLUMNS}
    row.update(quantity=quantity, design=design, dx_fine_m=h1, dx_medium_m=h2,
               dx_coarse_m=h3, phi_fine=p1, phi_medium=p2, phi_coarse=p3,
               r21=h2 / h1, r32=h3 / h2, convergence="", reference="finest",
               reference_value=p1, note="")
    if not all(math.isfinite(p) for p in (p1, p2, p3)):
        row.update(convergence="undefined", note="a value of the series is missing (NaN)")
        return row
    if p3 != p2:
        row["ratio"] = (p2 - p1) / (p3 - p2)
    try:
        res = convergence.grid_convergence([h1, h2, h3], [p1, p2, p3])
    except (ValueError, ZeroDivisionError, OverflowError) as exc:
        row.update(convergence="undefined",
                   note=f"no order of convergence: {exc}; errors are against the finest case")
        return row
    row.update(convergence=res.convergence, ratio=res.ratio)
    if res.convergence != "monotonic":
        row["note"] = (f"{res.convergence} (R = ε21/ε32 = {res.ratio:.3g}): no order, "
                       "extrapolation or GCI; errors are against the finest case")
        return row
    note = "monotonic convergence"
    if not ORDER_RANGE[0] <= res.order <= ORDER_RANGE[1]:
        note += (f"; the order {res.order:.2g} lies outside {ORDER_RANGE[0]}–{ORDER_RANGE[1]}"
                 " (the spacings may not yet be in the asymptotic range: a rough GCI)")
    row.update(order=res.order, extrapolated=res.extrapolated,
               approx_error_pct=100 * res.approx_error,
               extrapolated_error_pct=100 * res.extrapolated_error,
               gci_fine_pct=100 * res.gci_fine, uncertainty=res.gci_fine * abs(p1),
               reference="extrapolated", reference_value=res.extrapolated, note=note)
    return row


# --- the table --------------------------------------------------------------------------

def pareto_front(times, errors):
    """Boolean array: which points (time, |error|) no other point beats, i.e. none has a
    time and an |error| both at most as large and one of them smaller. Points with a NaN
    are never on the front."""
    t = np.asarray(times, dtype=float)
    e = np.abs(np.asarray(errors, dtype=float))
    ok = np.isfinite(t) & np.isfinite(e)
    front = np.zeros(len(t), dtype=bool)
    for i in np.nonzero(ok)[0]:
        beaten = ok & (t <= t[i]) & (e <= e[i]) & ((t < t[i]) | (e < e[i]))
        front[i] = not beaten.any()
    return front


def _relative_pct(value, reference):
    if not (math.isfinite(reference) and reference != 0):
        return math.nan
    return 100.0 * (value - reference) / reference


def speed_accuracy(cases, designs, baseline, volumes, costs, window, wave_volumes=None):
    """The study's tables ``(table, conv)``.

    ``cases``: the `Case` list of `plan`; ``designs``: design names (``baseline`` among
    them); ``volumes``: {(case name, design): volume over ``window``, m²}; ``costs``:
    {(case name, design): {"cpu_time_s", "wall_time_s", "max_rss_mb", "n_steps", "particles",
    "solver_wall_time_s"}}; ``window``: the shared `overtopping.Window`; ``wave_volumes``
    (optional): {(case name, design): the per-wave volumes over ``window``, m²}, from
    which each quantity's 95 % interval at the finest spacing is given beside its GCI
    (``fine_ci_low``/``fine_ci_high``, `isph.analysis.uncertainty` over that run's waves;
    NaN without them).

    ``table``: one row per case and design, `TABLE_COLUMNS`; ``conv``: one row per
    quantity of the resolution series (each design's volume, each other design's
    increase), `CONVERGENCE_COLUMNS`."""
    if baseline not in designs:
        raise ValueError(f"baseline '{baseline}' is not among the study's designs "
                         f"({', '.join(designs)})")
    increase = {(c.name, d): overtopping.increase_pct(volumes[(c.name, d)],
                                                      volumes[(c.name, baseline)])
                for c in cases for d in designs}
    res = [c for c in cases if c.series == "resolution"]
    dx = [c.dx for c in res]
    conv_rows, ref_volume, ref_increase = [], {}, {}
    for d in designs:
        row = convergence_row("overtopping_volume_m2", d, dx,
                              [volumes[(c.name, d)] for c in res])
        conv_rows.append(row)
        ref_volume[d] = row["reference_value"]
    for d in designs:
        if d == baseline:
            continue
        row = convergence_row("increase_pct", d, dx, [increase[(c.name, d)] for c in res])
        conv_rows.append(row)
        ref_increase[d] = row["reference_value"]
    finest = min(res, key=lambda c: c.dx) if res else None
    for row in conv_rows:
        row["fine_ci_low"] = row["fine_ci_high"] = math.nan
        if not wave_volumes or finest is None or not window.n_waves:
            continue
        own = wave_volumes[(finest.name, row["design"])]
        if row["quantity"] == "overtopping_volume_m2":
            ci = uncertainty.volume_interval(own, window.n_waves)
        else:
            ci = uncertainty.increase_interval(own, wave_volumes[(finest.name, baseline)])
        row["fine_ci_low"], row["fine_ci_high"] = ci
    rows = []
    for c in cases:
        for d in designs:
            cost = costs[(c.name, d)]
            v = volumes[(c.name, d)]
            inc = increase[(c.name, d)]
            rows.append({
                "case": c.name, "series": c.series, "design": d, "dx_m": c.dx,
                "time_step_factor": c.time_step_factor, "tolerance": c.tolerance,
                "cpu_time_s": float(cost["cpu_time_s"]),
                "wall_time_s": float(cost["wall_time_s"]),
                "solver_wall_time_s": float(cost["solver_wall_time_s"]),
                "max_rss_mb": float(cost["max_rss_mb"]), "n_steps": int(cost["n_steps"]),
                "particles": int(cost["particles"]),
                "overtopping_volume_m2": v,
                "volume_error_pct": _relative_pct(v, ref_volume[d]),
                "increase_pct": inc,
                "increase_error_pp": (inc - ref_increase[d] if d in ref_increase
                                      else math.nan),
                "window_start_s": window.start, "window_end_s": window.end,
                "n_waves": window.n_waves,
            })
    table = pd.DataFrame(rows)
    table["on_volume_front"] = False
    for d in designs:
        sel = table["design"] == d
        table.loc[sel, "on_volume_front"] = pareto_front(
            table.loc[sel, COST], table.loc[sel, "volume_error_pct"])
    per_case = case_costs(table, baseline)
    on_front = dict(zip(per_case["case"], pareto_front(per_case[COST],
                                                       per_case["increase_error_pp"])))
    table["on_increase_front"] = table["case"].map(on_front).astype(bool)
    return table[list(TABLE_COLUMNS)], pd.DataFrame(conv_rows)[list(CONVERGENCE_COLUMNS)]


def case_costs(table, baseline):
    """One row per case: the CPU time of all its designs together (s, what the comparison
    costs) and the largest |increase error| (pp) of its non-baseline designs (NaN if none
    is known)."""
    rows = []
    for name, g in table.groupby("case", sort=False):
        errs = g.loc[g["design"] != baseline, "increase_error_pp"].abs()
        rows.append({"case": name, "series": g["series"].iloc[0],
                     COST: g[COST].sum(min_count=len(g)),
                     "increase_error_pp": errs.max() if errs.notna().any() else math.nan})
    return pd.DataFrame(rows)


# --- Markdown ---------------------------------------------------------------------------

def _f(value, fmt, unit=""):
    """``value`` formatted (with `` unit`` after it), or – when it is missing."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "–"
    return format(value, fmt) + (f" {unit}" if unit else "")


def _ci(row, unit):
    low, high = row.get("fine_ci_low", math.nan), row.get("fine_ci_high", math.nan)
    if math.isnan(low) or math.isnan(high):
        return "–"
    return f"[{low:.4g}, {high:.4g}]{' ' + unit if unit else ''}"


def to_markdown(table, conv, window, baseline, title="Speed and accuracy"):
    """The study as Markdown: the cases (cost, volume, increase, errors), the convergence
    of each quantity, the window and how to read them."""
    cases = []
    for _, r in table.iterrows():
        inc = "baseline" if r["design"] == baseline else _f(r["increase_pct"], "+.1f", "%")
        front = " *" if r["on_volume_front"] else ""
        cases.append([
            r["case"], r["series"], r["design"], f"{r['dx_m']:g}",
            f"{r['time_step_factor']:g}", _exponent(r["tolerance"]),
            f"{_f(r['cpu_time_s'], '.1f')}{front}", _f(r["wall_time_s"], ".1f"),
            _f(r["max_rss_mb"], ".0f"), f"{r['n_steps']}", f"{r['particles']}",
            _f(r["overtopping_volume_m2"], ".4g"), _f(r["volume_error_pct"], "+.1f", "%"),
            inc, _f(r["increase_error_pp"], "+.1f", "pp")])
    quantities = []
    for _, r in conv.iterrows():
        unit = QUANTITY_UNITS.get(r["quantity"], "")
        values = ", ".join(_f(r[k], ".4g") for k in ("phi_fine", "phi_medium", "phi_coarse"))
        quantities.append([
            r["quantity"], r["design"],
            f"{r['dx_fine_m']:g} / {r['dx_medium_m']:g} / {r['dx_coarse_m']:g}", values,
            r["convergence"], _f(r["order"], ".2f"), _f(r["extrapolated"], ".4g"),
            _f(r["gci_fine_pct"], ".1f", "%"), _f(r["uncertainty"], ".3g", unit),
            _ci(r, unit), r["note"]])
    lines = ([f"## {title}", ""]
             + markdown.table(["case", "series", "design", "dx (m)", "Δt factor", "PPE tol.",
                               "CPU time (s)", "wall time (s)", "max RSS (MB)", "steps",
                               "particles", "volume (m³/m)", "volume error", "increase",
                               "increase error"], cases, right=range(3, 15))
             + [""]
             + markdown.table(["quantity", "design", "dx fine/medium/coarse (m)", "values",
                               "convergence", "order p", "extrapolated", "GCI fine",
                               "uncertainty (±)", "95 % interval, finest (its waves)",
                               "note"], quantities, right=range(5, 10)))
    lines += [
        "",
        f"Analysis window: {window.start:.2f}–{window.end:.2f} s ({window.rule}; "
        f"{window.n_waves} whole wave period(s) of T = {window.period:g} s), the same for "
        "every case and design. Volume: m³ per metre of crest over the window; increase: "
        f"over the baseline `{baseline}` in the same case. Errors: volume in % of the "
        "reference value, increase in percentage points; the reference is the "
        "Richardson-extrapolated value of the resolution series where it converges "
        "monotonically, else the finest case (convergence table). GCI: Roache's grid "
        "convergence index of the finest spacing (F_s = 1.25); uncertainty = GCI × |finest "
        "value|, the numerical error; beside it the 95 % interval of the finest case over "
        "its own waves (bootstrap, the increase paired wave by wave), the scatter between "
        "waves. CPU time, wall time and memory: Snakemake's benchmark of each simulation "
        "job (start-up and numba cache load included); the jobs run on one thread, so the "
        "CPU time is the wall time the job takes on an idle core. * on the Pareto front "
        "of the design's volume error against CPU time.",
        "",
    ]
    return "\n".join(lines)
