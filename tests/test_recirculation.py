"""The return pipe of `isph.recirculation`: its books balance at every step, each batch
comes back by the pump's schedule, a landing every period comes back by the schedule as
a steady flow with no mean delay, the lead by the flume's crossing runs ahead of the
schedule by its own rule and gives it back, the paddle's inflow displaces exactly what it
pumps, and landed particles re-enter first landed first."""

import math

import numpy as np
import pytest

from isph import diagnostics
from isph import scene as scene_mod
from isph.paddle import Paddle
from isph.recirculation import CrossingLead, ReturnFlow

VOLUME = 4e-4  # m² per particle (dx = 0.02 m)


def returned_fraction(s, tau):
    """The part of one batch pumped back s seconds after it landed: 1.5 of it evenly over
    the first period, then 0.5 of it taken back evenly over the second (twice the
    one-period moving average less the two-period one, each spreading the batch evenly
    over its width)."""
    return (2.0 * min(max(s / tau, 0.0), 1.0)
            - min(max(s / (2.0 * tau), 0.0), 1.0))


def test_the_books_balance_and_each_batch_comes_back_by_the_pumps_schedule():
    tau, dt, depth = 1.4, 0.002, 0.28
    pipe = ReturnFlow(VOLUME, time_scale=tau)
    displaced = 0.0
    landed_at = {10: 7, 11: 7, 400: 7}  # step: particles landed at the end of that step
    lowest = 0.0
    for step in range(2000):
        u = pipe.pump(dt, depth)  # step `step` runs from step·dt to (step + 1)·dt
        displaced += u * dt * depth
        t = (step + 1) * dt
        # every batch from the end of its step: 1.5 of it back by τ, all of it by 2τ
        expected = sum(n * VOLUME * returned_fraction(t - (s + 1) * dt, tau)
                       for s, n in landed_at.items() if s < step)
        assert pipe.returned_volume == pytest.approx(expected, rel=0, abs=1e-15)
        lowest = min(lowest, pipe.pipe_volume)
        if step in landed_at:
            pipe.land(range(step * 10, step * 10 + landed_at[step]))
    # ahead of the landings at times, by less than half of what had landed
    assert -0.5 * 21 * VOLUME < lowest < -0.25 * 21 * VOLUME
    # what the paddle's inflow displaced is what left the pipe
    assert displaced == pytest.approx(pipe.returned_volume, rel=1e-12)
    assert pipe.n_landed == 21 and pipe.landed_volume == pytest.approx(21 * VOLUME)
    # the last batch landed at 0.802 s: 2.8 s later, at 3.602 s, it is all back
    assert 2000 * dt > 0.802 + 2 * tau and pipe.pipe_volume == 0.0 and not pipe.batch_t


def test_the_same_landing_every_period_comes_back_as_a_steady_flow_without_delay():
    """One batch a wave period (overtopping's pulse per wave): after the first two
    periods the pump's flow is constant, V/τ, with nothing at the wave's frequency, and
    the pipe holds nothing on average (no mean delay), between +V/2 just after a landing
    and −V/2 just before the next."""
    tau, dt, depth, per_step = 1.4, 0.002, 0.28, 700  # 700 steps = one period
    pipe = ReturnFlow(VOLUME, time_scale=tau)
    flows, held = [], []
    for step in range(8 * per_step):
        flows.append(pipe.pump(dt, depth) * depth)  # m²/s
        held.append(pipe.pipe_volume)
        if step % per_step == 123:
            pipe.land(range(10))
    flows, held = np.array(flows[3 * per_step:]), np.array(held[3 * per_step:])
    batch = 10 * VOLUME
    np.testing.assert_allclose(flows, batch / tau, rtol=1e-9)
    assert abs(held.mean()) <= batch * 1e-3  # the sampling's half step of the sawtooth, 1/1400
    assert held.max() <= batch / 2 + 1e-13 and held.min() >= -batch / 2 - 1e-13
    assert held.max() > 0.49 * batch and held.min() < -0.49 * batch


def test_the_lead_pumps_a_steady_return_ahead_by_a_crossing_and_gives_it_back():
    """A return that starts at t₀ at a steady q comes back as q(1 + b(−r)^k) in the k-th
    crossing τ_c after t₀ (b = 1/(2 − r)): ahead by b q, then each crossing giving back r
    of the last one's lead. Once the return stops its lead dies away by r a crossing,
    so the water comes back in full."""
    tau, r, q, dt = 1.0, 0.75, 0.01, 0.01
    lead = CrossingLead(tau, r)
    b = 1.0 / (2.0 - r)
    t0, t_stop, steps = 0.5, 4.5, 1050
    flows, scheduled = [], 0.0
    for n in range(steps):
        t1 = (n + 1) * dt
        base = q * dt if t0 <= n * dt < t_stop - 1e-9 else 0.0
        scheduled += base
        flows.append(lead.step(t1, base, scheduled) / dt)
    mids = t0 + tau * (np.arange(4) + 0.5)  # the middle of crossings 0-3
    for k, mid in enumerate(mids):
        assert flows[int(round(mid / dt))] == pytest.approx(q * (1 + b * (-r) ** k), rel=1e-9)
    # four crossings of return leave b q τ (1 − r⁴)/(1 + r) ahead at 4.5 s; six crossings
    # after it stopped, by 10.5 s, r⁶ of that
    assert lead.volume == pytest.approx(b * q * tau * (1 - r ** 4) / (1 + r) * r ** 6,
                                        rel=1e-9)
    # the history holds no more than the last crossing and a margin
    assert len(lead.t) <= tau / dt + 258


def test_the_pump_with_the_lead_keeps_its_books_and_a_resumed_run_its_bits():
    """ReturnFlow with a crossing time: a batch is back in full to within r^k of its size
    k crossings after its schedule has ended, the pipe then holding exactly what the
    lead has put in ahead; a run resumed from its state in the middle of a schedule
    pumps the same, to the bit."""
    tau, dt, depth = 1.4, 0.002, 0.28
    pipe = ReturnFlow(VOLUME, time_scale=tau, crossing_time=3.0)
    copy = None
    for step in range(9000):  # 18 s
        if step == 300:  # two batches being pumped back, a third to land at step 400
            assert pipe.batch_t
            copy = ReturnFlow(VOLUME, time_scale=tau, crossing_time=3.0)
            copy.restore(pipe.state())
        u = pipe.pump(dt, depth)
        if copy is not None:
            assert copy.pump(dt, depth) == u
        if step in (10, 11, 400):
            pipe.land(range(step * 10, step * 10 + 7))
            if copy is not None:
                copy.land(range(step * 10, step * 10 + 7))
    assert copy.returned_volume == pipe.returned_volume and copy.lead.t == pipe.lead.t
    # the schedule ends 2τ after the last landing (3.6 s): 14.4 s later, 4.8 crossings
    assert abs(pipe.pipe_volume) <= 0.75 ** 4 * 21 * VOLUME
    assert pipe.lead.volume == pytest.approx(-pipe.pipe_volume, abs=1e-15)


def test_under_a_steady_overtopping_the_lead_keeps_the_pump_a_constant_volume_ahead():
    """A landing of V every period τ: the schedule holds nothing on average, and the lead
    settles at b q τ_c / (1 + r) ahead of it (q = V/τ; from E = b q τ_c − r E), so the
    pipe stands at minus that on average, the paddle forward by it while the column
    waits for the landings."""
    tau, dt, depth, per_step, crossing = 1.4, 0.002, 0.28, 700, 1.0
    pipe = ReturnFlow(VOLUME, time_scale=tau, crossing_time=crossing)
    held = []
    for step in range(40 * per_step):  # 56 s: 56 crossings, the lead settled to 0.75⁴⁸
        pipe.pump(dt, depth)
        held.append(pipe.pipe_volume)
        if step % per_step == 123:
            pipe.land(range(10))
    b, r, q = 1.0 / (2.0 - 0.75), 0.75, 10 * VOLUME / tau
    ahead = b * q * crossing / (1.0 + r)
    assert pipe.lead.volume == pytest.approx(ahead, rel=1e-6)
    # (the schedule's sawtooth sampled before each landing: half a step of it, V/1400)
    assert np.mean(held[-10 * per_step:]) == pytest.approx(-ahead, abs=10 * VOLUME * 1e-3)


def test_landed_particles_re_enter_first_landed_first():
    pipe = ReturnFlow(VOLUME, time_scale=1.0)
    pipe.land([5, 9, 2])
    pipe.land([7])
    assert pipe.take_ids(5) is None  # fewer waiting than the column needs
    assert pipe.take_ids(3).tolist() == [5, 9, 2]
    assert pipe.queue == [7] and pipe.n_inserted == 3
    state = pipe.state()
    again = ReturnFlow(VOLUME, time_scale=1.0)
    again.restore(state)
    assert again.queue == [7] and again.n_landed == 4 and again.n_inserted == 3
    assert again.landed_volume == pipe.landed_volume
    for _ in range(3):  # the same schedule, to the bit
        pipe.land([11, 12, 13])
        again.land([11, 12, 13])
        pipe.pump(0.3, 0.28)
        again.pump(0.3, 0.28)
    assert again.returned_volume == pipe.returned_volume > 0.0
    assert again.waiting == pipe.waiting and again.batch_t == pipe.batch_t


@pytest.mark.parametrize("old", [
    # the exponential pipe's: no schedule in it
    {"return_landed": 10, "return_inserted": 0, "return_volume": 6 * VOLUME,
     "return_queue": list(range(10))},
    # the one-period moving average's: its batches and one running sum (two particles
    # back in full, a batch of eight landed at 2.5 s and half back by 3.0 s, τ = 1 s)
    {"return_landed": 10, "return_inserted": 0, "return_volume": 6 * VOLUME,
     "return_queue": list(range(10)), "return_t": 3.0,
     "return_batch_t": np.array([2.5]), "return_batch_volume": np.array([8 * VOLUME]),
     "return_waiting": 8 * VOLUME}], ids=["exponential", "moving_average"])
def test_a_checkpoint_of_an_earlier_pump_is_pumped_back_as_one_batch(old):
    """A checkpoint written by an earlier pump: what its pipe held is one batch landed
    at the restart, back by this pump's schedule, and the books still balance."""
    pipe = ReturnFlow(VOLUME, time_scale=1.0)
    pipe.restore(old)
    assert pipe.pipe_volume == pytest.approx(4 * VOLUME)
    back = sum(pipe.pump(0.01, 0.28) * 0.01 * 0.28 for _ in range(50))  # 0.5 τ
    assert back == pytest.approx(4 * VOLUME * returned_fraction(0.5, 1.0), rel=1e-12)
    for _ in range(151):
        pipe.pump(0.01, 0.28)
    assert pipe.pipe_volume == 0.0 and pipe.returned_volume == pytest.approx(10 * VOLUME)


def test_the_inflow_moves_the_paddle_forward_and_a_step_back_returns_it():
    first = Paddle(-1.0, 0.04, 1.0, 0.28)
    pumped = Paddle(-1.0, 0.04, 1.0, 0.28)
    for n in range(500):
        t = n * 0.002
        first.advance(t, 0.002)
        pumped.advance(t, 0.002, inflow_velocity=0.01)
    assert pumped.x - first.x == pytest.approx(0.01, rel=1e-9)  # 1 cm/s for 1 s
    assert pumped.u - first.u == pytest.approx(0.01)
    pumped.step_back(0.01)
    assert pumped.x == pytest.approx(first.x, abs=1e-12) and abs(pumped.offset) < 1e-12


def test_recirculate_needs_a_paddle(tank_scene):
    d = tank_scene()
    d["overtopping"] = {"x": 0.5, "z_min": 0.2, "return": "recirculate"}
    with pytest.raises(scene_mod.SceneError) as err:
        scene_mod.from_dict(d)
    assert str(err.value) == ("overtopping.return: recirculate needs a paddle (the water is "
                              "pumped back through the paddle's face)")
    d["overtopping"]["return"] = "pump"
    with pytest.raises(scene_mod.SceneError) as err:
        scene_mod.from_dict(d)
    assert str(err.value) == "overtopping.return: 'pump' is not one of ['none', 'recirculate']"


def test_the_still_water_surface_is_the_top_rows_length():
    """A flume 1 m long and 0.28 m deep at dx = 0.02 m, its end cut by a 1:1.5 slope from
    x = 0.5 m at the bed: the still-water surface meets the slope at x = 0.92 m, and the
    top row of the lattice spans it to within a spacing."""
    dx = 0.02
    x, z = np.meshgrid(np.arange(dx / 2, 1.0, dx), np.arange(-0.28 + dx / 2, 0.0, dx))
    x, z = x.ravel(), z.ravel()
    wet = x < 0.5 + 1.5 * (z + 0.28)
    length = diagnostics.still_water_length(z[wet], 0.0, dx)
    assert abs(length - 0.92) <= dx + 1e-12
    assert diagnostics.still_water_length(z, 0.0, dx) == pytest.approx(1.0)


def test_the_flume_level_rises_with_the_paddles_drift_and_falls_with_the_missing_water():
    """The books of the flume's level: a paddle 40 mm forward of its motion over a
    0.28-m deep flume of 5.12 m raises the level by 0.04 × 0.28 / 5.12 = 2.19 mm; 0.010
    m² overtopped of which 0.004 m² is back lowers it by 0.006 / 5.12 = 1.17 mm."""
    raised = diagnostics.flume_level(0.04, 0.28, 0.0, 0.0, 5.12)
    missing = diagnostics.flume_level(0.0, 0.28, 0.010, 0.004, 5.12)
    assert raised == pytest.approx(0.0021875, rel=1e-12)
    assert missing == pytest.approx(-0.00117188, rel=1e-5)
    assert diagnostics.flume_level(0.04, 0.28, 0.010, 0.004, 5.12) == pytest.approx(
        raised + missing, rel=1e-12)
    assert math.isnan(diagnostics.flume_level(0.04, 0.28, 0.0, 0.0, 0.0))
