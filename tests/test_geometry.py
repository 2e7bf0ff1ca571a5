import numpy as np
import pytest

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


def _slope_tank(dx, offset=0.0, slope=1.5, depth=0.3):
    from tests.physics.tanks import still_tank
    return still_tank(dx, 3.0, depth, offset, duration=1.0, slope=slope,
                      sloped_faces="fitted")


def test_a_sloped_face_gets_wall_layers_parallel_to_it():
    """Behind a 1:1.5 beach the walls are rows along its face at ½, 1½ and 2½ dx behind
    it with the face's outward normal, not the lattice's staircase; no two wall particles
    closer than 0.6 dx."""
    from scipy.spatial import cKDTree

    for offset in (0.0, 0.3):
        sc = _slope_tank(0.02, offset)
        faces = geometry.sloped_faces(sc.solids, sc.domain)
        assert faces.shape[0] == 1
        x0, z0, x1, z1, n_x, n_z = faces[0]
        np.testing.assert_allclose([n_x, n_z], np.array([-0.4, 0.6]) / np.hypot(0.4, 0.6))
        g = geometry.build(sc)
        on = (np.abs(g["wall_nx"] - n_x) < 1e-12) & (np.abs(g["wall_nz"] - n_z) < 1e-12)
        depth = -((g["wall_x"][on] - x0) * n_x + (g["wall_z"][on] - z0) * n_z) / sc.dx
        rows = np.round(depth - 0.5)
        np.testing.assert_allclose(depth, rows + 0.5, atol=1e-9)
        assert sorted(set(rows)) == [0.0, 1.0, 2.0]
        assert np.array_equal(g["wall_front"][on], rows == 0)
        # each row spans the face, about one particle a spacing
        length = np.hypot(x1 - x0, z1 - z0)
        assert abs(np.sum(rows == 0) - length / sc.dx) <= 1.0
        # no wall node of the lattice left in front of the rows' last one
        behind = -((g["wall_x"] - x0) * n_x + (g["wall_z"] - z0) * n_z)
        staircase = ~on & (behind > 0.0) & (behind < 2.5 * sc.dx)
        t = ((g["wall_x"] - x0) * (x1 - x0) + (g["wall_z"] - z0) * (z1 - z0)) / length**2
        assert not np.any(staircase & (t > 0.1) & (t < 0.9))
        pts = np.column_stack([g["wall_x"], g["wall_z"]])
        d, _ = cKDTree(pts).query(pts, k=2)
        assert d[:, 1].min() >= 0.6 * sc.dx


def test_fluid_beside_a_slope_starts_at_the_reference_density_a_spacing_off_the_walls():
    """The fluid packed beside the beach has the summation density of the interior within
    2 % (below 3 dx under the surface), and starts, as beside a face along the lattice, a
    spacing or more from the plane of every front wall particle it faces (half a spacing
    clear of the wall guard)."""
    from scipy.spatial import cKDTree

    from tests.physics.tanks import density_beside_the_beach

    sc = _slope_tank(0.02, 0.3)
    P, beside, departure = density_beside_the_beach(sc, 3 * sc.dx, 0.3 - 3 * sc.dx)
    x0, z0, x1, z1, n_x, n_z = geometry.sloped_faces(sc.solids, sc.domain)[0]
    fluid = P.kind == FLUID
    s = (P.x - x0) * n_x + (P.z - z0) * n_z
    assert beside.sum() > 20
    assert np.abs(departure).max() < 0.02
    front = (P.kind == WALL) & P.ppe_wall
    tree = cKDTree(np.column_stack([P.x[front], P.z[front]]))
    length2 = (x1 - x0) ** 2 + (z1 - z0) ** 2
    t = ((P.x - x0) * (x1 - x0) + (P.z - z0) * (z1 - z0)) / length2
    near_slope = fluid & (s < 4 * sc.dx) & (t > 0.0) & (t < 1.0)
    fx, fz = P.x[near_slope], P.z[near_slope]
    fi = np.flatnonzero(front)
    for a, near in enumerate(tree.query_ball_point(np.column_stack([fx, fz]), 2 * sc.dx)):
        for k in near:
            b = fi[k]
            rx, rz = fx[a] - P.x[b], fz[a] - P.z[b]
            d = rx * P.nx[b] + rz * P.nz[b]
            side = (rx - d * P.nx[b]) ** 2 + (rz - d * P.nz[b]) ** 2
            if -sc.dx < d and side <= sc.dx**2:
                assert d >= sc.dx * (1 - 1e-9), (fx[a], fz[a], d / sc.dx)


@pytest.mark.parametrize("slope, offset", [(1.0, 0.0), (1.0, 0.5), (2.0, 0.5)])
def test_the_packing_refills_fluid_beside_a_slope_where_it_is_light(slope, offset):
    """Beside the beaches where the lattice cut by the face leaves the fluid light (8.4 to
    8.6 % before the packing added any), the packed fluid's summation density is within
    3 % of the interior's, 3 dx and more from the bed and the surface (depth 0.31 m)."""
    from tests.physics.tanks import density_beside_the_beach

    sc = _slope_tank(0.02, offset, slope, 0.31)
    bed = offset * sc.dx
    _, beside, departure = density_beside_the_beach(sc, bed + 3 * sc.dx,
                                                    bed + 0.31 - 3 * sc.dx)
    assert beside.sum() > 20
    assert departure.min() > -0.03, departure.min()
    assert departure.max() < 0.03, departure.max()


@pytest.mark.parametrize("slope, depth", [(2.0, 0.31), (1.5, 0.30)])
def test_the_packing_lifts_no_fluid_above_the_surface(slope, depth):
    """Where a beach's top lies half a spacing under the surface, against the wall (1:2),
    and at a shoreline (1:1.5), the packed fluid stays at or below the lattice's top row,
    and no two particles end closer than half a spacing: once a particle was pushed a
    spacing and a half above it, into the air, and another, held under the row, slid to
    0.1 dx of its neighbour; both tanks broke up (58 % and 38 % of √(g d))."""
    from scipy.spatial import cKDTree

    from tests.physics.tanks import still_tank

    dx = 0.02
    fitted = from_scene(still_tank(dx, 3.0, depth, 0.5, duration=1.0, slope=slope,
                                   sloped_faces="fitted"))
    lattice = from_scene(still_tank(dx, 3.0, depth, 0.5, duration=1.0))
    fluid = fitted.kind == FLUID
    assert fitted.z[fluid].max() <= lattice.z[lattice.kind == FLUID].max() + 1e-9 * dx
    pts = np.column_stack([fitted.x, fitted.z])
    d, _ = cKDTree(pts).query(pts, k=2)
    assert d[fluid, 1].min() >= 0.5 * dx


def test_the_surface_ceiling_follows_each_basin_and_not_the_gap_between_them():
    """The packing's ceiling (`geometry._surface_ceiling`) is each water column's top row,
    interpolated only between columns that both hold water: beside or over a column
    without any (a structure between two basins) it is the top of the nearest column with
    water. It once drew a line from one basin's surface to the other's, half a spacing
    into the gap 0.45 dx above the lower basin's top row and 0.45 dx below the higher
    one's."""
    dx = 0.02
    cols = np.r_[np.arange(5), np.arange(8, 13)]          # a gap of three columns
    tops = np.where(cols < 5, 0.30, 0.10) + np.where(cols == 12, dx, 0.0)
    fx = np.concatenate([np.full(k + 1, c * dx) for c, k in zip(cols, range(10))])
    fz = np.concatenate([t - dx * np.arange(k + 1) for t, k in zip(tops, range(10))])
    ceiling = geometry._surface_ceiling(fx, fz, dx)
    x = dx * np.array([2.5, 4.0, 4.3, 5.2, 6.8, 7.7, 8.0, 11.5])
    np.testing.assert_allclose(ceiling(x), [0.30, 0.30, 0.30, 0.30, 0.10, 0.10, 0.10, 0.11],
                               atol=1e-12)


def test_walls_along_the_lattice_are_built_as_before_beside_a_slope():
    """The beach changes only the walls behind its face: the left wall, far from it, is
    the lattice's nodes, as in the tank without it."""
    g = geometry.build(_slope_tank(0.02))
    from tests.physics.tanks import still_tank
    plain = geometry.build(still_tank(0.02, 3.0, 0.3, 0.0, duration=1.0))
    left = g["wall_x"] < 0.1
    left_plain = plain["wall_x"] < 0.1
    np.testing.assert_array_equal(np.sort(g["wall_x"][left] * 1e6 + g["wall_z"][left]),
                                  np.sort(plain["wall_x"][left_plain] * 1e6
                                          + plain["wall_z"][left_plain]))


def _beach_to_the_edge(sloped_faces, beyond):
    """A 1:1.5 beach against the domain's right-hand edge (x = 0.8 m): the polygon ends at
    the edge, or ``beyond`` it (as the bed does)."""
    x1, xe = 0.8, 0.8 + (0.2 if beyond else 0.0)
    return scene.from_dict({
        "name": "edge", "dx": 0.02, "duration": 1.0, "output_interval": 0.1,
        "domain": {"xmin": -0.16, "xmax": x1, "zmin": -0.16, "zmax": 0.9},
        "fluid_regions": [{"box": [0.0, 0.0, x1, 0.3]}],
        "solids": [{"polygon": [[-0.06, -0.06], [xe, -0.06], [xe, 0.0], [-0.06, 0.0]]},
                   {"polygon": [[-0.06, 0.0], [0.0, 0.0], [0.0, 0.8], [-0.06, 0.8]]},
                   {"polygon": [[x1 - 0.6, 0.0], [xe, 0.0], [xe, (xe - x1 + 0.6) / 1.5]]}],
        "walls": {"sloped_faces": sloped_faces}})


@pytest.mark.parametrize("beyond", [False, True])
def test_a_slope_that_runs_into_the_domains_edge_keeps_its_walls_beyond_it(beyond):
    """A solid that ends at the domain's edge continues beyond it; fitted walls along its
    slope replace only the nodes inside the domain and the solids, so the wall beyond the
    edge is the lattice's, node for node, and no two wall particles are closer than
    0.6 dx."""
    from scipy.spatial import cKDTree

    lat = geometry.build(_beach_to_the_edge("lattice", beyond))
    fit = geometry.build(_beach_to_the_edge("fitted", beyond))

    def outside(g):
        out = g["wall_x"] > 0.8
        return np.sort(np.round(g["wall_x"][out], 9) * 1e6 + np.round(g["wall_z"][out], 9))

    assert outside(lat).size > 0
    np.testing.assert_array_equal(outside(fit), outside(lat))
    pairs = cKDTree(np.column_stack([fit["wall_x"], fit["wall_z"]])).query_pairs(0.6 * 0.02)
    assert not pairs
