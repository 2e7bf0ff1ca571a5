"""The guard against fluid going through a wall (`isph.guards`): a fluid particle
more than dx inside a solid or the paddle's column, or one whose step out of the domain
crossed a body, stops the run with `InstabilityError` naming the step, time, particle,
position and body; fluid near a face, in a porous zone or leaving through an open end
does not."""

import numpy as np
import pytest

from isph import boundaries
from isph import scene as scene_mod
from isph.particles import FLUID
from isph.simulation import InstabilityError, Simulation

DX = 0.02
BLOCK = [[0.3, 0.0], [0.4, 0.0], [0.4, 0.1], [0.3, 0.1]]  # solids[1], 5 dx × 5 dx


def sim_with(tank_scene, **extra):
    d = tank_scene(width=0.5, depth=0.2, dx=DX, duration=0.02, **extra)
    d["solids"].append({"polygon": BLOCK})
    return Simulation(scene_mod.from_dict(d), progress=False)


def move_one(sim, x, z):
    """Put one fluid particle at (x, z); returns its id."""
    P = sim.particles
    i = np.flatnonzero(P.kind == FLUID)[7]
    P.x[i], P.z[i] = x, z
    return int(P.ids[i])


def test_a_particle_deep_inside_a_solid_stops_the_run_naming_it(tank_scene):
    sim = sim_with(tank_scene)
    sim.guards.after_step(sim)  # the initial state passes
    pid = move_one(sim, 0.37, 0.04)  # 0.03 m = 1.5 dx from the block's nearest face
    with pytest.raises(InstabilityError) as exc:
        sim.guards.after_step(sim)
    msg = str(exc.value)
    assert "\n" not in msg
    assert msg.startswith("step 0, t=0.0000 s: ")
    assert f"fluid particle id {pid} (x=0.370, z=0.040) is 0.030 m inside solids[1]" in msg
    assert "through the wall" in msg


def test_the_tanks_own_wall_is_watched_too(tank_scene):
    sim = sim_with(tank_scene)
    move_one(sim, 0.25, -0.03)  # in the middle of the 3-dx bed
    with pytest.raises(InstabilityError, match=r"is 0\.030 m inside solids\[0\]"):
        sim.guards.after_step(sim)


@pytest.mark.parametrize("x, z", [(0.35, 0.082),   # 0.9 dx below the block's top face
                                  (0.298, 0.05),   # a hair inside its side face
                                  (0.05, 0.05)])   # in the porous zone
def test_near_wall_jitter_and_porous_zones_do_not_trip_it(tank_scene, x, z):
    zone = [[0.0, 0.0], [0.2, 0.0], [0.2, 0.15], [0.0, 0.15]]
    sim = sim_with(tank_scene, porous=[{"polygon": zone, "drag_coefficient": 100.0}])
    move_one(sim, x, z)
    sim.guards.after_step(sim)


def test_a_particle_inside_the_paddle_stops_the_run(tank_scene):
    sim = sim_with(tank_scene, paddle={"x": 0.1, "height": 0.01, "period": 1.0,
                                       "depth": 0.2})
    face = sim.particles.x[sim.guards.paddle].max() + 0.5 * DX
    pid = move_one(sim, face - 1.5 * DX, 0.1)
    with pytest.raises(InstabilityError, match=rf"id {pid} .* inside the paddle"):
        sim.guards.after_step(sim)
    # the column moves with the paddle: the same place, the paddle pulled back 2 dx
    sim.particles.x[sim.guards.paddle] -= 2 * DX
    sim.guards.after_step(sim)


def test_a_thin_body_is_never_reported():
    """A polygon thinner than 2 × depth has no point that deep: the prefilter skips it."""
    vx, vz, off = boundaries.pack_polygons([[(0, 0), (1, 0), (1, 0.03), (0, 0.03)]])
    x = np.array([0.5, 0.5])
    z = np.array([0.015, 0.02])
    assert boundaries.first_inside(x, z, np.ones(2, bool), vx, vz, off, 0.02)[0] == -1
    a, k, depth = boundaries.first_inside(x, z, np.ones(2, bool), vx, vz, off, 0.01)
    assert (a, k) == (0, 0) and depth == pytest.approx(0.015)


def test_fluid_thrown_through_the_bed_and_out_of_the_domain_is_not_just_removed(tank_scene):
    """A first step of 0.3 s (dt_max that large, nothing moving yet to limit it) drops
    the water through the 0.06-m bed and out of the domain in one step. Without the check
    of the path the run would remove all of it as having left the domain, and finish."""
    d = tank_scene(width=0.3, depth=0.2, dx=DX, duration=0.5, output_interval=0.5,
                   gauge_interval=0.5, time_step={"dt_max": 0.3})
    sim = Simulation(scene_mod.from_dict(d), progress=False)
    with pytest.raises(InstabilityError, match=r"^step 1, .* left the domain at .* through "
                                               r"solids\[0\]: its step from"):
        sim.run()


def test_the_no_penetration_guard_counts_corrections_and_particles(tank_scene):
    """One fluid particle of a still tank's bottom row lowered 0.7 dx, to 0.2 dx inside
    the bed's face: the guard puts it back to the face and no other particle; `wall_guard_corrections` counts each step it does so,
    `wall_guard_particles` the one particle (by id, over the steps)."""
    sim = Simulation(scene_mod.from_dict(tank_scene(width=0.5, depth=0.2, dx=DX)),
                     progress=False)
    P = sim.particles
    fluid = np.flatnonzero(P.kind == FLUID)
    i = fluid[np.argmin(np.abs(P.x[fluid] - 0.25) + P.z[fluid])]  # bottom row, mid-tank
    pid = int(P.ids[i])
    P.z[i] -= 0.7 * DX  # the bed's face is z = 0; the particle rested at dx/2 above it
    for _ in range(3):
        sim.advance(1e-3)
    meta = sim.metadata()
    assert meta["wall_guard_particles"] == 1
    assert 1 <= meta["wall_guard_corrections"] <= 3
    assert np.flatnonzero(sim.stepper.wall_guarded).tolist() == [pid]
    j = int(np.flatnonzero(P.ids == pid)[0])
    assert P.z[j] >= -1e-9  # at or outside the guard's plane: the face, dx/2 off the
    # first layer of wall particles


def _guard_at_block(points, velocities, tank_scene):
    """The no-penetration guard of a tank holding `BLOCK` applied once to fluid particles
    at ``points`` (m) with ``velocities`` (m/s), every front wall particle their neighbour;
    returns (positions, velocities, hits) after it and the guard's faces."""
    sim = sim_with(tank_scene)
    P = sim.particles
    walls = np.flatnonzero(P.kind != FLUID)
    faces = boundaries.guard_faces(P.x[walls], P.z[walls], P.kind[walls] != FLUID,
                                   P.ppe_wall[walls], P.nx[walls], P.nz[walls], DX)
    pts = np.asarray(points, float)
    vel = np.asarray(velocities, float)
    m, nw = len(pts), walls.size
    x = np.concatenate([P.x[walls], pts[:, 0]])
    z = np.concatenate([P.z[walls], pts[:, 1]])
    u = np.concatenate([np.zeros(nw), vel[:, 0]])
    w = np.concatenate([np.zeros(nw), vel[:, 1]])
    fluid = np.concatenate([np.zeros(nw, bool), np.ones(m, bool)])
    front = np.concatenate([P.ppe_wall[walls], np.zeros(m, bool)])
    pad = [np.concatenate([f, np.zeros(m, f.dtype)]) for f in faces]
    fronts = np.flatnonzero(front)
    start = np.concatenate([np.zeros(nw + 1, np.int64),
                            (np.arange(1, m + 1) * fronts.size).astype(np.int64)])
    index = np.tile(fronts, m).astype(np.int64)
    hit = boundaries.no_penetration(x, z, u, w, fluid, front, *pad, np.zeros(nw + m),
                                    np.zeros(nw + m), start, index, 0.5 * DX)
    return np.column_stack([x[nw:], z[nw:]]), np.column_stack([u[nw:], w[nw:]]), hit[nw:], \
        (faces, P.x[walls], P.z[walls])


def test_the_guard_holds_fluid_to_the_drawn_faces_at_a_convex_corner(tank_scene):
    """`BLOCK`'s top seaward corner is (0.30, 0.10); its corner wall particle, at
    (0.31, 0.09), has the diagonal smoothed normal. The guard takes the corner's quadrant,
    not that normal's half-plane, which reaches out of the block in front of both faces:
    fluid 2 mm in front of the face and 3 mm above the crest is left alone (the half-plane
    caught both), and fluid inside the corner's cell is put back through the nearer face,
    with only its velocity into that face removed."""
    pts = [(0.298, 0.086),   # 2 mm in front of the face, 14 mm below the crest
           (0.310, 0.103),   # 3 mm above the crest, 10 mm behind the corner
           (0.304, 0.094),   # 4 mm inside the face, 6 mm below the crest
           (0.306, 0.097)]   # 3 mm inside the crest, 6 mm inside the face
    vel = [(0.5, 0.2), (0.3, -0.4), (0.5, 0.2), (0.1, -0.3)]
    pos, v, hit, (faces, wx, wz) = _guard_at_block(pts, vel, tank_scene)
    e1x, e1z, e2x, e2z, corner = faces
    c = np.flatnonzero(np.hypot(wx - 0.31, wz - 0.09) < 1e-9)[0]
    assert corner[c] and (e1x[c], e1z[c], e2x[c], e2z[c]) == (-1.0, 0.0, 0.0, 1.0)
    f = np.flatnonzero(np.hypot(wx - 0.31, wz - 0.07) < 1e-9)[0]  # the face below it
    assert not corner[f] and (e1x[f], e1z[f]) == (-1.0, 0.0)
    # the block has two convex corners in the fluid, the tank's walls two at their tops
    assert np.count_nonzero(corner) == 4
    assert hit.tolist() == [0, 0, 1, 1]
    np.testing.assert_allclose(pos[:2], pts[:2], atol=1e-15)
    np.testing.assert_allclose(v[:2], vel[:2], atol=1e-15)
    np.testing.assert_allclose(pos[2], (0.300, 0.094), atol=1e-12)  # out through the face
    np.testing.assert_allclose(v[2], (0.0, 0.2), atol=1e-12)
    np.testing.assert_allclose(pos[3], (0.306, 0.100), atol=1e-12)  # out through the crest
    np.testing.assert_allclose(v[3], (0.1, 0.0), atol=1e-12)
