"""Snakemake script of rule `analyse`: the overtopping summary of all designs and repeats
(isph.analysis.overtopping over isph.io.open_gauges of each repeat, dask-backed) and the
report of the wave each design was tested with in repeat 0 (isph.analysis.wave_report).

Everything runs under ``if __name__ == "__main__"``: the distributed scheduler's worker
processes import this file again (as their main module), without Snakemake's preamble."""

import logging
import sys
from pathlib import Path

import pandas as pd

from isph import scene as isph_scene
from isph.analysis import eurotop, overtopping, scheduler, wave_report
from isph.io import open_dataset, open_gauges

log = logging.getLogger("analyse")


def common_period(scenes):
    """The wave period T (s) of the designs' paddles, which must agree."""
    periods = {name: sc.paddle.period for name, sc in scenes.items()}
    if len(set(periods.values())) != 1:
        sys.exit(f"analyse: the designs' wave periods differ ({periods}); a comparison "
                 "needs the same wave")
    return next(iter(periods.values()))


def main():
    logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,
                        format="%(asctime)s analyse: %(message)s", datefmt="%H:%M:%S")
    designs = snakemake.params.designs
    names = [d["name"] for d in designs]
    n_rep = int(snakemake.params.repeats)
    # inputs are design by design, each with its repeats r0 … r{n_rep-1}
    gauge_files = {(name, k): snakemake.input.gauges[i * n_rep + k]
                   for i, name in enumerate(names) for k in range(n_rep)}
    scene_files = {(name, k): snakemake.input.scenes[i * n_rep + k]
                   for i, name in enumerate(names) for k in range(n_rep)}
    scenes = {name: isph_scene.load(scene_files[name, 0]) for name in names}
    period = common_period(scenes)
    settings = snakemake.params.analysis
    with scheduler.compute_with(snakemake.params.scheduler, snakemake.threads) as client:
        log.info("dask scheduler: %s%s", snakemake.params.scheduler,
                 f" ({client.dashboard_link})" if client is not None else "")
        gauges = [open_gauges([Path(gauge_files[name, k]).parent for name in names])
                  for k in range(n_rep)]
        isph, waves, window = overtopping.analyse(
            gauges, period, snakemake.params.baseline, start=settings["window_start"],
            threshold=settings["threshold_m2"])
    log.info("window %.3f-%.3f s (%s), %d waves of T = %g s, %d repeat(s)", window.start,
             window.end, window.rule, window.n_waves, window.period, n_rep)
    references = {d["name"]: d["reference"] for d in designs}
    estimates = {d["name"]: ((d["eurotop"] or {}).get("type"),
                             eurotop.from_scene(scenes[d["name"]], d["eurotop"]))
                 for d in designs}
    table = overtopping.summary_table(isph, snakemake.params.baseline, references, estimates)
    order = {name: i for i, name in enumerate(names)}
    table = table.sort_values("design", key=lambda s: s.map(order)).reset_index(drop=True)
    waves = waves.sort_values(["design", "repeat", "wave"], key=lambda s: s.map(order)
                              if s.name == "design" else s).reset_index(drop=True)
    overtopping.with_spec_names(table).to_csv(snakemake.output.csv, index=False,
                                              float_format="%.10g")
    overtopping.with_spec_names(waves).to_csv(snakemake.output.per_wave, index=False,
                                              float_format="%.10g")
    incident = []
    for name in names:
        with open_dataset(gauge_files[name, 0]) as ds:
            level = ds["flume_level"].values if "flume_level" in ds else None
            incident.append(wave_report.report(name, ds["time"].values, ds["eta"].values,
                                               scenes[name], window, flume_level=level))
    pd.DataFrame(incident, columns=list(wave_report.COLUMNS)).to_csv(
        snakemake.output.waves, index=False, float_format="%.10g")
    preset = Path(snakemake.output.csv).parents[1].name
    Path(snakemake.output.md).write_text(overtopping.to_markdown(
        table, window, snakemake.params.baseline, title=f"Overtopping, preset {preset}"))
    for _, row in table.iterrows():
        log.info("%s: V = %.4g m2 [%.4g, %.4g], q = %.4g m2/s, increase %.4g %% [%.4g, "
                 "%.4g]", row["design"], row["overtopping_volume_m2"],
                 row["volume_ci_low_m2"], row["volume_ci_high_m2"], row["isph_q_m2_s"],
                 row["increase_pct"], row["increase_ci_low_pct"], row["increase_ci_high_pct"])
    for row in incident:
        log.info("%s: incident first harmonic %.4g m (Fenton %.4g), K_r %.3g, mean level "
                 "drift %.4g m", row["design"], row["incident_height_m"],
                 row["fenton_first_harmonic_m"], row["reflection_coefficient"],
                 row["mean_level_drift_m"])


if __name__ == "__main__":
    main()
