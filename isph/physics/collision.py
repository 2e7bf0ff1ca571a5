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

The same collision with a solid (`collide_walls`, `free_surface.wall_collision_distance`):
a surface particle a closer than dx/2 + δ_w to a front wall particle b (b lies half a
spacing behind the solid's face, so with δ_w = dx/2 this is closer than the lattice
spacing, the first fluid row's distance), in front of b and facing it (within dx/2 of
its normal sideways), and approaching the face, loses its velocity along b's outward
normal n_b relative to the wall,

    Δu_a = −((u_a − u_b)·n_b) n_b   for r_ab < dx/2 + δ_w, d = (r_a − r_b)·n_b > 0,
                                     r_ab² − d² ≤ (dx/2)² and (u_a − u_b)·n_b < 0,

the wall taking the whole change (restitution 0 against a body that does not move for it;
u_b is the paddle's velocity where b is the paddle's). The distance is to the particle,
not to the plane through it, and only a particle that faces b counts: a convex corner's
particle has a diagonal normal, and its plane would reach into the first row that flows
past the edge (over a caisson's crest) and turn that flow upwards; a row at the lattice
spacing from the walls is never closer than dx to a particle it faces. Water landing on
a wall with its surface at P = 0 is otherwise stopped by the wall's solved pressure only
after about 2.5 steps, w × 5 ms at Δt = 2 ms: at dx = 0.01 m a film landing at 1 m/s
sank onto the face, where the no-penetration guard caught it (docs/validation.md, the
crest's film). A particle moving along the wall or leaving it is not touched, one
resting on it loses at most what the pressure leaves of the g Δt its prediction gains
towards the face, and the fluid below the surface is not touched. The changes are
applied one wall particle after another, in place: where two qualifying normals point
against each other (a wedge sharper than a right angle, which no design has) the second
can leave a small approach to the first.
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


@njit(cache=True, parallel=True)
def _collide_walls(x, z, u, w, fluid, surface, front, nx, nz, u_wall, w_wall, start, index,
                   reach, side):
    n = x.shape[0]
    du = np.zeros(n)
    dw = np.zeros(n)
    r2_max = reach * reach
    side2 = side * side * (1.0 + 1e-9)
    for a in prange(n):
        if not (fluid[a] and surface[a]):
            continue
        ua = u[a]
        wa = w[a]
        for k in range(start[a], start[a + 1]):
            b = index[k]
            if not front[b]:
                continue
            rx = x[a] - x[b]
            rz = z[a] - z[b]
            r2 = rx * rx + rz * rz
            d = rx * nx[b] + rz * nz[b]
            # closer than the reach, in front of b, and facing b: within half a spacing
            # of its normal sideways (every point of a face is, of one of its particles)
            if r2 >= r2_max or d <= 0.0 or r2 - d * d > side2:
                continue
            vn = (ua - u_wall[b]) * nx[b] + (wa - w_wall[b]) * nz[b]
            if vn < 0.0:
                ua -= vn * nx[b]
                wa -= vn * nz[b]
        du[a] = ua - u[a]
        dw[a] = wa - w[a]
    return du, dw


def collide_walls(x, z, u, w, fluid, surface, front, nx, nz, u_wall, w_wall, start, index,
                  distance, dx):
    """Velocity changes (Δu, Δw) in m/s that stop surface particles approaching a solid
    within ``distance`` (m) of its face, that is closer than dx/2 + ``distance`` to a
    front wall particle (module docstring). (x, z): positions (m) at which the neighbour
    list (start, index) was built; (u, w): velocities (m/s); ``front``: the wall particles
    that face the fluid, with outward normals (nx, nz) and velocities (u_wall, w_wall) in
    m/s; ``dx``: the particle spacing (m)."""
    f64 = np.float64
    return _collide_walls(np.ascontiguousarray(x, dtype=f64), np.ascontiguousarray(z, dtype=f64),
                          np.ascontiguousarray(u, dtype=f64), np.ascontiguousarray(w, dtype=f64),
                          np.ascontiguousarray(fluid, dtype=np.bool_),
                          np.ascontiguousarray(surface, dtype=np.bool_),
                          np.ascontiguousarray(front, dtype=np.bool_),
                          np.ascontiguousarray(nx, dtype=f64), np.ascontiguousarray(nz, dtype=f64),
                          np.ascontiguousarray(u_wall, dtype=f64),
                          np.ascontiguousarray(w_wall, dtype=f64),
                          start, index, float(distance + 0.5 * dx), float(0.5 * dx))
