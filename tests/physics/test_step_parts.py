"""The time loop's pieces: the clock and its schedules (one dataclass for the checkpoint),
the parts of the step a scene declares (and none it does not), and a restart that
continues bit for bit."""

import math
from dataclasses import fields

import numpy as np
import pytest

from isph import scene as scene_mod
from isph import step_parts
from isph.clock import Clock, next_multiple
from isph.simulation import Simulation

from .test_designs import shortened


def test_the_clock_counts_steps_and_lands_on_a_schedule():
    c = Clock()
    c.tick(0.002, stable_dt=0.0025)
    c.tick(0.0015, stable_dt=0.0015, t_end=0.0035)
    assert (c.t, c.n_steps) == (0.0035, 2)
    assert c.dt_sum == pytest.approx(0.0035, abs=1e-15)
    assert c.dt_min == 0.0015 and c.dt_mean == pytest.approx(0.00175)
    assert next_multiple(0.0035, 0.01) == pytest.approx(0.01)
    assert next_multiple(0.01, 0.01) == pytest.approx(0.02)  # a time on the schedule: the next


def test_the_checkpoint_keeps_every_field_of_the_clock():
    c = Clock(t=1.25, n_steps=7, dt_sum=1.2, dt_min=1e-3, wall_time_s=3.5, next_out=1.5,
              next_gauge=1.26, last_out=1.0, next_checkpoint=2.0)
    st = c.state()
    assert set(st) == {f.name for f in fields(Clock)}
    again = Clock()
    again.restore(st)
    assert again == c and isinstance(again.n_steps, int)
    assert Clock().dt_min == math.inf and Clock().last_out == -1.0


def test_a_scene_has_the_parts_it_declares_and_no_others(tank_scene):
    sim = Simulation(scene_mod.from_dict(tank_scene()), progress=False)
    assert [type(p) for p in sim.parts] == [step_parts.Outflow]
    assert sim.paddle is None and sim.overtopping is None and sim.returns is None
    meta = sim.metadata()
    assert (meta["particles_overtopped"], meta["overtopping_return"], meta["particles_returned"]
            ) == (0, "none", 0)
    flume = Simulation(shortened("sloping"), progress=False)
    assert [type(p) for p in flume.parts] == [step_parts.Outflow, step_parts.Wavemaker,
                                               step_parts.OvertoppingLine,
                                               step_parts.WaterReturn]
    assert flume.water_return.wavemaker is flume.wavemaker
    assert flume.overtopping_line.returns is flume.water_return


def test_a_restored_run_continues_bit_for_bit():
    """Ten steps of the shortened flume (paddle, overtopping line, return), its state
    handed to a fresh simulation, and both run ten steps more: the same particles, clock,
    step and part books to the last bit."""
    scene = shortened("sloping")
    a = Simulation(scene, progress=False)
    for _ in range(10):
        a.stable_dt_now = a.next_dt()
        a.advance(a.stable_dt_now)
    b = Simulation(scene, progress=False)
    b.restore({k: np.copy(v) if isinstance(v, np.ndarray) else v for k, v in a.state().items()})
    for sim in (a, b):
        for _ in range(10):
            sim.stable_dt_now = sim.next_dt()
            sim.advance(sim.stable_dt_now)
    sa, sb = a.state(), b.state()
    assert set(sa) == set(sb)
    for k in sa:
        if k in ("wall_time_s", "timer_values"):
            continue  # wall clock
        assert np.array_equal(np.asarray(sa[k]), np.asarray(sb[k])), k
    assert a.clock.n_steps == 20 and a.paddle.x == b.paddle.x
