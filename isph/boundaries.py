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


def guard_faces(x, z, wall, front, nx, nz, dx):
    """The faces the no-penetration guard holds each front wall particle's fluid to.

    ``wall`` flags the fixed wall particles (m positions ``x, z``, smoothed outward
    normals ``nx, nz``, lattice spacing ``dx``). A front particle on the lattice is tested
    along the axis directions: a direction is open where no wall particle lies within
    0.3 dx of the node one spacing along it. With one open direction (a face along an axis,
    its smoothed normal within 25° of it) the guard takes that axis as the face's normal,
    so a face particle next to a corner, whose smoothed normal leans towards the corner,
    holds the fluid to the drawn face and not to a tilted plane through the fluid. With two
    perpendicular open directions and the other two closed (a convex corner, as a crest's
    edge, its smoothed normal between them) the guard's region is the corner's quadrant,
    the intersection of the two faces' half-planes, not the half-plane of the diagonal
    normal, which reaches out of the solid in front of both faces. Every other front
    particle (a concave corner, a wall fitted to a slope, the paddle) keeps its normal.

    Returns (e1x, e1z, e2x, e2z, corner), arrays over all particles: the guard's normal(s)
    and True for a convex corner (e2 is its second face; elsewhere e2 = e1).
    """
    from scipy.spatial import cKDTree

    n = x.shape[0]
    e1x, e1z = nx.astype(float).copy(), nz.astype(float).copy()
    e2x, e2z = e1x.copy(), e1z.copy()
    corner = np.zeros(n, bool)
    walls = np.flatnonzero(wall)
    fronts = np.flatnonzero(wall & front)
    if fronts.size == 0:
        return e1x, e1z, e2x, e2z, corner
    tree = cKDTree(np.column_stack([x[walls], z[walls]]))
    axes = np.array([[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]])
    fx, fz = x[fronts], z[fronts]
    open_ = np.zeros((fronts.size, 4), bool)
    for k, (ax, az) in enumerate(axes):
        dist, _ = tree.query(np.column_stack([fx + dx * ax, fz + dx * az]))
        open_[:, k] = dist > 0.3 * dx
    count = open_.sum(axis=1)
    fnx, fnz = nx[fronts], nz[fronts]
    # one open direction, the smoothed normal within 25° of it: a face along that axis
    k = np.argmax(open_, axis=1)
    face = (count == 1) & (fnx * axes[k, 0] + fnz * axes[k, 1] > np.cos(np.radians(25.0)))
    b = fronts[face]
    e1x[b] = e2x[b] = axes[k[face], 0]
    e1z[b] = e2z[b] = axes[k[face], 1]
    # one open x direction and one open z direction (not two opposite ones, a one-node-thin
    # wall), the smoothed normal between them: a convex corner
    sx = np.where(open_[:, 0], 1.0, -1.0)
    sz = np.where(open_[:, 2], 1.0, -1.0)
    convex = ((count == 2) & (open_[:, 0] != open_[:, 1]) & (open_[:, 2] != open_[:, 3])
              & (fnx * sx > 0.3) & (fnz * sz > 0.3))
    b = fronts[convex]
    e1x[b], e1z[b], e2x[b], e2z[b] = sx[convex], 0.0, 0.0, sz[convex]
    corner[b] = True
    return e1x, e1z, e2x, e2z, corner


@njit(cache=True, parallel=True)
def no_penetration(x, z, u, w, fluid, front, e1x, e1z, e2x, e2z, corner, u_wall, w_wall,
                   start, index, gap):
    """Last-resort guard at solid faces, in place: a fluid particle closer than ``gap``
    (m) to the face of a front wall particle b (along the face's outward normal e1_b,
    `guard_faces`) is put back at that distance, and its velocity towards the wall
    relative to the wall is removed. At a convex corner (``corner[b]``) a particle is
    closer than ``gap`` to both faces (e1_b and e2_b) to be caught, and it is put back
    through the nearer one. Returns, per particle, 1 where it was corrected and 0
    elsewhere.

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
            rx = x[a] - x[b]
            rz = z[a] - z[b]
            d = rx * e1x[b] + rz * e1z[b]
            if corner[b]:
                d2 = rx * e2x[b] + rz * e2z[b]
                # in the corner's quadrant, within a spacing of its node
                if d >= gap or d2 >= gap or d < -2.0 * gap or d2 < -2.0 * gap:
                    continue
                if d2 > d:  # the nearer face is the second one
                    d = d2
                    mx, mz = e2x[b], e2z[b]
                else:
                    mx, mz = e1x[b], e1z[b]
            else:
                # only the face the particle is at: not one it lies more than a spacing
                # behind (the other face of a thin wall, whose front layer is within reach)
                if d < -2.0 * gap or d >= gap:
                    continue
                # only walls the particle faces: it lies within one spacing of b sideways
                tx = rx - d * e1x[b]
                tz = rz - d * e1z[b]
                if tx * tx + tz * tz > gap * gap * 4.0:
                    continue
                mx, mz = e1x[b], e1z[b]
            x[a] += (gap - d) * mx
            z[a] += (gap - d) * mz
            vn = (u[a] - u_wall[b]) * mx + (w[a] - w_wall[b]) * mz
            if vn < 0.0:
                u[a] -= vn * mx
                w[a] -= vn * mz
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
