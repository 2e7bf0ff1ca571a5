import math

import numpy as np
import pytest

from isph.kernels import dw_dr, w, w_and_dw_dr


@pytest.mark.parametrize("h_factor", [1.2, 1.3])
def test_normalisation_on_a_lattice(h_factor):
    """Σ_b (m_b/ρ_b) W_ab = Σ dx² W on a square lattice equals 1 within 1e-3."""
    dx = 0.01
    h = h_factor * dx
    i = np.arange(-5, 6)
    total = sum(dx * dx * w(math.hypot(a * dx, b * dx), h) for a in i for b in i)
    assert abs(total - 1.0) < 1e-3


def test_integral_is_one():
    """∫ W dA = 2π ∫ W r dr = 1 (fine quadrature)."""
    h = 0.012
    r = np.linspace(0, 2 * h, 20001)
    vals = np.array([w(x, h) for x in r]) * 2 * np.pi * r
    assert abs(np.trapezoid(vals, r) - 1.0) < 1e-6


def test_gradient_is_derivative_and_antisymmetric():
    h = 0.012
    rng = np.random.default_rng(1)
    for r in rng.uniform(1e-4, 2.2 * h, 50):
        eps = 1e-8
        fd = (w(r + eps, h) - w(r - eps, h)) / (2 * eps)
        assert abs(dw_dr(r, h) - fd) < 1e-5 * max(1.0, abs(fd))
    # ∇_a W_ab = dW/dr r_ab/r = −∇_b W_ba
    ra, rb = np.array([0.001, 0.002]), np.array([0.008, -0.003])
    rab = ra - rb
    r = np.linalg.norm(rab)
    ga = dw_dr(r, h) * rab / r
    gb = dw_dr(r, h) * (-rab) / r
    np.testing.assert_allclose(ga, -gb, rtol=0, atol=0)


def test_compact_support_and_continuity():
    h = 0.01
    assert w(2 * h, h) == 0.0 and dw_dr(2 * h, h) == 0.0
    assert w(2.5 * h, h) == 0.0
    # continuous at q = 1
    assert abs(w(h * (1 - 1e-9), h) - w(h * (1 + 1e-9), h)) < 1e-6 * w(h, h)
    assert abs(dw_dr(h * (1 - 1e-9), h) - dw_dr(h * (1 + 1e-9), h)) < 1e-6 * abs(dw_dr(h, h))


def test_the_pair_loops_kernel_is_w_and_its_derivative():
    """`w_and_dw_dr` (the pair loops' form, with 1/h multiplied) gives W and ∂W/∂r to
    round-off over the support and beyond, and exactly zero from r = 2h on."""
    h = 0.012
    for r in np.linspace(0.0, 2.5 * h, 251):
        wr, dwr = w_and_dw_dr(r, h)
        assert abs(wr - w(r, h)) <= 1e-14 * w(0.0, h)
        assert abs(dwr - dw_dr(r, h)) <= 1e-14 * abs(dw_dr(h, h))
    assert w_and_dw_dr(2 * h, h) == (0.0, 0.0) and w_and_dw_dr(3 * h, h) == (0.0, 0.0)
