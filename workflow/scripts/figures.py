"""Snakemake script of rule `figures`: the particle fields (shared colour scales), the
overtopping history, the gauge and probe records and the incident wave against Fenton's
of all designs of a preset (isph.analysis.figures)."""

import logging

import numpy as np
import pandas as pd

from isph import scene as isph_scene
from isph.analysis import figures
from isph.analysis.overtopping import Window
from isph.io import open_dataset

log = logging.getLogger("figures")


def load_inputs(names):
    """Scenes, particles (dask-backed), gauges, the summary, the per-wave table and the
    wave report; time in float seconds (isph.io.open_dataset)."""
    inp = snakemake.input
    scenes = {n: isph_scene.load(f) for n, f in zip(names, inp.scenes)}
    particles = {n: open_dataset(f, chunks={}) for n, f in zip(names, inp.particles)}
    gauges = {n: open_dataset(f).load() for n, f in zip(names, inp.gauges)}
    return (scenes, particles, gauges, pd.read_csv(inp.summary), pd.read_csv(inp.per_wave),
            pd.read_csv(inp.waves))


def field_figures(names, scenes, particles, records, wave):
    """Figs. 2–10: pick the instants of ``wave`` per design, then draw each quantity on
    colour limits shared by all designs; writes instants.csv."""
    p = snakemake.params
    instants, snaps = {}, {}
    for n in names:
        instants[n] = figures.pick_instants(particles[n], *records[n], scenes[n], wave)
        snaps[n] = {key: figures.snapshot(particles[n], instants[n][key])
                    for key in ("interaction", "overtopping")}
        log.info("%s: %s", n, instants[n])
    pd.DataFrame([{"design": n, "wave_start_s": wave[0], "wave_end_s": wave[1],
                   "interaction_s": instants[n]["interaction"],
                   "overtopping_s": instants[n]["overtopping"],
                   "overtopped": instants[n]["overtopped"]} for n in names]
                 ).to_csv(snakemake.output.instants, index=False, float_format="%.6g")
    for kind in p.kinds:
        values = [figures.field_values(snap, kind, scenes[n].rho0, scenes[n].gravity,
                                       scenes[n].nu)
                  for n in names for snap in snaps[n].values()]
        limits = figures.colour_limits(values, kind)
        log.info("%s colour limits: %s", kind, limits)
        for n in names:
            note = "" if instants[n]["overtopped"] else " (no overtopping in this wave)"
            title = f"{n}: {figures.QUANTITIES[kind]['title']}{note}"
            fig = figures.plot_field(snaps[n], kind, limits, scenes[n], p.window, title)
            figures.save(fig, snakemake.output[f"{kind}_{n}"], dpi=p.dpi)


def main():
    logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,
                        format="%(asctime)s figures: %(message)s", datefmt="%H:%M:%S")
    p = snakemake.params
    names = list(p.names)
    scenes, particles, gauges, summary, waves, report = load_inputs(names)
    first = summary.iloc[0]
    window = Window(start=float(first["window_start_s"]), end=float(first["window_end_s"]),
                    n_waves=int(first["n_waves"]),
                    period=scenes[p.baseline].paddle.period,
                    rule="from the summary")
    records = {n: (gauges[n]["time"].values,
                   np.nan_to_num(gauges[n]["overtopping_volume"].values)) for n in names}
    wave = figures.choose_wave(waves, window)
    log.info("wave for the field figures: %.3f-%.3f s", *wave)
    field_figures(names, scenes, particles, records, wave)
    figures.save(figures.plot_overtopping(records, summary, waves, window, p.baseline),
                 snakemake.output.overtopping, dpi=p.dpi)
    figures.save(figures.plot_gauges(gauges), snakemake.output.gauges, dpi=p.dpi)
    base = scenes[p.baseline]
    figures.save(figures.plot_probes(gauges, base.rho0, base.gravity),
                 snakemake.output.probes, dpi=p.dpi)
    reports = {row["design"]: row for row in report.to_dict("records")}
    figures.save(figures.plot_incident_wave(gauges, scenes, reports),
                 snakemake.output.incident, dpi=p.dpi)
    log.info("done")


if __name__ == "__main__":
    main()
