"""Parametric design studies: one design run over a grid (or zipped lists) of scene
parameters, each point compared with another design at the same parameter values
(plain pandas, no Snakemake; its figure is `isph.analysis.figures.sweep_figure`).

A sweep (config ``sweeps: {NAME: {design, parameters, compare_with, combine}}``):

- ``parameters``: {dotted scene key: [values]}, e.g. ``breakwater.crest_level: [0.0, 0.02]``
  or ``paddle.height``; a numeric part indexes a list (``porous.0.porosity``);
- ``combine``: ``grid`` (every combination, the default) or ``zip`` (the lists side by
  side, all of one length);
- ``compare_with``: the design each point is compared with. Where that design's scene
  file sets every swept key, it is run at the same parameter values; otherwise (a caisson
  has no armour slope) its scene as it stands is the comparison, one run for all points.
  Without ``compare_with`` each point is compared with its own design as it stands (the
  base design).

The increase of a point is 100 (V_point / V_compared − 1) %: with ``design: vertical`` and
``compare_with: porous`` it is the vertical caisson's increase over the porous design at
each parameter value, the quantity of the paper's table.

Points are named ``DESIGN@KEY=VALUE[,KEY=VALUE…]`` with the last part of each key, e.g.
``porous@crest_level=0.04``; that is also the name of the point's scene and run folder.

The analysis (`sweep_table`) takes every point's and comparison's runs over one window
shared by all of them (`isph.analysis.overtopping.analyse`), so that every volume counts
the same waves, and gives each point's volume with its 95 % interval, its mean discharge
beside EurOtop's, and its increase over its comparison with the paired interval
(`isph.analysis.uncertainty`).
"""

import copy
import itertools
import math
from dataclasses import dataclass, field

import pandas as pd

from . import uncertainty

COMBINE = ("grid", "zip")
LENGTH_KEYS = ("crest_level", "caisson_width", "berm_width", "wall_x", "toe_x", "height",
               "bed_level", "x", "z_min", "depth")


@dataclass(frozen=True)
class Point:
    """One run of a sweep: ``name`` (also its folder), the ``design`` it modifies and the
    parameter ``values`` ({dotted key: value})."""

    name: str
    design: str
    values: dict = field(default_factory=dict)

    def apply(self, data):
        """A copy of scene dict ``data`` with the point's values set."""
        out = copy.deepcopy(data)
        for key, value in self.values.items():
            set_path(out, key, value)
        return out


class SweepError(ValueError):
    """A sweep that cannot be planned; the message names the sweep and the parameter."""


def _parts(key):
    return [int(p) if p.isdigit() else p for p in key.split(".")]


def set_path(data, key, value):
    """Set the dotted ``key`` of nested dict/list ``data`` to ``value`` in place; mappings
    on the way are created where missing (the scene's schema then refuses an unknown key),
    a list index must exist."""
    parts = _parts(key)
    node = data
    for i, part in enumerate(parts[:-1]):
        if isinstance(part, int):
            if not isinstance(node, list) or part >= len(node):
                raise SweepError(f"{'.'.join(map(str, parts[:i + 1]))}: no such list item")
            node = node[part]
        else:
            if not isinstance(node, dict):
                raise SweepError(f"{'.'.join(map(str, parts[:i + 1]))}: not a mapping")
            node = node.setdefault(part, {})
    last = parts[-1]
    if isinstance(last, int):
        if not isinstance(node, list) or last >= len(node):
            raise SweepError(f"{key}: no such list item")
    elif not isinstance(node, dict):
        raise SweepError(f"{key}: not a mapping")
    node[last] = value


def has_path(data, key):
    """Whether nested dict/list ``data`` sets the dotted ``key``."""
    node = data
    for part in _parts(key):
        if isinstance(part, int):
            if not isinstance(node, list) or part >= len(node):
                return False
        elif not isinstance(node, dict) or part not in node:
            return False
        node = node[part]
    return True


def value_label(value):
    """A parameter value as points and figures name it: a float in ``g`` form."""
    return f"{value:g}" if isinstance(value, float) else str(value)


def point_name(design, values):
    """``design@leaf=value,…`` (module docstring); the full key where two leaves clash."""
    leaves = [k.split(".")[-1] for k in values]
    keys = [k if leaves.count(k.split(".")[-1]) > 1 else k.split(".")[-1] for k in values]
    return f"{design}@" + ",".join(f"{k}={value_label(v)}"
                                   for k, v in zip(keys, values.values()))


def combinations(name, spec):
    """The list of {key: value} of a sweep's points, in config order."""
    params = spec["parameters"]
    keys = list(params)
    combine = spec.get("combine", "grid")
    if combine == "zip":
        lengths = {k: len(v) for k, v in params.items()}
        if len(set(lengths.values())) != 1:
            raise SweepError(f"sweeps.{name}.parameters: zipped lists differ in length "
                             f"({lengths})")
        rows = zip(*params.values())
    elif combine == "grid":
        rows = itertools.product(*params.values())
    else:
        raise SweepError(f"sweeps.{name}.combine: '{combine}' is not one of "
                         f"{', '.join(COMBINE)}")
    return [dict(zip(keys, row)) for row in rows]


def plan(name, spec, raw_scenes):
    """(points, comparisons): the `Point` list of sweep ``name`` and, per point name, the
    `Point` it is compared with (a point of the ``compare_with`` design at the same values,
    or that design's own scene, a Point without values).

    ``raw_scenes``: {design: its scene file as a dict (with the preset applied)}, to tell
    whether the compared design sets the swept keys."""
    design = spec["design"]
    other = spec.get("compare_with") or design
    for role, d in (("design", design), ("compare_with", other)):
        if d not in raw_scenes:
            raise SweepError(f"sweeps.{name}.{role}: '{d}' is not one of the designs "
                             f"({', '.join(raw_scenes)})")
    for key in spec["parameters"]:
        if key.split(".")[0] in ("name", "seed"):
            raise SweepError(f"sweeps.{name}.parameters.{key}: the workflow sets it")
        if key in ("paddle.period", "dx", "duration"):
            raise SweepError(f"sweeps.{name}.parameters.{key}: not a design parameter (the "
                             "analysis compares whole periods of one wave at one resolution; "
                             "the study varies dx)")
    points, comparisons = [], {}
    for values in combinations(name, spec):
        p = Point(point_name(design, values), design, values)
        points.append(p)
        if other != design and all(has_path(raw_scenes[other], k) for k in values):
            comparisons[p.name] = Point(point_name(other, values), other, values)
        else:
            comparisons[p.name] = Point(other, other, {})
    names = [p.name for p in points]
    for i, n in enumerate(names):
        if n in names[:i]:
            raise SweepError(f"sweeps.{name}.parameters: the point '{n}' comes twice")
    return points, comparisons


def runs(points, comparisons):
    """Every distinct `Point` to run (the points, then their comparisons), in order."""
    seen, out = set(), []
    for p in list(points) + list(comparisons.values()):
        if p.name not in seen:
            seen.add(p.name)
            out.append(p)
    return out


SWEEP_COLUMNS = (
    "point", "design", "compare_with", "overtopping_volume_m2", "volume_ci_low_m2",
    "volume_ci_high_m2", "isph_q_m2_s", "eurotop_q_m2_s", "compare_volume_m2",
    "increase_pct", "increase_ci_low_pct", "increase_ci_high_pct", "window_start_s",
    "window_end_s", "n_waves", "n_repeats",
)


def sweep_table(points, comparisons, summary, waves, eurotop_q):
    """The sweep's table, one row per point: the parameter values (one column per key),
    then `SWEEP_COLUMNS`. ``summary``/``waves``: `isph.analysis.overtopping.analyse` over
    all the sweep's runs (designs named by point); ``eurotop_q``: {point name: m²/s}."""
    rows = summary.set_index("design")
    rows_out = []
    for p in points:
        r = rows.loc[p.name]
        row = dict(p.values)
        cmp = comparisons[p.name]
        v = waves[waves["design"] == p.name].sort_values(["repeat", "wave"])
        row.update({
            "point": p.name, "design": p.design,
            "compare_with": cmp.name,
            "overtopping_volume_m2": r["overtopping_volume_m2"],
            "volume_ci_low_m2": r["volume_ci_low_m2"],
            "volume_ci_high_m2": r["volume_ci_high_m2"],
            "isph_q_m2_s": r["isph_q_m2_s"],
            "eurotop_q_m2_s": eurotop_q.get(p.name, math.nan),
            "window_start_s": r["window_start_s"], "window_end_s": r["window_end_s"],
            "n_waves": r["n_waves"], "n_repeats": r["n_repeats"],
        })
        row["compare_volume_m2"] = rows.loc[cmp.name, "overtopping_volume_m2"]
        if r["n_waves"] > 0:  # paired wave by wave, repeat by repeat
            b = waves[waves["design"] == cmp.name].sort_values(["repeat", "wave"])
            units, base = v["volume_m2"].to_numpy(), b["volume_m2"].to_numpy()
            row["increase_pct"] = uncertainty.increase(units, base)
            row["increase_ci_low_pct"], row["increase_ci_high_pct"] = \
                uncertainty.increase_interval(units, base)
        else:
            row["increase_pct"] = row["increase_ci_low_pct"] = \
                row["increase_ci_high_pct"] = math.nan
        rows_out.append(row)
    keys = list(points[0].values) if points else []
    return pd.DataFrame(rows_out, columns=keys + list(SWEEP_COLUMNS))
