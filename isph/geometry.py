"""Scene geometry to particle lattices: fluid fill, wall layers and zones (numpy only).

All particles sit on one global lattice of spacing dx with nodes at ((i + ½)dx, (j + ½)dx),
so a solid face on a multiple of dx lies half a spacing from the first particle layer on
either side, and fluid and wall lattices interlock without gaps or overlaps.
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
    (`ThinSolidError`).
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
    backing = np.full(wx.shape[0], -1, dtype=np.int64)
    if np.any(~wfront) and np.any(wfront):
        backing[~wfront] = _backing(wx, wz, wfront, X[fluid], Z[fluid], dx)
    return {
        "wall_x": wx, "wall_z": wz, "wall_front": wfront, "wall_backing": backing,
        "wall_nx": nx, "wall_nz": nz,
        "fluid_x": X[fluid], "fluid_z": Z[fluid],
    }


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
