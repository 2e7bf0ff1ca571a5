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
    removed. Returns, per particle, 1 where it was corrected and 0 elsewhere.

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
            # only the face the particle is at: not one it lies more than a spacing
            # behind (the other face of a thin wall, whose front layer is within reach)
            if d < -2.0 * gap:
                continue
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
    return hit


@njit(cache=True, parallel=True)
def submerged_walls(candidate, wet_wall, x, z, nx, nz, start, index, tolerance):
    """True for the wall particles flagged ``candidate`` (walls outside the pressure solve
    and not at the water's surface) that lie behind a wet wall neighbour, one in the
    pressure solve (``wet_wall``): more than ``tolerance`` (m) behind its face along its
    outward normal (nx, nz), and not above its level by more than ``tolerance``. They
    are inside a wall whose face the water wets, and are extrapolated from whichever
    particle sums over them.

    Without this a particle of a wall with two faces that is nearest (its ``backing``) to
    the dry face's front layer, or that is that front layer, was taken as dry, P = 0,
    inside the wall: in a tank whose bed is five layers thick with its underside open, the
    bed's middle layer sat at P = 0 two spacings below the wetted front, which pulled the
    bed's pressure 20 % below hydrostatic and let still water fall into the corners. A dry
    wall particle beside a wet one on the same face (the bed ahead of a surge) is not
    behind it and stays dry, and so does a wall particle above the waterline."""
    n = z.shape[0]
    out = np.zeros(n, np.bool_)
    for a in prange(n):
        if not candidate[a]:
            continue
        for k in range(start[a], start[a + 1]):
            b = index[k]
            if not wet_wall[b] or z[b] < z[a] - tolerance:
                continue
            if (x[a] - x[b]) * nx[b] + (z[a] - z[b]) * nz[b] < -tolerance:
                out[a] = True
                break
    return out


def pack_polygons(polygons):
    """Closed polygons [[(x, z), …], …] as flat vertex arrays for `first_inside`: returns
    (vx, vz, offsets), the vertices of polygon k at offsets[k]:offsets[k + 1]."""
    vx, vz, offsets = [], [], [0]
    for poly in polygons:
        pts = np.asarray(poly, dtype=float).reshape(-1, 2)
        vx.append(pts[:, 0])
        vz.append(pts[:, 1])
        offsets.append(offsets[-1] + pts.shape[0])
    if not vx:
        return np.zeros(0), np.zeros(0), np.zeros(1, np.int64)
    return np.concatenate(vx), np.concatenate(vz), np.array(offsets, np.int64)


@njit(cache=True)
def first_inside(x, z, fluid, vx, vz, offsets, depth):
    """The first fluid particle that lies inside one of the polygons (`pack_polygons`,
    even-odd rule) more than ``depth`` (m) from that polygon's boundary.

    Returns (particle index, polygon index, its distance from the boundary in m), or
    (-1, -1, 0.0) when there is none. A point that deep lies inside the polygon's bounding
    box shrunk by ``depth`` on every side: only those points are tested, so a polygon
    thinner than 2·depth costs nothing, and only the (rare) points found inside get the
    distance computed.
    """
    nb = offsets.shape[0] - 1
    box = np.empty((nb, 4))
    for k in range(nb):
        i0, i1 = offsets[k], offsets[k + 1]
        box[k, 0] = vx[i0:i1].min() + depth
        box[k, 1] = vz[i0:i1].min() + depth
        box[k, 2] = vx[i0:i1].max() - depth
        box[k, 3] = vz[i0:i1].max() - depth
    for a in range(x.shape[0]):
        if not fluid[a]:
            continue
        px, pz = x[a], z[a]
        for k in range(nb):
            if px <= box[k, 0] or px >= box[k, 2] or pz <= box[k, 1] or pz >= box[k, 3]:
                continue
            i0, i1 = offsets[k], offsets[k + 1]
            inside = False
            x0, z0 = vx[i1 - 1], vz[i1 - 1]
            for i in range(i0, i1):
                x1, z1 = vx[i], vz[i]
                if (z1 > pz) != (z0 > pz):
                    if px < x0 + (pz - z0) * (x1 - x0) / (z1 - z0):
                        inside = not inside
                x0, z0 = x1, z1
            if not inside:
                continue
            # distance from the boundary: the nearest edge
            d2 = np.inf
            x0, z0 = vx[i1 - 1], vz[i1 - 1]
            for i in range(i0, i1):
                x1, z1 = vx[i], vz[i]
                ex, ez = x1 - x0, z1 - z0
                L2 = ex * ex + ez * ez
                s = 0.0
                if L2 > 0.0:
                    s = min(1.0, max(0.0, ((px - x0) * ex + (pz - z0) * ez) / L2))
                qx, qz = px - x0 - s * ex, pz - z0 - s * ez
                d2 = min(d2, qx * qx + qz * qz)
                x0, z0 = x1, z1
            if d2 > depth * depth:
                return a, k, np.sqrt(d2)
    return -1, -1, 0.0
