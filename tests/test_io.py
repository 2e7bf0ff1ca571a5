"""Run outputs: CF-described datasets, streamed; checkpoints and --resume."""

import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import xarray as xr
import yaml

from isph import cli, io


def small_tank(tank_scene, duration=0.2, **extra):
    scene = tank_scene(dx=0.025, width=0.5, depth=0.2, duration=duration,
                       gauges=[{"name": "mid", "x": 0.25}, {"name": "side", "x": 0.05}],
                       probes=[{"name": "mid_depth", "x": 0.25, "z": 0.1}], **extra)
    scene["output_interval"] = 0.05
    scene["gauge_interval"] = 0.01
    return scene


def test_round_trip_of_every_variable_and_attribute(tmp_path, tank_scene):
    path = tmp_path / "tank.yaml"
    path.write_text(yaml.safe_dump(small_tank(tank_scene, duration=0.1)))
    sim = cli.run(path, tmp_path / "run", progress=False)
    P = sim.particles
    particles, gauges = io.open_run(tmp_path / "run")
    last = particles.isel(time=-1)
    for name in ("x", "z", "u", "w", "p", "rho", "nu_t"):
        np.testing.assert_array_equal(last[name].values[P.ids],
                                      getattr(P, name).astype(np.float32))
        assert particles[name].encoding["zlib"] and particles[name].dtype == np.float32
        assert particles[name].encoding["chunksizes"] == (1, P.n_total)
    np.testing.assert_array_equal(particles.kind.values[P.ids], P.kind)
    np.testing.assert_allclose(particles.time.values, [0.0, 0.05, 0.1], atol=1e-15)
    np.testing.assert_allclose(gauges.time.values, np.arange(11) * 0.01, atol=1e-15)
    meta = sim.metadata()
    for key, value in meta.items():
        assert particles.attrs[key] == value and gauges.attrs[key] == value
    assert yaml.safe_load(particles.attrs["scene"]) == sim.scene.data
    assert particles.attrs["isph_version"] and particles.attrs["platform"]
    assert particles.design.item() == "tank"
    assert list(gauges.gauge_name.values) == ["mid", "side"]
    np.testing.assert_array_equal(gauges.gauge_x.values, [0.25, 0.05])
    assert gauges.sizes["time"] == 11 and gauges.overtopping_volume.units == "m2"
    # the flume's level from its water is written at every sample (a closed tank: 0)
    assert gauges.flume_level.units == "m"
    np.testing.assert_array_equal(gauges.flume_level.values, 0.0)


def test_cf_attributes(tmp_path, tank_scene):
    path = tmp_path / "tank.yaml"
    path.write_text(yaml.safe_dump(small_tank(tank_scene, duration=0.02)))
    cli.run(path, tmp_path / "run", progress=False)
    for name, feature in (("particles.nc", "trajectory"), ("gauges.nc", "timeSeries")):
        ds = xr.open_dataset(tmp_path / "run" / name, decode_cf=False)
        assert ds.attrs["Conventions"] == "CF-1.10" and ds.attrs["featureType"] == feature
        for var in ds.variables.values():
            assert "long_name" in var.attrs, var.name
            if var.dtype.kind == "f":
                assert "units" in var.attrs, var.name
        if name == "particles.nc":
            assert ds.kind.attrs["flag_meanings"] == "fluid wall paddle"
            assert list(ds.kind.attrs["flag_values"]) == [0, 1, 2]
            assert ds.status.attrs["flag_meanings"] == "active overtopped left_domain"
            assert ds.particle.attrs["cf_role"] == "trajectory_id"
        else:
            assert ds.gauge_name.attrs["cf_role"] == "timeseries_id"



def test_time_reads_as_float_seconds_of_simulated_time(tmp_path, tank_scene):
    """The files' time units are CF's "seconds since <epoch>", which xarray would decode to
    datetimes; the readers give float seconds from the start of the run."""
    path = tmp_path / "tank.yaml"
    path.write_text(yaml.safe_dump(small_tank(tank_scene, duration=0.02)))
    cli.run(path, tmp_path / "run", progress=False)
    with xr.open_dataset(tmp_path / "run" / "gauges.nc") as bare:
        assert bare.time.dtype.kind == "M"  # what decode_times=False avoids
    particles, gauges = io.open_run(tmp_path / "run")
    several = io.open_gauges([tmp_path / "run"])
    one = io.open_dataset(tmp_path / "run" / "particles.nc")
    for ds, expected in ((particles, [0.0, 0.02]), (one, [0.0, 0.02]),
                         (gauges, [0.0, 0.01, 0.02]), (several, [0.0, 0.01, 0.02])):
        assert ds.time.dtype == np.float64
        np.testing.assert_allclose(ds.time.values, expected, atol=1e-15)
        assert ds.time.attrs["units"] == io.TIME_UNITS

@pytest.mark.slow
def test_killed_run_leaves_nothing_complete_and_resume_matches(tmp_path, tank_scene):
    scene = small_tank(tank_scene, duration=1.0, checkpoint_interval=0.1)
    path = tmp_path / "tank.yaml"
    path.write_text(yaml.safe_dump(scene))
    out = tmp_path / "killed"
    proc = subprocess.Popen([sys.executable, "-m", "isph", "run", str(path), "--out",
                             str(out), "--quiet"], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    while io.latest_checkpoint(out) is None or \
            int(io.latest_checkpoint(out).name) < 150:
        assert proc.poll() is None, "the run ended before it could be killed"
        assert time.time() < deadline
        time.sleep(0.05)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    assert not (out / "particles.nc").exists() and not (out / "gauges.nc").exists()
    t_ckpt = float(io.load_state(io.latest_checkpoint(out))["t"])
    assert 0.0 < t_ckpt < 1.0

    resumed = cli.run(path, out, progress=False, resume=True)
    whole = cli.run(path, tmp_path / "whole", progress=False)
    assert resumed.n_steps == whole.n_steps
    for name in ("x", "z", "u", "w", "p"):
        a, b = getattr(resumed.particles, name), getattr(whole.particles, name)
        assert np.abs(a - b).max() <= (1e-9 if name in "xz" else 1e-6)
    r, rg = io.open_run(out)
    w, wg = io.open_run(tmp_path / "whole")
    np.testing.assert_array_equal(r.time.values, w.time.values)
    for name in ("x", "z", "p"):
        np.testing.assert_allclose(r[name].values, w[name].values, atol=1e-6, rtol=0)
    # the gauge samples are written in blocks (io.GAUGE_BLOCK) and at each checkpoint:
    # the resumed record has every sample once, as the uninterrupted one
    assert rg.sizes["time"] == wg.sizes["time"] == 101
    np.testing.assert_allclose(rg.time.values, np.arange(101) * 0.01, atol=1e-12)
    np.testing.assert_allclose(rg.eta.values, wg.eta.values, atol=1e-6, rtol=0)
    assert not (out / "checkpoint").exists()


def test_a_second_checkpoint_of_a_step_never_leaves_latest_naming_a_missing_folder(
        tmp_path, tank_scene, monkeypatch):
    from isph.scene import from_dict
    from isph.simulation import Simulation

    sc = from_dict(small_tank(tank_scene, duration=0.05))
    sim = Simulation(sc, progress=False)
    sim.run()
    writer = io.RunWriter(tmp_path / "run", sc, sim.particles)
    state = sim.state()
    writer.checkpoint(state)
    first = io.latest_checkpoint(tmp_path / "run")
    real = os.replace

    def killed_before_the_new_folder_is_named(src, dst):
        if str(src).endswith(".tmp") and not str(src).endswith("LATEST.tmp"):
            raise KeyboardInterrupt
        return real(src, dst)

    monkeypatch.setattr(io.os, "replace", killed_before_the_new_folder_is_named)
    with pytest.raises(KeyboardInterrupt):
        writer.checkpoint(state)  # the same step again, stopped half way
    assert io.latest_checkpoint(tmp_path / "run") == first  # the first one still stands
    monkeypatch.setattr(io.os, "replace", real)
    writer.checkpoint(state)
    second = io.latest_checkpoint(tmp_path / "run")
    assert second is not None and second != first and not first.exists()
    assert int(io.load_state(second)["n_steps"]) == sim.n_steps
    writer.abort()


@pytest.mark.slow
def test_memory_stays_flat_over_a_long_run(tmp_path, tank_scene):
    """Snapshots go to disk as they are taken: the resident memory of a run of 3,000
    steps grows by less than 20 MB between its first and last thousand steps."""
    psutil = pytest.importorskip("psutil")
    from isph.scene import from_dict
    from isph.simulation import Simulation

    scene = small_tank(tank_scene, duration=6.0)
    scene["output_interval"] = 0.01
    scene["time_step"] = {"dt_max": 0.002}
    sc = from_dict(scene)
    sim = Simulation(sc, progress=False)
    writer = io.RunWriter(tmp_path / "run", sc, sim.particles)
    rss = []

    class Probe:
        def snapshot(self, t, particles, status=None):
            writer.snapshot(t, particles, status)
            rss.append(psutil.Process().memory_info().rss)

        def gauges(self, *args):
            writer.gauges(*args)

    sim.run(Probe())
    writer.finish(sim.metadata())
    assert sim.n_steps == 3000 and len(rss) == 601
    grow = max(rss[-100:]) - max(rss[100:200])
    assert grow < 20e6, grow
    assert (tmp_path / "run" / "particles.nc").stat().st_size > 0


def test_gauges_of_several_runs_open_as_one_dataset(tmp_path, tank_scene):
    dirs = []
    for name, depth in (("shallow", 0.15), ("deep", 0.2)):
        scene = small_tank(tank_scene, duration=0.05)
        scene["name"] = name
        scene["fluid_regions"] = [{"box": [0.0, 0.0, 0.5, depth]}]
        path = tmp_path / f"{name}.yaml"
        path.write_text(yaml.safe_dump(scene))
        cli.run(path, tmp_path / name, progress=False)
        dirs.append(tmp_path / name)
    ds = io.open_gauges(dirs)
    assert list(ds.design.values) == ["shallow", "deep"]
    assert ds.eta.dims == ("design", "gauge", "time") and ds.sizes["time"] == 6
    eta0 = ds.eta.isel(time=0, gauge=0).compute().values
    np.testing.assert_allclose(eta0, [0.15, 0.2], atol=0.025 / 4)
