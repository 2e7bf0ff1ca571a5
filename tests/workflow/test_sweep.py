"""Parametric sweeps in the workflow (config `sweeps:`): the points the shipped sweeps
plan and the scenes they generate, a bad sweep refused naming the sweep and the parameter
before any job, and the test preset's sweep end to end."""

import numpy as np
import pandas as pd
import pytest
import yaml

from isph.analysis.sweep import SWEEP_COLUMNS
from isph.io import open_dataset

from .helpers import job_counts, snakemake, workflow_copy


def test_the_shipped_sweeps_plan_their_points():
    proc = snakemake("-n", "--forceall", "--cores", "2", "sweep")
    assert proc.returncode == 0, proc.output
    # freeboard: 4 crest levels of the caisson and of the porous design, the 0.02 m ones
    # being the designs as they stand; armour slope: 4 slopes, 1:1.5 the porous design
    # itself; wave height: 4 heights of both, 0.105 m the designs themselves
    # each point with the paper preset's three repeats
    counts = job_counts(proc.output)
    assert counts["simulate_sweep"] == 3 * (3 + 3 + 3 + 3 + 3)
    assert counts["simulate"] == 2 * 3  # the designs' own runs, porous and vertical r0-r2
    assert counts["sweep_analyse"] == 3
    for point in ("vertical@crest_level=0", "porous@crest_level=0.06",
                  "porous@armour_slope=3", "vertical@height=0.12"):
        assert f"/{point}/r0/gauges.nc" in proc.output
    assert "sweeps/armour_slope/porous@armour_slope=1.5/" not in proc.output
    assert "results/paper/sweeps/freeboard.csv" in proc.output


def test_a_point_scene_carries_its_parameter(tmp_path):
    wf = workflow_copy(tmp_path / "wf")
    target = "results/paper/sweeps/freeboard/vertical@crest_level=0.06/r0/scene.yaml"
    proc = snakemake("--cores", "1", target, cwd=wf)
    assert proc.returncode == 0, proc.output
    scene = yaml.safe_load((wf / target).read_text())
    assert scene["name"] == "vertical@crest_level=0.06" and "seed" not in scene
    assert scene["breakwater"]["crest_level"] == 0.06
    assert scene["overtopping"]["z_min"] == 0.06  # the line follows the crest
    caisson = [s for s in scene["solids"] if s.get("source") == "breakwater"][0]["polygon"]
    assert max(z for _, z in caisson) == 0.06


BAD_SWEEPS = [
    ({"design": "porous", "parameters": {"breakwater.crest": [0.04]}},
     "config: sweeps.bad.parameters (breakwater.crest = 0.04, point porous@crest=0.04) "
     "with preset 'paper': breakwater.crest: unknown key"),
    ({"design": "porous", "parameters": {"paddle.height": [-0.1]}},
     "config: sweeps.bad.parameters (paddle.height = -0.1, point porous@height=-0.1) with "
     "preset 'paper': paddle.height: -0.1 is less than or equal to the minimum of 0"),
    ({"design": "vertical", "parameters": {"breakwater.crest_level": [-0.02]}},
     "breakwater.crest_level: -0.02 m puts the crest below the still water"),
    ({"design": "porous", "parameters": {"breakwater.toe_x": [-0.3]}},
     "point porous@toe_x=-0.3) with preset 'paper': breakwater.toe_x: -0.3 m with "
     "armour_slope 1.5 and berm_width 0.05 m reaches x = 0.2 m: the armour would run "
     "through the caisson"),
    ({"design": "porous", "combine": "zip",
      "parameters": {"paddle.height": [0.1, 0.12], "breakwater.crest_level": [0.02]}},
     "config: sweeps.bad.parameters: zipped lists differ in length"),
    ({"design": "porous", "parameters": {"paddle.period": [1.2, 1.6]}},
     "config: sweeps.bad.parameters.paddle.period: not a design parameter"),
]


@pytest.mark.parametrize("bad, message", BAD_SWEEPS, ids=range(len(BAD_SWEEPS)))
def test_a_bad_sweep_is_refused_naming_the_sweep_and_the_parameter(tmp_path, bad, message):
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump({"sweeps": {"bad": bad}}))
    proc = snakemake("-n", "--cores", "2", "sweep", "--configfile", str(path))
    assert proc.returncode != 0
    assert message in proc.output, proc.output
    assert "rule simulate" not in proc.output


@pytest.fixture(scope="module")
def sweep_run(tmp_path_factory):
    """The test config's sweep `crest` (two crest levels of the caisson against the
    porous design) on the test preset, shortened to 1 simulated second and one repeat to
    keep the suite short (the repeats are pooled as in the summary, which
    test_end_to_end.py checks with two)."""
    wf = workflow_copy(tmp_path_factory.mktemp("sweep") / "wf")
    (wf / "short.yaml").write_text(
        "presets:\n  test: {dx: 0.04, duration: 1.0, output_interval: 0.1, "
        "gauge_interval: 0.02, repeats: 1}\n")
    proc = snakemake("results/test/sweeps/crest.csv", "--cores", "2", "--configfile",
                     "config/test/config.yaml", "short.yaml", cwd=wf)
    assert proc.returncode == 0, proc.output
    return wf, proc


def test_the_test_sweep_runs_end_to_end(sweep_run):
    wf, proc = sweep_run
    # vertical@0.02 and porous@0.02 are the designs as they stand: their own runs
    assert job_counts(proc.output)["simulate_sweep"] == 2
    assert job_counts(proc.output)["simulate"] == 2
    table = pd.read_csv(wf / "results/test/sweeps/crest.csv")
    assert list(table.columns) == ["breakwater.crest_level", *SWEEP_COLUMNS]
    assert list(table["point"]) == ["vertical@crest_level=0.02", "vertical@crest_level=0.04"]
    assert list(table["compare_with"]) == ["porous@crest_level=0.02",
                                           "porous@crest_level=0.04"]
    assert (table["n_repeats"] == 1).all()
    # EurOtop's vertical wall: q falls as exp(-2.78 Rc/H) with the freeboard
    q = table["eurotop_q_m2_s"].to_numpy()
    assert q[1] / q[0] == pytest.approx(2.718281828 ** (-2.78 * 0.02 / 0.105), rel=1e-6)
    # the volume is the run's window volume
    row = table.iloc[1]
    vols = []
    for k in range(1):
        run = wf / f"results/test/sweeps/crest/vertical@crest_level=0.04/r{k}"
        with open_dataset(run / "gauges.nc") as g:
            t, v = g.time.values, g.overtopping_volume.values
        t0, t1 = row["window_start_s"], row["window_end_s"]
        vols.append(np.interp(t1, t, v) - np.interp(t0, t, v))
    assert row["overtopping_volume_m2"] == pytest.approx(vols[0], abs=1e-12)
    png = (wf / "results/test/sweeps/crest.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    assert (wf / "results/test/sweeps/crest.pdf").read_bytes()[:5] == b"%PDF-"
