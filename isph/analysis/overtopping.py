"""Overtopping volumes, mean discharges and their increase over a baseline design.

Input: the gauge records of several designs as one dataset with a ``design`` dimension
(``isph.io.open_gauges``, dask-backed ``xr.open_mfdataset``), whose
``overtopping_volume(design, time)`` is the cumulative volume per metre of crest, m²
(m³ per m), that has crossed the overtopping line landward.

The analysis window (`records_window`) is one interval of time, the same for every design
so that the comparison is fair:

- start: half a wave period before the first overtopping among all designs, t_s =
  min_designs(t_first) − T/2 (not before the start of the record), where t_first is the
  first sample with V > threshold. Before t_first no design has any volume, so the half
  period changes no volume; it puts the first overtopping event in the middle of the first
  wave's slot instead of at its edge. A fixed start (s) can be given instead. When no
  design overtops at all, the window starts at the start of the record.
- end: a whole number N of wave periods after the start, t_e = t_s + N T, the largest that
  fits in the records of all designs, so that the mean discharge is averaged over whole
  waves. When less than one period remains, the window ends at the end of the records
  (N = 0).

Over the window: volume V(t_e) − V(t_s) (m²), mean discharge q = volume/(t_e − t_s)
(m²/s), per-wave volumes V(t_s + (k+1)T) − V(t_s + kT) for k = 0…N−1, and the increase
over the baseline 100 (V/V_baseline − 1) % (NaN when the baseline has no volume). V is
read between samples by linear interpolation.

With repeats (the same scenes with their lattices perturbed, one dataset per repeat) the
window is shared by all designs and repeats; a design's volume is the mean over repeats,
its increase that of the volumes summed over repeats, and both come with a 95 % interval
by bootstrap over the (repeat, wave) units (`isph.analysis.uncertainty`).
"""

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import pandas as pd

from . import markdown, uncertainty

SUMMARY_COLUMNS = (
    "design", "overtopping_volume_m2", "volume_ci_low_m2", "volume_ci_high_m2",
    "increase_pct", "increase_ci_low_pct", "increase_ci_high_pct", "paper_increase_pct",
    "paper_inside_ci", "liu_increase_pct", "liu_inside_ci", "eurotop_q_m2_s", "isph_q_m2_s",
    "eurotop_increase_pct", "eurotop_type", "first_overtopping_s", "window_start_s",
    "window_end_s", "n_waves", "n_repeats",
)
PER_WAVE_COLUMNS = ("design", "repeat", "wave", "t_start_s", "t_end_s", "volume_m2")


@dataclass(frozen=True)
class Window:
    """The analysis window: start and end (s), the number of whole wave periods in it,
    the wave period T (s) and how the start was chosen."""

    start: float
    end: float
    n_waves: int
    period: float
    rule: str

    @property
    def length(self):
        """Window length, s."""
        return self.end - self.start

    def wave_edges(self):
        """Times (s) that split the window into its N wave periods (N + 1 values)."""
        return self.start + self.period * np.arange(self.n_waves + 1)


def first_time_above(t, volume, threshold=0.0):
    """The first time (s) at which the cumulative volume (m²) exceeds ``threshold`` (m²),
    or NaN when it never does."""
    t, volume = _valid(t, volume)
    above = np.nonzero(volume > threshold)[0]
    return float(t[above[0]]) if len(above) else math.nan


def analysis_window(first_times, period, record_start, record_end, start="first_overtopping"):
    """The `Window` shared by all designs (module docstring), the rule alone:
    `records_window` gives it from the records themselves.

    ``first_times``: each design's first overtopping time (s, NaN if none); ``period``: T,
    s; ``record_start``/``record_end``: the time span (s) that all records cover;
    ``start``: ``"first_overtopping"`` or a fixed start time in s."""
    if period <= 0:
        raise ValueError(f"wave period must be positive, got {period} s")
    if record_end <= record_start:
        raise ValueError(f"empty record: from {record_start} s to {record_end} s")
    if start == "first_overtopping":
        first = [f for f in first_times if not math.isnan(f)]
        if first:
            t_s = max(record_start, min(first) - 0.5 * period)
            rule = "half a period before the first overtopping"
        else:
            t_s = record_start
            rule = "start of the record (no design overtopped)"
    else:
        t_s = float(start)
        if not record_start <= t_s < record_end:
            raise ValueError(f"window start {t_s} s lies outside the records "
                             f"({record_start}–{record_end} s)")
        rule = "fixed start"
    n = int(math.floor((record_end - t_s) / period + 1e-9))
    t_e = t_s + n * period if n >= 1 else record_end
    return Window(start=float(t_s), end=float(t_e), n_waves=n, period=float(period), rule=rule)


def records_window(records, period, start="first_overtopping", threshold=0.0):
    """The one `Window` of several records (module docstring): every design of a
    comparison, every repeat, every case of a study.

    ``records``: ``{label: (t, V)}`` or an iterable of ``(t, V)`` pairs (labelled by their
    position), t the times (s) and V the cumulative overtopping volume (m²) of one record,
    NaN samples dropped; ``period``: the wave period T, s; ``start``:
    ``"first_overtopping"`` or a fixed start time in s; ``threshold``: the volume (m²) a
    record must exceed to have overtopped.

    The first overtopping time of each record (`first_time_above`) and the span that all
    records cover (from the latest first sample to the earliest last sample) go to
    `analysis_window`: half a period before the earliest first overtopping, whole periods
    to the end of the shortest record. Raises ValueError when there is no record, or
    naming the record with fewer than two samples (a label that is a string is its name
    as it stands, e.g. ``"design 'porous' (repeat 0)"``; any other reads ``record
    <label>``)."""
    labelled = records.items() if isinstance(records, Mapping) else enumerate(records)
    valid = []
    for label, (t, volume) in labelled:
        t, volume = _valid(t, volume)
        if len(t) < 2:
            name = label if isinstance(label, str) else f"record {label}"
            raise ValueError(f"{name} has fewer than two overtopping samples")
        valid.append((t, volume))
    if not valid:
        raise ValueError("no records to take the analysis window over")
    first = [first_time_above(t, volume, threshold) for t, volume in valid]
    record_start = max(t[0] for t, _ in valid)
    record_end = min(t[-1] for t, _ in valid)
    return analysis_window(first, period, record_start, record_end, start)


def volume_at(t, volume, when):
    """Cumulative volume (m²) at time(s) ``when`` (s), linear between samples."""
    t, volume = _valid(t, volume)
    return np.interp(when, t, volume)


def window_volume(t, volume, window):
    """Volume (m²) that overtops in the window: V(t_e) − V(t_s)."""
    v0, v1 = volume_at(t, volume, [window.start, window.end])
    return float(v1 - v0)


def wave_volumes(t, volume, window):
    """Volume (m²) of each of the window's N wave periods (an array of N values)."""
    return np.diff(volume_at(t, volume, window.wave_edges()))


def increase_pct(volume, baseline_volume):
    """Increase of ``volume`` over ``baseline_volume`` in % (NaN if the baseline has none)."""
    if not baseline_volume > 0:
        return math.nan
    return 100.0 * (volume / baseline_volume - 1.0)


def _valid(t, volume):
    t = np.asarray(t, dtype=float)
    volume = np.asarray(volume, dtype=float)
    ok = ~np.isnan(volume)
    return t[ok], volume[ok]


def _records(gauges):
    """{design: (t, V)} of a dataset with a design dimension (NaN samples dropped)."""
    v = gauges["overtopping_volume"].load()
    t = gauges["time"].values
    return {str(name): _valid(t, v.sel(design=name).values) for name in v["design"].values}


def analyse(gauges, period, baseline, start="first_overtopping", threshold=0.0):
    """Overtopping of every design over the window shared by all designs and repeats.

    ``gauges``: one dataset with a design dimension (`isph.io.open_gauges`), or a list of
    them, one per repeat (index = repeat number), each with the same designs.

    Returns ``(summary, waves, window)``: ``summary`` a DataFrame, one row per design with
    ``overtopping_volume_m2`` (the mean over repeats of the window volume, m²) and its 95 %
    interval ``volume_ci_low_m2``/``volume_ci_high_m2``, ``isph_q_m2_s`` (m²/s),
    ``increase_pct`` over ``baseline`` (of the summed volumes of all repeats) and its
    paired interval ``increase_ci_low_pct``/``increase_ci_high_pct``
    (`isph.analysis.uncertainty`), ``first_overtopping_s`` (the earliest over repeats),
    ``window_start_s``, ``window_end_s``, ``n_waves``, ``n_repeats``; ``waves`` a DataFrame
    of the per-wave volumes (design, repeat, wave, t_start_s, t_end_s, volume_m2);
    ``window`` the `Window`."""
    runs = list(gauges) if isinstance(gauges, (list, tuple)) else [gauges]
    if not runs:
        raise ValueError("no runs to analyse")
    by_run = [_records(ds) for ds in runs]
    names = list(by_run[0])
    for k, records in enumerate(by_run):
        if list(records) != names:
            raise ValueError(f"repeat {k} has the designs {', '.join(records)}, repeat 0 "
                             f"{', '.join(names)}")
    if baseline not in names:
        raise ValueError(f"baseline '{baseline}' is not among the designs "
                         f"({', '.join(names)})")
    window = records_window({f"design '{name}' (repeat {k})": records[name]
                             for name in names for k, records in enumerate(by_run)},
                            period, start, threshold)
    first = {name: [first_time_above(*records[name], threshold) for records in by_run]
             for name in names}
    edges = window.wave_edges()
    volumes = {name: np.array([window_volume(*records[name], window) for records in by_run])
               for name in names}
    per_wave = {name: np.array([wave_volumes(*records[name], window) for records in by_run])
                for name in names}  # (repeat, wave)
    rows, wave_rows = [], []
    for name in names:
        mean_volume = float(np.mean(volumes[name]))
        units, base_units = per_wave[name].ravel(), per_wave[baseline].ravel()
        v_low, v_high = uncertainty.volume_interval(units, window.n_waves)
        if window.n_waves:
            rise = uncertainty.increase(units, base_units)
            i_low, i_high = uncertainty.increase_interval(units, base_units)
        else:  # no whole wave: the window's volumes alone, no interval
            rise = increase_pct(mean_volume, float(np.mean(volumes[baseline])))
            i_low = i_high = math.nan
        rows.append({
            "design": name,
            "overtopping_volume_m2": mean_volume,
            "volume_ci_low_m2": v_low,
            "volume_ci_high_m2": v_high,
            "isph_q_m2_s": mean_volume / window.length,
            "increase_pct": rise,
            "increase_ci_low_pct": i_low,
            "increase_ci_high_pct": i_high,
            "first_overtopping_s": float(np.nanmin(first[name]))
            if not all(math.isnan(f) for f in first[name]) else math.nan,
            "window_start_s": window.start,
            "window_end_s": window.end,
            "n_waves": window.n_waves,
            "n_repeats": len(runs),
        })
        for k in range(len(runs)):
            for j, vol in enumerate(per_wave[name][k]):
                wave_rows.append({"design": name, "repeat": k, "wave": j + 1,
                                  "t_start_s": edges[j], "t_end_s": edges[j + 1],
                                  "volume_m2": float(vol)})
    waves = pd.DataFrame(wave_rows, columns=list(PER_WAVE_COLUMNS))
    return pd.DataFrame(rows), waves, window


def summary_table(isph, baseline, references=None, eurotop=None):
    """The summary of SPEC §5: ``isph`` (from `analyse`) with the reference increases and
    the EurOtop estimates added, columns in the order of `SUMMARY_COLUMNS`.

    ``references``: {design: {"paper": %, "liu": %}} (missing: NaN; the baseline's are 0
    by definition); ``eurotop``: {design: (type or None, q in m²/s or NaN)}."""
    references = references or {}
    eurotop = eurotop or {}
    table = isph.copy()
    for key in ("paper", "liu"):
        table[f"{key}_increase_pct"] = [
            0.0 if v == baseline else float(references.get(v, {}).get(key, math.nan))
            for v in table["design"]]
        # whether the reference lies in the 95 % interval of the increase (empty: no
        # reference, no interval, or the baseline itself, whose increase is 0 by definition)
        table[f"{key}_inside_ci"] = pd.array(
            [None if r["design"] == baseline else
             uncertainty.inside(r[f"{key}_increase_pct"], r["increase_ci_low_pct"],
                    r["increase_ci_high_pct"]) for _, r in table.iterrows()], dtype="boolean")
    kinds = {v: (eurotop.get(v) or (None, math.nan))[0] for v in table["design"]}
    q = {v: float((eurotop.get(v) or (None, math.nan))[1]) for v in table["design"]}
    table["eurotop_type"] = [kinds[v] or "" for v in table["design"]]
    table["eurotop_q_m2_s"] = [q[v] for v in table["design"]]
    q_base = q.get(baseline, math.nan)
    table["eurotop_increase_pct"] = [increase_pct(q[v], q_base) for v in table["design"]]
    return table[list(SUMMARY_COLUMNS)]


def _missing(value):
    return value is None or value is pd.NA or (isinstance(value, float) and math.isnan(value))


def _fmt(value, kind):
    if isinstance(value, str):
        return value or "–"
    if _missing(value):
        return "–"
    if kind == "pct":
        return f"{value:+.0f} %"
    if kind == "sci":
        return f"{value:.3g}"
    if kind == "s":
        return f"{value:.2f}"
    return str(value)


def format_interval(value, low, high, kind):
    """A value with its interval, e.g. "+25 % [+16, +40]" (kind "pct") or
    "0.0348 [0.0301, 0.0395]" (kind "sci"); the value alone where there is no interval."""
    text = _fmt(value, kind)
    if _missing(value) or _missing(low) or _missing(high):
        return text
    if kind == "pct":
        return f"{text} [{low:+.0f}, {high:+.0f}]"
    return f"{text} [{low:.3g}, {high:.3g}]"


def with_spec_names(table):
    """A copy of a design table (the summary or the per-wave volumes) with the column
    ``variant`` beside ``design``, the same names: SPEC §5 and §6 name that column of
    ``overtopping.csv`` and ``per_wave.csv`` so, and their readers find it there."""
    out = table.copy()
    out.insert(out.columns.get_loc("design") + 1, "variant", out["design"])
    return out


MARKDOWN_COLUMNS = (
    ("design", "design", None),
    ("overtopping_volume_m2", "volume (m³/m) [95 %]", "sci"),
    ("increase_pct", "increase [95 %]", "pct"),
    ("paper_increase_pct", "paper (ISPH)", "pct"),
    ("liu_increase_pct", "Liu et al. (RANS)", "pct"),
    ("isph_q_m2_s", "q ISPH (m³/s per m)", "sci"),
    ("eurotop_q_m2_s", "q EurOtop (m³/s per m)", "sci"),
    ("eurotop_increase_pct", "EurOtop increase", "pct"),
)
INTERVALS = {"overtopping_volume_m2": ("volume_ci_low_m2", "volume_ci_high_m2"),
             "increase_pct": ("increase_ci_low_pct", "increase_ci_high_pct")}


def _cell(row, column, kind):
    if column in INTERVALS and all(c in row for c in INTERVALS[column]):
        low, high = INTERVALS[column]
        return format_interval(row[column], row[low], row[high], kind)
    return _fmt(row[column], kind)


def _inside_note(table, baseline):
    """One clause per reference: the designs whose interval holds it, and those whose
    interval does not."""
    out = []
    for key, who in (("paper", "the paper's ISPH"), ("liu", "Liu et al.'s RANS")):
        col = f"{key}_inside_ci"
        if col not in table:
            continue
        rows = table[(table["design"] != baseline) & table[col].notna()]
        inside = [r["design"] for _, r in rows.iterrows() if r[col]]
        outside = [r["design"] for _, r in rows.iterrows() if not r[col]]
        parts = ([f"inside the interval for {', '.join(inside)}"] if inside else []) + \
                ([f"outside it for {', '.join(outside)}" if inside else
                  f"outside the interval for {', '.join(outside)}"] if outside else [])
        if parts:
            out.append(f"{who} increase lies {' and '.join(parts)}")
    return "; ".join(out)


def to_markdown(table, window, baseline, title="Overtopping"):
    """The summary table as Markdown, with the window, the intervals and the caveats under
    it."""
    head = [h for _, h, _ in MARKDOWN_COLUMNS]
    rows = []
    for _, row in table.iterrows():
        cells = [_cell(row, c, kind) for c, _, kind in MARKDOWN_COLUMNS]
        if row["design"] == baseline:  # its increases are 0 by definition
            for i, (c, _, _) in enumerate(MARKDOWN_COLUMNS):
                if c in ("increase_pct", "paper_increase_pct", "liu_increase_pct",
                         "eurotop_increase_pct"):
                    cells[i] = "baseline" if c == "increase_pct" else "–"
        rows.append(cells)
    lines = [f"## {title}", ""] + markdown.table(head, rows, right=range(1, len(head)))
    n_rep = int(table["n_repeats"].iloc[0]) if "n_repeats" in table else 1
    note = _inside_note(table, baseline)
    lines += [
        "",
        f"Analysis window: {window.start:.2f}–{window.end:.2f} s ({window.rule}; "
        f"{window.n_waves} whole wave period(s) of T = {window.period:g} s), the same for every "
        f"design. Volume: m³ per metre of crest over the window, the mean of {n_rep} "
        f"repeat(s); q: volume / window length; increases over the baseline `{baseline}`.",
        "",
        f"Brackets: 95 % intervals by bootstrap over the {n_rep * window.n_waves} waves "
        f"({n_rep} repeat(s) × {window.n_waves}), the increases paired wave by wave"
        + (f"; {note}." if note else "."),
        "",
        "EurOtop (2018) formulas are for irregular waves; they are applied with the regular "
        "wave height H for Hm0 and the period T for Tm−1,0, and are a guide to the order of "
        "magnitude only.",
        "",
    ]
    return "\n".join(lines)
