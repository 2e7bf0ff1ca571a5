"""The coarse grid of the two-level PPE preconditioner: its coarse matrix and its banded
Cholesky factor against dense linear algebra."""

import numpy as np
import scipy.sparse as sp

from isph import coarse_grid


def random_spd_csr(n, seed):
    rng = np.random.default_rng(seed)
    B = sp.random(n, n, density=0.05, random_state=rng)
    A = (B + B.T) + sp.identity(n) * (abs(B).sum(axis=1).max() * 2 + 1.0)
    return sp.csr_matrix(A)


def test_coarse_matrix_is_r_a_rt():
    """A_c = R A Rᵀ for R the 0/1 map of unknowns to cells, in lower banded storage by columns."""
    rng = np.random.default_rng(1)
    n = 120
    A = random_spd_csr(n, 2)
    x, z = rng.uniform(0, 1.0, n), rng.uniform(0, 0.3, n)
    agg, n_cells = coarse_grid.aggregate(x, z, 0.1)
    R = sp.csr_matrix((np.ones(n), (agg, np.arange(n))), shape=(n_cells, n))
    dense = (R @ A @ R.T).toarray()
    empty = np.asarray(R.sum(axis=1)).ravel() == 0
    dense[empty, empty] = 1.0
    u32 = np.uint32
    band = coarse_grid.bandwidth(A.indptr.view(u32), A.indices.view(u32), agg)
    ab = coarse_grid.coarse_matrix(A.indptr.view(u32), A.indices.view(u32), A.data, agg,
                                   n_cells, band)
    for d in range(band + 1):
        assert np.allclose(ab[:n_cells - d, d], np.diag(dense, -d), rtol=0, atol=1e-12)
    assert np.abs(np.tril(dense, -band - 1)).max() == 0.0  # nothing outside the band


def test_cells_run_along_the_shorter_side_first():
    """On a 2 m × 0.2 m box of cells 0.1 m the cells along z are numbered first: a
    neighbour across x is 2 cells away, so the half-bandwidth is about that side's count."""
    x = np.array([0.0, 2.0, 0.0, 0.1])
    z = np.array([0.0, 0.2, 0.1, 0.0])
    agg, n_cells = coarse_grid.aggregate(x, z, 0.1)
    assert n_cells == 21 * 3
    assert agg[2] - agg[0] == 1 and agg[3] - agg[0] == 3


def test_banded_cholesky_solves_like_dense():
    rng = np.random.default_rng(3)
    n, band = 60, 5
    M = np.zeros((n, n))
    for d in range(band + 1):
        v = rng.uniform(-1, 1, n - d)
        M += np.diag(v, -d) + (np.diag(v, d) if d else 0)
    M += np.eye(n) * (np.abs(M).sum(axis=1).max() + 1.0)  # diagonally dominant: SPD
    ab = np.zeros((n, band + 1))
    for d in range(band + 1):
        ab[:n - d, d] = np.diag(M, -d)
    assert coarse_grid.cholesky_banded(ab)
    y = rng.normal(size=n)
    want = np.linalg.solve(M, y)
    coarse_grid.solve_banded(ab, y)
    assert np.allclose(y, want, rtol=1e-12, atol=1e-12)
    # a matrix that is not positive definite is reported, not factored
    bad = np.zeros((3, 2))
    bad[:, 0] = [1.0, -1.0, 1.0]
    assert not coarse_grid.cholesky_banded(bad)
