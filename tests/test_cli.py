import os
import subprocess
import sys

import pytest
import yaml

from isph import io
from isph.cli import main


def write_scene(path, scene):
    path.write_text(yaml.safe_dump(scene))
    return path


def test_run_writes_both_datasets(tmp_path, tank_scene):
    scene = tank_scene(dx=0.025, width=0.5, depth=0.2, duration=0.05,
                       gauges=[{"name": "mid", "x": 0.25}],
                       probes=[{"name": "mid_depth", "x": 0.25, "z": 0.1}])
    scene["output_interval"] = 0.02
    scene["gauge_interval"] = 0.01
    path = write_scene(tmp_path / "tank.yaml", scene)
    out = tmp_path / "run"
    assert main(["run", str(path), "--out", str(out), "--quiet"]) == 0
    p = io.open_dataset(out / "particles.nc")
    g = io.open_dataset(out / "gauges.nc")
    assert p.attrs["featureType"] == "trajectory" and g.attrs["featureType"] == "timeSeries"
    assert yaml.safe_load(p.attrs["scene"])["name"] == "tank"
    for key in ("isph_version", "n_steps", "wall_time_s", "dt_mean", "physics_terms"):
        assert key in p.attrs
    # snapshots at t = 0, 0.02, 0.04 and the end
    assert p.sizes["time"] == 4 and abs(float(p.time[-1]) - 0.05) < 1e-9
    for name in ("x", "z", "u", "w", "p", "rho", "nu_t"):
        assert p[name].dims == ("time", "particle") and "units" in p[name].attrs
    assert list(p.kind.attrs["flag_meanings"].split()) == ["fluid", "wall", "paddle"]
    assert g.eta.dims == ("gauge", "time") and g.sizes["time"] >= 5
    # still water 0.2 m deep: the gauge reads the level within dx/4, and the probe at
    # z = 0.1 m the hydrostatic pressure below the free-surface particles (where P = 0,
    # at z = 0.2 − dx/2) within 5 %
    assert abs(float(g.eta.isel(gauge=0, time=0)) - 0.2) < 0.025 / 4
    ref = 1000 * 9.81 * (0.2 - 0.0125 - 0.1)
    assert abs(float(g.p.isel(probe=0, time=-1)) / ref - 1) < 0.05
    assert not list(out.glob("*.part"))


def test_bad_scene_exits_2_with_one_line_and_no_outputs(tmp_path, tank_scene):
    scene = tank_scene()
    scene["dx"] = -1
    path = write_scene(tmp_path / "bad.yaml", scene)
    out = tmp_path / "run"
    proc = subprocess.run([sys.executable, "-m", "isph", "run", str(path), "--out", str(out)],
                          capture_output=True, text=True)
    assert proc.returncode == 2
    assert proc.stderr.strip().count("\n") == 0
    assert "dx: -1 is less than or equal to the minimum of 0" in proc.stderr
    assert not out.exists() or not any(out.iterdir())


def test_a_bad_scene_leaves_no_earlier_run_that_looks_like_its_own(tmp_path, tank_scene):
    scene = tank_scene()
    scene["dx"] = -1
    path = write_scene(tmp_path / "bad.yaml", scene)
    out = tmp_path / "run"
    out.mkdir()
    for name in ("particles.nc", "gauges.nc"):  # an earlier run's finished datasets
        (out / name).write_bytes(b"CDF")
    assert main(["run", str(path), "--out", str(out), "--quiet"]) == 2
    assert not any(out.iterdir())


def test_a_failure_while_the_files_get_their_names_leaves_neither(tmp_path, tank_scene,
                                                                  monkeypatch):
    from isph import cli

    real = os.replace

    def fails_on_particles(src, dst):
        if str(dst).endswith("particles.nc"):
            raise OSError("disk full")
        return real(src, dst)

    scene = tank_scene(dx=0.05, width=0.5, depth=0.2, duration=0.05)
    path = write_scene(tmp_path / "tank.yaml", scene)
    out = tmp_path / "run"
    monkeypatch.setattr(io.os, "replace", fails_on_particles)
    with pytest.raises(OSError, match="disk full"):
        cli.run(path, out, progress=False)
    # gauges.nc had its name first, and is taken back: nothing there looks finished
    assert not (out / "particles.nc").exists() and not (out / "gauges.nc").exists()
    assert not list(out.glob("*.part"))


def test_failed_run_leaves_no_complete_looking_file(tmp_path, tank_scene, monkeypatch):
    from isph import cli, simulation

    def boom(self, dt, moving=None):
        raise simulation.InstabilityError("step 1, t=0.0 s: forced failure")

    scene = tank_scene(dx=0.05, width=0.5, depth=0.2, duration=0.05)
    path = write_scene(tmp_path / "tank.yaml", scene)
    out = tmp_path / "run"
    monkeypatch.setattr(simulation.ProjectionStep, "step", boom)
    assert cli.main(["run", str(path), "--out", str(out), "--quiet"]) == 3
    assert not (out / "particles.nc").exists() and not (out / "gauges.nc").exists()
    assert not list(out.glob("*.part"))


def test_fluid_through_a_wall_exits_3_with_one_line_and_no_outputs(tmp_path, tank_scene,
                                                                   capsys):
    """A genuine escape: a first step of 0.1 s (dt_max that large, nothing moving yet to
    limit it) drops the water through the bed, and the guard stops the run."""
    from isph import cli

    scene = tank_scene(dx=0.02, width=0.3, depth=0.2, duration=0.5, output_interval=0.5,
                       gauge_interval=0.5, time_step={"dt_max": 0.1})
    path = write_scene(tmp_path / "tank.yaml", scene)
    out = tmp_path / "run"
    assert cli.main(["run", str(path), "--out", str(out), "--quiet"]) == 3
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0
    assert err.startswith("isph: unstable: step 1, t=0.1000 s: fluid particle id ")
    assert "inside solids[0]: it went through the wall" in err
    assert not (out / "particles.nc").exists() and not (out / "gauges.nc").exists()
    assert not list(out.glob("*.part"))


def test_a_run_that_fails_keeps_its_last_checkpoint_and_resumes_from_it(tmp_path, tank_scene,
                                                                         monkeypatch):
    """Checkpoints every 0.02 s; the step fails once t passes 0.05 s: exit 3, no outputs,
    the checkpoint of t = 0.04 s kept, and --resume continues from it to the end."""
    from isph import cli, io, simulation

    scene = tank_scene(dx=0.05, width=0.5, depth=0.2, duration=0.08, output_interval=0.04,
                       gauge_interval=0.01, checkpoint_interval=0.02)
    path = write_scene(tmp_path / "tank.yaml", scene)
    out = tmp_path / "run"
    real_step = simulation.ProjectionStep.step
    clock = {}

    def failing(self, dt, moving=None):
        if clock["sim"].t > 0.05:
            raise simulation.InstabilityError("forced failure")
        return real_step(self, dt, moving)

    real_init = simulation.Simulation.__init__

    def remember(self, *a, **k):
        real_init(self, *a, **k)
        clock["sim"] = self

    monkeypatch.setattr(simulation.Simulation, "__init__", remember)
    monkeypatch.setattr(simulation.ProjectionStep, "step", failing)
    assert cli.main(["run", str(path), "--out", str(out), "--quiet"]) == 3
    assert not (out / "particles.nc").exists() and not (out / "gauges.nc").exists()
    ckpt = io.latest_checkpoint(out)
    assert ckpt is not None
    assert float(io.load_state(ckpt)["t"]) == pytest.approx(0.04, abs=1e-9)
    monkeypatch.setattr(simulation.ProjectionStep, "step", real_step)
    assert cli.main(["run", str(path), "--out", str(out), "--quiet", "--resume"]) == 0
    assert (out / "particles.nc").exists() and (out / "gauges.nc").exists()


def test_a_run_sharing_cores_holds_its_seat_while_it_runs_and_gives_the_same_result(
        tmp_path, tank_scene, monkeypatch):
    """`--share-cores FOLDER`: the run holds a seat in FOLDER while it runs (seen from the
    step), leaves it at the end, and writes the particles of a run without it."""
    from isph import simulation

    scene = tank_scene(dx=0.025, width=0.5, depth=0.2, duration=0.02)
    path = write_scene(tmp_path / "tank.yaml", scene)
    seats = tmp_path / "cores"
    assert main(["run", str(path), "--out", str(tmp_path / "alone"), "--quiet"]) == 0
    seen = []
    advance = simulation.Simulation.advance

    def advance_and_look(sim, dt, t_end=None):
        seen.append(len(list(seats.glob("*"))))
        return advance(sim, dt, t_end)

    monkeypatch.setattr(simulation.Simulation, "advance", advance_and_look)
    assert main(["run", str(path), "--out", str(tmp_path / "shared"), "--quiet",
                 "--share-cores", str(seats)]) == 0
    assert seen and set(seen) == {1}
    assert not list(seats.glob("*"))
    a = io.open_dataset(tmp_path / "alone" / "particles.nc")
    b = io.open_dataset(tmp_path / "shared" / "particles.nc")
    for name in ("x", "z", "u", "w", "p"):
        assert (a[name].values == b[name].values).all()
