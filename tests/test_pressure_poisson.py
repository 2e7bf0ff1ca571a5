import os

import numpy as np
import pytest

from isph import scene as scene_mod
from isph.integrator import ProjectionStep
from isph.neighbours import kernel_pairs
from isph.particles import FLUID, from_scene
from isph.pressure_poisson import assemble, laplacian, solve

DX = 0.01
H = 1.2 * DX


def lattice(n=10, jitter=0.0, seed=0):
    i = np.arange(-n, n + 1)
    X, Z = np.meshgrid(i * DX, i * DX)
    x, z = X.ravel().copy(), Z.ravel().copy()
    if jitter:
        rng = np.random.default_rng(seed)
        x += rng.uniform(-jitter, jitter, x.size) * DX
        z += rng.uniform(-jitter, jitter, x.size) * DX
    return x, z, kernel_pairs(x, z, np.ones(x.size, bool), 2 * H, H)


def test_laplacian_of_a_quadratic_on_a_lattice():
    """Eq 14 of P = x² + z² (∇²P = 4) at an interior lattice particle: within 3 %.
    (With h = 1.2 dx and η² = 0.01 h² the lattice value is 0.981 of the exact one.)"""
    x, z, pairs = lattice()
    rho = np.full(x.size, 1000.0)
    L = laplacian(x, z, x**2 + z**2, rho, pairs, 1000.0 * DX * DX, H)
    centre = np.argmin(x**2 + z**2)
    assert L[centre] * 1000.0 == pytest.approx(4.0, rel=0.03)
    # and a linear field has no Laplacian (exact up to round-off)
    L1 = laplacian(x, z, 3 * x - 2 * z, rho, pairs, 1000.0 * DX * DX, H)
    assert abs(L1[centre]) < 1e-9


def test_matrix_is_symmetric_and_diagonally_dominant():
    x, z, pairs = lattice(jitter=0.2)
    n = x.size
    rng = np.random.default_rng(2)
    rho = rng.uniform(990, 1010, n)
    r = np.hypot(x, z)
    unknown = r < 0.07  # an inner disc; the ring around it has known pressure
    p_known = np.where(unknown, 0.0, 100.0)
    A, b, row = assemble(x, z, rho, p_known, np.zeros(n), unknown, pairs, 0.1, H)
    for i in range(A.shape[0]):  # each row: its diagonal first, every column once
        cols = A.indices[A.indptr[i]:A.indptr[i + 1]]
        assert cols[0] == i and np.unique(cols).size == cols.size
    diff = abs(A - A.T).max()  # (scipy sorts the rows in place here)
    assert diff <= 1e-12 * abs(A).max()
    d = A.diagonal()
    off = np.asarray(abs(A).sum(axis=1)).ravel() - d
    assert np.all(d >= off - 1e-12 * d)
    # a constant known pressure on the ring with zero source gives that constant inside
    P, stats = solve(A, b, np.zeros(A.shape[0]), tolerance=1e-10)
    assert stats.converged
    np.testing.assert_allclose(P, 100.0, rtol=1e-7)


def test_first_solve_in_a_still_tank_is_hydrostatic(tank_scene):
    """One projection step from rest: P = ρ g (z_s − z) within 2 % away from the surface,
    z_s the level of the free-surface particles, where the PPE puts P = 0; the fluid
    stays at rest within 5 % of the gravity impulse g Δt (eq 11 on a lattice gives 0.99
    of a linear gradient, so 1–2 % is expected)."""
    sc = scene_mod.from_dict(tank_scene(dx=0.02, shifting={"enabled": False}))
    P = from_scene(sc)
    step = ProjectionStep(sc, P)
    step.step(0.002)
    fluid = P.kind == FLUID
    z_s = P.z[fluid & step.free].mean()
    deep = fluid & (P.z < z_s - 3 * sc.dx)
    ref = sc.rho0 * abs(sc.gravity) * (z_s - P.z[deep])
    assert np.abs(P.p[deep] / ref - 1).max() < 0.02
    interior = deep & (P.x > 3 * sc.dx) & (P.x < 1.0 - 3 * sc.dx)
    assert np.abs(P.w[interior]).max() < 0.05 * abs(sc.gravity) * 0.002


@pytest.mark.parametrize("method", ["cg", "two_level", "amg"])
def test_every_solver_reaches_the_tolerance_and_the_same_pressure(method):
    """A jittered disc with a random source and known ring pressure: each method stops
    at |b − A P| ≤ tol |b| from a warm start and agrees with a direct solve within what
    that residual allows."""
    import scipy.sparse.linalg as spla

    x, z, pairs = lattice(n=14, jitter=0.2, seed=3)
    n = x.size
    rng = np.random.default_rng(4)
    unknown = np.hypot(x, z) < 0.11
    p_known = np.where(unknown, 0.0, 50.0)
    A, b, row = assemble(x, z, np.full(n, 1000.0), p_known, rng.normal(0, 1e3, n),
                         unknown, pairs, 0.1, H)
    exact = spla.spsolve(A.tocsc(), b)
    x0 = exact + rng.normal(0, 1.0, exact.size)  # a warm start off by about 1 Pa
    P, stats = solve(A, b, x0, 1e-8, 1000, method, (x[unknown], z[unknown]), 3 * DX)
    assert stats.converged and stats.residual <= 1.5e-8
    assert np.linalg.norm(b - A @ P) <= 1.5e-8 * np.linalg.norm(b)
    # the error is bounded by the residual over the smallest eigenvalue
    lam_min = spla.eigsh(A, k=1, sigma=0, which="LM", return_eigenvectors=False)[0]
    assert np.linalg.norm(P - exact) <= 1.5e-8 * np.linalg.norm(b) / lam_min


def test_a_particle_with_only_dry_walls_around_it_is_in_the_air():
    """A near-surface row whose every neighbour is a dry wall particle (counted as air)
    has nothing left on its diagonal: it becomes P = 0, not a singular row."""
    x, z, pairs = lattice(n=3)
    n = x.size
    centre = np.argmin(x**2 + z**2)
    unknown = np.zeros(n, bool)
    unknown[centre] = True
    others = ~unknown
    source = np.full(n, 5.0e3)
    A, b, _ = assemble(x, z, np.full(n, 1000.0), np.zeros(n), source, unknown, pairs,
                       0.1, H, air=unknown.copy(), g_air=(0.0, -9.81), dry=others)
    assert A.shape == (1, 1) and A[0, 0] == 1.0 and b[0] == 0.0
    # the same row with walls that are not dry keeps its Laplacian diagonal
    A2, b2, _ = assemble(x, z, np.full(n, 1000.0), np.zeros(n), source, unknown, pairs,
                         0.1, H, air=unknown.copy(), g_air=(0.0, -9.81))
    assert A2[0, 0] > 0.0 and b2[0] == pytest.approx(-5.0e3)


def test_the_coarse_grid_cuts_the_iterations_in_a_long_flume():
    """A long, shallow box of still water (400 × 14 particles, known pressure on its
    top row): Jacobi-CG needs of the order of L/dx iterations to carry the correction
    along it; the two-level preconditioner's coarse solve does that at once. Both reach
    the same pressure, the hydrostatic one to the solver's tolerance."""
    nx, nz = 400, 14
    X, Z = np.meshgrid(np.arange(nx) * DX, -np.arange(nz) * DX)
    x, z = X.ravel(), Z.ravel()
    n = x.size
    pairs = kernel_pairs(x, z, np.ones(n, bool), 2 * H, H)
    top = z > -0.5 * DX
    unknown = ~top
    # the hydrostatic source of a lattice at rest: the Laplacian of ρ g |z| is zero, and
    # the walls around the box are left out, so the rows at its sides and bottom only
    # see fewer neighbours; the known top row carries the level
    p_known = np.zeros(n)
    A, b, row = assemble(x, z, np.full(n, 1000.0), p_known, np.zeros(n), unknown, pairs,
                         1000.0 * DX * DX, H)
    b = b + A @ (1000.0 * 9.81 * -z[unknown])  # a right-hand side whose solution is ρ g |z|
    x0 = np.zeros(A.shape[0])
    P1, s1 = solve(A, b, x0, 1e-8, 5000, "cg")
    P2, s2 = solve(A, b, x0, 1e-8, 5000, "two_level", (x[unknown], z[unknown]), 3 * DX)
    assert s1.converged and s2.converged
    assert s2.iterations * 3 < s1.iterations  # measured: 27 against 134
    exact = 1000.0 * 9.81 * -z[unknown]
    for P in (P1, P2):
        assert np.abs(P - exact).max() < 1e-5 * exact.max()


def test_hydrostatic_pressure_solves_every_row_of_a_disordered_set_exactly():
    """Particles jittered by up to 0.3 dx, the outer ring known at the hydrostatic
    pressure P = ρ0 |g| (z_ref − z), no source: in rows made consistent (the walls' and
    those next to the surface) the solution is that hydrostatic field to round-off. Without the right-hand side's hydrostatic term, the disorder
    alone makes a source of order ρ0 g times the support's first moment (here the
    pressure then misses the hydrostatic one by up to 36 Pa, 3.7 mm of head)."""
    x, z, pairs = lattice(jitter=0.3, seed=4)
    n = x.size
    rho0, g = 1000.0, -9.81
    hydro = rho0 * abs(g) * (0.2 - z)
    unknown = np.hypot(x, z) < 0.07
    p_known = np.where(unknown, 0.0, hydro)
    everywhere = np.ones(n, bool)
    A, b, row = assemble(x, z, np.full(n, rho0), p_known, np.zeros(n), unknown, pairs,
                         rho0 * DX * DX, H, rho0=rho0, g_air=(0.0, g),
                         consistent=everywhere)
    np.testing.assert_allclose(A @ hydro[unknown], b, rtol=1e-12, atol=1e-9 * abs(b).max())
    P, stats = solve(A, b, np.zeros(A.shape[0]), tolerance=1e-12)
    np.testing.assert_allclose(P, hydro[unknown], rtol=1e-9)
    # the same rows without the consistency term miss it
    A0, b0, _ = assemble(x, z, np.full(n, rho0), p_known, np.zeros(n), unknown, pairs,
                         rho0 * DX * DX, H, rho0=rho0, g_air=(0.0, g))
    P0, _ = solve(A0, b0, np.zeros(A0.shape[0]), tolerance=1e-12)
    assert np.abs(P0 - hydro[unknown]).max() > 1.0


def test_the_two_level_solve_gives_the_same_bits_on_any_number_of_threads():
    """Conjugate gradients sum their dot products block by block in a fixed order, so
    one and three threads give the same pressure to the last bit (a run does not depend
    on how many threads it is given; in a process of its own with three threads, as the
    suite's workers have one)."""
    import subprocess
    import sys
    import textwrap

    code = textwrap.dedent(f"""
        import numba, numpy as np
        from isph.neighbours import kernel_pairs
        from isph.pressure_poisson import assemble, solve
        rng = np.random.default_rng(5)
        g = np.arange(-40, 41) * {DX}
        x, z = [a.ravel() + rng.uniform(-0.2, 0.2, a.size) * {DX}
                for a in np.meshgrid(g, g[:30])]
        pairs = kernel_pairs(x, z, np.ones(x.size, bool), 2 * {H}, {H})
        unknown = z < z.max() - 2 * {DX}
        A, b, _ = assemble(x, z, np.full(x.size, 1000.0), np.zeros(x.size),
                           rng.normal(0, 1e3, x.size), unknown, pairs, 0.1, {H})
        out = []
        for threads in (1, 3):
            numba.set_num_threads(threads)
            P, stats = solve(A, b, np.zeros(b.size), 1e-8, 1000, "two_level",
                             (x[unknown], z[unknown]), 3 * {DX})
            out.append((P.tobytes(), stats.iterations))
        assert numba.get_num_threads() == 3
        print(out[0] == out[1], out[0][1])
    """)
    env = dict(os.environ, NUMBA_NUM_THREADS="3")
    same, iterations = subprocess.run([sys.executable, "-c", code], env=env,
                                      capture_output=True, text=True, check=True,
                                      timeout=300).stdout.split()
    assert int(iterations) > 5  # the solve did iterate
    assert same == "True"


def test_the_diagonal_read_from_the_first_entries_gives_the_same_bits():
    """`assemble` writes each row's diagonal first, so `solve` may read it there
    (``diagonal_first``): the same Jacobi and the same pressure, to the bit, as searching
    each row for it."""
    x, z, pairs = lattice(jitter=0.2)
    n = x.size
    rho = np.random.default_rng(3).uniform(990, 1010, n)
    unknown = np.hypot(x, z) < 0.07
    source = np.where(unknown, 50.0, 0.0)
    A, b, _ = assemble(x, z, rho, np.zeros(n), source, unknown, pairs, 0.1, H)
    assert np.array_equal(A.data[A.indptr[:-1]], A.diagonal())
    searched, _ = solve(A, b, np.zeros(A.shape[0]), tolerance=1e-10)
    read, stats = solve(A, b, np.zeros(A.shape[0]), tolerance=1e-10, diagonal_first=True)
    assert stats.converged and np.array_equal(read, searched)
