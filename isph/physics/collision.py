"""Collisions of free-surface particles (after the collision model of MPS, Gotoh & Sakai).

On the free surface the pressure is set to zero (eq 9), so nothing in the pressure
solve keeps two surface particles apart: where the flow converges, in a thin sheet or in
the water draining out of an armour whose drag has stopped it, they drift onto one
another, and shifting cannot part them (at the surface it keeps only the component
tangent to the surface, and its strength scales with the particle's speed, which the
drag has taken away). A clump of coincident surface particles is a point mass that the
next particle to strike it meets with a pressure spike: in an 8 s run of the porous
design at dx = 0.02 m one such clump on the caisson's crest sent five particles out of
the flume at 30–60 m/s.

The model: for each pair of fluid particles a, b, at least one of them on the free
surface, closer than the collision distance δ and approaching, the normal part of their
relative velocity is removed, half from each (equal masses; a perfectly inelastic
collision in the normal direction, restitution 0):

    Δu_a = −½ ((u_a − u_b)·e_ab) e_ab   for r_ab < δ and (u_a − u_b)·e_ab < 0,

e_ab = (r_a − r_b)/r_ab. Each pair's change to a is the opposite of its change to b, so
momentum is conserved exactly, and a pair that is parting or farther apart than δ is not
touched: the term does nothing to a well-spaced flow. Interior pairs are left to the
pressure, which keeps them apart.
"""

import math

import numpy as np
from numba import njit, prange


@njit(cache=True, parallel=True)
def _collide(x, z, u, w, fluid, surface, start, index, distance):
    n = x.shape[0]
    du = np.zeros(n)
    dw = np.zeros(n)
    d2 = distance * distance
    for a in prange(n):
        if not fluid[a]:
            continue
        for k in range(start[a], start[a + 1]):
            b = index[k]
            if b == a or not fluid[b] or not (surface[a] or surface[b]):
                continue
            rx = x[a] - x[b]
            rz = z[a] - z[b]
            r2 = rx * rx + rz * rz
            if r2 >= d2 or r2 <= 0.0:
                continue
            r = math.sqrt(r2)
            ex = rx / r
            ez = rz / r
            approach = (u[a] - u[b]) * ex + (w[a] - w[b]) * ez
            if approach < 0.0:
                du[a] -= 0.5 * approach * ex
                dw[a] -= 0.5 * approach * ez
    return du, dw


def collide(x, z, u, w, fluid, surface, start, index, distance):
    """Velocity changes (Δu, Δw) in m/s that remove the approach of close pairs of fluid
    particles on the free surface (module docstring). (x, z): positions (m) at which the
    neighbour list (start, index) was built; (u, w): velocities (m/s); ``fluid``,
    ``surface``: flags per particle; ``distance``: the collision distance δ (m)."""
    return _collide(np.ascontiguousarray(x, dtype=np.float64),
                    np.ascontiguousarray(z, dtype=np.float64),
                    np.ascontiguousarray(u, dtype=np.float64),
                    np.ascontiguousarray(w, dtype=np.float64),
                    np.ascontiguousarray(fluid, dtype=np.bool_),
                    np.ascontiguousarray(surface, dtype=np.bool_),
                    start, index, float(distance))
