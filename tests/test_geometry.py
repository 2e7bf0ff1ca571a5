import numpy as np

from isph import geometry, scene
from isph.particles import FLUID, WALL, from_scene, lattice_mass
from isph import operators
from isph.neighbours import kernel_pairs


def test_point_in_polygon():
    sq = [(0, 0), (1, 0), (1, 1), (0, 1)]
    px = np.array([0.5, 1.5, -0.1, 0.99])
    pz = np.array([0.5, 0.5, 0.5, 0.01])
    assert list(geometry.points_in_polygon(px, pz, sq)) == [True, False, False, True]
    tri = [(0, 0), (2, 0), (0, 2)]
    assert list(geometry.points_in_polygon(np.array([0.9, 1.1]), np.array([0.9, 1.1]), tri)) == [True, False]


def test_tank_fill_counts_and_layers(tank_scene):
    sc = scene.from_dict(tank_scene(width=1.0, depth=0.3, dx=0.02))
    P = from_scene(sc)
    assert P.n_fluid == 50 * 15  # 1.0/0.02 columns, 0.3/0.02 rows
    walls = P.kind == WALL
    # three layers under the bed: z = -0.01, -0.03, -0.05
    bed = walls & (P.x > 0.1) & (P.x < 0.9)
    assert sorted(set(np.round(P.z[bed], 6))) == [-0.05, -0.03, -0.01]
    assert np.all(P.ppe_wall[bed] == np.isclose(P.z[bed], -0.01))
    # every back-layer particle is backed by a front-layer one
    back = walls & ~P.ppe_wall
    assert np.all(P.backing[back] >= 0) and np.all(P.ppe_wall[P.backing[back]])
    # hydrostatic start: the bottom fluid row at depth 0.29 m
    bottom = (P.kind == FLUID) & np.isclose(P.z, 0.01)
    np.testing.assert_allclose(P.p[bottom], 1000 * 9.81 * 0.29)


def test_full_support_at_walls_gives_reference_density(tank_scene):
    """Wall particles count in the density sum: fluid next to the bed and in a corner
    has the summation density of the interior (ρ0 within 1e-9)."""
    sc = scene.from_dict(tank_scene(dx=0.02))
    P = from_scene(sc)
    rho = operators.density(kernel_pairs(P.x, P.z, np.ones(P.n, bool), 2 * sc.h, sc.h),
                            P.mass, sc.h)
    near_wall = (P.kind == FLUID) & (P.z < 0.1)
    np.testing.assert_allclose(rho[near_wall], 1000.0, rtol=1e-9)
    assert abs(lattice_mass(1000.0, 0.02, sc.h) - 1000 * 0.02**2) < 3e-4 * 1000 * 0.02**2
