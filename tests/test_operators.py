"""SPH operators of SPEC §1 on a square lattice, where their accuracy is known."""

import numpy as np
import pytest

from isph import operators
from isph.neighbours import kernel_pairs
from isph.physics.viscosity import viscous_acceleration

DX = 0.01
H = 1.2 * DX
MASS = 1000.0 * DX * DX


@pytest.fixture(scope="module")
def lattice():
    i = np.arange(-10, 11)
    X, Z = np.meshgrid(i * DX, i * DX)
    x, z = X.ravel(), Z.ravel()
    pairs = kernel_pairs(x, z, np.ones(x.size, bool), 2 * H, H)
    centre = int(np.argmin(x**2 + z**2))
    return x, z, pairs, centre


def test_divergence_of_a_linear_field(lattice):
    """u = (3x, −z): ∇·u = 2. Eq 12 and the difference form both give it within 1 %
    (on a lattice with h = 1.2 dx the first-moment sum is 0.991, hence the 1 %)."""
    x, z, pairs, c = lattice
    rho = np.full(x.size, 1000.0)
    d12 = operators.divergence(x, z, 3 * x, -z, rho, pairs, MASS)
    ddf = operators.divergence_difference(x, z, 3 * x, -z, rho, pairs, MASS)
    assert d12[c] == pytest.approx(2.0, rel=0.01)
    assert ddf[c] == pytest.approx(2.0, rel=0.01)
    # a uniform flow has no divergence in the difference form, exactly
    uni = operators.divergence_difference(x, z, np.full(x.size, 0.7), np.full(x.size, -0.2),
                                          rho, pairs, MASS)
    assert np.abs(uni).max() < 1e-12


def test_pressure_gradient_of_hydrostatic_pressure(lattice):
    """Eq 11 of P = ρ g (0.1 − z): ∇P/ρ = (0, −g) within 1 % inside the lattice."""
    x, z, pairs, c = lattice
    n = x.size
    rho = np.full(n, 1000.0)
    p = 1000.0 * 9.81 * (0.1 - z)
    gx, gz = operators.pressure_gradient(x, z, p, rho, pairs, MASS,
                                         np.ones(n, bool), np.zeros(n, bool), 1000.0,
                                         np.zeros(n), np.zeros(n))
    assert abs(gx[c]) < 1e-9
    assert gz[c] == pytest.approx(-9.81, rel=0.01)


def test_renormalised_gradient_is_exact_on_a_cut_support(lattice):
    """Half a lattice (a free surface at z = 0): the corrected gradient of a linear field
    is exact on the surface, where eq 11 gives about half of it."""
    x, z, _, _ = lattice
    keep = z <= 1e-12
    x, z = x[keep], z[keep]
    pairs = kernel_pairs(x, z, np.ones(x.size, bool), 2 * H, H)
    n = x.size
    p = 1000.0 * 9.81 * (-z)
    none, zeros = np.zeros(n, bool), np.zeros(n)
    gx, gz = operators.pressure_gradient(x, z, p, np.full(n, 1000.0), pairs, MASS,
                                         np.ones(n, bool), none, 1000.0, zeros, zeros)
    top = int(np.flatnonzero((np.abs(z) < 1e-12) & (np.abs(x) < 1e-12))[0])
    assert gz[top] == pytest.approx(-0.5 * 9.81, rel=0.02)
    rho = np.full(n, 1000.0)
    operators.pressure_gradient_renormalised(x, z, p, rho, pairs, MASS, DX * DX,
                                             np.ones(n, bool), none, 1000.0, zeros, zeros,
                                             0.1, none, gx, gz)
    assert gz[top] == pytest.approx(-9.81, rel=1e-9)
    assert abs(gx[top]) < 1e-9


def test_viscous_term_of_a_parabolic_profile(lattice):
    """Eq 15 of u = x² (∇²u = 2) with ν = 1e-6: ν∇²u = 2e-6 within 3 %."""
    x, z, pairs, c = lattice
    n = x.size
    ax, az = viscous_acceleration(x, z, x**2, np.zeros(n), np.full(n, 1000.0),
                                  np.full(n, 1e-6), pairs, MASS, H, np.ones(n, bool))
    assert ax[c] == pytest.approx(2e-6, rel=0.03)
    assert abs(az[c]) < 1e-15


def test_density_and_position_divergence_inside(lattice):
    x, z, pairs, c = lattice
    rho = operators.density(pairs, MASS, H)
    assert rho[c] == pytest.approx(1000.0, rel=1e-3)
    none = np.zeros(x.shape[0], bool)
    div_r = operators.position_divergence(x, z, pairs, DX * DX, none, none)
    assert div_r[c] == pytest.approx(2.0, rel=0.01)


def test_renormalised_gradient_falls_back_to_eq_11_where_b_is_singular():
    """A pair of particles (spray): B has rank one, det B = 0, and the corrected gradient
    writes eq 11's value, exactly the sum `pressure_gradient` gives."""
    x, z = np.array([0.0, DX]), np.array([0.0, 0.0])
    pairs = kernel_pairs(x, z, np.ones(2, bool), 2 * H, H)
    p, rho = np.array([50.0, 10.0]), np.full(2, 1000.0)
    none, zeros, every = np.zeros(2, bool), np.zeros(2), np.ones(2, bool)
    gx11, gz11 = operators.pressure_gradient(x, z, p, rho, pairs, MASS, every,
                                             none, 1000.0, zeros, zeros)
    gx, gz = np.full(2, np.nan), np.full(2, np.nan)
    operators.pressure_gradient_renormalised(x, z, p, rho, pairs, MASS, DX * DX,
                                             every, none, 1000.0, zeros, zeros, 0.1, none,
                                             gx, gz)
    assert np.all(gx11 != 0.0)
    np.testing.assert_array_equal(gx, gx11)
    np.testing.assert_array_equal(gz, gz11)


def test_renormalised_gradient_limits_a_pressure_peak(lattice):
    """A particle on top of a free surface (all its neighbours below it) carrying a
    pressure above theirs: its corrected gradient is the one it would have at its
    neighbours' largest pressure, however large the excess, so the excess cannot drive
    it into the fluid; the particle below it still sees the excess and is pushed away
    (downwards) the more, the larger the peak."""
    x, z, _, _ = lattice
    keep = z <= 1e-12
    x = np.append(x[keep], 0.3 * DX)
    z = np.append(z[keep], 0.7 * DX)
    pairs = kernel_pairs(x, z, np.ones(x.size, bool), 2 * H, H)
    n = x.size
    top, below = n - 1, int(np.argmin(x**2 + z**2))
    rho, none, zeros = np.full(n, 1000.0), np.zeros(n, bool), np.zeros(n)
    p = 1000.0 * 9.81 * np.maximum(-z, 0.0)
    nb = pairs.index[pairs.start[top]:pairs.start[top + 1]]
    p_max = p[nb].max()
    assert np.all(z[nb] < z[top]) and p_max > 0.0

    def gradient(p_top):
        q = p.copy()
        q[top] = p_top
        gx, gz = np.zeros(n), np.zeros(n)
        operators.pressure_gradient_renormalised(x, z, q, rho, pairs, MASS,
                                                 DX * DX, np.ones(n, bool), none, 1000.0,
                                                 zeros, zeros, 0.1, none, gx, gz)
        return gx, gz

    gx0, gz0 = gradient(p_max)
    for peak in (5e3, 5e4):
        gx, gz = gradient(peak)
        assert gx[top] == pytest.approx(gx0[top], rel=1e-12, abs=1e-12)
        assert gz[top] == pytest.approx(gz0[top], rel=1e-12, abs=1e-12)
    assert gradient(5e4)[1][below] > gradient(5e3)[1][below] > gz0[below]
    # not a peak: at zero pressure on top of the hydrostatic lattice the plain corrected
    # sum holds, and the pressure falls upwards (∂P/∂z < 0), lifting the particle
    assert gradient(0.0)[1][top] < 0.0
