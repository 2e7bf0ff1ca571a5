"""End to end on the tiny test configuration (config/test/config.yaml: the three designs at
dx = 0.04 m for 2 simulated seconds), in a copy of the workflow: simulations, the table,
the figures and the report, checked against the run's own data."""

import re
import time

import numpy as np
import pandas as pd
import pytest
import yaml

from isph.analysis import eurotop
from isph.analysis.overtopping import SUMMARY_COLUMNS
from isph.io import open_dataset

from .helpers import snakemake, workflow_copy

DESIGNS = ["porous", "vertical", "sloping"]
REPEATS = 2  # the test preset's
FIGURES = (["fig01_setups"]
           + [f"fig{2 + i + 3 * k:02d}_{kind}_{name}"
              for k, kind in enumerate(("velocity", "pressure", "turbulence"))
              for i, name in enumerate(DESIGNS)]
           + ["fig11_overtopping", "fig12_gauges", "fig13_probes", "fig14_incident"])


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    wf = workflow_copy(tmp_path_factory.mktemp("e2e") / "wf")
    start = time.perf_counter()
    proc = snakemake("--cores", "2", "--configfile", "config/test/config.yaml", cwd=wf)
    assert proc.returncode == 0, proc.output
    report = snakemake("--configfile", "config/test/config.yaml", "--report",
                       "results/report.html", cwd=wf)
    assert report.returncode == 0, report.output
    return wf, proc, time.perf_counter() - start


def test_every_design_ran_with_the_test_preset(run):
    wf, proc, _ = run
    for name in DESIGNS:
        first = None
        for k in range(REPEATS):
            d = wf / "results/test" / name / f"r{k}"
            scene = yaml.safe_load((d / "scene.yaml").read_text())
            assert (scene["name"], scene["dx"], scene["duration"]) == (name, 0.04, 2.0)
            assert scene.get("seed") == (k if k else None)  # r0 as drawn, rk seed k
            particles = open_dataset(d / "particles.nc")
            assert particles.attrs["scene_name"] == name
            assert particles.attrs["seed"] == (k if k else -1)
            np.testing.assert_allclose(particles.time.values[[0, -1]], [0.0, 2.0],
                                       atol=1e-12)
            assert particles.sizes["time"] == 21  # every 0.1 s
            command = (f"isph run results/test/{name}/r{k}/scene.yaml --out "
                       f"results/test/{name}/r{k} --share-cores results/.core_share")
            assert particles.attrs["history"].endswith(f"run of scene '{name}' (command: "
                                                       f"{command})")
            # the repeats start from lattices apart by at most 0.01 dx and end apart
            x = particles["x"].isel(time=[0, -1]).values
            if first is None:
                first = x
            else:
                start, end = np.nanmax(np.abs(x - first), axis=1)
                assert 0 < start <= 0.01 * 0.04 * (1 + 1e-9) and end > start
            log = (d / "simulate.log").read_text()
            # run locally: each job starts on its one thread with numba's pool as large as
            # --cores, sharing them with the others (threads.share_idle_cores)
            assert "--share-cores results/.core_share with NUMBA_NUM_THREADS=2 (job " \
                   "threads 1)" in log and " steps in " in log
            assert re.search(r"isph: threads: [12] \(\d runs? sharing 2 cores\)", log), log
            bench = pd.read_csv(d / "benchmark.tsv", sep="\t")
            assert bench.loc[0, "s"] > 0


def test_the_table_agrees_with_the_gauge_records(run):
    wf, _, _ = run
    table = pd.read_csv(wf / "results/test/summary/overtopping.csv")
    # SPEC §5's name for the design column, `variant`, stands beside it with the same names
    assert list(table.columns) == ["design", "variant"] + list(SUMMARY_COLUMNS)[1:]
    assert list(table["design"]) == DESIGNS and list(table["variant"]) == DESIGNS
    rows = table.set_index("design")
    t0, t1 = rows["window_start_s"].iloc[0], rows["window_end_s"].iloc[0]
    assert (rows["window_start_s"] == t0).all() and (rows["window_end_s"] == t1).all()
    # whole periods of T = 1.4 s within the 2 s of record, or what remains if none fits
    n = rows["n_waves"].iloc[0]
    assert n == int((2.0 - t0) / 1.4 + 1e-9)
    assert t1 == pytest.approx(t0 + 1.4 * n if n else 2.0)
    assert (rows["n_repeats"] == REPEATS).all()
    for name in DESIGNS:
        expected = []  # the mean over repeats of each repeat's window volume
        for k in range(REPEATS):
            g = open_dataset(wf / "results/test" / name / f"r{k}" / "gauges.nc")
            t, v = g.time.values, g.overtopping_volume.values
            expected.append(np.interp(t1, t, v) - np.interp(t0, t, v))
        expected = np.mean(expected)
        assert rows.loc[name, "overtopping_volume_m2"] == pytest.approx(expected, abs=1e-12)
        assert rows.loc[name, "isph_q_m2_s"] == pytest.approx(expected / (t1 - t0), abs=1e-12)
    # references of SPEC §3 and the EurOtop estimates of the configured structure types
    assert rows.loc["vertical", "paper_increase_pct"] == 55
    assert rows.loc["sloping", "liu_increase_pct"] == 100
    assert rows.loc["porous", "eurotop_q_m2_s"] == pytest.approx(
        eurotop.mean_discharge("armoured_crown_wall", 0.02, 0.105, 1.4, gamma_f=0.40), rel=1e-8)
    assert rows.loc["vertical", "eurotop_q_m2_s"] == pytest.approx(3.137756e-3, rel=1e-6)
    assert rows.loc["sloping", "eurotop_type"] == "smooth_slope"
    md = (wf / "results/test/summary/overtopping.md").read_text()
    assert md.count("\n| ") == 1 + len(DESIGNS) and "Analysis window" in md
    per_wave = pd.read_csv(wf / "results/test/summary/per_wave.csv")
    assert list(per_wave.columns) == ["design", "variant", "repeat", "wave", "t_start_s",
                                      "t_end_s", "volume_m2"]
    assert set(per_wave["design"]) <= set(DESIGNS)
    assert (per_wave["variant"] == per_wave["design"]).all()
    assert len(per_wave) == len(DESIGNS) * REPEATS * n
    # the wave report: one row per design, Fenton's reference of the paddle's wave
    from isph.analysis import wave_report, waves

    report = pd.read_csv(wf / "results/test/summary/waves.csv")
    assert list(report.columns) == list(wave_report.COLUMNS)
    assert list(report["design"]) == DESIGNS
    assert (report["level_gauge"] == "g-4.0").all()
    ref = waves.fenton(0.105, 1.4, 0.28)
    np.testing.assert_allclose(report["fenton_first_harmonic_m"], ref.first_harmonic)
    np.testing.assert_allclose(report["fenton_length_m"], ref.length)
    # the flume's level from its water, recorded over the whole window for every design
    level = report[["flume_level_min_m", "flume_level_mean_m", "flume_level_max_m"]]
    assert np.isfinite(level.values).all()


def test_every_figure_as_png_and_pdf(run):
    wf, _, _ = run
    folder = wf / "results/test/figures"
    for stem in FIGURES:
        png = (folder / f"{stem}.png").read_bytes()
        assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10_000, stem
        assert (folder / f"{stem}.pdf").read_bytes()[:5] == b"%PDF-", stem
    instants = pd.read_csv(folder / "instants.csv")
    assert list(instants["design"]) == DESIGNS
    assert (instants["interaction_s"] <= instants["overtopping_s"]).all()


def test_the_report_gathers_figures_and_table_with_captions(run):
    wf, _, _ = run
    html = (wf / "results/report.html").read_text()
    for stem in FIGURES:
        assert f"{stem}.png" in html
    assert "overtopping.csv" in html
    assert "reconstruction from the numbers the paper states" in html  # Fig. 1 caption
    assert "Velocity magnitude" in html


def test_a_finished_run_has_nothing_left_to_do(run):
    wf, _, _ = run
    proc = snakemake("-n", "--cores", "2", "--configfile", "config/test/config.yaml", cwd=wf)
    assert proc.returncode == 0 and "Nothing to be done" in proc.output, proc.output
