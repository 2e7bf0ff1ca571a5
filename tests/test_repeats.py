"""Repeats: a scene's ``seed`` perturbs its fluid lattice by at most 0.01 dx, reproducibly;
two seeds give two different runs of the same flume, one seed the same run twice."""

from pathlib import Path

import numpy as np
import pytest

from isph import scene as scene_mod
from isph.particles import FLUID, REPEAT_DISPLACEMENT, from_scene, perturbed_lattice
from isph.simulation import Simulation


def flume(seed=None, duration=0.4, dx=0.04):
    """The validation flume (paddle, bed, beach) at a coarse spacing."""
    d = scene_mod.load(Path(__file__).parents[1] / "config" / "scenes" / "flume.yaml").data
    d.update(dx=dx, duration=duration, output_interval=duration)
    if seed is not None:
        d["seed"] = seed
    return scene_mod.from_dict(d)


def test_the_perturbation_is_small_reproducible_and_fluid_only():
    sc0, sc1 = flume(), flume(seed=1)
    p0, p1 = from_scene(sc0), from_scene(sc1)
    fluid = p0.kind == FLUID
    assert np.array_equal(p0.kind, p1.kind)
    # walls and paddle stay on their nodes
    assert np.array_equal(p0.x[~fluid], p1.x[~fluid])
    assert np.array_equal(p0.z[~fluid], p1.z[~fluid])
    moved = np.hypot(p1.x[fluid] - p0.x[fluid], p1.z[fluid] - p0.z[fluid])
    assert moved.max() <= REPEAT_DISPLACEMENT * sc0.dx * (1 + 1e-12)
    assert moved.max() > 0.9 * REPEAT_DISPLACEMENT * sc0.dx and moved.min() >= 0.0
    # uniform over the disc: the mean radius is 2/3 of the largest
    assert moved.mean() == pytest.approx(2 / 3 * REPEAT_DISPLACEMENT * sc0.dx, rel=0.05)
    again = from_scene(flume(seed=1))
    assert np.array_equal(again.x, p1.x) and np.array_equal(again.z, p1.z)
    other = from_scene(flume(seed=2))
    assert not np.array_equal(other.x[fluid], p1.x[fluid])


def test_perturbed_lattice_leaves_its_input_alone():
    x, z = np.arange(5.0), np.zeros(5)
    px, pz = perturbed_lattice(x, z, 0.01, 3)
    assert np.array_equal(x, np.arange(5.0)) and not np.array_equal(px, x)
    assert np.all(np.hypot(px - x, pz - z) <= 1e-4 * (1 + 1e-12))


def test_seed_is_refused_unless_a_non_negative_integer():
    d = flume().data
    for bad in (-1, 1.5, "one"):
        with pytest.raises(scene_mod.SceneError, match="seed"):
            scene_mod.from_dict({**d, "seed": bad})


class Positions:
    """A writer that keeps the last snapshot's fluid positions (m) by particle id."""

    def snapshot(self, t, particles, status=None):
        f = particles.kind == FLUID
        order = np.argsort(particles.ids[f])
        self.x, self.z = particles.x[f][order], particles.z[f][order]
        self.ids = particles.ids[f][order]

    def gauges(self, *args, **kwargs):
        pass


def run(seed):
    out = Positions()
    Simulation(flume(seed=seed), progress=False).run(out)
    return out


def test_two_seeds_give_two_runs_and_one_seed_the_same_run():
    a, b, a_again = run(1), run(2), run(1)
    assert np.array_equal(a.ids, a_again.ids)
    # the same seed: the same run to 1e-9 m
    assert np.abs(a.x - a_again.x).max() <= 1e-9 and np.abs(a.z - a_again.z).max() <= 1e-9
    # another seed: a different run, with particles apart by more than the initial
    # perturbation's 0.01 dx after 0.4 s of paddle motion
    assert np.array_equal(a.ids, b.ids)
    apart = np.hypot(a.x - b.x, a.z - b.z)
    assert apart.max() > 2 * REPEAT_DISPLACEMENT * 0.04
