"""Model only what a scene requires: a term the scene does not declare is never called."""

import numpy as np
import pytest

from isph import integrator
from isph import scene as scene_mod
from isph.simulation import Simulation

PATCHED = [(integrator.porous, "drag_rates"), (integrator.porous, "apply_drag"),
           (integrator.turbulence, "sps_acceleration"),
           (integrator.viscosity, "viscous_acceleration"),
           (integrator.shifting, "shift"), (integrator.collision, "collide"),
           (integrator.collision, "collide_walls")]


@pytest.fixture
def calls(monkeypatch):
    """Counts the calls of each optional term's kernel (still running it)."""
    counts = {}
    for module, name in PATCHED:
        original = getattr(module, name)

        def counted(*args, _name=name, _original=original, **kwargs):
            counts[_name] = counts.get(_name, 0) + 1
            return _original(*args, **kwargs)

        monkeypatch.setattr(module, name, counted)
    return counts


def run_steps(scene, n=3):
    sim = Simulation(scene, progress=False)
    for _ in range(n):
        sim.stepper.step(1e-3)
    return sim


def test_a_plain_scene_calls_no_optional_kernel(tank_scene, calls):
    scene = scene_mod.from_dict(tank_scene(width=0.3, depth=0.2, dx=0.02,
                                           fluid={"nu": 0.0}, shifting={"enabled": False}))
    sim = run_steps(scene)
    assert calls == {}
    assert sim.stepper.terms == ["gravity", "pressure_projection"]
    assert set(sim.stepper.timers) == {"neighbours", "prediction", "ppe_assembly",
                                       "ppe_solve", "correction"}
    assert np.all(sim.particles.nu_t == 0.0)


def test_declared_terms_run_and_are_timed(tank_scene, calls):
    zone = [[0.0, 0.0], [0.1, 0.0], [0.1, 0.1], [0.0, 0.1]]
    scene = scene_mod.from_dict(tank_scene(
        width=0.3, depth=0.2, dx=0.02, physics={"turbulence": "sps"},
        porous=[{"polygon": zone, "drag_coefficient": 1.25}],
        free_surface={"collision_distance": 0.5, "wall_collision_distance": 0.5}))
    sim = run_steps(scene)
    # with SPS on, the laminar viscosity is summed in SPS's strain-rate pass and timed
    # with it: its own kernel is not called
    assert calls == {"drag_rates": 3, "apply_drag": 3, "sps_acceleration": 3, "shift": 3,
                     "collide": 3, "collide_walls": 3}
    assert sim.stepper.terms == ["gravity", "pressure_projection", "laminar_viscosity",
                                 "sps_turbulence", "porous_drag", "shifting",
                                 "surface_collisions", "wall_collisions"]
    for term in ("sps_turbulence", "porous_drag", "shifting", "wall_collisions"):
        assert sim.stepper.timers[term] > 0.0
    meta = sim.metadata()
    assert meta["physics_terms"].split() == sim.stepper.terms
    assert "porous_drag=" in meta["stage_time_share"]


def test_laminar_viscosity_without_sps_runs_its_own_kernel(tank_scene, calls):
    scene = scene_mod.from_dict(tank_scene(width=0.3, depth=0.2, dx=0.02,
                                           fluid={"nu": 1.0e-6}, shifting={"enabled": False}))
    sim = run_steps(scene)
    assert calls == {"viscous_acceleration": 3}
    assert sim.stepper.terms == ["gravity", "pressure_projection", "laminar_viscosity"]
    assert sim.stepper.timers["laminar_viscosity"] > 0.0
