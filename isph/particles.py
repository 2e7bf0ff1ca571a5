"""The particle state as a structure of flat numpy arrays.

Order is fixed at set-up: wall particles first, then paddle particles, then fluid. Fluid
particles that leave the computation are removed by compaction (`Particles.keep`); their
stable ``ids`` let the writers put every particle in its own column for the whole run.
Walls and paddle are never removed, so indices into them (``backing``) stay valid.
"""

from dataclasses import dataclass, field

import numpy as np

FLUID, WALL, PADDLE = 0, 1, 2
KIND_NAMES = ("fluid", "wall", "paddle")

# status of a particle id in the outputs
ACTIVE, OVERTOPPED, LEFT_DOMAIN = 0, 1, 2
STATUS_NAMES = ("active", "overtopped", "left_domain")

REPEAT_DISPLACEMENT = 0.01
"""Largest displacement of a fluid particle from its lattice node in a perturbed repeat
(scene key ``seed``), in particle spacings dx."""


@dataclass
class Particles:
    """Particle arrays (SI units): positions x, z (m), velocities u, w (m/s),
    pressure p (Pa), density rho (kg/m³), eddy viscosity nu_t (m²/s).

    ``kind``: FLUID, WALL or PADDLE. ``ppe_wall``: True for the wall or paddle particles
    of the layer that faces the fluid, where the pressure Poisson equation is solved;
    the layers behind it ("dummies") take their pressure by hydrostatic extrapolation from
    the particle given in ``backing`` (-1 for fluid and PPE wall particles).
    ``nx, nz``: unit normal out of the solid for wall particles (zero for fluid).
    """

    x: np.ndarray
    z: np.ndarray
    u: np.ndarray
    w: np.ndarray
    p: np.ndarray
    rho: np.ndarray
    nu_t: np.ndarray
    kind: np.ndarray
    ids: np.ndarray
    ppe_wall: np.ndarray
    backing: np.ndarray
    nx: np.ndarray
    nz: np.ndarray
    mass: float
    n_total: int = field(default=0)

    def __post_init__(self):
        if self.n_total == 0:
            self.n_total = self.x.shape[0]

    @property
    def n(self):
        return self.x.shape[0]

    @property
    def n_fluid(self):
        return int(np.count_nonzero(self.kind == FLUID))

    ARRAYS = ("x", "z", "u", "w", "p", "rho", "nu_t", "kind", "ids", "ppe_wall", "backing",
              "nx", "nz")

    def keep(self, mask):
        """Keep only the particles where ``mask`` is True (fluid only may be dropped)."""
        if np.any(~mask & (self.kind != FLUID)):
            raise ValueError("only fluid particles can leave the computation")
        for name in self.ARRAYS:
            setattr(self, name, getattr(self, name)[mask])

    def add_fluid(self, ids, x, z, u, w, p, rho):
        """Append fluid particles (after all others, as set-up orders them): ids, positions
        (m), velocities (m/s), pressure (Pa), density (kg/m³); no eddy viscosity."""
        n = len(ids)
        new = {"x": x, "z": z, "u": u, "w": w, "p": p, "rho": rho, "nu_t": np.zeros(n),
               "kind": np.full(n, FLUID, np.int8), "ids": ids,
               "ppe_wall": np.zeros(n, bool), "backing": np.full(n, -1, np.int64),
               "nx": np.zeros(n), "nz": np.zeros(n)}
        for name in self.ARRAYS:
            old = getattr(self, name)
            setattr(self, name, np.concatenate([old, np.asarray(new[name], dtype=old.dtype)]))


def lattice_mass(rho0, dx, h):
    """Particle mass (kg per m of width) such that the summation density (eq 10) of a
    full square lattice of spacing dx is exactly rho0: m = ρ0 / Σ_b W(|r_ab|, h).

    (For h = 1.2 dx the lattice sum is 0.99976/dx², so m is ρ0 dx² within 2.5e-4.)
    """
    from .kernels import w

    n = int(np.ceil(2.0 * h / dx)) + 1
    i = np.arange(-n, n + 1)
    X, Z = np.meshgrid(i * dx, i * dx)
    r = np.hypot(X, Z).ravel()
    return rho0 / sum(w(float(ri), h) for ri in r)


def hydrostatic_pressure(x, z, fluid_x, fluid_z, dx, rho0, g, reach=4):
    """P = ρ0 |g| (z_top − z) with z_top the top of the fluid column (dx wide) above
    each point (top particle + dx/2). Points in a column without fluid (a side wall) take
    the nearest fluid column within ``reach`` columns; zero elsewhere and above z_top. Pa."""
    if fluid_x.size == 0:
        return np.zeros_like(x)
    col0 = np.floor(min(x.min(), fluid_x.min()) / dx) - reach
    ncol = int(np.floor(max(x.max(), fluid_x.max()) / dx) - col0) + reach + 1
    cols = (np.floor(fluid_x / dx) - col0).astype(np.int64)
    top = np.full(ncol, -np.inf)
    np.maximum.at(top, cols, fluid_z + 0.5 * dx)
    filled = top.copy()
    for k in range(1, reach + 1):
        for shifted in (np.roll(top, k), np.roll(top, -k)):
            take = ~np.isfinite(filled) & np.isfinite(shifted)
            filled[take] = shifted[take]
    ztop = filled[(np.floor(x / dx) - col0).astype(np.int64)]
    p = rho0 * abs(g) * (ztop - z)
    return np.where(np.isfinite(ztop) & (p > 0.0), p, 0.0)


def paddle_column(scene, fluid_x, fluid_z):
    """Particles of a piston paddle: ``wall_layers`` columns behind the face at the
    paddle's x, from the bed to well above the water. Returns (x, z, front, backing
    within the paddle, z_bed, still-water level) or None without a paddle."""
    from .geometry import wall_layers

    pad = scene.paddle
    if pad is None:
        return None
    dx = scene.dx
    xp = pad.x
    face = (fluid_x >= xp) & (fluid_x < xp + dx)
    if not np.any(face):
        raise ValueError("paddle.x: no fluid in front of the paddle")
    z_bed = fluid_z[face].min() - 0.5 * dx
    swl = fluid_z[face].max() + 0.5 * dx
    top = min(scene.domain["zmax"], swl + 3.0 * pad.height + 3 * dx)
    zs = np.arange(z_bed + 0.5 * dx, top, dx)
    n_layers = wall_layers(dx, scene.h)
    x = np.concatenate([np.full(zs.size, xp - (i + 0.5) * dx) for i in range(n_layers)])
    z = np.tile(zs, n_layers)
    front = np.arange(x.size) < zs.size
    backing = np.where(front, -1, np.arange(x.size) % zs.size)
    return x, z, front, backing, z_bed, swl


def perturbed_lattice(x, z, dx, seed):
    """Fluid positions (m) ``x, z`` each moved by a displacement drawn uniformly from the
    disc of radius `REPEAT_DISPLACEMENT` · dx (m) with numpy's default generator seeded
    with ``seed``: the same seed gives the same positions on every machine. Returns new
    arrays; the inputs are unchanged."""
    rng = np.random.default_rng(seed)
    radius = REPEAT_DISPLACEMENT * dx * np.sqrt(rng.random(x.shape[0]))
    angle = 2.0 * np.pi * rng.random(x.shape[0])
    return x + radius * np.cos(angle), z + radius * np.sin(angle)


def from_scene(scene):
    """The initial particles of a scene: walls (front layer, then back layers), the
    paddle if the scene has one, fluid at rest with hydrostatic pressure. With a scene
    ``seed`` the fluid lattice is perturbed (`perturbed_lattice`); walls and paddle stay on
    their nodes."""
    from . import geometry

    geo = geometry.build(scene)
    fx, fz = geo["fluid_x"], geo["fluid_z"]
    nw = geo["wall_x"].shape[0]
    col = paddle_column(scene, fx, fz)
    if col is not None:
        behind = fx < scene.paddle.x
        fx, fz = fx[~behind], fz[~behind]
        px, pz, pfront, pback, _, _ = col
        pback = np.where(pback >= 0, pback + nw, -1)
    else:
        px = pz = np.zeros(0)
        pfront = np.zeros(0, bool)
        pback = np.zeros(0, np.int64)
    seed = scene.data.get("seed")
    if seed is not None:  # after the paddle column, which is laid out from the lattice
        fx, fz = perturbed_lattice(fx, fz, scene.dx, int(seed))
    npd, nf = px.shape[0], fx.shape[0]
    x = np.concatenate([geo["wall_x"], px, fx])
    z = np.concatenate([geo["wall_z"], pz, fz])
    n = nw + npd + nf
    kind = np.concatenate([np.full(nw, WALL, np.int8), np.full(npd, PADDLE, np.int8),
                           np.full(nf, FLUID, np.int8)])
    ppe_wall = np.concatenate([geo["wall_front"], pfront, np.zeros(nf, bool)])
    backing = np.concatenate([geo["wall_backing"], pback, np.full(nf, -1, np.int64)])
    p = hydrostatic_pressure(x, z, fx, fz, scene.dx, scene.rho0, scene.gravity)
    back = backing >= 0
    p[back] = p[backing[back]] + scene.rho0 * abs(scene.gravity) * (z[backing[back]] - z[back])
    nx = np.concatenate([geo["wall_nx"], np.ones(npd), np.zeros(nf)])
    nz = np.concatenate([geo["wall_nz"], np.zeros(npd), np.zeros(nf)])
    return Particles(
        x=x, z=z, u=np.zeros(n), w=np.zeros(n), p=p, rho=np.full(n, scene.rho0),
        nu_t=np.zeros(n), kind=kind, ids=np.arange(n, dtype=np.int64), ppe_wall=ppe_wall,
        backing=backing, nx=nx, nz=nz, mass=lattice_mass(scene.rho0, scene.dx, scene.h),
    )
