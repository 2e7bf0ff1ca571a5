"""Particle shifting on a square lattice, where the answer is known."""

import numpy as np

from isph.kernels import w_and_dw_dr
from isph.neighbours import find_neighbours
from isph.physics import shifting

DX = 0.01
H = 1.2 * DX
VOLUME = DX * DX


def lattice(n=11):
    i = np.arange(-n, n + 1)
    X, Z = np.meshgrid(i * DX, i * DX)
    return X.ravel(), Z.ravel()


def surface_block():
    """A lattice block whose top row, at z = 0, is its free surface, with the surface
    particle at x = 0 moved 0.2 dx along it: (x, z, top row, that particle, the
    particles away from the block's sides, u = 0.5 m/s everywhere)."""
    x, z = lattice()
    keep = z <= 0.0
    x, z = x[keep], z[keep]
    top = np.isclose(z, 0.0)
    a = int(np.flatnonzero(top & np.isclose(x, 0.0))[0])
    x[a] += 0.2 * DX
    return x, z, top, a, np.abs(x) < 7.5 * DX, np.full(x.size, 0.5)


def shift(x, z, u, w, targets, surface, coefficient=2.0, max_fraction=0.5, dt=1e-3,
          tangential=False):
    start, index = find_neighbours(x, z, np.ones(x.size, bool), 2 * H)
    return shifting.shift(x, z, u, w, start, index, VOLUME, H, DX, dt, coefficient,
                          max_fraction * DX, targets, surface, tangential)


def test_a_displaced_particle_is_shifted_back_and_a_regular_lattice_not_at_all():
    """On a regular lattice the concentration gradient vanishes inside (no shift); a
    particle moved 0.2 dx off its site is moved back towards it, by D |∇C| with
    D = A h |u| Δt, and never past it or beyond the cap."""
    x, z = lattice()
    n = x.size
    centre = int(np.argmin(x**2 + z**2))
    inner = (np.abs(x) < 7.5 * DX) & (np.abs(z) < 7.5 * DX)
    u = np.full(n, 0.5)
    w = np.zeros(n)
    no_surface = np.zeros(n, bool)
    sx, sz = shift(x, z, u, w, inner, no_surface)
    assert np.abs(sx[inner]).max() < 1e-15 and np.abs(sz[inner]).max() < 1e-15
    x[centre] += 0.2 * DX
    z[centre] -= 0.1 * DX
    sx, sz = shift(x, z, u, w, inner, no_surface)
    d = np.array([sx[centre], sz[centre]])
    back = np.array([-0.2, 0.1]) * DX
    cos = d @ back / (np.linalg.norm(d) * np.linalg.norm(back))
    assert cos > 0.99  # towards the site
    assert 0.01 * DX < np.linalg.norm(d) < np.linalg.norm(back)
    # particles outside the targets are not moved; at rest nothing moves (D = 0)
    assert np.all(sx[~inner] == 0.0) and np.all(sz[~inner] == 0.0)
    sx0, sz0 = shift(x, z, np.zeros(n), w, inner, no_surface)
    assert np.all(sx0 == 0.0) and np.all(sz0 == 0.0)
    # the cap |δr| ≤ max_fraction dx
    sx, sz = shift(x, z, u, w, inner, no_surface, coefficient=1e4, max_fraction=0.05)
    assert np.hypot(sx, sz).max() <= 0.05 * DX * (1 + 1e-12)
    assert abs(np.hypot(sx[centre], sz[centre]) - 0.05 * DX) < 1e-15  # reached there


def test_on_the_free_surface_the_normal_shift_is_removed():
    """The top row of a lattice block is its free surface. A surface particle moved off
    its site keeps no shift along the normal n = −∇C/|∇C|, while the same particle
    unflagged is shifted, out of the block. (The normal is taken from the same sum as
    the shift, so nothing tangential is left either: surface particles are not shifted.)"""
    x, z, top, a, targets, u = surface_block()
    n = x.size
    sx, sz = shift(x, z, u, np.zeros(n), targets, top)
    free_x, free_z = shift(x, z, u, np.zeros(n), targets, np.zeros(n, bool))
    assert free_z[a] > 0.1 * abs(free_x[a]) > 0.0  # unflagged: pushed out of the block
    normal = -np.array([free_x[a], free_z[a]]) / np.hypot(free_x[a], free_z[a])
    assert abs(sx[a] * normal[0] + sz[a] * normal[1]) <= 1e-12 * np.hypot(free_x[a],
                                                                          free_z[a])
    # the rows below the surface are shifted as before
    below = targets & ~top & (z > -3.5 * DX)
    np.testing.assert_array_equal(sx[below], free_x[below])


def test_with_surface_tangential_a_surface_particle_is_shifted_along_the_surface_only():
    """`shifting.surface: tangential`. A surface particle moved 0.2 dx along the surface
    is shifted back towards its site; what it keeps of its shift has no component along
    the normal of the plain kernel gradient, −Σ_b ∇_a W_ab (computed here pair by pair);
    with ``none`` the same particle is not shifted at all. The rows below the surface
    are shifted as with ``none``."""
    x, z, top, a, targets, u = surface_block()
    n = x.size
    sx, sz = shift(x, z, u, np.zeros(n), targets, top, tangential=True)
    none_x, none_z = shift(x, z, u, np.zeros(n), targets, top)
    assert abs(none_x[a]) < 1e-18 and abs(none_z[a]) < 1e-18, (none_x[a], none_z[a])
    assert sx[a] < -1e-3 * DX, sx[a]  # back towards its site
    g = np.zeros(2)
    for b in range(n):
        r = np.hypot(x[a] - x[b], z[a] - z[b])
        if 0.0 < r < 2 * H:
            g += w_and_dw_dr(r, H)[1] * np.array([x[a] - x[b], z[a] - z[b]]) / r
    normal = -g / np.hypot(*g)
    assert normal[1] > 0.95  # the outward normal, within 15° of vertical: tilted by the move
    assert abs(sx[a] * normal[0] + sz[a] * normal[1]) <= 1e-12 * np.hypot(sx[a], sz[a])
    below = targets & ~top
    np.testing.assert_array_equal(sx[below], none_x[below])
    np.testing.assert_array_equal(sz[below], none_z[below])
