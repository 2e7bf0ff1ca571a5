"""Wave gauges, pressure probes and numbers that describe the state (numpy).

- `surface_elevation`: η at a gauge x, m: on each side of x, the highest fluid particle
  within 1.5 dx that belongs to the water column, interpolated linearly to x, plus dx/2,
  the half spacing the particle stands for; NaN where there is no fluid. The column, of
  the particles within 2 dx of the gauge, rises from its lowest particle and ends at the
  first vertical gap larger than 1.5 dx, so that a particle or droplet thrown off the
  surface is not read as the surface (it gave one-sample spikes in the records). Taking
  the highest particle of a ±dx window instead of interpolating would read a sloping
  surface high by up to slope × dx (2 mm in the paper's wave at dx = 0.02 m), enough to
  make an absorbing paddle drift. Each side spans 1.5 dx, not dx, so that it always holds
  a whole column of the lattice: with sides of dx, a column standing at the gauge's x
  split between the sides by its particles' jitter while the next column stood just
  beyond dx, and a side then held only the lower part of the split column (in the
  paper preset's records, single samples 3–5 dx low in still water as columns drifted
  past the gauges).
- `probe_pressure`: P at a point, Pa, by kernel interpolation over fluid particles with
  Shepard normalisation, Σ V_b P_b W / Σ V_b W; NaN where no fluid lies within 2h.
- `still_water_length` and `flume_level`: the flume's mean water level from its water, m:
  what the absorbing paddle's drift adds and what is missing (overtopped, not yet pumped
  back), over the length of the still-water surface; the run's books, with no gauge's
  noise in them.
"""

import numpy as np
from numba import njit

from .kernels import SUPPORT, w


@njit(cache=True)
def _kernel_weights(r, h):
    out = np.empty(r.shape[0])
    for i in range(r.shape[0]):
        out[i] = w(r[i], h)
    return out


def _column_top(z, gap):
    """The highest z of the run of particles that rises from the lowest one with no step
    between neighbours larger than ``gap`` (m): the top of the water column, without the
    spray or a detached particle above it."""
    zs = np.sort(z)
    breaks = np.flatnonzero(np.diff(zs) > gap)
    return zs[breaks[0]] if breaks.size else zs[-1]


def surface_elevation(x, z, gauge_x, dx):
    """η (m) at each gauge position for fluid particles at (x, z): on each side of the
    gauge, the highest particle within 1.5 dx that belongs to the water column,
    interpolated linearly to the gauge, plus dx/2. The column is that of the particles
    within 2 dx of the gauge, rising from the lowest with no vertical gap above 1.5 dx: a
    particle or a droplet thrown off the surface is not the surface."""
    out = np.full(len(gauge_x), np.nan)
    for i, xg in enumerate(gauge_x):
        near = np.flatnonzero((x >= xg - 2 * dx) & (x <= xg + 2 * dx))
        if not near.size:
            continue
        xn, zn = x[near], z[near]  # the tests below on these few particles only
        top = _column_top(zn, 1.5 * dx) + 1e-12
        left = (xn >= xg - 1.5 * dx) & (xn < xg) & (zn <= top)
        right = (xn >= xg) & (xn <= xg + 1.5 * dx) & (zn <= top)
        if np.any(left) and np.any(right):
            il = np.flatnonzero(left)[np.argmax(zn[left])]
            ir = np.flatnonzero(right)[np.argmax(zn[right])]
            s = (xg - xn[il]) / (xn[ir] - xn[il])
            out[i] = zn[il] + s * (zn[ir] - zn[il]) + 0.5 * dx
        elif np.any(left) or np.any(right):
            out[i] = zn[left | right].max() + 0.5 * dx
    return out


def probe_pressure(x, z, p, px, pz, h):
    """Shepard-interpolated pressure (Pa) at each probe (px, pz)."""
    out = np.full(len(px), np.nan)
    reach = SUPPORT * h
    for i, (xp, zp) in enumerate(zip(px, pz)):
        # the distances only within the square around the probe that holds its support
        box = np.flatnonzero((np.abs(x - xp) < reach) & (np.abs(z - zp) < reach))
        r = np.hypot(x[box] - xp, z[box] - zp)
        near = r < reach
        if np.any(near):
            wgt = _kernel_weights(r[near], h)
            s = wgt.sum()
            if s > 0:
                out[i] = float((wgt * p[box[near]]).sum() / s)
    return out


def still_water_length(fluid_z, still_water_level, dx):
    """The length (m) of the still-water surface: the fluid particles of the top row (z
    within a spacing of ``still_water_level``, m) times the spacing ``dx`` (m), the
    surface each of them stands for. At set-up, before anything moves."""
    return float(np.count_nonzero(np.asarray(fluid_z) > still_water_level - dx)) * dx


def flume_level(paddle_drift, depth, overtopped, returned, length):
    """The flume's mean water level from its water (m, about the still-water level): the
    water the absorbing paddle's drift ``paddle_drift`` (m; its face's position less its
    target motion and the return's offset) pushes in over the ``depth`` (m) at its face,
    less the water missing, ``overtopped`` (m², the overtopping line's count) less
    ``returned`` (m², pumped back at the paddle), over the still-water surface's
    ``length`` (m); NaN without a surface."""
    if not length > 0:
        return float("nan")
    return (paddle_drift * depth - (overtopped - returned)) / length
