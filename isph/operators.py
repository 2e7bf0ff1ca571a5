"""SPH summations of SPEC §1 on CSR neighbour lists (numba, one slot per particle).

- `density`: eq 10, ρ_a = Σ_b m_b W_ab (the particle itself included).
- `pressure_gradient`: eq 11, (∇P/ρ)_a = Σ_b m_b (P_a/ρ_a² + P_b/ρ_b²) ∇_a W_ab, m/s².
- `divergence`: eq 12, (∇·u)_a = ρ_a Σ_b m_b (u_a/ρ_a² + u_b/ρ_b²)·∇_a W_ab, 1/s.
- `divergence_difference`: (∇·u)_a = −(1/ρ_a) Σ_b m_b u_ab·∇_a W_ab, 1/s: the divergence
  that the density summation (10) itself sees (dρ_a/dt = Σ_b m_b u_ab·∇_a W_ab), exact for
  a uniform flow even where the kernel support is cut by the free surface, so it is the
  one the pressure Poisson source uses.
- `position_divergence`: ∇·r = −Σ_b (m_b/ρ0) r_ab·∇_a W_ab, ≈ 2 inside the fluid in 2-D,
  smaller at the free surface.
"""

import math

import numpy as np
from numba import njit, prange

from .kernels import dw_dr, w


@njit(cache=True, parallel=True)
def density(x, z, start, index, mass, h):
    """Summation density (eq 10), kg/m³, for every particle with neighbours."""
    n = x.shape[0]
    rho = np.empty(n)
    w0 = w(0.0, h)
    for a in prange(n):
        s = w0
        for k in range(start[a], start[a + 1]):
            b = index[k]
            rx = x[a] - x[b]
            rz = z[a] - z[b]
            s += w(math.sqrt(rx * rx + rz * rz), h)
        rho[a] = mass * s
    return rho


@njit(cache=True)
def _eq11_at(a, x, z, p, rho, start, index, mass, h, extrap, rho0, ax, az):
    """Eq 11 at one particle a, (∇P/ρ)_a in m/s², as a tuple (the sum of
    `pressure_gradient`, and the fallback of `pressure_gradient_renormalised`)."""
    pa = p[a] / (rho[a] * rho[a])
    sx = 0.0
    sz = 0.0
    for k in range(start[a], start[a + 1]):
        b = index[k]
        rx = x[a] - x[b]
        rz = z[a] - z[b]
        r = math.sqrt(rx * rx + rz * rz)
        if r <= 0.0:
            continue
        pb = p[b]
        if extrap[b]:
            pb = max(0.0, p[a] + rho0 * (ax[b] * (x[b] - x[a]) + az[b] * (z[b] - z[a])))
        f = mass * (pa + pb / (rho[b] * rho[b])) * dw_dr(r, h) / r
        sx += f * rx
        sz += f * rz
    return sx, sz


@njit(cache=True, parallel=True)
def pressure_gradient(x, z, p, rho, start, index, mass, h, targets, extrap, rho0, ax, az):
    """Eq 11 at the particles flagged in ``targets``: returns (gx, gz) = ∇P/ρ, m/s².

    A neighbour b flagged in ``extrap`` (a wall back layer) takes the pressure
    max(0, P_a + ρ0 (ax_b (x_b − x_a) + az_b (z_b − z_a))), (ax, az) = g − a_wall in m/s².
    """
    n = x.shape[0]
    gx = np.zeros(n)
    gz = np.zeros(n)
    for a in prange(n):
        if targets[a]:
            gx[a], gz[a] = _eq11_at(a, x, z, p, rho, start, index, mass, h, extrap, rho0,
                                    ax, az)
    return gx, gz


@njit(cache=True, parallel=True)
def divergence(x, z, u, v, rho, start, index, mass, h):
    """Eq 12, the symmetric SPH divergence of (u, v), 1/s."""
    n = x.shape[0]
    out = np.zeros(n)
    for a in prange(n):
        ua = u[a] / (rho[a] * rho[a])
        va = v[a] / (rho[a] * rho[a])
        s = 0.0
        for k in range(start[a], start[a + 1]):
            b = index[k]
            rx = x[a] - x[b]
            rz = z[a] - z[b]
            r = math.sqrt(rx * rx + rz * rz)
            if r <= 0.0:
                continue
            f = mass * dw_dr(r, h) / r
            s += f * ((ua + u[b] / (rho[b] * rho[b])) * rx + (va + v[b] / (rho[b] * rho[b])) * rz)
        out[a] = rho[a] * s
    return out


@njit(cache=True, parallel=True)
def divergence_difference(x, z, u, v, rho, start, index, mass, h):
    """−(1/ρ_a) Σ_b m_b (u_a − u_b)·∇_a W_ab, 1/s."""
    n = x.shape[0]
    out = np.zeros(n)
    for a in prange(n):
        s = 0.0
        for k in range(start[a], start[a + 1]):
            b = index[k]
            rx = x[a] - x[b]
            rz = z[a] - z[b]
            r = math.sqrt(rx * rx + rz * rz)
            if r <= 0.0:
                continue
            f = mass * dw_dr(r, h) / r
            s += f * ((u[a] - u[b]) * rx + (v[a] - v[b]) * rz)
        out[a] = -s / rho[a]
    return out


@njit(cache=True, parallel=True)
def position_divergence(x, z, start, index, volume, h, fluid, dry):
    """∇·r = −Σ_b V_b r_ab·∇_a W_ab with a constant particle volume V_b (m²). For a
    fluid particle (``fluid``) the wall particles flagged ``dry`` (in the air above the
    water beside them) are left out of the sum, as the air is."""
    n = x.shape[0]
    out = np.zeros(n)
    for a in prange(n):
        s = 0.0
        for k in range(start[a], start[a + 1]):
            b = index[k]
            if fluid[a] and dry[b]:
                continue
            rx = x[a] - x[b]
            rz = z[a] - z[b]
            r = math.sqrt(rx * rx + rz * rz)
            s += r * dw_dr(r, h)
        out[a] = -volume * s
    return out



@njit(cache=True, parallel=True)
def pressure_gradient_renormalised(x, z, p, rho, start, index, mass, volume, h, targets,
                                   extrap, rho0, ax, az, min_det, ignore, gx, gz):
    """Kernel-gradient-corrected ∇P/ρ (m/s²), written into (gx, gz) at ``targets``:

        ∇P_a = B_a⁻¹ Σ_b V_b (P_b − P_a) ∇_a W_ab,   B_a = Σ_b V_b ∇_a W_ab ⊗ (r_b − r_a),

    exact for a linear pressure even where the free surface cuts the kernel support,
    where eq 11 gives about half the gradient. Where det B_a < ``min_det`` (a particle
    with too few neighbours: spray) it writes eq 11's value instead (`_eq11_at`, a
    second pass over that particle's neighbours only). Wall back layers (``extrap``)
    enter with the extrapolated pressure where it is positive; where it is not, and for
    the neighbours flagged in ``ignore`` (wall particles in the air), the wall lies above
    the water and is left out of the corrected sum, as the air is. The gradient is
    divided by ρ0, not by the summation density, which the cut support lowers (to about
    0.8 ρ0 on a flat surface) although the water there is not any lighter.

    A pressure peak, P_a above the pressure of every neighbour, enters the sum with its
    neighbours' largest pressure instead of its own. On a particle whose neighbours all
    lie below it (the top of a crest that the ∇·r test left out of P = 0) the corrected
    sum turns P_a's excess into a pull towards the neighbours: the particle is driven
    into the fluid, the next solve answers the compression with a larger P_a, and in the
    paper case's flume a particle near the paddle reached 2 m/s in 5 steps (at half the
    default time step the run blew up). The limited peak no longer accelerates itself;
    its neighbours still see P_a and are pushed apart. Where P_a is not a peak the sum is
    unchanged: everywhere in water whose pressure grows with depth, since below every
    fluid particle lies more fluid, a wall or the free surface's P = 0.
    """
    n = x.shape[0]
    for a in prange(n):
        if not targets[a]:
            continue
        b11 = 0.0
        b12 = 0.0
        b21 = 0.0
        b22 = 0.0
        sx = 0.0  # Σ V (P_b − P_a) ∇W over the back layers, P_b extrapolated from P_a
        sz = 0.0
        px = 0.0  # Σ V P_b ∇W and Σ V ∇W over the others
        pz = 0.0
        cx = 0.0
        cz = 0.0
        p_max = -np.inf
        for k in range(start[a], start[a + 1]):
            b = index[k]
            rx = x[a] - x[b]
            rz = z[a] - z[b]
            r = math.sqrt(rx * rx + rz * rz)
            if r <= 0.0:
                continue
            f = volume * dw_dr(r, h) / r
            wx = f * rx
            wz = f * rz
            if extrap[b]:
                dp = rho0 * (ax[b] * (x[b] - x[a]) + az[b] * (z[b] - z[a]))
                if p[a] + dp < 0.0:
                    continue
                sx += dp * wx
                sz += dp * wz
            elif ignore[b]:
                continue
            else:
                px += p[b] * wx
                pz += p[b] * wz
                cx += wx
                cz += wz
                p_max = max(p_max, p[b])
            b11 -= wx * rx
            b12 -= wx * rz
            b21 -= wz * rx
            b22 -= wz * rz
        # a pressure peak (P_a above every neighbour) enters as its neighbours' largest
        # pressure (and the back layers are extrapolated from that): see the docstring
        p_ref = min(p[a], p_max) if p_max > -np.inf else p[a]
        sx += px - p_ref * cx
        sz += pz - p_ref * cz
        det = b11 * b22 - b12 * b21
        if det < min_det:
            gx[a], gz[a] = _eq11_at(a, x, z, p, rho, start, index, mass, h, extrap, rho0,
                                    ax, az)
        else:
            gx[a] = (b22 * sx - b12 * sz) / det / rho0
            gz[a] = (-b21 * sx + b11 * sz) / det / rho0
