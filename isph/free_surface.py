"""Free-surface detection: which particles get the Dirichlet condition P = 0 in eq 9.

A particle is on the free surface when its kernel support is cut by the air:
  - the divergence of position ∇·r (2 inside a 2-D fluid) falls below
    ``divergence_threshold`` (default 1.5, Lee et al. 2008; Lind et al. 2012), or
  - its density ρ*/ρ0 falls below ``density_threshold`` (Shao's 0.99; off by default,
    0.0, because the density of a moving particle arrangement fluctuates by about 1 %
    inside the fluid, which would punch pressure holes there).
Wall and paddle particles count as neighbours in both sums, so fluid at a wall keeps a
full support and is not mistaken for surface. Wall particles are surface particles
where their own support is cut (above the water) or where they stand level with the
surface of the fluid beside them (`walls_at_surface_level`).
"""

import numpy as np
from numba import njit, prange


def detect(div_r, rho, rho0, divergence_threshold=1.5, density_threshold=0.0):
    """Boolean array, True on the free surface."""
    free = div_r < divergence_threshold
    if density_threshold > 0.0:
        free |= rho < density_threshold * rho0
    return free


# n_z above which a wall face counts as a bed (cos 40°)
BED_NZ = 0.766

# how far below a free-surface fluid particle a wall particle beside it still stands at
# the waterline (`walls_at_surface_level`), in particle spacings. Over 8 periods of the
# standing wave with the designs' options, 27 runs each at dx = 0.02 and 0.01 m, no
# particle left the surface at a wall with 0.75 where 0.5 let 26 leave at 0.02 m
# (`python -m tests.validation.waterline DX 8 A designs --runs 9`, A = 0.007, 0.01,
# 0.013; docs/validation.md, standing wave). Below 1: a wall particle level with the
# second row of a lattice, one spacing down, stays wet.
WATERLINE_TOLERANCE = 0.75


@njit(cache=True, parallel=True)
def walls_at_surface_level(is_wall, fluid_free, z, nz, start, index, tolerance):
    """True for wall particles level with or above a neighbouring free-surface fluid
    particle (z_wall ≥ z_surface − tolerance, m; the solver's is `WATERLINE_TOLERANCE`
    spacings): at the waterline of a wall the pressure is atmospheric, and a wall
    pressure there would push the surface off the wall.
    A face that looks up (outward normal n_z > `BED_NZ`: a bed, a crest, a slope of up to
    about 40°) has no waterline: water on it lies on top of it, a film or a run-up
    tongue, and the wall's pressure is what holds that water up."""
    n = z.shape[0]
    out = np.zeros(n, np.bool_)
    for a in prange(n):
        if not is_wall[a] or nz[a] > BED_NZ:
            continue
        for k in range(start[a], start[a + 1]):
            b = index[k]
            if fluid_free[b] and z[a] >= z[b] - tolerance:
                out[a] = True
                break
    return out


@njit(cache=True, parallel=True)
def dry_walls(is_wall, is_fluid, z, nz, start, index, tolerance):
    """True for wall particles that stand in the air: no fluid neighbour at or above
    z_wall − ``tolerance`` (m), and a face that does not look down (n_z > −0.5; the
    underside of a deck is wet where fluid touches it from below). Left out of the
    fluid's ∇·r, they no longer fill the kernel support of the fluid at a wall's
    waterline, which is then found on the free surface like the rest of the surface."""
    n = z.shape[0]
    out = np.zeros(n, np.bool_)
    for a in prange(n):
        if not is_wall[a] or nz[a] < -0.5:
            continue
        dry = True
        for k in range(start[a], start[a + 1]):
            b = index[k]
            if is_fluid[b] and z[b] >= z[a] - tolerance:
                dry = False
                break
        out[a] = dry
    return out
