"""SPH summations of SPEC §1 on neighbour lists with their kernel values
(`isph.neighbours.Pairs`: ``pairs.w[k]`` = W_ab, ∇_a W_ab = ``pairs.f[k]`` r_ab; numba,
one slot per particle).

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

import numpy as np
from numba import njit, prange

from .kernels import w


@njit(cache=True, parallel=True)
def density(pairs, mass, h):
    """Summation density (eq 10), kg/m³, of every particle (h: the smoothing length, m,
    for the particle's own W(0))."""
    start, wk = pairs.start, pairs.w
    n = start.shape[0] - 1
    rho = np.empty(n)
    w0 = w(0.0, h)
    for a in prange(n):
        s = w0
        for k in range(start[a], start[a + 1]):
            s += wk[k]
        rho[a] = mass * s
    return rho


@njit(cache=True)
def _eq11_at(a, x, z, p, rho, pairs, mass, extrap, rho0, ax, az):
    """Eq 11 at one particle a, (∇P/ρ)_a in m/s², as a tuple (the sum of
    `pressure_gradient`, and the fallback of `pressure_gradient_renormalised`)."""
    start, index, fk = pairs.start, pairs.index, pairs.f
    pa = p[a] / (rho[a] * rho[a])
    sx = 0.0
    sz = 0.0
    for k in range(start[a], start[a + 1]):
        b = index[k]
        rx = x[a] - x[b]
        rz = z[a] - z[b]
        pb = p[b]
        if extrap[b]:
            pb = max(0.0, p[a] + rho0 * (ax[b] * (x[b] - x[a]) + az[b] * (z[b] - z[a])))
        f = mass * (pa + pb / (rho[b] * rho[b])) * fk[k]
        sx += f * rx
        sz += f * rz
    return sx, sz


@njit(cache=True, parallel=True)
def pressure_gradient(x, z, p, rho, pairs, mass, targets, extrap, rho0, ax, az):
    """Eq 11 at the particles flagged in ``targets``: returns (gx, gz) = ∇P/ρ, m/s².

    A neighbour b flagged in ``extrap`` (a wall back layer) takes the pressure
    max(0, P_a + ρ0 (ax_b (x_b − x_a) + az_b (z_b − z_a))), (ax, az) = g − a_wall in m/s².
    """
    n = x.shape[0]
    gx = np.zeros(n)
    gz = np.zeros(n)
    for a in prange(n):
        if targets[a]:
            gx[a], gz[a] = _eq11_at(a, x, z, p, rho, pairs, mass, extrap, rho0, ax, az)
    return gx, gz


@njit(cache=True, parallel=True)
def divergence(x, z, u, v, rho, pairs, mass):
    """Eq 12, the symmetric SPH divergence of (u, v), 1/s."""
    start, index, fk = pairs.start, pairs.index, pairs.f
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
            f = mass * fk[k]
            s += f * ((ua + u[b] / (rho[b] * rho[b])) * rx + (va + v[b] / (rho[b] * rho[b])) * rz)
        out[a] = rho[a] * s
    return out


@njit(cache=True, parallel=True)
def divergence_difference(x, z, u, v, rho, pairs, mass):
    """−(1/ρ_a) Σ_b m_b (u_a − u_b)·∇_a W_ab, 1/s."""
    start, index, fk = pairs.start, pairs.index, pairs.f
    n = x.shape[0]
    out = np.zeros(n)
    for a in prange(n):
        xa = x[a]
        za = z[a]
        ua = u[a]
        va = v[a]
        s = 0.0
        for k in range(start[a], start[a + 1]):
            b = index[k]
            s += fk[k] * ((ua - u[b]) * (xa - x[b]) + (va - v[b]) * (za - z[b]))
        out[a] = -mass * s / rho[a]
    return out


@njit(cache=True, parallel=True)
def position_divergence(x, z, pairs, volume, fluid, dry):
    """∇·r = −Σ_b V_b r_ab·∇_a W_ab with a constant particle volume V_b (m²). For a
    fluid particle (``fluid``) the wall particles flagged ``dry`` (in the air above the
    water beside them) are left out of the sum, as the air is."""
    start, index, fk = pairs.start, pairs.index, pairs.f
    n = x.shape[0]
    out = np.zeros(n)
    for a in prange(n):
        xa = x[a]
        za = z[a]
        skip_dry = fluid[a]
        s = 0.0
        for k in range(start[a], start[a + 1]):
            b = index[k]
            if skip_dry and dry[b]:
                continue
            rx = xa - x[b]
            rz = za - z[b]
            s += (rx * rx + rz * rz) * fk[k]
        out[a] = -volume * s
    return out



@njit(cache=True, parallel=True)
def pressure_gradient_renormalised(x, z, p, rho, pairs, mass, volume, targets, extrap, rho0,
                                   ax, az, min_det, ignore, gx, gz):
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
    start, index, fk = pairs.start, pairs.index, pairs.f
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
            if rx == 0.0 and rz == 0.0:
                continue
            f = volume * fk[k]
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
            gx[a], gz[a] = _eq11_at(a, x, z, p, rho, pairs, mass, extrap, rho0, ax, az)
        else:
            gx[a] = (b22 * sx - b12 * sz) / det / rho0
            gz[a] = (-b21 * sx + b11 * sz) / det / rho0
