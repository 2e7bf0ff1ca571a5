"""The pressure Poisson equation (eq 9 with the Laplacian of eq 14): assemble and solve.

Eq 14 writes the Laplacian of particle a as

    L_a(P) = Σ_b m_b · 8/(ρ_a + ρ_b)² · (P_a − P_b) (r_ab·∇_a W_ab) / (|r_ab|² + η²),

η² = 0.01 h². With k_ab = −m_b · 8/(ρ_a + ρ_b)² · (r_ab·∇_a W_ab)/(|r_ab|² + η²) > 0
(∇W points against r_ab), L_a = S_a becomes

    Σ_b k_ab (P_a − P_b) = −S_a,

one row per unknown particle. Neighbours whose pressure is known — free-surface
particles (P = 0) and the back layers of walls (hydrostatic extrapolation, taken from the
previous step) — move to the right-hand side, so the matrix is a symmetric M-matrix
(k_ab = k_ba for equal masses), positive definite as soon as one row touches a known
pressure, and preconditioned conjugate gradients apply. Assembly is numba, straight into
CSR arrays (each row's diagonal first, then its neighbours in list order).

The source (1/s²) is, with the density weight α of the scene:

    S_a = (∇·u*)_a / Δt + α (ρ0 − ρ_t,a)/(ρ0 Δt²).

Because the density summation moves as ρ* ≈ ρ_t − Δt ρ ∇·u*, α = 1 is the paper's
density-invariant source (eq 9, (ρ0 − ρ*)/(ρ0 Δt²)) to first order in Δt, and α = 0 the
divergence-free one; a small α (default 0.05) keeps the divergence-free form's quiet
pressure and still pulls density errors back (Asai et al. 2012). The integrator takes
∇·u* with the walls moving at u_wall + Δt g, so that the hydrostatic part of the wall
condition is carried by the wall pressures and not by a spurious source at the wall.
"""

import time

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numba import njit, prange

from . import coarse_grid


@njit(cache=True, inline="always")
def _k(rx, rz, rho_a, rho_b, mass, f, eta2):
    """k_ab from r_ab = (rx, rz) and f = W'(r_ab)/r_ab (`isph.neighbours.Pairs`)."""
    r2 = rx * rx + rz * rz
    s = rho_a + rho_b
    return -mass * 8.0 * r2 * f / (s * s * (r2 + eta2))  # one division a pair


@njit(cache=True, parallel=True)
def laplacian(x, z, p, rho, pairs, mass, h):
    """Eq 14 applied to a pressure field p: returns L_a, (Pa/m²)/(kg/m³)."""
    start, index, fk = pairs.start, pairs.index, pairs.f
    n = x.shape[0]
    out = np.zeros(n)
    eta2 = 0.01 * h * h
    for a in prange(n):
        s = 0.0
        for k in range(start[a], start[a + 1]):
            b = index[k]
            kab = _k(x[a] - x[b], z[a] - z[b], rho[a], rho[b], mass, fk[k], eta2)
            s -= kab * (p[a] - p[b])
        out[a] = s
    return out


@njit(cache=True, parallel=True)
def _count(row, start, index):
    n = row.shape[0]
    nnz = np.zeros(n, np.int64)
    for a in prange(n):
        if row[a] < 0:
            continue
        c = 1
        for k in range(start[a], start[a + 1]):
            if row[index[k]] >= 0:
                c += 1
        nnz[a] = c
    return nnz


@njit(cache=True, parallel=True)
def _fill(x, z, rho, p_known, source, row, start, index, fk, mass, h, offset, indices, data,
          rhs, extrap, rho0, ax, az, air, gx_air, gz_air, dry, consistent):
    n = x.shape[0]
    eta2 = 0.01 * h * h
    for a in prange(n):
        ra = row[a]
        if ra < 0:
            continue
        diag_pos = offset[a]  # the diagonal first, then the neighbours in list order
        indices[diag_pos] = ra
        pos = diag_pos + 1
        diag = 0.0
        b_rhs = -source[a]
        mx = 0.0  # Σ_b k_ab (r_a − r_b) over the support present, for the correction below
        mz = 0.0
        for k in range(start[a], start[a + 1]):
            b = index[k]
            if air[a] and dry[b]:
                continue
            kab = _k(x[a] - x[b], z[a] - z[b], rho[a], rho[b], mass, fk[k], eta2)
            mx += kab * (x[a] - x[b])
            mz += kab * (z[a] - z[b])
            rb = row[b]
            if extrap[b]:
                # P_b = max(0, P_a + Δ), Δ = ρ0 (g − a_b)·(r_b − r_a); the branch is taken
                # from the last pressure. On the positive branch only Δ remains (no
                # diagonal term); the zero branch is a Dirichlet neighbour.
                delta = rho0 * (ax[b] * (x[b] - x[a]) + az[b] * (z[b] - z[a]))
                if p_known[a] + delta > 0.0:
                    b_rhs += kab * delta
                    continue
                diag += kab
                continue
            diag += kab
            if rb >= 0:
                indices[pos] = rb
                data[pos] = -kab
                pos += 1
            else:
                b_rhs += kab * p_known[b]
        if air[a] or consistent[a]:
            # hydrostatic consistency: a field with the hydrostatic gradient ρ0 g gives
            # Σ_b k_ab (P_a − P_b) = ρ0 g·Σ_b k_ab (r_a − r_b) over the support present,
            # not zero where the air cuts the support (rows next to the surface, whose
            # missing neighbours are thus extrapolated hydrostatically) nor where the
            # particles beside a wall are disordered; on the right-hand side, hydrostatic
            # pressure is an exact solution of the row
            b_rhs += rho0 * (gx_air * mx + gz_air * mz)
        if diag <= 0.0:
            # nothing but air (dry walls count as air here) within the kernel's reach:
            # a particle in the air has the atmospheric pressure. Its off-diagonal
            # entries are all zero (each would have added to the diagonal), so the row
            # P_a = 0 keeps the matrix symmetric.
            diag = 1.0
            b_rhs = 0.0
        data[diag_pos] = diag
        rhs[ra] = b_rhs


def row_numbers(unknown):
    """Row of each particle in the system (-1 where the pressure is known)."""
    row = np.full(unknown.shape[0], -1, dtype=np.int64)
    row[unknown] = np.arange(int(np.count_nonzero(unknown)))
    return row


def assemble(x, z, rho, p_known, source, unknown, pairs, mass, h, extrap=None,
             rho0=1000.0, ax=None, az=None, air=None, g_air=(0.0, 0.0), dry=None,
             consistent=None):
    """The PPE as a CSR matrix A (SPD) and right-hand side b: A P = b on the unknowns.

    ``rho``: density per particle used in eq 14 (kg/m³); ``p_known``: pressure of the
    particles whose pressure is given, and for the unknowns the last pressure (Pa);
    ``source``: S_a (1/s²). Particles flagged in ``extrap`` (wall back layers) take, in
    the row of each particle a, the pressure max(0, P_a + ρ0 (g − a_b)·(r_b − r_a)),
    (ax, az) = g − a_b per particle (m/s²): the wall condition ∂P/∂n = ρ0 (g − a_w)·n
    without lag and keeping A symmetric; the floor at zero keeps a wall above the
    waterline from sucking the fluid up.

    Rows flagged in ``air`` (next to the free surface) and in ``consistent`` (the walls')
    are made exact for hydrostatic pressure, whose gradient is ρ0 g_air (g_air, m/s², the
    gravity vector): the operator applied to such a field over the support present,
    ρ0 g_air·Σ_b k_ab (r_a − r_b), goes to the right-hand side. Next to the surface this
    is the hydrostatic extrapolation of the part of the support that lies in the air
    (without it the cut support lowers the pressure below the surface by about
    ρ0 g dx/6). In a wall's rows it removes what the disorder of the fluid beside the
    wall makes of the hydrostatic field: left in, it drove a mode that grew from round-off
    to 14 % of √(g d) in 10 s of still water in a tank whose bed was five layers thick
    (with a bed three layers thick, whose rows happened to be flagged next to the surface
    through its open underside, the same tank stayed still). In the fluid's own rows the
    term is left out: there, in a surge striking a wall, it tripled the peak pressure on
    the wall (18 kPa against 6 kPa), the disordered support's moment being no measure of
    a hydrostatic field in an impact. Neighbours flagged in ``dry`` (wall particles in the
    air, whose known pressure is zero) are left out of the ``air`` rows and so
    extrapolated as air: at P = 0 they would stand above the hydrostatic line and push
    the fluid at a wall's waterline off the wall. Returns (A, b, row).
    """
    start, index = pairs.start, pairs.index
    row = row_numbers(unknown)
    nnz = _count(row, start, index)
    offset = np.zeros(nnz.shape[0] + 1, np.int64)
    np.cumsum(nnz, out=offset[1:])
    m = int(np.count_nonzero(unknown))
    # 32-bit column indices and row pointers, as scipy keeps them: it would otherwise
    # copy both into 32 bits on every assembly
    indices = np.empty(offset[-1], np.int32)
    data = np.empty(offset[-1])
    rhs = np.zeros(m)
    n = x.shape[0]
    if extrap is None:
        extrap = np.zeros(n, np.bool_)
        ax = np.zeros(n)
        az = np.zeros(n)
    if air is None:
        air = np.zeros(n, np.bool_)
    if dry is None:
        dry = np.zeros(n, np.bool_)
    if consistent is None:
        consistent = np.zeros(n, np.bool_)
    _fill(x, z, rho, p_known, source, row, start, index, pairs.f, mass, h, offset, indices,
          data, rhs, extrap, rho0, ax, az, air, float(g_air[0]), float(g_air[1]), dry,
          consistent)
    indptr = np.concatenate(([0], offset[1:][unknown])).astype(np.int32)
    A = sp.csr_matrix((data, indices, indptr), shape=(m, m))
    A.has_sorted_indices = False  # each row: the diagonal, then the neighbour-list order
    return A, rhs, row


class SolveStats:
    """What the last solve cost: iterations, relative residual, seconds in setup and solve.

    ``residual`` is the true relative residual |b − A P|/|b|. The conjugate gradients stop
    on the recursively updated one, so the true one costs a matrix-vector product more
    (0.2 ms of a 27-ms step on the paper case); it is computed when first read, which only
    a failed solve's message and the tests do."""

    __slots__ = ("iterations", "_residual", "_system", "setup_s", "solve_s", "converged")

    def __init__(self):
        self.iterations = 0
        self._residual = 0.0
        self._system = None  # (indptr, indices, data, b, P) while the residual is unread
        self.setup_s = 0.0
        self.solve_s = 0.0
        self.converged = True

    @property
    def residual(self):
        if self._system is not None:
            indptr, indices, data, b, x = self._system
            _, rr = _residual(indptr, indices, data, b, x, np.empty_like(x))
            self._residual = float(np.sqrt(rr) / np.linalg.norm(b))
            self._system = None
        return self._residual

    @residual.setter
    def residual(self, value):
        self._residual = float(value)
        self._system = None


# the vectors of conjugate gradients are cut into blocks of this many entries: each
# block's partial dot product is summed by one thread and the partials are added in
# block order, so the iterates are the same bits whatever the number of threads
BLOCK = 512


@njit(cache=True, inline="always")
def _block_range(j, m):
    """Rows of block j, as unsigned bounds: numba checks every access through a signed
    index for a negative value, and the vector loops below ran 2-3 times slower so."""
    return np.uint64(j * BLOCK), np.uint64(min(m, (j + 1) * BLOCK))


@njit(cache=True, parallel=True)
def _diagonal(indptr, indices, data):
    """The diagonal of a CSR matrix (unsigned index views), zero where a row has none."""
    m = indptr.shape[0] - 1
    out = np.empty(m)
    for i in prange(m):
        s = 0.0
        for k in range(indptr[i], indptr[i + 1]):
            if indices[k] == i:
                s += data[k]
        out[i] = s
    return out


@njit(cache=True, inline="always")
def _ordered_sum(part):
    """The blocks' partial sums added in block order."""
    total = 0.0
    for j in range(part.shape[0]):
        total += part[j]
    return total


@njit(cache=True, parallel=True)
def _residual(indptr, indices, data, b, x, r):
    """r ← b − A x (CSR with unsigned index views); returns (b·b, r·r), summed block by
    block in block order."""
    m = b.shape[0]
    nb = (m + BLOCK - 1) // BLOCK
    part_b = np.empty(nb)
    part_r = np.empty(nb)
    for j in prange(nb):
        i0, i1 = _block_range(j, m)
        sb = 0.0
        sr = 0.0
        for i in range(i0, i1):
            s = 0.0
            for k in range(indptr[i], indptr[i + 1]):
                s += data[k] * x[indices[k]]
            r[i] = b[i] - s
            sb += b[i] * b[i]
            sr += r[i] * r[i]
        part_b[j] = sb
        part_r[j] = sr
    return _ordered_sum(part_b), _ordered_sum(part_r)


@njit(cache=True, parallel=True)
def _pcg(indptr, indices, data, inv_diag, agg, factor, b, x0, tolerance, max_iterations):
    """Preconditioned conjugate gradients on a CSR matrix, warm-started from x0; stops
    once |r| ≤ tolerance |b| (the recursively updated residual, as scipy's cg does).

    The preconditioner is Jacobi, M⁻¹ r = D⁻¹ r (``inv_diag`` = 1/diag A), plus, where
    ``factor`` has rows, the coarse-grid correction Rᵀ A_c⁻¹ R r of `coarse_grid`
    (``agg``: the cell of each unknown, ``factor``: A_c's banded Cholesky factor; the
    coarse solve is serial, the rest runs on the threads in blocks of `BLOCK` rows whose
    partial sums are added in block order: the same result on any number of threads).
    ``indices`` and ``agg`` unsigned (views): numba then skips the negative-index check
    on every gather, which made the product 2× slower than scipy's.
    Returns (x, iterations, converged).
    """
    m = b.shape[0]
    n_cells = factor.shape[0]
    nb = (m + BLOCK - 1) // BLOCK
    x = x0.copy()
    r = np.empty(m)
    zr = np.empty(m)
    p = np.zeros(m)
    q = np.empty(m)
    rc = np.empty(n_cells)
    part = np.empty(nb)
    bb, rr = _residual(indptr, indices, data, b, x, r)
    limit = tolerance * tolerance * bb
    rz = 0.0
    iterations = 0
    while rr > limit and iterations < max_iterations:
        if n_cells > 0:  # coarse correction: rc = A_c⁻¹ R r
            rc[:] = 0.0
            for i in range(np.uint64(m)):
                rc[agg[i]] += r[i]
            coarse_grid.solve_banded(factor, rc)
        for j in prange(nb):  # z = M⁻¹ r and r·z
            i0, i1 = _block_range(j, m)
            s = 0.0
            for i in range(i0, i1):
                zi = inv_diag[i] * r[i]
                if n_cells > 0:
                    zi += rc[agg[i]]
                zr[i] = zi
                s += r[i] * zi
            part[j] = s
        rz_new = _ordered_sum(part)
        beta = rz_new / rz if iterations > 0 else 0.0
        rz = rz_new
        for j in prange(nb):
            i0, i1 = _block_range(j, m)
            for i in range(i0, i1):
                p[i] = zr[i] + beta * p[i]
        for j in prange(nb):  # q = A p and p·q
            i0, i1 = _block_range(j, m)
            sp_ = 0.0
            for i in range(i0, i1):
                s = 0.0
                for k in range(indptr[i], indptr[i + 1]):
                    s += data[k] * p[indices[k]]
                q[i] = s
                sp_ += p[i] * s
            part[j] = sp_
        pq = _ordered_sum(part)
        if not pq > 0.0:  # not positive definite along p: stop, reported as not converged
            break
        alpha = rz / pq
        for j in prange(nb):
            i0, i1 = _block_range(j, m)
            s = 0.0
            for i in range(i0, i1):
                x[i] += alpha * p[i]
                r[i] -= alpha * q[i]
                s += r[i] * r[i]
            part[j] = s
        rr = _ordered_sum(part)
        iterations += 1
    return x, iterations, not rr > limit


def solve(A, b, x0, tolerance=1e-6, max_iterations=1000, method="cg",
          positions=None, cell=None, diagonal_first=False):
    """Solve A P = b by preconditioned conjugate gradients, warm-started from ``x0``.

    ``method``: ``two_level`` (Jacobi plus a coarse-grid correction on square cells of
    side ``cell``, m, over the unknowns at ``positions`` = (x, z), m; `coarse_grid`),
    ``cg`` (Jacobi alone) or ``amg`` (scipy's cg with pyamg smoothed aggregation as the
    preconditioner). All stop once the residual is ``tolerance`` times |b|. Where the
    coarse matrix is not positive definite, ``two_level`` falls back to Jacobi.
    ``diagonal_first``: each row's first entry is its only diagonal one, as `assemble`
    writes them, so Jacobi reads the diagonal there instead of searching every row for
    it (0.2 ms of a step on the paper case). Returns (P, SolveStats).
    """
    stats = SolveStats()
    if A.shape[0] == 0:
        return np.zeros(0), stats
    t0 = time.perf_counter()
    bnorm = np.linalg.norm(b)
    if bnorm == 0.0:
        return np.zeros_like(b), stats
    if method == "amg":
        import pyamg

        A.sort_indices()  # pyamg's aggregation expects sorted rows
        ml = pyamg.smoothed_aggregation_solver(A, symmetry="symmetric", max_coarse=200)
        M = ml.aspreconditioner(cycle="V")
        t1 = time.perf_counter()
        count = [0]

        def tick(_):
            count[0] += 1

        x, info = spla.cg(A, b, x0=x0, rtol=tolerance, atol=0.0, maxiter=max_iterations,
                          M=M, callback=tick)
        iterations, converged = count[0], info == 0
    elif method in ("cg", "two_level"):
        unsigned = np.uint32 if A.indices.dtype == np.int32 else np.uint64
        indptr, indices = A.indptr.view(unsigned), A.indices.view(unsigned)
        if diagonal_first:
            inv = 1.0 / A.data[A.indptr[:-1]]
        else:
            inv = 1.0 / _diagonal(indptr, indices, A.data)
        agg, factor = np.zeros(0, np.int64), np.zeros((0, 1))
        if method == "two_level":
            if positions is None or cell is None:
                raise ValueError("pressure_solver.method two_level needs the unknowns' "
                                 "positions and the coarse cell size")
            grid = coarse_grid.build(indptr, indices, A.data,
                                     np.ascontiguousarray(positions[0], dtype=np.float64),
                                     np.ascontiguousarray(positions[1], dtype=np.float64),
                                     float(cell))
            if grid is not None:
                agg, factor = grid
        t1 = time.perf_counter()
        x, iterations, converged = _pcg(
            indptr, indices, A.data, inv, agg.view(np.uint64), factor,
            np.asarray(b, dtype=np.float64), np.asarray(x0, dtype=np.float64),
            float(tolerance), int(max_iterations))
    else:
        raise ValueError(f"pressure_solver.method: unknown method {method!r}")
    t2 = time.perf_counter()
    stats.iterations = int(iterations)
    if method == "amg":
        stats.residual = float(np.linalg.norm(b - A @ x) / bnorm)
    else:
        stats._system = (indptr, indices, A.data, np.asarray(b, dtype=np.float64), x)
    stats.setup_s = t1 - t0
    stats.solve_s = t2 - t1
    stats.converged = bool(converged)
    return x, stats
