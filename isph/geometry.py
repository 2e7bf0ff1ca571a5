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
    """
    dx = scene.dx
    X, Z = lattice(scene.domain, dx)
    solid = np.zeros(X.shape, dtype=bool)
    for poly in scene.solids:
        solid |= points_in_polygon(X, Z, poly)
    fluid = np.zeros(X.shape, dtype=bool)
    for box in scene.fluid_regions:
        fluid |= points_in_box(X, Z, box)
    fluid &= ~solid

    # depth of each solid node below the solid surface, in lattice spacings
    depth = ndimage.distance_transform_edt(solid)
    n_layers = wall_layers(dx, scene.h)
    wall = solid & (depth <= n_layers + 1e-9)
    front = solid & (depth < 1.5)
    wx, wz, wfront = X[wall], Z[wall], front[wall]
    # outward normal: down the gradient of the depth below the solid surface
    smooth = ndimage.gaussian_filter(depth, 1.0)
    gz_, gx_ = np.gradient(smooth)
    norm = np.hypot(gx_, gz_)
    norm[norm == 0] = 1.0
    nx, nz = (-gx_ / norm)[wall], (-gz_ / norm)[wall]
    backing = np.full(wx.shape[0], -1, dtype=np.int64)
    if np.any(~wfront) and np.any(wfront):
        idx_front = np.flatnonzero(wfront)
        tree = cKDTree(np.column_stack([wx[idx_front], wz[idx_front]]))
        back = np.flatnonzero(~wfront)
        _, nearest = tree.query(np.column_stack([wx[back], wz[back]]))
        backing[back] = idx_front[nearest]
    return {
        "wall_x": wx, "wall_z": wz, "wall_front": wfront, "wall_backing": backing,
        "wall_nx": nx, "wall_nz": nz,
        "fluid_x": X[fluid], "fluid_z": Z[fluid],
    }

