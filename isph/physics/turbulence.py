"""Sub-particle-scale (SPS) turbulence, eqs 3, 4 and 13 (SPEC §1).

    S_ij = ½(∂u_i/∂x_j + ∂u_j/∂x_i),   |S| = (2 S_ij S_ij)^½                    (1/s)
    ν_T = (C_s Δx)² |S|,   k = C_I Δx² |S|²,   C_I = 0.0066                  (eq 4)
    τ_ij/ρ = 2 ν_T S_ij − (2/3) k δ_ij                                        (eq 3, m²/s²)
    ((1/ρ)∇·τ)_a = Σ_b m_b (τ_a/ρ_a² + τ_b/ρ_b²)·∇_a W_ab                     (eq 13, m/s²)

The velocity gradient is the SPH difference form ∂u_i/∂x_j = Σ_b V_b (u_i,b − u_i,a)
∂W_ab/∂x_j,a, V_b = m_b/ρ_b, over all neighbours (walls carry their own velocity, so the
fluid sees no slip). Only fluid particles carry a stress; walls contribute none.
"""

import math

import numpy as np
from numba import njit, prange


C_I = 0.0066


@njit(cache=True, parallel=True)
def strain_rate(x, z, u, w, rho, pairs, mass, targets, nu0=0.0, h=0.0):
    """S_xx, S_xz, S_zz (1/s) at the targets (zero elsewhere), and the laminar viscous
    acceleration (ν0∇²u)_a of eq 15 (m/s², x and z; zero where ``nu0`` = 0), summed in the
    same pass over the pairs for a uniform laminar ν0 (m²/s; h: the smoothing length, m):
    the same terms in the same order as `viscosity.viscous_acceleration`, so the same
    bits, for one pass over the pairs instead of two (on the paper case 1.3 ms against
    0.65 + 0.9 ms for the two)."""
    start, index, fk = pairs.start, pairs.index, pairs.f
    n = x.shape[0]
    sxx = np.zeros(n)
    sxz = np.zeros(n)
    szz = np.zeros(n)
    vx = np.zeros(n)
    vz = np.zeros(n)
    laminar = nu0 > 0.0
    eta2 = 0.01 * h * h
    vol = np.empty(n)  # V_b = m/ρ_b once per particle, not once per pair (the same bits)
    for b in prange(n):
        vol[b] = mass / rho[b]
    for a in prange(n):
        if not targets[a]:
            continue
        dudx = 0.0
        dudz = 0.0
        dwdx = 0.0
        dwdz = 0.0
        lx = 0.0
        lz = 0.0
        for k in range(start[a], start[a + 1]):
            b = index[k]
            rx = x[a] - x[b]
            rz = z[a] - z[b]
            f = vol[b] * fk[k]
            du = u[b] - u[a]
            dw = w[b] - w[a]
            dudx += f * du * rx
            dudz += f * du * rz
            dwdx += f * dw * rx
            dwdz += f * dw * rz
            if laminar:
                r2 = rx * rx + rz * rz
                fl = (mass * 2.0 * (nu0 + nu0) * r2 * fk[k]
                      / ((rho[a] + rho[b]) * (r2 + eta2)))
                lx += fl * (u[a] - u[b])
                lz += fl * (w[a] - w[b])
        sxx[a] = dudx
        szz[a] = dwdz
        sxz[a] = 0.5 * (dudz + dwdx)
        vx[a] = lx
        vz[a] = lz
    return sxx, sxz, szz, vx, vz


@njit(cache=True, parallel=True)
def sps_stress(sxx, sxz, szz, dx, cs, targets):
    """ν_T (m²/s) and the stress per unit density τ/ρ (m²/s²: Txx, Txz, Tzz), eqs 3–4."""
    n = sxx.shape[0]
    nu_t = np.zeros(n)
    txx = np.zeros(n)
    txz = np.zeros(n)
    tzz = np.zeros(n)
    for a in prange(n):
        if not targets[a]:
            continue
        s = math.sqrt(2.0 * (sxx[a] ** 2 + szz[a] ** 2 + 2.0 * sxz[a] ** 2))
        nt = (cs * dx) ** 2 * s
        k = C_I * dx * dx * s * s
        nu_t[a] = nt
        txx[a] = 2.0 * nt * sxx[a] - 2.0 / 3.0 * k
        tzz[a] = 2.0 * nt * szz[a] - 2.0 / 3.0 * k
        txz[a] = 2.0 * nt * sxz[a]
    return nu_t, txx, txz, tzz


@njit(cache=True, parallel=True)
def stress_divergence(x, z, txx, txz, tzz, rho, pairs, mass, targets):
    """Eq 13, (1/ρ)∇·τ (m/s²) at the targets, from τ/ρ per particle."""
    start, index, fk = pairs.start, pairs.index, pairs.f
    n = x.shape[0]
    ax = np.zeros(n)
    az = np.zeros(n)
    # τ_a/ρ_a² + τ_b/ρ_b² with τ/ρ stored: (τ/ρ)_a/ρ_a + (τ/ρ)_b/ρ_b; each particle's
    # (τ/ρ)/ρ once, not once per pair (the same bits, without six divisions per pair)
    qxx = np.empty(n)
    qxz = np.empty(n)
    qzz = np.empty(n)
    for b in prange(n):
        qxx[b] = txx[b] / rho[b]
        qxz[b] = txz[b] / rho[b]
        qzz[b] = tzz[b] / rho[b]
    for a in prange(n):
        if not targets[a]:
            continue
        sx = 0.0
        sz = 0.0
        for k in range(start[a], start[a + 1]):
            b = index[k]
            rx = x[a] - x[b]
            rz = z[a] - z[b]
            f = mass * fk[k]
            cxx = qxx[a] + qxx[b]
            cxz = qxz[a] + qxz[b]
            czz = qzz[a] + qzz[b]
            sx += f * (cxx * rx + cxz * rz)
            sz += f * (cxz * rx + czz * rz)
        ax[a] = sx
        az[a] = sz
    return ax, az


def sps_acceleration(x, z, u, w, rho, pairs, mass, dx, cs, fluid, nu0=0.0, h=0.0):
    """ν_T (m²/s) and (1/ρ)∇·τ (m/s²) of the fluid particles (``pairs``: the
    `isph.neighbours.Pairs` at (x, z)). With a laminar ν0 > 0 (m²/s, smoothing length h
    in m) also the laminar viscous acceleration of eq 15, from the strain rate's pass over
    the pairs: returns (ν_T, ax, az, ax_laminar, az_laminar)."""
    sxx, sxz, szz, vx, vz = strain_rate(x, z, u, w, rho, pairs, mass, fluid, float(nu0),
                                        float(h))
    nu_t, txx, txz, tzz = sps_stress(sxx, sxz, szz, dx, cs, fluid)
    ax, az = stress_divergence(x, z, txx, txz, tzz, rho, pairs, mass, fluid)
    if nu0 > 0.0:
        return nu_t, ax, az, vx, vz
    return nu_t, ax, az
