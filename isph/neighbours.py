"""Neighbour search with cell-linked lists, O(N), rebuilt every step.

Particles are binned into square cells of side ``radius``/2; each particle's neighbours
are looked for in the 5 × 5 block of cells around its own (6.25 r² of candidates against
9 r² for cells of side r and a 3 × 3 block: 20 % less time on the paper case). The result is a CSR list:
the neighbours of particle a are ``index[start[a]:start[a + 1]]`` (a itself excluded).
The lists are symmetric (b is in a's list exactly when a is in b's) and deterministic:
each is in the order the cells are visited (rows of cells bottom to top, each row's five
cells left to right, each cell's members by index), not sorted by index; sorting them
cost a third of the search.
Only particles flagged ``active`` take part; inactive ones have no neighbours.

`kernel_pairs` adds to the lists the kernel of every pair, W_ab and W'(r_ab)/r_ab,
evaluated once: the sums of a step (density, ∇·r, ∇·u, the pressure Poisson matrix, the
pressure gradient, viscosity, SPS) then read them instead of each taking a square root
and the kernel again (a sum over the list took 3.9 ms computing them and 1.2 ms reading
them, on the paper case's 16,466 particles and 276,000 pairs). The search keeps each
candidate's squared distance beside it, so the kernel is evaluated as the lists are
packed, without gathering the coordinates again.

One pass over the candidates: the members of a particle's block of cells bound its
list, so the pairs go into a buffer at those offsets and are then packed. The cells of a
row of the block are consecutive in the cell numbering, so each row is one run of the
binned particles, whose coordinates are gathered in bin order for contiguous reads.
"""

import math
from typing import NamedTuple

import numpy as np
from numba import njit, prange

from .kernels import w_and_dw_dr

REACH = 2  # cells of side radius / REACH; a particle's block is (2 REACH + 1)² cells


@njit(cache=True)
def _bin(x, z, active, side):
    n = x.shape[0]
    xmin = np.inf
    zmin = np.inf
    xmax = -np.inf
    zmax = -np.inf
    for i in range(n):
        if active[i]:
            xmin = min(xmin, x[i])
            xmax = max(xmax, x[i])
            zmin = min(zmin, z[i])
            zmax = max(zmax, z[i])
    if xmin > xmax:  # nobody active
        xmin = xmax = zmin = zmax = 0.0
    nx = int((xmax - xmin) / side) + 1
    nz = int((zmax - zmin) / side) + 1
    cell = np.full(n, -1, np.int64)
    count = np.zeros(nx * nz + 1, np.int64)
    for i in range(n):
        if active[i]:
            cx = int((x[i] - xmin) / side)
            cz = int((z[i] - zmin) / side)
            c = cz * nx + cx
            cell[i] = c
            count[c + 1] += 1
    for c in range(nx * nz):
        count[c + 1] += count[c]
    order = np.empty(count[nx * nz], np.int64)
    fill = count[:-1].copy()
    for i in range(n):  # ascending i, so each cell's members are in index order
        c = cell[i]
        if c >= 0:
            order[fill[c]] = i
            fill[c] += 1
    return cell, count, order, nx, nz


@njit(cache=True, inline="always")
def _block(c, nx, nz):
    """The block of cells around cell c: its columns lo..hi and rows z0..z1 − 1."""
    cx = c % nx
    cz = c // nx
    return (max(cx - REACH, 0), min(cx + REACH, nx - 1), max(cz - REACH, 0),
            min(cz + REACH, nz - 1) + 1)


@njit(cache=True, parallel=True)
def _pairs(x, z, cell, cell_start, order, nx, nz, radius, h):
    """The CSR lists, and with h > 0 the kernel of each pair (W, W'/r; see `Pairs`).
    ``cell_start`` and ``order`` unsigned, and the offsets kept unsigned: no gather or
    store through them pays numba's check for a negative index (see `_search`)."""
    n = x.shape[0]
    m = order.shape[0]
    xc = np.empty(m)
    zc = np.empty(m)
    for s in prange(m):
        xc[s] = x[order[s]]
        zc[s] = z[order[s]]
    bound = np.zeros(n + 1, np.uint64)  # members of each particle's block of cells
    for a in prange(n):
        c = cell[a]
        if c < 0:
            continue
        lo, hi, z0, z1 = _block(c, nx, nz)
        t = np.uint64(0)
        for jz in range(z0, z1):
            t += cell_start[jz * nx + hi + 1] - cell_start[jz * nx + lo]
        bound[a + 1] = t
    for a in range(n):
        bound[a + 1] += bound[a]
    buf = np.empty(bound[n], np.uint32)  # particle numbers fit in 32 bits
    d2buf = np.empty(bound[n])
    count = np.zeros(n + 1, np.uint64)
    r2max = radius * radius
    for a in prange(n):
        c = cell[a]
        if c < 0:
            continue
        lo, hi, z0, z1 = _block(c, nx, nz)
        xa = x[a]
        za = z[a]
        ua = np.uint64(a)
        k = bound[a]
        for jz in range(z0, z1):
            for s in range(cell_start[jz * nx + lo], cell_start[jz * nx + hi + 1]):
                # without a branch: every candidate is written, and kept (k moves on)
                # only if it is a neighbour; about half of the candidates are, so a
                # branch on it was mispredicted half the time
                ddx = xa - xc[s]
                ddz = za - zc[s]
                d2 = ddx * ddx + ddz * ddz
                b = order[s]
                buf[k] = b
                d2buf[k] = d2
                k += np.uint64((d2 < r2max) & (b != ua))
        count[a + 1] = k - bound[a]
    for a in range(n):
        count[a + 1] += count[a]
    index = np.empty(count[n], np.uint32)
    kernel = h > 0.0
    n_kernel = count[n] if kernel else np.uint64(0)
    wk = np.empty(n_kernel)
    fk = np.empty(n_kernel)
    for a in prange(n):
        o = bound[a]
        s0 = count[a]
        for i in range(count[a + 1] - s0):
            index[s0 + i] = buf[o + i]
        if kernel:
            for i in range(count[a + 1] - s0):
                r = math.sqrt(d2buf[o + i])
                wr, dwr = w_and_dw_dr(r, h)
                wk[s0 + i] = wr
                fk[s0 + i] = dwr / r if r > 0.0 else 0.0
    return count, index, wk, fk


def find_neighbours(x, z, active, radius):
    """All pairs closer than ``radius`` (m) among active particles.

    Returns ``(start, index)``: unsigned CSR arrays, ``start`` (64-bit) of length N + 1
    and ``index`` (32-bit: every pair loop reads it, and half the bytes cost less
    memory traffic for the same bits).
    """
    start, index, _, _ = _search(x, z, active, radius, 0.0)
    return start, index


def _search(x, z, active, radius, h):
    """`_pairs` on contiguous float64 coordinates binned in cells of radius / REACH."""
    x = np.ascontiguousarray(x, dtype=np.float64)
    z = np.ascontiguousarray(z, dtype=np.float64)
    active = np.ascontiguousarray(active, dtype=np.bool_)
    cell, cell_start, order, nx, nz = _bin(x, z, active, radius / REACH)
    # unsigned lists: numba checks every gather x[index[k]] through a signed index for a
    # negative value (Python's wrap-around); through an unsigned one it does not, and a
    # pair loop such as ∇·u then runs 2.5-3.5 times faster, with the same bits
    return _pairs(x, z, cell, cell_start.view(np.uint64), order.view(np.uint64), nx, nz,
                  radius, float(h))


class Pairs(NamedTuple):
    """Neighbour lists with the kernel of each pair: the neighbours of particle a are
    ``index[k]`` for k in ``start[a]:start[a + 1]``; ``w[k]`` = W(r_ab, h) (1/m²) and
    ``f[k]`` = W'(r_ab, h)/r_ab (1/m⁴; 0 where r_ab = 0), so ∇_a W_ab = f[k] (r_a − r_b)."""

    start: np.ndarray
    index: np.ndarray
    w: np.ndarray
    f: np.ndarray


def kernel_pairs(x, z, active, radius, h):
    """`find_neighbours` within ``radius`` (m), with the kernel of smoothing length h (m)
    of every pair: a `Pairs`."""
    return Pairs(*_search(x, z, active, radius, h))
