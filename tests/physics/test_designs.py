"""The three breakwater designs of SPEC §3 (config/designs/) at dx = 0.02 m run 8 s
stable, the wall guard corrects few particles, and the porous armour overtops less than
the sloping wall.

To fit the suite, the flume is shortened: the paddle stands at x = −2.6 m (1.24
wavelengths from the wall) instead of −5.12 m, so that four waves reach the structure
within the 8 s; everything else is the design's file.

The porous design against the bare caisson is not asserted here: in this short flume at
this spacing the two overtop alike (porous 0.0220 and vertical 0.0252 m³/m at 8 s,
2026-12-25; 0.0216 and 0.0192 with the return and absorber before it), whereas in the full
flume the porous design overtops least at both spacings (the workflow's `quick` preset,
dx = 0.02 m: vertical +14 %; `paper`, 0.01 m: +12 %, 2026-12-25). With eq 11 inside the fluid, whose waves lost about 10 % a wavelength, the two had
come out in the paper's order here as well."""

from pathlib import Path

import numpy as np
import pytest
import yaml

from isph import scene as scene_mod
from isph.particles import FLUID
from isph.simulation import Simulation

from .recording import GaugeRecord

DESIGN_DIR = Path(__file__).parents[2] / "config" / "designs"
PADDLE_X = -2.6
DESIGNS = ("porous", "vertical", "sloping")


def designs_section(section, keys=None):
    """The scene section ``section`` (only ``keys`` of it, if given) as the three design
    files declare it; they must agree, so that a validation run "as the designs" is one
    setting."""
    found = {}
    for name in DESIGNS:
        declared = yaml.safe_load((DESIGN_DIR / f"{name}.yaml").read_text()).get(section, {})
        found[name] = {k: declared[k] for k in keys} if keys else dict(declared)
    first = found[DESIGNS[0]]
    if any(v != first for v in found.values()):
        raise ValueError(f"the designs declare different {section}: {found}")
    return dict(first)


def designs_collisions():
    """The collisions of surface particles, with each other and with the walls, as the
    design files declare them (their ``free_surface`` distances)."""
    return designs_section("free_surface", ("collision_distance", "wall_collision_distance"))


def shortened(name):
    d = yaml.safe_load((DESIGN_DIR / f"{name}.yaml").read_text())
    d.update(dx=0.02, duration=8.0, output_interval=8.0)
    x0 = d["domain"]["xmin"]
    d["domain"]["xmin"] = PADDLE_X - 0.2
    d["paddle"]["x"] = PADDLE_X
    d["fluid_regions"][0]["box"][0] = PADDLE_X
    for solid in d["solids"]:
        solid["polygon"] = [[PADDLE_X - 0.2 if x == x0 else x, z] for x, z in solid["polygon"]]
    d["gauges"] = [g for g in d["gauges"] if g["x"] > PADDLE_X]
    return scene_mod.from_dict(d)


def overtopping_run(name):
    sim = Simulation(shortened(name), progress=False)
    P = sim.particles
    n_fluid = P.n_fluid
    # the fluid seaward of the overtopping line at the start, for the flume's water
    n_seaward = int(np.count_nonzero((P.kind == FLUID) & (P.x < sim.scene.overtopping.x)))
    rec = GaugeRecord()
    sim.run(rec)
    return np.column_stack([rec.t, rec.volume]), sim, n_fluid, n_seaward


@pytest.fixture(scope="module")
def runs():
    return {name: overtopping_run(name) for name in DESIGNS}


@pytest.mark.slow
def test_each_design_runs_8_s_stable(runs):
    for name, (rows, sim, n_fluid, _) in runs.items():
        assert sim.t == pytest.approx(8.0), name
        meta = sim.metadata()
        # nothing lost but a few splashes over the domain's edge
        assert meta["particles_left_domain"] <= 0.002 * n_fluid, (name, meta)
        assert meta["particles_overtopped"] > 0, name
        # every overtopped particle that has left the computation landed behind the wall
        assert len(sim.landed) <= meta["particles_overtopped"]
        assert np.all(np.diff(rows[:, 1]) >= 0.0), name


@pytest.mark.slow
def test_the_porous_armour_overtops_less_than_the_sloping_wall(runs):
    volume = {name: rows[-1, 1] for name, (rows, _, _, _) in runs.items()}
    assert volume["porous"] < volume["sloping"], volume


@pytest.mark.slow
def test_the_wall_guard_concerns_few_particles(runs):
    """The no-penetration guard is a safety net: the pressure keeps the fluid off the
    walls, so the guard corrects few particles. The target is at most 200 particles in a
    13-s run of each design; over these 8 s, pro rata, 123. (Measured 2026-12-23, with
    the wall collisions the designs declare: porous 26, vertical 30, sloping 30 particles,
    in 254, 318 and 222 corrections; 2026-12-18, before them: 32, 46 and 89 particles in
    1,145, 1,760 and 2,757 corrections.)"""
    for name, (_, sim, _, _) in runs.items():
        meta = sim.metadata()
        print(f"{name}: the guard concerned {meta['wall_guard_particles']} particles in "
              f"{meta['wall_guard_corrections']} corrections")
        assert meta["wall_guard_particles"] <= 200 * 8.0 / 13.0, (name, meta)
        # one correction is one particle put back in one step
        assert meta["wall_guard_particles"] <= meta["wall_guard_corrections"], (name, meta)


@pytest.mark.slow
def test_the_return_keeps_the_books_in_the_flow(runs):
    """#16's return (`overtopping.return: recirculate`, the designs' own): water that has
    landed behind the structure leaves the computation and is pumped back through the
    paddle face. In each design's run every fluid particle it started with is in the
    flume, over the domain's edge or in the return pipe (landed and not yet put back):
    none is lost and none made twice. The water pumped back, the paddle's forward
    displacement times the depth at its face, is the volume of the particles put back to
    within one column in front of the paddle, since a column goes in each time the
    paddle has moved a spacing forward, and by what the pump is ahead of the landings
    (the pipe below zero), for which the column waits, or behind them while it gives its
    lead back. (Measured 2026-12-25, sloping: 103
    particles landed, 94 put back, 0.0423 m³/m pumped against their 0.0376, the pump
    0.0011 m³/m ahead.)"""
    for name, (_, sim, n_fluid, _) in runs.items():
        meta = sim.metadata()
        assert meta["overtopping_return"] == "recirculate", name
        in_pipe = meta["particles_landed"] - meta["particles_returned"]
        assert in_pipe >= 0, (name, meta)
        assert sim.particles.n_fluid == n_fluid - meta["particles_left_domain"] - in_pipe, (
            name, meta)
        assert meta["particles_returned"] > 0, (name, meta)
        dx = sim.scene.dx
        paddle = sim.scene.section("paddle")
        column = dx * (paddle["depth"] + paddle["height"])
        put_back = meta["particles_returned"] * dx * dx
        lead = abs(meta["return_pipe_volume_m2"])  # ahead, or giving its lead back
        assert abs(meta["returned_volume_m2"] - put_back) <= column + lead, (name, meta)


@pytest.mark.slow
def test_the_flume_level_from_its_books_is_the_water_in_the_flume(runs):
    """The flume's level that every run records (`Simulation.flume_level`: the paddle's
    drift times the depth at its face, less the water overtopped and not yet pumped back,
    over the still-water surface) against the water actually there at the end of each
    run: the fluid particles seaward of the overtopping line, gained or lost since the
    start, and the water the paddle's face displaces beyond its target motion, over the
    same length. The two books count a column put back differently (the particles up to
    the level beside it, the pump's offset at the still depth), so they agree to within a
    column's water, dx (d + H) / L; a wrong sign of the drift or of the returned water
    would part them by several times that. (Measured 2026-12-25, with the pump's lead:
    +0.52, +0.33 and +0.46 mm apart, the levels −2.83, −8.45 and −4.21 mm at 8 s: at an
    instant, with the absorbing paddle's motion against the reflected wave in them.)"""
    for name, (_, sim, _, n0) in runs.items():
        scene = sim.scene
        P = sim.particles
        volume = P.mass / scene.rho0
        n = np.count_nonzero((P.kind == FLUID) & (P.x < scene.overtopping.x))
        paddle, depth = sim.paddle, scene.paddle.depth
        displaced = (paddle.x - paddle.target_position(sim.t)) * depth
        water = ((n - n0) * volume + displaced) / sim.still_water_length
        column = scene.dx * (depth + scene.paddle.height) / sim.still_water_length
        print(f"{name}: recorded {1000 * sim.flume_level:+.2f} mm, the water in the flume "
              f"{1000 * water:+.2f} mm")
        assert abs(sim.flume_level - water) <= column, (name, sim.flume_level, water)
