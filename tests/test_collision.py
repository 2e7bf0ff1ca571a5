"""Collisions of free-surface particles (`isph.physics.collision`): what the model removes
is exactly the approach of close surface pairs, with momentum kept."""

import numpy as np
import pytest

from isph import scene as scene_mod
from isph.neighbours import find_neighbours
from isph.particles import FLUID, PADDLE
from isph.physics import collision
from isph.simulation import Simulation

DX = 0.02


def pairs(x, z):
    return find_neighbours(np.asarray(x, float), np.asarray(z, float),
                           np.ones(len(x), bool), 2.0 * DX)


def test_an_approaching_surface_pair_loses_its_normal_approach_and_keeps_its_momentum():
    x, z = np.array([0.0, 0.006]), np.array([0.0, 0.008])  # 0.5 dx apart
    u, w = np.array([1.0, -0.5]), np.array([0.3, 0.2])
    start, index = pairs(x, z)
    du, dw = collision.collide(x, z, u, w, np.ones(2, bool), np.array([True, False]),
                               start, index, 0.6 * DX)
    u1, w1 = u + du, w + dw
    e = np.array([-0.6, -0.8])  # (r_a − r_b)/r
    rel0 = np.array([u[0] - u[1], w[0] - w[1]])
    rel1 = np.array([u1[0] - u1[1], w1[0] - w1[1]])
    assert rel0 @ e < 0.0  # they were approaching
    assert rel1 @ e == pytest.approx(0.0, abs=1e-12)
    # the tangential part of the relative velocity is untouched
    t = np.array([-0.8, 0.6])
    assert rel1 @ t == pytest.approx(rel0 @ t, abs=1e-12)
    # equal masses: the total momentum is the same to round-off
    assert u1.sum() == pytest.approx(u.sum(), abs=1e-12)
    assert w1.sum() == pytest.approx(w.sum(), abs=1e-12)


def test_parting_distant_and_interior_pairs_are_left_alone():
    x, z = np.array([0.0, 0.008]), np.array([0.0, 0.0])
    fluid = np.ones(2, bool)
    start, index = pairs(x, z)
    # parting
    du, dw = collision.collide(x, z, np.array([-1.0, 1.0]), np.zeros(2), fluid,
                               np.ones(2, bool), start, index, 0.5 * DX)
    assert np.all(du == 0.0) and np.all(dw == 0.0)
    approaching = np.array([1.0, -1.0])
    # farther apart than the collision distance
    du, _ = collision.collide(x, z, approaching, np.zeros(2), fluid, np.ones(2, bool),
                              start, index, 0.3 * DX)
    assert np.all(du == 0.0)
    # both inside the fluid: the pressure keeps them apart, not this model
    du, _ = collision.collide(x, z, approaching, np.zeros(2), fluid, np.zeros(2, bool),
                              start, index, 0.5 * DX)
    assert np.all(du == 0.0)
    # a wall particle is not a collision partner
    du, _ = collision.collide(x, z, approaching, np.zeros(2), np.array([True, False]),
                              np.ones(2, bool), start, index, 0.5 * DX)
    assert np.all(du == 0.0)
    # the same pair on the surface and within reach does collide: head-on, both stop
    du, _ = collision.collide(x, z, approaching, np.zeros(2), fluid, np.ones(2, bool),
                              start, index, 0.5 * DX)
    np.testing.assert_allclose(approaching + du, [0.0, 0.0], atol=1e-12)


def wall_pair(ra, ua, n, u_wall=(0.0, 0.0), surface=True):
    """One fluid particle a at ``ra`` (m) moving at ``ua`` (m/s) and one front wall
    particle b at the origin with outward normal ``n``, moving at ``u_wall``: the change
    to a's velocity (Δu, Δw) by `collision.collide_walls` with δ_w = dx/2."""
    x, z = np.array([ra[0], 0.0]), np.array([ra[1], 0.0])
    start, index = pairs(x, z)
    du, dw = collision.collide_walls(
        x, z, np.array([ua[0], u_wall[0]]), np.array([ua[1], u_wall[1]]),
        np.array([True, False]), np.array([surface, False]), np.array([False, True]),
        np.array([0.0, n[0]]), np.array([0.0, n[1]]), np.array([0.0, u_wall[0]]),
        np.array([0.0, u_wall[1]]), start, index, 0.5 * DX, DX)
    assert du[1] == 0.0 and dw[1] == 0.0  # the wall is not moved
    return du[0], dw[0]


def wall_case(xa, za, ua, wa, surface=True):
    """`wall_pair` with b's face (z = dx/2) facing up and b at rest."""
    return wall_pair((xa, za), (ua, wa), (0.0, 1.0), surface=surface)


def test_a_surface_particle_landing_within_half_a_spacing_of_a_face_stops_approaching_it():
    # 0.3 dx above the face, falling and sliding: the fall is removed, the slide kept
    du, dw = wall_case(0.2 * DX, 0.8 * DX, 0.4, -1.0)
    assert dw == pytest.approx(1.0, abs=1e-12) and du == 0.0
    # on a face that slopes, only the part along its normal: n = (−0.6, 0.8)
    n = np.array([-0.6, 0.8])
    u0 = np.array([0.5, -1.0])
    du, dw = wall_pair(0.8 * DX * n, u0, n)  # 0.3 dx in front of the face
    u1 = u0 + np.array([du, dw])
    assert u1 @ n == pytest.approx(0.0, abs=1e-12)
    t = np.array([0.8, 0.6])
    assert u1 @ t == pytest.approx(u0 @ t, abs=1e-12)


def test_resting_leaving_distant_and_interior_particles_by_a_face_are_left_alone():
    assert wall_case(0.0, 0.8 * DX, 0.4, 0.5) == (0.0, 0.0)      # leaving the face
    assert wall_case(0.0, 0.8 * DX, 0.4, 0.0) == (0.0, 0.0)      # sliding along it
    assert wall_case(0.0, 1.05 * DX, 0.0, -1.0) == (0.0, 0.0)    # beyond half a spacing
    assert wall_case(0.0, 0.8 * DX, 0.0, -1.0, surface=False) == (0.0, 0.0)  # interior
    assert wall_case(1.2 * DX, 0.8 * DX, 0.0, -1.0) == (0.0, 0.0)  # farther than the reach
    # within the reach (0.92 dx) but 0.6 dx sideways: it faces another wall particle
    assert wall_case(0.6 * DX, 0.7 * DX, 0.0, -1.0) == (0.0, 0.0)
    # behind the wall particle (through a thin wall's far side): not this face's
    assert wall_case(0.0, -0.8 * DX, 0.0, -1.0) == (0.0, 0.0)


def test_a_face_that_advances_carries_a_surface_particle_at_rest_with_it():
    """The paddle's face (normal +x) moving at 0.3 m/s into a particle at rest 0.3 dx in
    front of it: the particle takes the face's speed; a face moving away leaves it."""
    for u_wall, expected in ((0.3, 0.3), (-0.3, 0.0)):
        du, dw = wall_pair((0.8 * DX, 0.0), (0.0, 0.0), (1.0, 0.0), u_wall=(u_wall, 0.0))
        assert du == pytest.approx(expected, abs=1e-12) and dw == 0.0


def test_a_row_flowing_past_a_convex_corner_is_left_alone():
    """A crest's seaward edge: the corner's wall particle at the origin has the diagonal
    normal (−1, 1)/√2. Surface particles flowing landward over it at 1 m/s, in the first
    row above the crest (a spacing above the wall particles) or 0.03 dx lower, are not
    turned: they do not face the corner particle within half a spacing, or are farther
    than a spacing from it (the plane through it, which the term used first, reached
    0.21 dx into that row and turned it upwards). Lower still the diagonal normal does
    act, in a window that widens as the row sinks: at 0.1 dx below the row, for
    −0.44 dx < x < −0.19 dx. One that comes down onto the edge along the diagonal is
    stopped."""
    n = np.array([-1.0, 1.0]) / np.sqrt(2.0)
    for height in (1.0, 0.97):
        for xa in np.linspace(-1.0, 1.0, 41) * DX:
            du, dw = wall_pair((xa, height * DX), (1.0, 0.0), n)
            assert du == 0.0 and dw == 0.0, (height, xa / DX)
    u0 = -n  # straight at the edge
    du, dw = wall_pair(0.6 * DX * n, u0, n)
    np.testing.assert_allclose(u0 + [du, dw], [0.0, 0.0], atol=1e-12)


def paddle_flume(wall_collision_distance):
    """A 0.6-m flume, water 0.1 m deep, its paddle started at full speed (no ramp:
    0.226 m/s landward at t = 0, the stroke of a 0.04-m, 1-s wave)."""
    t = 3 * DX
    return scene_mod.from_dict({
        "name": "paddle_face", "dx": DX, "duration": 0.1, "output_interval": 0.1,
        "domain": {"xmin": -0.2, "xmax": 0.6 + t, "zmin": -t, "zmax": 0.5},
        "fluid_regions": [{"box": [0.0, 0.0, 0.6, 0.1]}],
        "solids": [{"polygon": [[-0.2, -t], [0.6 + t, -t], [0.6 + t, 0.45], [0.6, 0.45],
                                [0.6, 0.0], [-0.2, 0.0]]}],
        "paddle": {"x": 0.0, "height": 0.04, "period": 1.0, "depth": 0.1,
                   "ramp_periods": 0},
        "free_surface": {"wall_collision_distance": wall_collision_distance}})


def test_the_time_step_gives_the_paddles_speed_to_the_wall_collisions():
    """One step of a flume whose paddle advances at 0.226 m/s, with a drop at rest in the
    air 0.9 dx in front of the paddle's face (above the water, so that its pressure is
    zero and only viscosity pulls it along): with the designs' δ_w = 0.5 the drop leaves
    the step at the paddle's end-of-step speed, which the time step sets on the paddle's
    particles before the collisions; without the term it gains a few per cent of it."""
    speeds = {}
    for delta_w in (0.0, 0.5):
        sim = Simulation(paddle_flume(delta_w), progress=False)
        P = sim.particles
        face = P.x[P.kind == PADDLE].max()
        i = np.flatnonzero(P.kind == FLUID)[0]
        P.x[i], P.z[i], P.u[i], P.w[i] = face + 0.9 * DX, 0.25, 0.0, 0.0
        sim.advance(sim.next_dt())
        paddle = sim.particles.u[sim.particles.kind == PADDLE]
        assert paddle.min() == paddle.max() > 0.2, paddle
        speeds[delta_w] = sim.particles.u[i] / paddle[0]
    assert speeds[0.5] == pytest.approx(1.0, abs=1e-9), speeds
    assert 0.0 < speeds[0.0] < 0.1, speeds
