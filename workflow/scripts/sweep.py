"""Snakemake script of rule `sweep_analyse`: the table and figure of one parametric sweep
(isph.analysis.sweep over isph.analysis.overtopping.analyse of all its runs, every repeat,
one shared window), with EurOtop's estimate of each point (isph.analysis.eurotop)."""

import logging
import math
import sys
from pathlib import Path

import numpy as np
import xarray as xr
import yaml

from isph import scene as isph_scene
from isph.analysis import eurotop, figures, overtopping
from isph.analysis import sweep as isph_sweep
from isph.io import open_dataset

log = logging.getLogger("sweep")
CURVE_POINTS = 41


def repeat_dataset(names, files):
    """One repeat's overtopping records as a dataset with a ``design`` dimension named by
    point (a point may take its design's own run, whose scene has the design's name)."""
    parts = []
    for name, path in zip(names, files):
        with open_dataset(path) as ds:
            v = ds["overtopping_volume"].load()
        parts.append(v.expand_dims(design=[name]))
    return xr.concat(parts, dim="design", join="outer").to_dataset(name="overtopping_volume")


def eurotop_curve(spec, design_scene, settings, window_length):
    """(x values, EurOtop volume m³/m) over the range of a one-parameter numeric sweep,
    from the design's scene with the parameter set at each x; None otherwise. The estimate
    does not depend on the particle spacing, so the scenes are checked at a coarse one."""
    if not settings or len(spec["parameters"]) != 1:
        return None
    key, values = next(iter(spec["parameters"].items()))
    if not all(isinstance(v, (int, float)) for v in values):
        return None
    xs = np.linspace(min(values), max(values), CURVE_POINTS)
    vol = []
    for x in xs:
        data = dict(design_scene)
        isph_sweep.set_path(data, key, float(x))
        data["dx"] = 0.04
        sc = isph_scene.from_dict(data)
        vol.append(eurotop.from_scene(sc, settings) * window_length)
    return xs, np.array(vol)


def main():
    logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,
                        format="%(asctime)s sweep: %(message)s", datefmt="%H:%M:%S")
    p = snakemake.params
    name = snakemake.wildcards.sweep
    spec = p.spec
    n_rep = int(p.repeats)
    runs = list(p.runs)
    names = [r["point"] for r in runs]
    # inputs are run by run, each with its repeats r0 … r{n_rep-1}
    gauges = [[snakemake.input.gauges[i * n_rep + k] for i in range(len(runs))]
              for k in range(n_rep)]
    scenes = {r["point"]: isph_scene.load(snakemake.input.scenes[i * n_rep])
              for i, r in enumerate(runs)}
    periods = {n: sc.paddle.period for n, sc in scenes.items()}
    if len(set(periods.values())) != 1:
        sys.exit(f"sweep {name}: the runs' wave periods differ ({periods})")
    period = next(iter(periods.values()))
    datasets = [repeat_dataset(names, files) for files in gauges]
    settings = p.analysis
    summary, waves, window = overtopping.analyse(
        datasets, period, names[0], start=settings["window_start"],
        threshold=settings["threshold_m2"])
    log.info("window %.3f-%.3f s (%s), %d waves, %d repeat(s), %d runs", window.start,
             window.end, window.rule, window.n_waves, n_rep, len(runs))
    by_name = {r["point"]: isph_sweep.Point(r["point"], r["design"], dict(r["values"]))
               for r in runs}
    points = [by_name[n] for n in p.points]
    comparisons = {k: by_name[v] for k, v in p.comparisons.items()}
    q_eurotop = {}
    for n, sc in scenes.items():
        design = by_name[n].design
        q_eurotop[n] = eurotop.from_scene(sc, p.eurotop.get(design)) \
            if p.eurotop.get(design) else math.nan
    table = isph_sweep.sweep_table(points, comparisons, summary, waves, q_eurotop)
    table.to_csv(snakemake.output.csv, index=False, float_format="%.10g")
    base = yaml.safe_load(Path(snakemake.input.scenes[0]).read_text())
    curve = eurotop_curve(spec, {k: v for k, v in base.items() if k != "seed"},
                          p.eurotop.get(spec["design"]), window.length)
    preset = Path(snakemake.output.csv).parents[1].name
    fig = figures.sweep_figure(table, list(spec["parameters"]), curve,
                               title=f"Sweep {name}, preset {preset} ({n_rep} repeat(s), "
                                     f"{window.n_waves} waves)")
    figures.save(fig, snakemake.output.png, dpi=p.dpi)
    for _, row in table.iterrows():
        log.info("%s: V = %.4g m2 [%.4g, %.4g], q = %.4g (EurOtop %.4g) m2/s, over %s "
                 "%.4g %% [%.4g, %.4g]", row["point"], row["overtopping_volume_m2"],
                 row["volume_ci_low_m2"], row["volume_ci_high_m2"], row["isph_q_m2_s"],
                 row["eurotop_q_m2_s"], row["compare_with"], row["increase_pct"],
                 row["increase_ci_low_pct"], row["increase_ci_high_pct"])


if __name__ == "__main__":
    main()
