"""Scene geometry to particle lattices: fluid fill, wall layers and zones (numpy only).

Particles sit on one global lattice of spacing dx with nodes at ((i + ½)dx, (j + ½)dx),
so a solid face on a multiple of dx lies half a spacing from the first particle layer on
either side, and fluid and wall lattices interlock without gaps or overlaps. Where a scene
asks for walls fitted to its sloped faces (`walls.sloped_faces: fitted`), the walls behind
such a face are rows parallel to it and the fluid beside it is packed off the lattice
(`_fit_sloped_faces`, `pack_fluid_at_faces`).
"""

import math

import numpy as np
from scipy import ndimage
from scipy.spatial import cKDTree


def points_in_polygon(px, pz, polygon):
    """Even-odd rule: True where the point (px, pz) lies inside ``polygon`` [(x, z), …]."""
    poly = np.asarray(polygon, dtype=float)
    inside = np.zeros(np.shape(px), dtype=bool)
    x0, z0 = poly[-1]
    for x1, z1 in poly:
        crosses = (z1 > pz) != (z0 > pz)
        with np.errstate(divide="ignore", invalid="ignore"):
            xc = x0 + (pz - z0) * (x1 - x0) / (z1 - z0)
        inside ^= crosses & (px < xc)
        x0, z0 = x1, z1
    return inside


def points_in_box(px, pz, box):
    """True where the point lies in the box [x0, z0, x1, z1] (closed on the low sides)."""
    x0, z0, x1, z1 = box
    return (px >= x0) & (px < x1) & (pz >= z0) & (pz < z1)


def _in_boxes(px, pz, regions):
    """True where the point lies in one of the ``fluid_regions`` boxes."""
    inside = np.zeros(np.shape(px), dtype=bool)
    for reg in regions:
        inside |= points_in_box(px, pz, reg["box"] if isinstance(reg, dict) else reg)
    return inside


def wall_layers(dx, h):
    """Number of wall-particle layers that give fluid at a wall a full kernel support."""
    return int(math.ceil(2.0 * h / dx + 0.5))


def lattice(domain, dx):
    """Lattice nodes covering the domain: returns (X, Z) 2-D arrays, indexed [j, i]."""
    i0 = math.floor(domain["xmin"] / dx - 0.5) + 1
    i1 = math.ceil(domain["xmax"] / dx - 0.5) - 1
    j0 = math.floor(domain["zmin"] / dx - 0.5) + 1
    j1 = math.ceil(domain["zmax"] / dx - 0.5) - 1
    xs = (np.arange(i0, i1 + 1) + 0.5) * dx
    zs = (np.arange(j0, j1 + 1) + 0.5) * dx
    return np.meshgrid(xs, zs)


def build(scene):
    """Particle positions for a scene.

    Returns a dict of arrays: ``wall_x, wall_z`` (all wall layers), ``wall_front`` (True
    for the layer that faces the fluid), ``wall_backing`` (index of the front particle each
    back-layer particle takes its pressure from, -1 for front particles), ``wall_nx,
    wall_nz`` (the unit normal out of the solid), ``fluid_x, fluid_z``.

    Walls are the `wall_layers` layers of lattice nodes behind every face of the solids, so
    that fluid beside a face has its whole kernel support. A solid that ends at the
    domain's edge continues beyond it (no face there), and a solid thinner than the layers
    behind a face that the fluid wets is thickened on its other, dry side
    (`thin_solid_layers`); one with fluid on both sides of it cannot be, and is refused
    (`ThinSolidError`). Behind a sloped face the scene asks to fit (`walls.sloped_faces:
    fitted`) the lattice's nodes are replaced by rows along the face (`_fit_sloped_faces`).
    """
    dx = scene.dx
    n_layers = wall_layers(dx, scene.h)
    X, Z, solid, fluid = _nodes(scene, n_layers + 1)
    extra, problem = thin_solid_layers(solid, fluid, n_layers)
    if problem is not None:
        raise ThinSolidError(_thin_solid_message(scene, X, Z, problem, n_layers))
    block = solid | extra
    # depth of each node below the surface of the walls, in lattice spacings
    depth = ndimage.distance_transform_edt(block)
    wall = block & (depth <= n_layers + 1e-9)
    front = block & (depth < 1.5)
    wx, wz, wfront = X[wall], Z[wall], front[wall]
    # outward normal: down the gradient of the signed distance from the walls' surface
    # (depth inside, minus the distance outside), lightly smoothed; across a thin wall
    # each face's particles get their own face's normal
    signed = depth - ndimage.distance_transform_edt(~block)
    gz_, gx_ = np.gradient(ndimage.gaussian_filter(signed, 0.5))
    norm = np.hypot(gx_, gz_)
    norm[norm == 0] = 1.0
    nx, nz = (-gx_ / norm)[wall], (-gz_ / norm)[wall]
    fx, fz = X[fluid], Z[fluid]
    edges = np.zeros((0, 6))
    if scene.data.get("walls", {}).get("sloped_faces", "lattice") == "fitted":
        edges = sloped_faces(scene.solids, scene.domain, 0.05 * dx)
    if edges.shape[0]:
        faces = exposed_faces(scene.solids, scene.domain, 0.05 * dx)
        wx, wz, wfront, nx, nz = _fit_sloped_faces(edges, faces, wx, wz, wfront, nx, nz, dx,
                                                   n_layers, scene.solids, scene.domain)

        def wet(px, pz):
            inside = _in_boxes(px, pz, scene.fluid_regions)
            for poly in scene.solids:
                inside |= points_in_polygon(px, pz, poly)
            return inside

        fx, fz = pack_fluid_at_faces(fx, fz, wx, wz, wfront, nx, nz, edges, wet, dx, scene.h)
    backing = np.full(wx.shape[0], -1, dtype=np.int64)
    if np.any(~wfront) and np.any(wfront):
        backing[~wfront] = _backing(wx, wz, wfront, fx, fz, dx)
    return {
        "wall_x": wx, "wall_z": wz, "wall_front": wfront, "wall_backing": backing,
        "wall_nx": nx, "wall_nz": nz,
        "fluid_x": fx, "fluid_z": fz,
    }


def exposed_faces(solids, domain, resolution=1e-3):
    """The faces of the solids that fluid can touch: the parts of polygon edges outside
    every other solid and inside the domain (where an edge runs along another solid, as
    a bed under a slope, or along the domain's edge, it is no face). Each edge is tested
    at points ``resolution`` (m) apart, a hair outside it, and a part's ends are snapped
    to the nearest polygon vertex within that distance. Returns an (n, 6) array of rows
    (x0, z0, x1, z1, n_x, n_z), n the unit outward normal (m)."""
    vertices = np.concatenate([np.asarray(p, dtype=float).reshape(-1, 2) for p in solids]) \
        if solids else np.zeros((0, 2))
    rows = []
    for poly in solids:
        pts = np.asarray(poly, dtype=float).reshape(-1, 2)
        area2 = np.sum(pts[:, 0] * np.roll(pts[:, 1], -1) - np.roll(pts[:, 0], -1) * pts[:, 1])
        orient = 1.0 if area2 > 0 else -1.0  # counter-clockwise: the outside is on the right
        for (x0, z0), (x1, z1) in zip(pts, np.roll(pts, -1, axis=0)):
            L = math.hypot(x1 - x0, z1 - z0)
            if L == 0.0:
                continue
            n_x, n_z = orient * (z1 - z0) / L, -orient * (x1 - x0) / L
            m = max(2, int(math.ceil(L / resolution)))
            s = (np.arange(m) + 0.5) / m
            eps = 1e-6 * max(L, 1.0)
            qx, qz = x0 + s * (x1 - x0) + eps * n_x, z0 + s * (z1 - z0) + eps * n_z
            free = ((qx > domain["xmin"]) & (qx < domain["xmax"]) & (qz > domain["zmin"])
                    & (qz < domain["zmax"]))
            for other in solids:
                free &= ~points_in_polygon(qx, qz, other)
            change = np.flatnonzero(np.diff(np.concatenate([[0], free.astype(int), [0]])))
            for a, b in zip(change[::2], change[1::2]):
                ends = []
                for t in (a / m, b / m):
                    px, pz = x0 + t * (x1 - x0), z0 + t * (z1 - z0)
                    if vertices.size:
                        dv = np.hypot(vertices[:, 0] - px, vertices[:, 1] - pz)
                        k = int(np.argmin(dv))
                        if dv[k] <= 1.5 * L / m:
                            px, pz = vertices[k]
                    ends.append((px, pz))
                rows.append((*ends[0], *ends[1], n_x, n_z))
    return np.array(rows, dtype=float).reshape(-1, 6)


def sloped_faces(solids, domain, resolution=1e-3):
    """The `exposed_faces` that do not lie along a lattice axis (a slope), same rows."""
    faces = exposed_faces(solids, domain, resolution)
    along = np.minimum(np.abs(faces[:, 4]), np.abs(faces[:, 5])) < 1e-9
    return faces[~along]


def _distance_to_faces(px, pz, faces):
    """Distance (m) of each point from each face segment: an (n_points, n_faces) array."""
    x0, z0, x1, z1 = (faces[:, k][None, :] for k in range(4))
    ex, ez = x1 - x0, z1 - z0
    s = np.clip(((px[:, None] - x0) * ex + (pz[:, None] - z0) * ez) / (ex * ex + ez * ez),
                0.0, 1.0)
    return np.hypot(px[:, None] - x0 - s * ex, pz[:, None] - z0 - s * ez)


def _fit_sloped_faces(sloped, faces, wx, wz, wfront, nx, nz, dx, n_layers, solids,
                      domain):
    """Walls that follow each sloped face in place of the lattice's staircase.

    The lattice nodes inside a solid form steps along a slope, whose front particles lie
    0.14–1.25 dx behind the true face, and the fluid beside them starts at varying
    distances from the guard's planes (the wall guard in the designs' flume,
    docs/validation.md). Here, behind each sloped face (length L), ``n_layers`` rows of
    particles lie parallel to it at (k + ½) dx behind it, round(L/dx) to a row, evenly
    spaced, with the face's normal; they replace the lattice wall nodes inside the solids
    nearer to that face than to any other face (those outside them, added to thicken a
    thin solid or to continue one beyond the domain's edge, and those beyond the domain's
    edge, stay). A fitted particle nearer another face than its own, or
    outside the solids, or within 0.6 dx of a lattice wall node that stays, is left out
    (at corners). The fluid beside the face is left to `pack_fluid_at_faces`. Returns the
    new (wx, wz, wfront, nx, nz)."""
    d_all = _distance_to_faces(wx, wz, faces)
    nearest = np.argmin(d_all, axis=1)
    is_sloped = np.minimum(np.abs(faces[:, 4]), np.abs(faces[:, 5])) >= 1e-9
    keep = ~is_sloped[nearest]
    # a tie between a slope and a face along the lattice (behind a corner): the lattice
    dmin = d_all.min(axis=1)
    tie = np.any((d_all <= dmin[:, None] + 1e-9 * dx) & ~is_sloped[None, :], axis=1)
    keep |= tie
    # nodes outside every solid (a thin solid thickened on its dry side, a solid continued
    # beyond the domain's edge) or outside the domain (where the sloped faces end) have no
    # fitted rows to replace them: they stay; a node on a face (a slope through the
    # lattice's nodes) is the solid's, not outside it
    in_solid = dmin < 0.1 * dx
    for poly in solids:
        in_solid |= points_in_polygon(wx, wz, poly)
    beyond = ((wx < domain["xmin"]) | (wx > domain["xmax"]) | (wz < domain["zmin"])
              | (wz > domain["zmax"]))
    keep |= ~in_solid | beyond
    px, pz, pfront, pnx, pnz, owner = [], [], [], [], [], []
    for e, (x0, z0, x1, z1, n_x, n_z) in enumerate(sloped):
        L = math.hypot(x1 - x0, z1 - z0)
        m = max(1, int(round(L / dx)))
        s = (np.arange(m) + 0.5) / m
        for k in range(n_layers):
            off = (k + 0.5) * dx
            px.append(x0 + s * (x1 - x0) - off * n_x)
            pz.append(z0 + s * (z1 - z0) - off * n_z)
            pfront.append(np.full(m, k == 0))
            pnx.append(np.full(m, n_x))
            pnz.append(np.full(m, n_z))
            owner.append(np.full(m, e))
    px, pz = np.concatenate(px), np.concatenate(pz)
    pfront, pnx, pnz = np.concatenate(pfront), np.concatenate(pnx), np.concatenate(pnz)
    owner = np.concatenate(owner)
    # each fitted particle's own face, among all faces
    own = np.array([np.flatnonzero(np.all(np.isclose(faces, row), axis=1))[0]
                    for row in sloped])[owner]
    d_fit = _distance_to_faces(px, pz, faces)
    ok = d_fit[np.arange(px.size), own] <= d_fit.min(axis=1) + 1e-9 * dx
    inside = np.zeros(px.size, dtype=bool)
    for poly in solids:
        inside |= points_in_polygon(px, pz, poly)
    ok &= inside
    if np.any(keep):
        gap, _ = cKDTree(np.column_stack([wx[keep], wz[keep]])).query(
            np.column_stack([px, pz]))
        ok &= gap >= 0.6 * dx
    return (np.concatenate([wx[keep], px[ok]]), np.concatenate([wz[keep], pz[ok]]),
            np.concatenate([wfront[keep], pfront[ok]]), np.concatenate([nx[keep], pnx[ok]]),
            np.concatenate([nz[keep], pnz[ok]]))


PACKING_BAND = 4.0
"""Fluid within this many spacings of a sloped face is packed (`pack_fluid_at_faces`)."""


def pack_fluid_at_faces(fx, fz, wx, wz, wfront, wnx, wnz, sloped, wet, dx, h,
                        iterations=400, step=0.1):
    """The fluid beside sloped faces packed to the lattice's summation density, in place of
    the lattice's rows cut at an angle by the face, which leave the fluid beside the
    fitted walls 20 % too light and start the pressure solve with a jolt. Returns new
    (fx, fz).

    The fluid nodes ``fx, fz`` within `PACKING_BAND` spacings of a sloped face (rows of
    ``sloped``, as `exposed_faces`) whose kernel support lies in water or within reach of
    the face (``wet(x, z)`` True, at points h and 2h around them) move; of the others,
    those closer than dx/2 to a sloped face are removed. Each iteration moves the movable
    ones down the gradient of the number density C = Σ_b W_ab, δr_a = −``step`` h² ∇C_a /
    C_lattice, by at most dx/10, and keeps them a spacing in front of the plane of every
    front wall particle they face (``wfront``, normals ``wnx, wnz``): dx/2 clear of the
    wall guard, as the lattice leaves fluid beside a face along it, and never above the
    lattice's top fluid row (`_surface_ceiling`: a particle pushed up there, where a beach
    meets the surface, was thrown into the air); of two that end closer than dx/2, the
    movable one is taken away (`_drop_crowded`). After a first packing (half the
    iterations) the movable particles' excess, Σ (C/C_lattice − 1) rounded, is taken away,
    nearest the face first, or, where it is short, as many particles are added where the
    fluid is lightest (`_refill_sites`; the lattice cut by a face left it up to 8.6 %
    light), and the rest packed again; after the fourth packing a last correction of
    either kind is packed in (half the iterations) before a last crowding check. Walls
    (``wx, wz``) do not move."""
    from .kernels import SUPPORT
    fx, fz = fx.copy(), fz.copy()
    d_face = _distance_to_faces(fx, fz, sloped).min(axis=1)
    reach = SUPPORT * h
    band = (d_face < PACKING_BAND * dx) & _support_wet(fx, fz, wet, sloped, reach)
    keep = band | (d_face >= 0.5 * dx)
    if not np.any(band):
        return fx[keep], fz[keep]
    # the particles that can reach the movable ones while they pack
    local_f = np.flatnonzero(keep & (d_face < (PACKING_BAND + 2.0) * dx + 2.0 * reach))
    d_wall = _distance_to_faces(wx, wz, sloped).min(axis=1)
    local_w = np.flatnonzero(d_wall < (PACKING_BAND + 2.0) * dx + 2.0 * reach)
    nw = local_w.size
    lx = np.concatenate([wx[local_w], fx[local_f]])
    lz = np.concatenate([wz[local_w], fz[local_f]])
    moving = np.zeros(lx.size, dtype=bool)
    moving[nw:] = band[local_f]
    alive = np.ones(lx.size, dtype=bool)
    c_lattice = _lattice_number_density(dx, h)
    front = (wx[wfront], wz[wfront], wnx[wfront], wnz[wfront])
    front_tree = cKDTree(np.column_stack(front[:2]))
    s_face = _distance_to_faces(lx, lz, sloped).min(axis=1)
    ceiling = _surface_ceiling(fx, fz, dx)
    for attempt in range(4):
        for _ in range(iterations if attempt else iterations // 2):
            _pack_step(lx, lz, moving & alive, alive, h, step, c_lattice, dx, front,
                       front_tree, ceiling)
        _drop_crowded(lx, lz, moving, alive, dx)
        C = _number_density(lx, lz, alive, h)
        excess = int(round(float(np.sum(C[moving & alive] / c_lattice - 1.0))))
        if excess == 0:
            break
        if excess > 0:
            order = np.flatnonzero(moving & alive)
            order = order[np.argsort(s_face[order], kind="stable")]
            alive[order[:excess]] = False
        else:  # short, also of what the crowding took away: refilled
            ax, az = _refill_sites(lx, lz, moving & alive, alive, -excess, h, dx, sloped,
                                   wet, front, front_tree, ceiling)
            lx, lz = np.concatenate([lx, ax]), np.concatenate([lz, az])
            moving = np.concatenate([moving, np.ones(ax.size, dtype=bool)])
            alive = np.concatenate([alive, np.ones(ax.size, dtype=bool)])
            s_face = np.concatenate([s_face,
                                     _distance_to_faces(ax, az, sloped).min(axis=1)])
        if attempt == 3:  # the last correction packed in
            for _ in range(iterations // 2):
                _pack_step(lx, lz, moving & alive, alive, h, step, c_lattice, dx, front,
                           front_tree, ceiling)
            _drop_crowded(lx, lz, moving, alive, dx)
            break
    n_local = nw + local_f.size
    fx[local_f], fz[local_f] = lx[nw:n_local], lz[nw:n_local]
    keep[local_f[~alive[nw:n_local]]] = False
    added = alive[n_local:]
    return (np.concatenate([fx[keep], lx[n_local:][added]]),
            np.concatenate([fz[keep], lz[n_local:][added]]))


def _support_wet(px, pz, wet, sloped, reach):
    """True where the kernel support around a point (m) lies in water or a solid, or within
    ``reach`` of a sloped face: at 16 points at reach/2 and at reach around it."""
    ok = np.ones(np.shape(px), dtype=bool)
    angles = np.linspace(0.0, 2.0 * np.pi, 16, endpoint=False)
    for c, s in zip(np.cos(angles), np.sin(angles)):
        for r in (0.5 * reach, reach):
            sx, sz = px + r * c, pz + r * s
            ok &= wet(sx, sz) | (_distance_to_faces(sx, sz, sloped).min(axis=1) < reach)
    return ok


def _facing_fronts(x, z, idx, front, front_tree, dx):
    """The front wall particles (``front``: x, z, nx, nz) within 2 dx of the points
    ``x[idx], z[idx]``, up to eight each: yields per neighbour rank (b, facing, dn), b the
    front particle's index, facing True where the point lies within a spacing sideways of
    its normal (and b exists), dn the point's distance (m) along that normal from its
    plane; the points are read afresh at each rank, so that a caller may move them."""
    front_x, front_z, front_nx, front_nz = front
    _, near = front_tree.query(np.column_stack([x[idx], z[idx]]), k=8,
                               distance_upper_bound=2.0 * dx)
    for k in range(near.shape[1]):
        b = near[:, k]
        has = b < front_x.size
        b = np.where(has, b, 0)
        rx, rz = x[idx] - front_x[b], z[idx] - front_z[b]
        dn = rx * front_nx[b] + rz * front_nz[b]
        tx, tz = rx - dn * front_nx[b], rz - dn * front_nz[b]
        yield b, has & (tx * tx + tz * tz <= dx * dx), dn


def _drop_crowded(lx, lz, moving, alive, dx):
    """Of two particles packed closer than half a spacing (two held under the surface's
    top row slide into one another), the movable one is taken away (``alive`` False), in
    place; the refill puts fluid back where it is then short."""
    i, j = _pairs(lx, lz, alive, 0.5 * dx)
    for a, b in zip(i, j):
        if alive[a] and alive[b]:
            if moving[b]:
                alive[b] = False
            elif moving[a]:
                alive[a] = False


REFILL_OFFSET = 0.6
"""Refill sites lie this many spacings from a movable particle (`_refill_sites`)..."""
REFILL_CLEARANCE = 0.55
"""... and at least this many from every particle and from each other, clear of the
crowding check's dx/2 (`_drop_crowded`)."""


def _refill_sites(lx, lz, moving, alive, count, h, dx, sloped, wet, front, front_tree,
                  ceiling):
    """``count`` new fluid positions (m) where the packed fluid of `pack_fluid_at_faces` is
    lightest: of the sites `REFILL_OFFSET` spacings around the movable particles (``moving``) that lie
    within the packing band, in water, a spacing clear of every front wall plane and
    `REFILL_CLEARANCE` spacings clear of every particle, the one of least number density
    Σ_b W, one at a time, each counted in the next one's density and kept clear of."""
    from .kernels import SUPPORT
    reach = SUPPORT * h
    angles = np.linspace(0.0, 2.0 * np.pi, 8, endpoint=False)
    mov = np.flatnonzero(moving)
    cx = (lx[mov][:, None] + REFILL_OFFSET * dx * np.cos(angles)[None, :]).ravel()
    cz = (lz[mov][:, None] + REFILL_OFFSET * dx * np.sin(angles)[None, :]).ravel()
    d_face = _distance_to_faces(cx, cz, sloped).min(axis=1)
    ok = (d_face >= 0.5 * dx) & (d_face < PACKING_BAND * dx) & (cz <= ceiling(cx))
    ok &= _support_wet(cx, cz, wet, sloped, reach)
    for b, close, dn in _facing_fronts(cx, cz, slice(None), front, front_tree, dx):
        ok &= ~(close & (dn < dx))
    idx = np.flatnonzero(alive)
    tree = cKDTree(np.column_stack([lx[idx], lz[idx]]))
    clear, _ = tree.query(np.column_stack([cx, cz]))
    ok &= clear >= REFILL_CLEARANCE * dx
    cx, cz = cx[ok], cz[ok]
    if cx.size == 0:
        return cx, cz
    near = cKDTree(np.column_stack([cx, cz])).sparse_distance_matrix(
        tree, reach, output_type="ndarray")
    C = np.bincount(near["i"], _spline(near["v"], h), cx.size)
    out = []
    for _ in range(min(count, cx.size)):
        a = int(np.argmin(C))
        out.append(a)
        d = np.hypot(cx - cx[a], cz - cz[a])
        C += _spline(d, h)
        C[d < REFILL_CLEARANCE * dx] = np.inf  # the next site clear of this one too
    out = np.asarray(out, dtype=np.int64)
    return cx[out], cz[out]


def _pairs(lx, lz, alive, reach):
    """Pairs (i, j), i < j, of the particles flagged ``alive`` closer than ``reach`` (m)."""
    idx = np.flatnonzero(alive)
    i, j = cKDTree(np.column_stack([lx[idx], lz[idx]])).query_pairs(
        reach, output_type="ndarray").T
    return idx[i], idx[j]


def _spline(r, h):
    """The cubic spline W(r, h) of `isph.kernels` (1/m²), on numpy arrays of r (m)."""
    q = r / h
    sig = 10.0 / (7.0 * np.pi * h * h)
    return sig * 0.25 * (np.maximum(0.0, 2.0 - q) ** 3 - 4.0 * np.maximum(0.0, 1.0 - q) ** 3)


def _number_density(lx, lz, alive, h):
    """C_a = Σ_b W_ab, self included (1/m²), over the particles flagged ``alive``."""
    from .kernels import SUPPORT
    i, j = _pairs(lx, lz, alive, SUPPORT * h)
    wk = _spline(np.hypot(lx[i] - lx[j], lz[i] - lz[j]), h)
    return (np.where(alive, _spline(0.0, h), 0.0) + np.bincount(i, wk, lx.size)
            + np.bincount(j, wk, lx.size))


def _surface_ceiling(fx, fz, dx):
    """The highest fluid node of each lattice column of ``fx, fz`` (m), as a function of x
    interpolated between the columns: packing never lifts fluid above the surface the
    lattice's top row draws. Returns f(x) -> z (m)."""
    x0 = fx.min()
    col = np.round((fx - x0) / dx).astype(np.int64)
    top = np.full(col.max() + 1, -np.inf)
    np.maximum.at(top, col, fz)

    # each column's nearest column with water (itself where it has some)
    wet_cols = np.flatnonzero(np.isfinite(top))
    k = np.clip(np.searchsorted(wet_cols, np.arange(top.size)), 1, max(wet_cols.size - 1, 1))
    lower, upper = wet_cols[k - 1], wet_cols[np.minimum(k, wet_cols.size - 1)]
    nearest = np.where(np.arange(top.size) - lower <= upper - np.arange(top.size), lower, upper)
    nearest_top = top[nearest]

    def ceiling(px):
        c = np.clip((np.asarray(px) - x0) / dx, 0.0, top.size - 1.0)
        i0 = np.minimum(np.floor(c).astype(np.int64), top.size - 1)
        i1 = np.minimum(i0 + 1, top.size - 1)
        t0, t1, frac = top[i0], top[i1], c - i0
        both = np.isfinite(t0) & np.isfinite(t1)
        # between two columns of water, the line between their tops; beside or over a
        # column without water (a solid, a gap between basins), the top of the nearest
        # column with water
        line = np.where(both, t0, 0.0) + frac * (np.where(both, t1, 0.0)
                                                 - np.where(both, t0, 0.0))
        return np.where(both, line, nearest_top[np.round(c).astype(np.int64)])

    return ceiling


def _pack_step(lx, lz, moving, alive, h, step, c_lattice, dx, front, front_tree,
               ceiling):
    """One packing iteration of `pack_fluid_at_faces`, in place."""
    from .kernels import SUPPORT
    i, j = _pairs(lx, lz, alive, SUPPORT * h)
    rx, rz = lx[i] - lx[j], lz[i] - lz[j]
    r = np.sqrt(rx * rx + rz * rz)
    q = r / h
    sig = 10.0 / (7.0 * np.pi * h * h)
    dw = sig / h * 0.75 * (4.0 * np.maximum(0.0, 1.0 - q) ** 2 - np.maximum(0.0, 2.0 - q) ** 2)
    dw_r = np.where(r > 0.0, dw / np.where(r > 0.0, r, 1.0), 0.0)
    gx, gz = dw_r * rx, dw_r * rz
    grad_x = np.bincount(i, gx, lx.size) - np.bincount(j, gx, lx.size)
    grad_z = np.bincount(i, gz, lx.size) - np.bincount(j, gz, lx.size)
    mx, mz = -step * h * h * grad_x / c_lattice, -step * h * h * grad_z / c_lattice
    big = np.hypot(mx, mz) / (0.1 * dx)
    scale = np.where(big > 1.0, 1.0 / np.maximum(big, 1e-300), 1.0)
    mov = np.flatnonzero(moving)
    nx_, nz_ = lx[mov] + (mx * scale)[mov], lz[mov] + (mz * scale)[mov]
    z_before = lz[mov]
    lx[mov] = nx_  # no higher than the surface's top row
    lz[mov] = np.minimum(nz_, np.maximum(ceiling(nx_), z_before))
    # as the wall guard sees it: no closer than a spacing to the plane of a front wall
    # particle it faces (within a spacing sideways), pushed back along its normal
    front_nx, front_nz = front[2], front[3]
    for b, close, dn in _facing_fronts(lx, lz, mov, front, front_tree, dx):
        close &= (dn < dx) & (dn > -dx)
        lx[mov] += np.where(close, (dx - dn) * front_nx[b], 0.0)
        lz[mov] += np.where(close, (dx - dn) * front_nz[b], 0.0)
    # pushed off a face that faces up: still no higher
    lz[mov] = np.minimum(lz[mov], np.maximum(ceiling(lx[mov]), z_before))


def _lattice_number_density(dx, h):
    """Σ_b W(r_ab, h) over a full square lattice of spacing dx, self included (1/m²)."""
    from .kernels import SUPPORT
    n = int(math.ceil(SUPPORT * h / dx)) + 1
    k = np.arange(-n, n + 1) * dx
    X, Z = np.meshgrid(k, k)
    return float(np.sum(_spline(np.hypot(X, Z), h)))


class ThinSolidError(ValueError):
    """A solid too thin for the wall layers the fluid on both of its sides needs."""


def thin_solid_problem(scene):
    """The one-line reason a scene's solids cannot be built (`ThinSolidError`'s), or None."""
    n_layers = wall_layers(scene.dx, scene.h)
    X, Z, solid, fluid = _nodes(scene, n_layers + 1)
    _, problem = thin_solid_layers(solid, fluid, n_layers)
    return None if problem is None else _thin_solid_message(scene, X, Z, problem, n_layers)


def _nodes(scene, margin):
    """The lattice over the domain and ``margin`` nodes beyond it on every side: (X, Z,
    solid, fluid) as 2-D arrays. Beyond the domain the solids continue as they end at its
    edge (a solid drawn to the edge has no face there) and there is no fluid."""
    dx = scene.dx
    X, Z = lattice(scene.domain, dx)
    solid = np.zeros(X.shape, dtype=bool)
    for poly in scene.solids:
        solid |= points_in_polygon(X, Z, poly)
    fluid = np.zeros(X.shape, dtype=bool)
    for box in scene.fluid_regions:
        fluid |= points_in_box(X, Z, box)
    fluid &= ~solid
    xs = (X[0, 0] + dx * np.arange(-margin, X.shape[1] + margin))
    zs = (Z[0, 0] + dx * np.arange(-margin, Z.shape[0] + margin))
    X, Z = np.meshgrid(xs, zs)
    solid = np.pad(solid, margin, mode="edge")
    fluid = np.pad(fluid, margin, mode="constant", constant_values=False)
    return X, Z, solid, fluid


def _shift(a, axis, steps):
    """``a`` moved by ``steps`` nodes along ``axis`` (0: z, 1: x), False where it came in
    from outside the array."""
    out = np.zeros_like(a)
    n = a.shape[axis]
    if abs(steps) >= n:
        return out
    src = [slice(None)] * 2
    dst = [slice(None)] * 2
    if steps >= 0:
        src[axis], dst[axis] = slice(0, n - steps), slice(steps, n)
    else:
        src[axis], dst[axis] = slice(-steps, n), slice(0, n + steps)
    out[tuple(dst)] = a[tuple(src)]
    return out


def thin_solid_layers(solid, fluid, n_layers):
    """Nodes that complete the wall layers behind faces of thin solids (2-D boolean arrays
    of the lattice; ``n_layers`` layers behind each face).

    A face node is a solid node with a fluid node beside it along a lattice axis; behind it,
    along that axis away from the fluid, the wall needs ``n_layers`` nodes. Where the solid
    is thinner, the nodes beyond its other face are added. Returns (added nodes, problem):
    ``problem`` is the (row, column) of a face node whose layers would reach fluid on the
    solid's other side, or None."""
    added = np.zeros_like(solid)
    for axis in (0, 1):
        for sign in (1, -1):
            face = solid & _shift(fluid, axis, sign)  # with fluid one node against +sign
            for s in range(1, n_layers):
                needed = _shift(face, axis, sign * s)
                hit = needed & fluid
                if np.any(hit):
                    rows, cols = np.nonzero(face & _shift(hit, axis, -sign * s))
                    return added, (int(rows[0]), int(cols[0]))
                added |= needed & ~solid
    return added, None


def _thin_solid_message(scene, X, Z, problem, n_layers):
    x, z = float(X[problem]), float(Z[problem])
    name = "a solid"
    for k, poly in enumerate(scene.solids):
        if points_in_polygon(np.array([x]), np.array([z]), poly)[0]:
            name = f"solids[{k}]"
            break
    return (f"{name}: at (x={x:.4g}, z={z:.4g}) m it is thinner than the {n_layers} layers "
            f"of wall particles ({n_layers * scene.dx:.3g} m at dx = {scene.dx:g} m) that the "
            f"fluid on each of its sides needs")


def _backing(wx, wz, wfront, fluid_x, fluid_z, dx):
    """For each back-layer wall particle, the front particle nearest to it; where fronts
    of two faces are equally near (a layer midway through a wall), the one nearer the
    fluid, whose face is the wetted one."""
    idx_front = np.flatnonzero(wfront)
    tree = cKDTree(np.column_stack([wx[idx_front], wz[idx_front]]))
    back = np.flatnonzero(~wfront)
    k = min(4, idx_front.size)
    dist, near = tree.query(np.column_stack([wx[back], wz[back]]), k=k)
    dist, near = dist.reshape(back.size, k), near.reshape(back.size, k)
    choice = near[:, 0].copy()
    if fluid_x.size:
        to_fluid, _ = cKDTree(np.column_stack([fluid_x, fluid_z])).query(
            np.column_stack([wx[idx_front], wz[idx_front]]))
        tied = dist <= dist[:, :1] + 1e-6 * dx
        score = np.where(tied, to_fluid[near], np.inf)
        choice = near[np.arange(back.size), np.argmin(score, axis=1)]
    return idx_front[choice]


TOE_GAUGE_OFFSETS = (0.9, 0.6, 0.3)
"""Distances (m) seaward of a breakwater's toe of the three toe gauges it adds (for the
incident and reflected waves, isph.analysis.wave_report)."""


class BreakwaterError(ValueError):
    """A breakwater section whose structure cannot be built; the message names the key."""


def breakwater_parts(bw, bed_level, domain):
    """The pieces of the parametric structure ``bw`` (a scene's ``breakwater`` section,
    defaults filled; lengths in m, z = 0 the still water, x landward) on a bed at
    ``bed_level`` (m) inside ``domain`` (the scene's).

    - caisson: a block ``caisson_width`` wide from the bed to ``crest_level``, its front
      wall at ``wall_x``;
    - armoured_caisson: the caisson with a porous armour against its front wall, a slope
      of 1:``armour_slope`` from the toe on the bed up to a berm ``berm_width`` wide at
      crest level;
    - sloping_wall: the caisson with the same shape in front of it, impermeable.

    The front wall is at ``wall_x`` (default 0); ``toe_x``, where given, places the toe
    instead, and where both are given they must agree. Returns a dict: ``solids`` and
    ``porous`` (lists of scene items), ``overtopping`` ({x, z_min}: the caisson's rear
    crest edge), ``toe_x`` (m) and ``toe_gauges`` (gauge items at `TOE_GAUGE_OFFSETS`
    seaward of the toe). Raises `BreakwaterError` naming the key."""
    kind, crest = bw["type"], float(bw["crest_level"])
    width = float(bw["caisson_width"])
    if crest < 0.0:
        raise BreakwaterError(f"breakwater.crest_level: {crest:g} m puts the crest below "
                              "the still water (z = 0)")
    if not bed_level < 0.0:
        raise BreakwaterError(f"breakwater.bed_level: {bed_level:g} m must lie below the "
                              "still water (z = 0)")
    if crest >= domain["zmax"]:
        raise BreakwaterError(f"breakwater.crest_level: {crest:g} m lies above the domain "
                              f"(zmax {domain['zmax']:g} m)")
    armoured = kind in ("armoured_caisson", "sloping_wall")
    run = (float(bw["armour_slope"]) * (crest - bed_level) + float(bw["berm_width"])
           if armoured else 0.0)  # horizontal extent of the armour or slope, toe to wall
    if "wall_x" in bw and "toe_x" in bw:
        wall = float(bw["wall_x"])
        implied = float(bw["toe_x"]) + run
        if abs(implied - wall) > 1e-9:
            what = "run through the caisson" if implied > wall else "stop short of it"
            raise BreakwaterError(
                f"breakwater.toe_x: {bw['toe_x']:g} m with armour_slope "
                f"{bw['armour_slope']:g} and berm_width {bw['berm_width']:g} m reaches "
                f"x = {implied:g} m: the armour would {what} (wall_x {wall:g} m)")
    elif "toe_x" in bw:
        wall = float(bw["toe_x"]) + run
    else:
        wall = float(bw.get("wall_x", 0.0))
    toe, wall = round(wall - run, 12), round(wall, 12)
    rear = round(wall + width, 12)
    if rear >= domain["xmax"]:
        raise BreakwaterError(f"breakwater.caisson_width: the caisson's rear ({rear:g} m) "
                              f"lies beyond the domain (xmax {domain['xmax']:g} m)")
    if toe <= domain["xmin"]:
        key = "toe_x" if "toe_x" in bw else "armour_slope" if armoured else "wall_x"
        raise BreakwaterError(f"breakwater.{key}: the structure's toe ({toe:g} m) lies "
                              f"outside the domain (xmin {domain['xmin']:g} m)")
    tag = {"source": "breakwater"}
    solids = [{"polygon": [[wall, bed_level], [rear, bed_level], [rear, crest],
                           [wall, crest]], **tag}]
    porous = []
    if armoured:
        slope = [[toe, bed_level], [wall, bed_level], [wall, crest],
                 [wall - float(bw["berm_width"]), crest]]
        if kind == "sloping_wall":
            solids.append({"polygon": slope, **tag})
        else:
            porous.append({"polygon": slope, "drag_coefficient": bw["drag_coefficient"],
                           "drag_length": bw["drag_length"], "porosity": bw["porosity"],
                           **tag})
    gauges = [{"name": f"toe{toe - d:+.2f}", "x": round(toe - d, 12), "group": "toe", **tag}
              for d in TOE_GAUGE_OFFSETS]
    return {"solids": solids, "porous": porous, "overtopping": {"x": rear, "z_min": crest},
            "toe_x": toe, "toe_gauges": gauges}
