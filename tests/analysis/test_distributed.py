"""The analysis of the workflow's `analyse` rule (isph.analysis.overtopping.analyse over
isph.io.open_gauges) on a dask.distributed LocalCluster, `dask.scheduler: local`: one
worker process reads the gauges.nc files and gives the same tables as the threaded
scheduler."""

import distributed
import numpy as np
import pandas as pd
import pytest
import xarray as xr

from isph import io
from isph.analysis import overtopping as ot
from isph.analysis import scheduler

from .test_overtopping import T, three_designs


@pytest.fixture(scope="module")
def run_dirs(tmp_path_factory):
    """Three designs' gauges.nc with the solver's time attributes (CF units, float s)."""
    root = tmp_path_factory.mktemp("gauges")
    dirs = []
    for name, (t, v) in three_designs().items():
        ds = xr.Dataset({"overtopping_volume": ("time", v),
                         "overtopping_rate": ("time", np.gradient(v, t))},
                        coords={"time": ("time", t, {"units": io.TIME_UNITS})},
                        attrs={"scene_name": name})
        (root / name).mkdir()
        ds.to_netcdf(root / name / "gauges.nc")
        dirs.append(root / name)
    return dirs


def analysis(dirs, setting, workers):
    """``(summary, waves, window, number of tasks the cluster ran)`` of the analysis with
    dask scheduler ``setting``; the count is None for dask's own schedulers."""
    with scheduler.compute_with(setting, workers) as client:
        gauges = io.open_gauges(dirs)
        if client is None:
            return (*ot.analyse(gauges, T, "porous"), None)
        with distributed.get_task_stream(client) as stream:
            result = ot.analyse(gauges, T, "porous")
        return (*result, len(stream.data))


def test_a_local_cluster_gives_the_tables_of_the_threaded_scheduler(run_dirs):
    summary, waves, window, _ = analysis(run_dirs, "threads", 2)
    on_cluster, waves_on_cluster, window_on_cluster, tasks = analysis(run_dirs, "local", 1)
    assert tasks > 0  # the gauge records were read on the cluster's worker
    pd.testing.assert_frame_equal(on_cluster, summary, check_exact=True)
    pd.testing.assert_frame_equal(waves_on_cluster, waves, check_exact=True)
    assert window_on_cluster == window
    assert list(summary["design"]) == ["porous", "vertical", "sloping"]
    assert summary["n_waves"].tolist() == [6, 6, 6] and len(waves) == 18
