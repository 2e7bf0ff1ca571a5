"""Snakemake script of rule `study_analyse`: the speed–accuracy table, the convergence of
the resolution series and the Pareto figure of the study (isph.analysis.study, the window
of isph.analysis.overtopping.records_window, the figure of isph.analysis.figures).

Every run is read from its folder: gauges.nc (the overtopping volume), particles.nc (steps,
particles and the solver's wall time, global attributes) and Snakemake's benchmark.tsv
beside them (wall time and max RSS of the simulation job)."""

import logging
import sys
from pathlib import Path

from isph import scene as isph_scene
from isph.analysis import figures, overtopping, study

log = logging.getLogger("study")


def main():
    logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,
                        format="%(asctime)s study: %(message)s", datefmt="%H:%M:%S")
    p = snakemake.params
    inp = snakemake.input
    cases = [study.Case(**c) for c in p.cases]
    keys = [(r["case"], r["design"]) for r in p.runs]
    periods = {key: isph_scene.load(f).paddle.period for key, f in zip(keys, inp.scenes)}
    if len(set(periods.values())) != 1:
        sys.exit(f"study: the runs' wave periods differ ({periods}); the study needs one wave")
    period = next(iter(periods.values()))
    records, costs = {}, {}
    for key, r, gauges, particles in zip(keys, p.runs, inp.gauges, inp.particles):
        records[key] = study.read_volume(gauges)
        costs[key] = {**study.read_benchmark(Path(gauges).parent / "benchmark.tsv"),
                      **study.read_run(particles)}
        log.info("%s/%s: run %s, %s", *key, r["dir"], costs[key])
    window = overtopping.records_window(records, period, start=p.analysis["window_start"],
                                        threshold=p.analysis["threshold_m2"])
    log.info("window %.3f-%.3f s (%s), %d waves of T = %g s", window.start, window.end,
             window.rule, window.n_waves, window.period)
    volumes = study.window_volumes(records, window)
    waves = {k: overtopping.wave_volumes(t, v, window) for k, (t, v) in records.items()}
    table, conv = study.speed_accuracy(cases, list(p.designs), p.baseline, volumes, costs,
                                       window, wave_volumes=waves)
    out = snakemake.output
    table.to_csv(out.csv, index=False, float_format="%.10g")
    conv.to_csv(out.convergence, index=False, float_format="%.10g")
    preset = Path(out.csv).parents[1].name
    title = f"Speed and accuracy, preset {preset}"
    Path(out.md).write_text(study.to_markdown(table, conv, window, p.baseline, title=title))
    figures.save(figures.pareto_figure(table, p.baseline, title=title), out.png, dpi=p.dpi)
    for _, row in conv.iterrows():
        log.info("%s %s: %s, p = %s, extrapolated %s, GCI %s %% (%s)", row["quantity"],
                 row["design"], row["convergence"], row["order"], row["extrapolated"],
                 row["gci_fine_pct"], row["note"])


if __name__ == "__main__":
    main()
