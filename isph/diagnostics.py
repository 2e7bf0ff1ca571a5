"""Wave gauges, pressure probes and numbers that describe the state (numpy).

- `surface_elevation`: η at a gauge x, m: the top of the fluid within ±dx of x (the
  highest fluid particle there plus dx/2, the half spacing the particle stands for);
  NaN where there is no fluid.
- `probe_pressure`: P at a point, Pa, by kernel interpolation over fluid particles with
  Shepard normalisation, Σ V_b P_b W / Σ V_b W; NaN where no fluid lies within 2h.
"""

import numpy as np

from .kernels import SUPPORT


def _cubic(r, h):
    q = r / h
    s = 10.0 / (7.0 * np.pi * h * h)
    return np.where(q < 1, s * (1 - 1.5 * q**2 + 0.75 * q**3),
                    np.where(q < 2, s * 0.25 * (2 - q) ** 3, 0.0))


def surface_elevation(x, z, gauge_x, dx):
    """η (m) at each gauge position for fluid particles at (x, z)."""
    out = np.full(len(gauge_x), np.nan)
    for i, xg in enumerate(gauge_x):
        near = np.abs(x - xg) <= dx
        if np.any(near):
            out[i] = z[near].max() + 0.5 * dx
    return out


def probe_pressure(x, z, p, px, pz, h):
    """Shepard-interpolated pressure (Pa) at each probe (px, pz)."""
    out = np.full(len(px), np.nan)
    for i, (xp, zp) in enumerate(zip(px, pz)):
        r = np.hypot(x - xp, z - zp)
        near = r < SUPPORT * h
        if np.any(near):
            wgt = _cubic(r[near], h)
            s = wgt.sum()
            if s > 0:
                out[i] = float((wgt * p[near]).sum() / s)
    return out
