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
    """The order within a list is the cell traversal's, fixed by the positions alone."""
    import numba

    rng = np.random.default_rng(5)
    x = rng.uniform(0, 1, 700)
    z = rng.uniform(0, 0.5, 700)
    active = np.ones(700, bool)
    before = numba.get_num_threads()
    numba.set_num_threads(1)
    try:
        one = find_neighbours(x, z, active, 0.07)
    finally:
        numba.set_num_threads(before)
    two = find_neighbours(x, z, active, 0.07)
    assert np.array_equal(one[0], two[0]) and np.array_equal(one[1], two[1])
