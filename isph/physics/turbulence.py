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
def strain_rate(x, z, u, w, rho, pairs, mass, targets):
    """S_xx, S_xz, S_zz (1/s) at the targets (zero elsewhere)."""
    start, index, fk = pairs.start, pairs.index, pairs.f
    n = x.shape[0]
    sxx = np.zeros(n)
    sxz = np.zeros(n)
    szz = np.zeros(n)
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
        sxx[a] = dudx
        szz[a] = dwdz
        sxz[a] = 0.5 * (dudz + dwdx)
    return sxx, sxz, szz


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


def sps_acceleration(x, z, u, w, rho, pairs, mass, dx, cs, fluid):
    """ν_T (m²/s) and (1/ρ)∇·τ (m/s²) of the fluid particles (``pairs``: the
    `isph.neighbours.Pairs` at (x, z))."""
    sxx, sxz, szz = strain_rate(x, z, u, w, rho, pairs, mass, fluid)
    nu_t, txx, txz, tzz = sps_stress(sxx, sxz, szz, dx, cs, fluid)
    ax, az = stress_divergence(x, z, txx, txz, tzz, rho, pairs, mass, fluid)
    return nu_t, ax, az
