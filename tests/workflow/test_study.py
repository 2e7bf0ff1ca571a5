"""The speed–accuracy study (`snakemake study`): its plan, bad study entries refused naming
the key, and the whole study end to end on the tiny test configuration."""

import time

import numpy as np
import pandas as pd
import pytest
import yaml

from isph.analysis.study import CONVERGENCE_COLUMNS, TABLE_COLUMNS
from isph.io import open_dataset

from .helpers import ROOT, job_counts, snakemake, workflow_copy

CONFIG = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
CASES = ["dx0.02", "dx0.015", "dx0.01", "dt0.5", "dt1.333", "tol1e-04", "tol1e-08"]


def test_the_study_config():
    assert CONFIG["study"] == {"designs": ["porous", "vertical"],
                               "resolutions": [0.02, 0.015, 0.01],
                               "time_step_factors": [0.5, 1.0, 1.333],
                               "tolerances": [1.0e-4, 1.0e-6, 1.0e-8], "reuse_runs": True}


def test_the_study_schema_defaults_are_the_shipped_study():
    # a config that leaves a study key out plans the study config.yaml ships (whose
    # time-step factors the presets' cfl of 0.375 allows), as docs/workflow.md gives it
    schema = yaml.safe_load((ROOT / "workflow" / "schemas" / "config.schema.yaml").read_text())
    study = schema["properties"]["study"]["properties"]
    assert {key: spec["default"] for key, spec in study.items()} == CONFIG["study"]
    cfl = max(p["time_step"]["cfl"] for p in CONFIG["presets"].values() if "time_step" in p)
    assert max(CONFIG["study"]["time_step_factors"]) * cfl <= 0.5


def test_the_study_plans_two_designs_over_seven_cases():
    proc = snakemake("-n", "--forceall", "--cores", "2", "study")
    assert proc.returncode == 0, proc.output
    # 2 designs × (3 resolutions + 2 time-step factors + 2 tolerances) = 14 simulations;
    # dx0.02 is preset quick's run and dx0.01 preset paper's, which the study takes
    assert job_counts(proc.output) == {"prepare_scene": 4, "simulate": 4,
                                       "prepare_study_scene": 10, "simulate_study": 10,
                                       "study_analyse": 1, "study": 1}
    for design in ("porous", "vertical"):
        for case in CASES[1:2] + CASES[3:]:
            for f in ("scene.yaml", "particles.nc", "gauges.nc", "benchmark.tsv"):
                assert f"results/paper/study/{design}/{case}/{f}" in proc.output
        for case in ("dx0.02", "dx0.01"):
            assert f"results/paper/study/{design}/{case}/" not in proc.output
        assert f"results/quick/{design}/r0/gauges.nc" in proc.output
        assert f"results/paper/{design}/r0/gauges.nc" in proc.output
    assert "results/paper/study/sloping" not in proc.output
    for name in ("speed_accuracy.csv", "speed_accuracy.md", "convergence.csv", "pareto.png",
                 "pareto.pdf"):
        assert f"results/paper/study/{name}" in proc.output


def test_without_reuse_every_case_runs_in_the_study_folder(tmp_path):
    path = tmp_path / "noreuse.yaml"
    path.write_text("study: {reuse_runs: false}\n")
    proc = snakemake("-n", "--forceall", "--cores", "2", "study", "--configfile", str(path))
    assert proc.returncode == 0, proc.output
    assert job_counts(proc.output) == {"prepare_study_scene": 14, "simulate_study": 14,
                                       "study_analyse": 1, "study": 1}
    assert "results/paper/study/porous/dx0.01/gauges.nc" in proc.output


def test_the_default_target_does_not_run_the_study():
    proc = snakemake("-n", "--forceall", "--cores", "2")
    assert proc.returncode == 0, proc.output
    assert "study" not in proc.output


BAD_STUDY = [
    ({"study": {"resolutions": [0.02, 0.01]}},
     "config: study.resolutions: [0.02, 0.01] is too short"),
    ({"study": {"resolutions": [0.02, 0.02, 0.01]}},
     "config: study.resolutions: [0.02, 0.02, 0.01] has non-unique elements"),
    ({"study": {"resolutions": [0.02, "fine", 0.01]}},
     "config: study.resolutions[1]: 'fine' is not of type 'number'"),
    ({"study": {"tolerance": [1.0e-4]}},
     "config: study.tolerance: unknown key (did you mean 'tolerances'?)"),
    ({"study": {"tolerances": [0.5]}},
     "config: study.tolerances[0]: 0.5 is greater than the maximum of 0.1"),
    ({"study": {"time_step_factors": [0.5, 2.0]}},
     "config: study.time_step_factors[1] (case dt2) applied to config/designs/porous.yaml "
     "with preset 'paper': time_step.cfl: 0.75 is greater than the maximum of 0.5"),
    ({"study": {"designs": ["porous", "rubble"]}},
     "config: study.designs[1]: 'rubble' is not one of the designs (porous, vertical, "
     "sloping)"),
    ({"study": {"designs": ["vertical"]}},
     "config: study.designs: ['vertical'] must include the baseline 'porous'"),
    ({"study": {"reuse_runs": "yes"}},
     "config: study.reuse_runs: 'yes' is not of type 'boolean'"),
]


@pytest.mark.parametrize("bad, message", BAD_STUDY, ids=[
    next(iter(b["study"])) + str(i) for i, (b, _) in enumerate(BAD_STUDY)])
def test_a_bad_study_entry_is_refused_naming_the_key(tmp_path, bad, message):
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(bad))
    proc = snakemake("-n", "--cores", "2", "study", "--configfile", str(path))
    assert proc.returncode != 0
    assert message in proc.output, proc.output
    assert "rule simulate" not in proc.output


# --- end to end on the test configuration -----------------------------------------------

TEST_CASES = ["dx0.05", "dx0.045", "dx0.04", "dt2", "tol1e-04"]
DESIGNS = ["porous", "vertical"]


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    wf = workflow_copy(tmp_path_factory.mktemp("study") / "wf")
    # the test preset for 1 simulated second: nothing overtops yet, the plumbing is checked
    (wf / "short.yaml").write_text(
        "presets:\n  test: {dx: 0.04, duration: 1.0, output_interval: 0.1, "
        "gauge_interval: 0.02}\n")
    start = time.perf_counter()
    proc = snakemake("--cores", "2", "study", "--configfile", "config/test/config.yaml",
                     "short.yaml", cwd=wf)
    assert proc.returncode == 0, proc.output
    return wf, proc, time.perf_counter() - start


def run_dir(wf, case, design):
    # dx0.04 is the test preset's own run, which the study takes
    if case == "dx0.04":
        return wf / "results/test" / design / "r0"
    return wf / "results/test/study" / design / case


def test_the_study_ran_every_case_of_the_test_config(run):
    wf, proc, _ = run
    assert job_counts(proc.output) == {"prepare_scene": 2, "simulate": 2,
                                       "prepare_study_scene": 8, "simulate_study": 8,
                                       "study_analyse": 1, "study": 1}
    assert not (wf / "results/test/study/porous/dx0.04").exists()
    for design in DESIGNS:
        scene = yaml.safe_load((run_dir(wf, "dt2", design) / "scene.yaml").read_text())
        assert (scene["name"], scene["dx"], scene["duration"]) == (design, 0.05, 1.0)
        assert scene["time_step"] == {"cfl": 0.5, "force_factor": 0.5, "dt_max": 0.004,
                                      "dt_min": 1.0e-6}
        scene = yaml.safe_load((run_dir(wf, "tol1e-04", design) / "scene.yaml").read_text())
        assert scene["pressure_solver"]["tolerance"] == 1.0e-4 and scene["dx"] == 0.05
        assert scene["time_step"]["cfl"] == 0.25
        scene = yaml.safe_load((run_dir(wf, "dx0.05", design) / "scene.yaml").read_text())
        assert scene["dx"] == 0.05 and scene["pressure_solver"]["tolerance"] == 1.0e-6
        log = (run_dir(wf, "dx0.05", design) / "simulate.log").read_text()
        assert "NUMBA_NUM_THREADS=1" in log and " steps in " in log


def test_the_table_agrees_with_the_runs(run):
    wf, _, _ = run
    table = pd.read_csv(wf / "results/test/study/speed_accuracy.csv")
    assert list(table.columns) == list(TABLE_COLUMNS)
    assert list(table["case"]) == [c for c in TEST_CASES for _ in DESIGNS]
    assert list(table["design"]) == DESIGNS * len(TEST_CASES)
    assert list(table["series"][::2]) == ["resolution"] * 3 + ["time_step", "tolerance"]
    assert list(table["dx_m"][::2]) == [0.05, 0.045, 0.04, 0.05, 0.05]
    t0, t1 = table["window_start_s"].iloc[0], table["window_end_s"].iloc[0]
    assert (table["window_start_s"] == t0).all() and (table["window_end_s"] == t1).all()
    for _, row in table.iterrows():
        d = run_dir(wf, row["case"], row["design"])
        with open_dataset(d / "particles.nc") as p:
            assert row["n_steps"] == p.attrs["n_steps"]
            assert row["particles"] == p.sizes["particle"]
            assert row["solver_wall_time_s"] == pytest.approx(p.attrs["wall_time_s"])
        bench = pd.read_csv(d / "benchmark.tsv", sep="\t")
        assert row["wall_time_s"] == pytest.approx(bench.loc[0, "s"])
        assert row["max_rss_mb"] == pytest.approx(bench.loc[0, "max_rss"])
        with open_dataset(d / "gauges.nc") as g:
            t, v = g.time.values, g.overtopping_volume.values
        expected = np.interp(t1, t, v) - np.interp(t0, t, v)
        assert row["overtopping_volume_m2"] == pytest.approx(expected, abs=1e-12)
    rows = table.set_index(["case", "design"])
    # fewer particles on the coarser lattice, fewer steps with the doubled time step
    assert rows.loc[("dx0.05", "porous"), "particles"] < rows.loc[("dx0.04", "porous"),
                                                                  "particles"]
    assert rows.loc[("dt2", "vertical"), "n_steps"] < rows.loc[("dx0.05", "vertical"),
                                                               "n_steps"]


def test_the_convergence_of_a_study_without_overtopping(run):
    wf, _, _ = run
    conv = pd.read_csv(wf / "results/test/study/convergence.csv", keep_default_na=False,
                       na_values=[""])
    assert list(conv.columns) == list(CONVERGENCE_COLUMNS)
    assert list(zip(conv["quantity"], conv["design"])) == [
        ("overtopping_volume_m2", "porous"), ("overtopping_volume_m2", "vertical"),
        ("increase_pct", "vertical")]
    # in one simulated second no wave reaches the structures: every volume is 0, so the
    # order is undefined, with a note, and the increase over a zero baseline is missing
    assert list(conv["convergence"]) == ["undefined"] * 3
    assert conv["order"].isna().all() and conv["gci_fine_pct"].isna().all()
    assert conv.loc[0, "note"].startswith("no order of convergence: two grids give the same")
    assert conv.loc[2, "note"] == "a value of the series is missing (NaN)"
    assert list(conv["dx_fine_m"]) == [0.04] * 3 and list(conv["dx_coarse_m"]) == [0.05] * 3


def test_the_markdown_and_the_figure(run):
    wf, _, _ = run
    folder = wf / "results/test/study"
    md = (folder / "speed_accuracy.md").read_text()
    assert md.startswith("## Speed and accuracy, preset test\n")
    assert sum(line.startswith(("| dx", "| dt", "| tol")) for line in md.splitlines()) == 10
    assert "Analysis window:" in md
    png = (folder / "pareto.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10_000
    assert (folder / "pareto.pdf").read_bytes()[:5] == b"%PDF-"
    assert "window" in (folder / "study.log").read_text()
    proc = snakemake("-n", "--cores", "2", "study", "--configfile", "config/test/config.yaml",
                     "short.yaml", cwd=wf)
    assert proc.returncode == 0 and "Nothing to be done" in proc.output, proc.output
