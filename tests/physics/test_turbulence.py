"""SPS turbulence (eqs 3, 4, 13) on a square lattice, where the answer is known."""

import numpy as np
import pytest

from isph.neighbours import kernel_pairs
from isph.physics import turbulence

DX = 0.01
H = 1.2 * DX
RHO0 = 1000.0
MASS = RHO0 * DX * DX
CS = 0.1


@pytest.fixture(scope="module")
def lattice():
    i = np.arange(-15, 16)
    X, Z = np.meshgrid(i * DX, i * DX)
    x, z = X.ravel(), Z.ravel()
    pairs = kernel_pairs(x, z, np.ones(x.size, bool), 2 * H, H)
    inner = (np.abs(x) < 10.5 * DX) & (np.abs(z) < 10.5 * DX)  # support fully inside
    return x, z, pairs, inner


def test_simple_shear_gives_smagorinsky_viscosity(lattice):
    """u = γ z: |S| = γ and ν_T = (C_s Δx)² γ within 2 % away from the edges."""
    x, z, pairs, inner = lattice
    gamma = 3.0
    rho = np.full(x.size, RHO0)
    everyone = np.ones(x.size, bool)
    sxx, sxz, szz, _, _ = turbulence.strain_rate(x, z, gamma * z, 0 * z, rho, pairs, MASS,
                                                 everyone)
    s_mag = np.sqrt(2 * (sxx**2 + szz**2 + 2 * sxz**2))
    np.testing.assert_allclose(s_mag[inner], gamma, rtol=0.02)
    nu_t, txx, txz, tzz = turbulence.sps_stress(sxx, sxz, szz, DX, CS, everyone)
    np.testing.assert_allclose(nu_t[inner], (CS * DX) ** 2 * gamma, rtol=0.02)
    # τ/ρ = 2 ν_T S − (2/3) k I, k = C_I Δx² |S|²
    k = turbulence.C_I * DX**2 * s_mag**2
    np.testing.assert_allclose(txz[inner], 2 * nu_t[inner] * sxz[inner], rtol=1e-12)
    np.testing.assert_allclose(txx[inner], -2.0 / 3.0 * k[inner], rtol=1e-9, atol=1e-18)
    # a uniform stress has no divergence (the symmetric sum cancels exactly in the interior)
    ax, az = turbulence.stress_divergence(x, z, txx, txz, tzz, rho, pairs, MASS,
                                          everyone)
    assert np.abs(ax[inner]).max() < 1e-12 and np.abs(az[inner]).max() < 1e-12


def test_stress_divergence_of_a_curved_profile(lattice):
    """u = ½ β z²: τ_xz/ρ = (C_s Δx)² β² z|z|, so (1/ρ)∂τ_xz/∂z = 2 (C_s Δx)² β² |z|, and
    the isotropic part gives a_z = −(2/3) ∂k/∂z = −(4/3) C_I Δx² β² z. Checked at
    |z| = 5 Δx within 5 % (a second derivative on a lattice with h = 1.2 Δx)."""
    x, z, pairs, inner = lattice
    beta = 40.0
    rho = np.full(x.size, RHO0)
    fluid = np.ones(x.size, bool)
    nu_t, ax, az = turbulence.sps_acceleration(x, z, 0.5 * beta * z**2, 0 * z, rho, pairs,
                                               MASS, DX, CS, fluid)
    for z0 in (5 * DX, -5 * DX):
        a = int(np.argmin(x**2 + (z - z0) ** 2))
        assert nu_t[a] == pytest.approx((CS * DX) ** 2 * beta * abs(z0), rel=0.02)
        assert ax[a] == pytest.approx(2 * (CS * DX) ** 2 * beta**2 * abs(z0), rel=0.05)
        assert az[a] == pytest.approx(-4.0 / 3.0 * turbulence.C_I * DX**2 * beta**2 * z0,
                                      rel=0.05)


def test_laminar_term_of_the_strain_pass_is_eq_15(lattice):
    """The laminar viscous acceleration summed in the strain rate's pass equals
    `viscosity.viscous_acceleration` to the bit, and for u = ½ β z² it is ν0 ∂²u/∂z² =
    ν0 β in the interior (within 5 %)."""
    from isph.physics.viscosity import viscous_acceleration

    x, z, pairs, inner = lattice
    beta, nu0 = 40.0, 1.0e-6
    rho = np.full(x.size, RHO0)
    fluid = np.ones(x.size, bool)
    u, w = 0.5 * beta * z**2, 0.1 * x * z
    nu_t, ax, az, lx, lz = turbulence.sps_acceleration(x, z, u, w, rho, pairs, MASS, DX, CS,
                                                       fluid, nu0, H)
    vx, vz = viscous_acceleration(x, z, u, w, rho, np.full(x.size, nu0), pairs, MASS, H,
                                  fluid)
    assert np.array_equal(lx, vx) and np.array_equal(lz, vz)
    np.testing.assert_allclose(lx[inner], nu0 * beta, rtol=0.05)
    # without a laminar ν0 the pass returns the SPS terms alone, unchanged
    alone = turbulence.sps_acceleration(x, z, u, w, rho, pairs, MASS, DX, CS, fluid)
    assert len(alone) == 3 and np.array_equal(alone[1], ax) and np.array_equal(alone[0], nu_t)
