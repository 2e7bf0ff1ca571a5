"""Particle shifting (Xu et al. 2009; Lind et al. 2012), an option of the scene.

Particles are moved a little down the gradient of the particle concentration C, which
keeps the arrangement uniform and so keeps the ISPH pressure free of noise:

    δr_a = −D_a Σ_b V_b (1 + R (W_ab / W(Δx))^4) ∇_a W_ab,   D_a = A h |u_a| Δt,

with R = 0.2 (the anti-clumping term of Lind et al.), V_b = m/ρ0, A the scene's
``coefficient`` (default 2) and |δr| capped at ``max_fraction``·Δx. On the free surface
only the component tangent to the surface is kept (n = −∇C/|∇C|), so the surface
does not diffuse.
"""

import math

import numpy as np
from numba import njit, prange

from ..kernels import w, w_and_dw_dr


@njit(cache=True, parallel=True)
def shift(x, z, u, v, start, index, volume, h, dx, dt, coefficient, max_shift, targets, surface):
    """Displacements (δx, δz) in m for the particles flagged in ``targets``."""
    n = x.shape[0]
    sx_out = np.zeros(n)
    sz_out = np.zeros(n)
    inv_w_dx = 1.0 / w(dx, h)  # reciprocals out of the pair loop: one division a pair
    for a in prange(n):
        if not targets[a]:
            continue
        gx = 0.0
        gz = 0.0
        for k in range(start[a], start[a + 1]):
            b = index[k]
            rx = x[a] - x[b]
            rz = z[a] - z[b]
            r = math.sqrt(rx * rx + rz * rz)
            if r <= 0.0:
                continue
            wr, dwr = w_and_dw_dr(r, h)
            ratio = wr * inv_w_dx
            f = volume * (1.0 + 0.2 * ratio * ratio * ratio * ratio) * dwr / r
            gx += f * rx
            gz += f * rz
        d = coefficient * h * math.hypot(u[a], v[a]) * dt
        sx = -d * gx
        sz = -d * gz
        if surface[a]:
            g = math.hypot(gx, gz)
            if g > 0.0:
                nx = -gx / g
                nz = -gz / g
                dot = sx * nx + sz * nz
                sx -= dot * nx
                sz -= dot * nz
        s = math.hypot(sx, sz)
        if s > max_shift:
            sx *= max_shift / s
            sz *= max_shift / s
        sx_out[a] = sx
        sz_out[a] = sz
    return sx_out, sz_out
