"""The coarse grid of the two-level PPE preconditioner (`pressure_poisson.solve`,
method ``two_level``): aggregation of the unknowns into cells, the coarse matrix and its
exact banded Cholesky factor, rebuilt every step for about ten matrix-vector products.

The unknowns are grouped by the square cells of side H (3 dx by default) of a grid over
their bounding box. With R the 0/1 matrix that sums the unknowns of each cell, the coarse
matrix is A_c = R A Rᵀ (SPD when A is), and the preconditioner of conjugate gradients is

    M⁻¹ r = D⁻¹ r + Rᵀ A_c⁻¹ R r                  (additive two-level, D = diag A),

symmetric positive definite, so plain preconditioned CG applies. Jacobi (D⁻¹) damps the
error at the particle scale; the coarse solve removes the smooth error across the flume,
which Jacobi-CG needs of the order of L/dx iterations to carry.

The cells are numbered along the box's shorter side first, so that A_c is banded with
about that side's number of cells as its half-bandwidth (A couples only neighbouring cells
while H exceeds the neighbour radius); its exact factor then costs O(n_c b²). Where that
would exceed ``budget`` × nnz(A) the cells are enlarged by half until it does not: a tall,
wide domain gets a coarser coarse grid, never an expensive one.
Cells with no unknown get a unit row, which decouples them.
"""

import math

import numpy as np
from numba import njit


@njit(cache=True)
def aggregate(x, z, cell):
    """Cell of each unknown at (x, z) (m) on a grid of side ``cell`` (m), numbered along
    the shorter side first. Returns (aggregate per unknown, number of cells)."""
    m = x.shape[0]
    x0 = x.min()
    z0 = z.min()
    nx = int((x.max() - x0) / cell) + 1
    nz = int((z.max() - z0) / cell) + 1
    agg = np.empty(m, np.int64)
    for i in range(m):
        cx = int((x[i] - x0) / cell)
        cz = int((z[i] - z0) / cell)
        agg[i] = cx * nz + cz if nx >= nz else cz * nx + cx
    return agg, nx * nz


@njit(cache=True)
def bandwidth(indptr, indices, agg):
    """Largest |c_i − c_j| over the matrix entries (i, j): A_c's half-bandwidth."""
    b = 0
    for i in range(agg.shape[0]):
        for k in range(indptr[i], indptr[i + 1]):
            b = max(b, abs(agg[i] - agg[indices[k]]))
    return b


@njit(cache=True)
def coarse_matrix(indptr, indices, data, agg, n_cells, band):
    """A_c = R A Rᵀ in lower banded storage by columns, ``ab[j, d] = A_c[j + d, j]``
    (each column's band contiguous, for the factor and the solves); empty cells get a
    unit diagonal."""
    width = band + 1
    # the entries above the band's diagonal (ci < cj: their transposes are summed) go to
    # one spare slot past the end instead of through a branch, which was mispredicted for
    # about half of them (0.51 against 0.77 ms on the paper case, the same sums in the
    # same order)
    flat = np.zeros(n_cells * width + 1)
    spare = n_cells * width
    used = np.zeros(n_cells, np.bool_)
    for i in range(agg.shape[0]):
        ci = agg[i]
        used[ci] = True
        for k in range(indptr[i], indptr[i + 1]):
            cj = agg[indices[k]]
            slot = cj * width + (ci - cj)
            flat[slot if ci >= cj else spare] += data[k]
    ab = flat[:spare].reshape((n_cells, width))
    for c in range(n_cells):
        if not used[c]:
            ab[c, 0] = 1.0
    return ab


@njit(cache=True)
def cholesky_banded(ab):
    """In place: the lower banded matrix ``ab`` (``ab[j, d] = A[j + d, j]``) becomes its
    Cholesky factor L (A = L Lᵀ), column by column, each column's update of the columns
    to its right read and written contiguously. Returns False, with ``ab`` spoilt, if a
    pivot is not positive."""
    n = np.uint64(ab.shape[0])  # unsigned indices: no negative-index check per access
    band = np.uint64(ab.shape[1] - 1)
    one = np.uint64(1)
    for j in range(n):
        s = ab[j, 0]
        if not s > 0.0:
            return False
        d = math.sqrt(s)
        ab[j, 0] = d
        reach = min(band, n - one - j)
        for p in range(one, reach + one):
            ab[j, p] /= d
        for p in range(one, reach + one):
            lp = ab[j, p]
            for q in range(p, reach + one):
                ab[j + p, q - p] -= ab[j, q] * lp
    return True


@njit(cache=True)
def solve_banded(factor, y):
    """In place: y ← (L Lᵀ)⁻¹ y with L from `cholesky_banded`."""
    n = np.uint64(factor.shape[0])  # unsigned indices: no negative-index check per access
    band = np.uint64(factor.shape[1] - 1)
    one = np.uint64(1)
    for j in range(n):  # L v = y, column by column
        yj = y[j] / factor[j, 0]
        y[j] = yj
        for p in range(one, min(band, n - one - j) + one):
            y[j + p] -= factor[j, p] * yj
    for t in range(n):  # Lᵀ y = v, from the last row up
        i = n - one - t
        s = y[i]
        for p in range(one, min(band, n - one - i) + one):
            s -= factor[i, p] * y[i + p]
        y[i] = s / factor[i, 0]


def build(indptr, indices, data, x, z, cell, budget=8.0):
    """The coarse grid for the CSR matrix (unsigned index views) whose unknowns sit at
    (x, z) (m), cells of side ``cell`` (m) enlarged until the factor costs at most
    ``budget`` × nnz. Returns (aggregate per unknown, factor L) or None where the coarse
    matrix is not positive definite."""
    nnz = max(int(data.shape[0]), 1)
    while True:
        agg, n_cells = aggregate(x, z, cell)
        band = bandwidth(indptr, indices, agg)
        if n_cells * (band + 1) ** 2 <= budget * nnz or n_cells <= 1:
            break
        cell *= 1.5
    factor = coarse_matrix(indptr, indices, data, agg, n_cells, band)
    if not cholesky_banded(factor):
        return None
    return agg, factor
