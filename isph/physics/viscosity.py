"""Laminar viscosity, eq 15 (Morris-type Laplacian of velocity):

    (ν∇²u)_a = Σ_b m_b · 2(ν_a + ν_b)/(ρ_a + ρ_b) · u_ab (r_ab·∇_a W_ab) / (|r_ab|² + η²)

with η² = 0.01 h². ν (m²/s) per particle (the laminar ν0: the SPS eddy viscosity acts
through the stress of eq 13, `turbulence`, not here).
Wall and paddle particles carry their own velocity (no slip). Returns m/s².
"""

import numpy as np
from numba import njit, prange


@njit(cache=True, parallel=True)
def viscous_acceleration(x, z, u, v, rho, nu, pairs, mass, h, targets):
    start, index, fk = pairs.start, pairs.index, pairs.f
    n = x.shape[0]
    ax = np.zeros(n)
    az = np.zeros(n)
    eta2 = 0.01 * h * h
    for a in prange(n):
        if not targets[a]:
            continue
        sx = 0.0
        sz = 0.0
        for k in range(start[a], start[a + 1]):
            b = index[k]
            rx = x[a] - x[b]
            rz = z[a] - z[b]
            r2 = rx * rx + rz * rz
            f = (mass * 2.0 * (nu[a] + nu[b]) * r2 * fk[k]  # one division a pair
                 / ((rho[a] + rho[b]) * (r2 + eta2)))
            sx += f * (u[a] - u[b])
            sz += f * (v[a] - v[b])
        ax[a] = sx
        az[a] = sz
    return ax, az
