"""How far the fluid's first row starts from the no-penetration guard, face by face.

The guard (`isph.boundaries.no_penetration`) puts back a fluid particle that comes closer
than half a spacing to the plane of a front wall particle, along that particle's normal,
within a spacing of it sideways. On a face that lies along the lattice the first fluid row
starts a whole spacing from the front wall row, half a spacing clear of the guard. On a
face that does not (a slope, built from the lattice nodes whose centres lie inside the
solid: a staircase) the front wall particles lie at varying depths behind the face, and
the fluid beside them starts at varying distances: closer to the guard's planes.

For one design at spacing ``dx``, as set up: for each fluid particle within the guard's
reach of a front wall particle, its margin, the least (d − dx/2)/dx over the front wall
particles whose plane it faces, grouped by the face (the bed, vertical faces, and sloped
faces, by the front particle's normal), as percentiles. Geometry only, no time step.

    python -m tests.validation.wall_margins [design] [dx]

(design default sloping, dx default 0.01 m.) The numbers: docs/validation.md, the wall
guard in the designs' flume.
"""

import sys

import numpy as np
from scipy.spatial import cKDTree

from isph import geometry
from isph import scene as scene_mod
from tests.physics.test_designs import DESIGN_DIR


def margins(scene):
    """Per fluid particle: the least margin (in spacings) to a front wall particle's guard
    plane, and that front particle's normal (nx, nz); inf where none is within reach."""
    g = geometry.build(scene)
    dx = scene.dx
    front = g["wall_front"]
    wx, wz = g["wall_x"][front], g["wall_z"][front]
    nx, nz = g["wall_nx"][front], g["wall_nz"][front]
    fx, fz = g["fluid_x"], g["fluid_z"]
    out = np.full(fx.size, np.inf)
    which = np.full(fx.size, -1)
    tree = cKDTree(np.column_stack([wx, wz]))
    for a, near in enumerate(tree.query_ball_point(np.column_stack([fx, fz]), 2.0 * dx)):
        for b in near:
            rx, rz = fx[a] - wx[b], fz[a] - wz[b]
            d = rx * nx[b] + rz * nz[b]
            if d < -dx:  # as the guard: not a face the particle lies behind
                continue
            tx, tz = rx - d * nx[b], rz - d * nz[b]
            if tx * tx + tz * tz > dx * dx:  # as the guard: within a spacing sideways
                continue
            m = d / dx - 0.5
            if m < out[a]:
                out[a], which[a] = m, b
    reach = which >= 0
    return out, np.where(reach, nx[np.maximum(which, 0)], np.nan), np.where(
        reach, nz[np.maximum(which, 0)], np.nan)


def main(design="sloping", dx=0.01):
    d = scene_mod.load(DESIGN_DIR / f"{design}.yaml").data
    d["dx"] = dx
    scene = scene_mod.from_dict(d)
    m, nx, nz = margins(scene)
    first = np.isfinite(m) & (m < 1.0)  # the first row beside a face
    faces = {"bed (n_z > 0.99)": nz > 0.99,
             "vertical faces (|n_x| > 0.99)": np.abs(nx) > 0.99,
             "sloped faces": (nz <= 0.99) & (np.abs(nx) <= 0.99)}
    print(f"{design}, dx = {dx} m: the first fluid row's margin to the guard's planes "
          "(spacings; 0 = at a plane), percentiles 0 / 10 / 50 / 90 / 100")
    for name, on in faces.items():
        sel = first & on
        if not sel.any():
            continue
        p = np.percentile(m[sel], [0, 10, 50, 90, 100])
        print(f"  {name:32s} {sel.sum():5d} particles: " + " / ".join(f"{v:.3f}" for v in p))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "sloping",
         float(sys.argv[2]) if len(sys.argv) > 2 else 0.01)
