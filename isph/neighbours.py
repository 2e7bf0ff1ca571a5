"""Neighbour search with cell-linked lists, O(N), rebuilt every step.

Particles are binned into square cells of side ``radius``; each particle's neighbours are
looked for in its own and the eight adjacent cells. The result is a CSR list:
the neighbours of particle a are ``index[start[a]:start[a + 1]]`` (a itself excluded),
sorted by particle index, so the list is symmetric and deterministic.
Only particles flagged ``active`` take part; inactive ones have no neighbours.
"""

import numpy as np
from numba import njit, prange


@njit(cache=True)
def _bin(x, z, active, radius):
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
    nx = int((xmax - xmin) / radius) + 1
    nz = int((zmax - zmin) / radius) + 1
    cell = np.full(n, -1, np.int64)
    count = np.zeros(nx * nz + 1, np.int64)
    for i in range(n):
        if active[i]:
            cx = int((x[i] - xmin) / radius)
            cz = int((z[i] - zmin) / radius)
            c = cz * nx + cx
            cell[i] = c
            count[c + 1] += 1
    for c in range(nx * nz):
        count[c + 1] += count[c]
    order = np.empty(count[nx * nz], np.int64)
    fill = count[:-1].copy()
    for i in range(n):  # ascending i, so each cell's members are sorted
        c = cell[i]
        if c >= 0:
            order[fill[c]] = i
            fill[c] += 1
    return cell, count, order, nx, nz


@njit(cache=True, parallel=True)
def _pairs(x, z, cell, cell_start, order, nx, nz, radius, start, index, fill):
    n = x.shape[0]
    r2max = radius * radius
    for a in prange(n):
        c = cell[a]
        if c < 0:
            continue
        cx = c % nx
        cz = c // nx
        k = 0
        for dz in range(-1, 2):
            jz = cz + dz
            if jz < 0 or jz >= nz:
                continue
            for dxc in range(-1, 2):
                jx = cx + dxc
                if jx < 0 or jx >= nx:
                    continue
                cc = jz * nx + jx
                for s in range(cell_start[cc], cell_start[cc + 1]):
                    b = order[s]
                    if b == a:
                        continue
                    ddx = x[a] - x[b]
                    ddz = z[a] - z[b]
                    if ddx * ddx + ddz * ddz < r2max:
                        if fill:
                            index[start[a] + k] = b
                        k += 1
        if not fill:
            start[a + 1] = k
        else:
            # insertion sort: a handful of entries, keeps lists ordered by index
            lo = start[a]
            for i in range(lo + 1, lo + k):
                v = index[i]
                j = i - 1
                while j >= lo and index[j] > v:
                    index[j + 1] = index[j]
                    j -= 1
                index[j + 1] = v


def find_neighbours(x, z, active, radius):
    """All pairs closer than ``radius`` (m) among active particles.

    Returns ``(start, index)``: int64 CSR arrays, ``start`` of length N + 1.
    """
    x = np.ascontiguousarray(x, dtype=np.float64)
    z = np.ascontiguousarray(z, dtype=np.float64)
    active = np.ascontiguousarray(active, dtype=np.bool_)
    cell, cell_start, order, nx, nz = _bin(x, z, active, radius)
    n = x.shape[0]
    start = np.zeros(n + 1, np.int64)
    dummy = np.empty(0, np.int64)
    _pairs(x, z, cell, cell_start, order, nx, nz, radius, start, dummy, False)
    np.cumsum(start, out=start)
    index = np.empty(start[-1], np.int64)
    _pairs(x, z, cell, cell_start, order, nx, nz, radius, start, index, True)
    return start, index
