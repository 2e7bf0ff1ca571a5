"""The cell-linked neighbour search against brute force, and its lists' properties."""

import os
import subprocess
import sys
import textwrap

import numpy as np

from isph.neighbours import find_neighbours


def brute(x, z, active, radius):
    out = []
    for a in range(len(x)):
        if not active[a]:
            out.append(set())
            continue
        d2 = (x - x[a]) ** 2 + (z - z[a]) ** 2
        nb = set(np.flatnonzero((d2 < radius * radius) & active).tolist()) - {a}
        out.append(nb)
    return out


def test_equals_brute_force_on_random_particles():
    rng = np.random.default_rng(42)
    n = 800
    x = rng.uniform(-0.3, 0.7, n)
    z = rng.uniform(0.0, 0.4, n)
    active = rng.uniform(size=n) > 0.1
    radius = 0.024
    start, index = find_neighbours(x, z, active, radius)
    ref = brute(x, z, active, radius)
    for a in range(n):
        got = index[start[a]:start[a + 1]]
        assert sorted(got) == sorted(ref[a]), a  # each pair once, a itself excluded
    assert start[-1] == sum(len(s) for s in ref)


def test_lists_are_symmetric():
    rng = np.random.default_rng(3)
    x = rng.uniform(0, 1, 500)
    z = rng.uniform(0, 1, 500)
    start, index = find_neighbours(x, z, np.ones(500, bool), 0.08)
    pairs = {(a, int(b)) for a in range(500) for b in index[start[a]:start[a + 1]]}
    assert all((b, a) in pairs for a, b in pairs)


def test_lists_do_not_depend_on_the_number_of_threads():
    """The order within a list is the cell traversal's, fixed by the positions alone: one
    thread and two give the same lists (in a process of its own with two threads, as the
    suite's workers have one)."""
    code = textwrap.dedent("""
        import numba, numpy as np
        from isph.neighbours import find_neighbours
        rng = np.random.default_rng(5)
        x = rng.uniform(0, 1, 700)
        z = rng.uniform(0, 0.5, 700)
        active = np.ones(700, bool)
        lists = []
        for threads in (1, 2):
            numba.set_num_threads(threads)
            lists.append(find_neighbours(x, z, active, 0.07))
        (s1, i1), (s2, i2) = lists
        assert numba.get_num_threads() == 2
        print(np.array_equal(s1, s2) and np.array_equal(i1, i2), i1.size)
    """)
    env = dict(os.environ, NUMBA_NUM_THREADS="2")
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                         text=True, check=True).stdout.split()
    assert out[0] == "True" and int(out[1]) > 700


def test_kernel_pairs_carry_the_kernel_of_each_pair():
    """`kernel_pairs`: the lists of `find_neighbours`, and per pair W(r) and W'(r)/r as
    the kernel gives them (to round-off); two particles at one point have W(0) and
    f = 0 (no direction, no gradient)."""
    from isph.kernels import dw_dr, w
    from isph.neighbours import kernel_pairs

    rng = np.random.default_rng(7)
    x = np.append(rng.uniform(0, 0.3, 400), 0.1)
    z = np.append(rng.uniform(0, 0.2, 400), 0.05)
    x[0], z[0] = 0.1, 0.05  # particle 0 on top of the last one
    h = 0.012
    active = np.ones(x.size, bool)
    pairs = kernel_pairs(x, z, active, 2 * h, h)
    start, index = find_neighbours(x, z, active, 2 * h)
    assert np.array_equal(pairs.start, start) and np.array_equal(pairs.index, index)
    owner = np.repeat(np.arange(x.size), np.diff(start).astype(np.int64))
    r = np.hypot(x[owner] - x[index], z[owner] - z[index])
    np.testing.assert_allclose(pairs.w, [w(q, h) for q in r], rtol=1e-12)
    moving = r > 0
    np.testing.assert_allclose(pairs.f[moving] * r[moving],
                               [dw_dr(q, h) for q in r[moving]], rtol=1e-12)
    assert (~moving).sum() == 2 and np.all(pairs.f[~moving] == 0.0)
    assert np.all(pairs.w[~moving] == w(0.0, h))
