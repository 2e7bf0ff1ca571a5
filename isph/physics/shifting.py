"""Particle shifting (Xu et al. 2009; Lind et al. 2012), an option of the scene.

Particles are moved a little down the gradient of the particle concentration C, which
keeps the arrangement uniform and so keeps the ISPH pressure free of noise:

    δr_a = −D_a Σ_b V_b (1 + R (W_ab / W(Δx))^4) ∇_a W_ab,   D_a = A h |u_a| Δt,

with R = 0.2 (the anti-clumping term of Lind et al.), V_b = m/ρ0, A the scene's
``coefficient`` (default 2) and |δr| capped at ``max_fraction``·Δx. On the free surface
only the component tangent to the surface is kept, so that the surface does not diffuse.
With ``surface: none`` (the default) the normal n = −∇C/|∇C| is taken from this same sum,
so it is parallel to the shift and nothing is left: surface particles are not shifted.
With ``surface: tangential`` the normal is taken from the plain kernel gradient
Σ_b ∇_a W_ab (V_b is the same for all), which the anti-clumping term does not turn, and
surface particles keep the part of their shift along the surface, as Lind et al. shift
them (`pytest tests/physics/test_shifting.py`; what it does at a wall's waterline and to
the dam break's front: docs/validation.md, standing wave).
"""

import math

import numpy as np
from numba import njit, prange

from ..kernels import w, w_and_dw_dr


@njit(cache=True, parallel=True)
def _squared_distances(x, z, start, index, targets, out):
    """|r_ab|² (m²) into ``out`` at each pair of the targets."""
    for a in prange(x.shape[0]):
        if not targets[a]:
            continue
        xa = x[a]
        za = z[a]
        for k in range(start[a], start[a + 1]):
            b = index[k]
            rx = xa - x[b]
            rz = za - z[b]
            out[k] = rx * rx + rz * rz


@njit(cache=True, parallel=True, error_model="numpy")
def _pair_weights(d2, volume, h, inv_w_dx):
    """In place: |r_ab|² becomes V_b (1 + R (W_ab/W(Δx))⁴) W'(r_ab)/r_ab (1/m²: V_b in m²
    per metre of width, W'/r in 1/m⁴; 0 where r_ab = 0). A loop over the pairs alone,
    without a sum: the compiler evaluates it four pairs at a time (square roots and
    divisions included), where inside the sum over the neighbours it could not;
    ``error_model="numpy"`` leaves out the division's check for zero, whose result the
    select below drops."""
    for k in prange(d2.shape[0]):
        r = math.sqrt(d2[k])
        wr, dwr = w_and_dw_dr(r, h)
        ratio = wr * inv_w_dx
        f = volume * (1.0 + 0.2 * ratio * ratio * ratio * ratio) * dwr / r
        d2[k] = f if r > 0.0 else 0.0


@njit(cache=True)
def _plain_gradient(a, x, z, start, index, h):
    """Σ_b ∇_a W_ab (1/m³ without the volume) at particle a: the direction of the
    concentration gradient without the anti-clumping term."""
    gx = 0.0
    gz = 0.0
    for k in range(start[a], start[a + 1]):
        b = index[k]
        rx = x[a] - x[b]
        rz = z[a] - z[b]
        r = math.sqrt(rx * rx + rz * rz)
        if r > 0.0:
            dwr = w_and_dw_dr(r, h)[1]
            gx += dwr * rx / r
            gz += dwr * rz / r
    return gx, gz


@njit(cache=True, parallel=True)
def _displacements(x, z, u, v, start, index, fk, h, dt, coefficient, max_shift, targets,
                   surface, tangential):
    n = x.shape[0]
    sx_out = np.zeros(n)
    sz_out = np.zeros(n)
    for a in prange(n):
        if not targets[a]:
            continue
        gx = 0.0
        gz = 0.0
        for k in range(start[a], start[a + 1]):
            b = index[k]
            f = fk[k]
            gx += f * (x[a] - x[b])
            gz += f * (z[a] - z[b])
        d = coefficient * h * math.hypot(u[a], v[a]) * dt
        sx = -d * gx
        sz = -d * gz
        if surface[a]:
            if tangential:
                gx, gz = _plain_gradient(a, x, z, start, index, h)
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


def shift(x, z, u, v, start, index, volume, h, dx, dt, coefficient, max_shift, targets, surface,
          tangential=False):
    """Displacements (δx, δz) in m for the particles flagged in ``targets``, the
    concentration gradient taken at (x, z) (m) over the lists (start, index);
    ``surface`` flags the free-surface particles, ``tangential`` shifts them along the
    surface (``surface: tangential``) rather than not at all.

    The kernel is evaluated again at (x, z), in three passes: the pairs' squared
    distances, each pair's weight, then the sums, which add the same terms in the same
    order as one fused loop would (the same bits): on the paper case 1.9 ms of a step
    against 3.1 ms for the fused loop, whose square root and division per pair could not
    be evaluated several pairs at a time inside the sum.
    """
    buf = np.zeros(index.shape[0])
    _squared_distances(x, z, start, index, targets, buf)
    _pair_weights(buf, float(volume), float(h), 1.0 / w(dx, h))
    return _displacements(x, z, u, v, start, index, buf, float(h), float(dt),
                          float(coefficient), float(max_shift), targets, surface,
                          bool(tangential))
