"""Still water in a closed tank: hydrostatic pressure and no spurious currents after 3 s."""

import math

import numpy as np
import pytest

from isph import scene as scene_mod
from isph.particles import FLUID
from isph.simulation import Simulation

DEPTH = 0.3


@pytest.fixture(scope="module")
def settled(tank_scene):
    sc = scene_mod.from_dict(tank_scene(width=1.0, depth=DEPTH, dx=0.02, duration=3.0))
    sim = Simulation(sc, progress=False)
    n_fluid0 = sim.particles.n_fluid
    sim.run()
    return sc, sim, n_fluid0


@pytest.mark.slow
def test_pressure_is_hydrostatic(settled):
    """P = ρ0 g (z_s − z) within 2 % at depths of 3 dx and more, z_s the level of the
    free-surface particles (where the pressure Poisson equation puts P = 0)."""
    sc, sim, _ = settled
    P = sim.particles
    fluid = P.kind == FLUID
    z_s = P.z[fluid & sim.stepper.free].mean()
    deep = fluid & (P.z < z_s - 3 * sc.dx)
    ref = sc.rho0 * abs(sc.gravity) * (z_s - P.z[deep])
    assert np.abs(P.p[deep] / ref - 1).max() < 0.02


@pytest.mark.slow
def test_no_spurious_currents(settled):
    sc, sim, _ = settled
    P = sim.particles
    fluid = P.kind == FLUID
    speed = np.hypot(P.u[fluid], P.w[fluid]).max()
    assert speed < 0.02 * math.sqrt(abs(sc.gravity) * DEPTH)


@pytest.mark.slow
def test_nothing_lost_nothing_through_a_wall(settled):
    sc, sim, n_fluid0 = settled
    P = sim.particles
    fluid = P.kind == FLUID
    assert P.n_fluid == n_fluid0 and not sim.left_domain
    x, z = P.x[fluid], P.z[fluid]
    assert x.min() > 0.0 and x.max() < 1.0 and z.min() > 0.0
    # the surface stays flat: within dx/2 of its mean level
    z_top = z[sim.stepper.free[fluid]]
    assert np.ptp(z_top) < 0.5 * sc.dx
