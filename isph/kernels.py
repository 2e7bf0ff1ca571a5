"""The SPH interpolation kernel: the cubic spline normalised in 2-D (SPEC §1).

    W(r, h) = σ (1 − 1.5 q² + 0.75 q³)   for 0 ≤ q < 1
            = σ · 0.25 (2 − q)³           for 1 ≤ q < 2
            = 0                           for q ≥ 2,        q = r/h, σ = 10 / (7 π h²)

W has units 1/m²; ``dw_dr`` is ∂W/∂r in 1/m³. The gradient with respect to particle a
of W(|r_a − r_b|) is ``dw_dr(r) * (r_a − r_b) / r``.
All functions are numba-compiled scalars so that the pair loops can inline them. The pair
loops take r as ``math.sqrt(rx * rx + rz * rz)``, not ``math.hypot``: hypot guards against
overflow that particle distances never reach and made the density sum 2.7× slower.
"""

import math

from numba import njit

SUPPORT = 2.0  # the kernel vanishes beyond SUPPORT * h


@njit(cache=True, inline="always")
def sigma(h):
    """Normalisation constant σ = 10/(7πh²) of the 2-D cubic spline, 1/m²."""
    return 10.0 / (7.0 * math.pi * h * h)


@njit(cache=True, inline="always")
def w(r, h):
    """Kernel value W(r, h), 1/m², for a distance r ≥ 0 in m.

    Written without branches, W = σ/4 [(2 − q)₊³ − 4 (1 − q)₊³] with (·)₊ = max(·, 0),
    which is the piecewise form above: in the pair loops the two branches of the
    piecewise form were mispredicted so often that this halves the density sum."""
    q = r / h
    a = max(0.0, 2.0 - q)
    b = max(0.0, 1.0 - q)
    return sigma(h) * 0.25 * (a * a * a - 4.0 * b * b * b)


@njit(cache=True, inline="always")
def w_and_dw_dr(r, h):
    """(W, ∂W/∂r) at once, 1/m² and 1/m³, for the pair loops: q = r/h as one
    multiplication by 1/h, and the powers of (2 − q)₊ and (1 − q)₊ shared."""
    inv_h = 1.0 / h
    q = r * inv_h
    a = max(0.0, 2.0 - q)
    b = max(0.0, 1.0 - q)
    s = sigma(h)
    return (s * 0.25 * (a * a * a - 4.0 * b * b * b),
            s * inv_h * 0.75 * (4.0 * b * b - a * a))


@njit(cache=True, inline="always")
def dw_dr(r, h):
    """Radial derivative ∂W/∂r, 1/m³ (≤ 0): (3σ/4h) [4 (1 − q)₊² − (2 − q)₊²]."""
    q = r / h
    a = max(0.0, 2.0 - q)
    b = max(0.0, 1.0 - q)
    return sigma(h) / h * 0.75 * (4.0 * b * b - a * a)
