"""Wall and paddle particles: the pressure of the back layers.

The layer of wall particles that faces the fluid solves the pressure Poisson equation;
each particle of the layers behind it takes the pressure of its backing front particle w
plus the hydrostatic (and, for a moving wall, inertial) difference:

    P_d = P_w + ρ0 (g − a_w)·(r_d − r_w),

so the pressure gradient across the wall holds the fluid up (SPEC §1, pitfalls).
"""

import numpy as np
from numba import njit, prange


@njit(cache=True, parallel=True)
def back_layer_pressure(p, x, z, backing, rho0, gax, gaz):
    """Set p in place for every particle with ``backing[d] >= 0`` (Pa); (gax, gaz) per
    particle is g − a_wall (m/s²)."""
    n = p.shape[0]
    for d in prange(n):
        wi = backing[d]
        if wi < 0:
            continue
        p[d] = max(0.0, p[wi] + rho0 * (gax[d] * (x[d] - x[wi]) + gaz[d] * (z[d] - z[wi])))


@njit(cache=True, parallel=True)
def no_penetration(x, z, u, w, fluid, front, nx, nz, u_wall, w_wall, start, index, gap):
    """Last-resort guard at solid faces, in place: a fluid particle closer than ``gap``
    (m) to the plane of a front wall particle b (along b's outward normal n_b) is put
    back at that distance, and its velocity towards the wall relative to the wall is
    removed. Returns the number of particles corrected.

    The pressure keeps fluid off the walls; this only catches what the pressure misses
    at coarse resolution and high speed (spray striking a wall), so that no particle
    ever passes through a solid.
    """
    n = x.shape[0]
    hit = np.zeros(n, np.int64)
    for a in prange(n):
        if not fluid[a]:
            continue
        for k in range(start[a], start[a + 1]):
            b = index[k]
            if not front[b]:
                continue
            d = (x[a] - x[b]) * nx[b] + (z[a] - z[b]) * nz[b]
            # only walls the particle faces: it lies within one spacing of b sideways
            tx = (x[a] - x[b]) - d * nx[b]
            tz = (z[a] - z[b]) - d * nz[b]
            if tx * tx + tz * tz > gap * gap * 4.0:
                continue
            if d < gap:
                x[a] += (gap - d) * nx[b]
                z[a] += (gap - d) * nz[b]
                vn = (u[a] - u_wall[b]) * nx[b] + (w[a] - w_wall[b]) * nz[b]
                if vn < 0.0:
                    u[a] -= vn * nx[b]
                    w[a] -= vn * nz[b]
                hit[a] = 1
    return hit.sum()
