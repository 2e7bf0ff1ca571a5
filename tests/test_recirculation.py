"""The return pipe of `isph.recirculation`: its books balance at every step, it empties
with its time scale, the paddle's inflow displaces exactly what it pumps, and landed
particles re-enter first landed first."""

import math

import pytest

from isph import scene as scene_mod
from isph.paddle import Paddle
from isph.recirculation import ReturnFlow

VOLUME = 4e-4  # m² per particle (dx = 0.02 m)


def test_the_books_balance_and_the_pipe_empties_with_its_time_scale():
    pipe = ReturnFlow(VOLUME, time_scale=1.4)
    dt, depth = 0.002, 0.28
    displaced = 0.0
    for step in range(3000):
        if step in (10, 11, 400):
            pipe.land(range(step * 10, step * 10 + 7))
        u = pipe.pump(dt, depth)
        displaced += u * dt * depth
        assert pipe.landed_volume == pytest.approx(pipe.returned_volume + pipe.pipe_volume,
                                                   rel=0, abs=1e-15)
        assert pipe.pipe_volume >= 0.0
    # what the paddle's inflow displaced is what left the pipe
    assert displaced == pytest.approx(pipe.returned_volume, rel=1e-12)
    assert pipe.n_landed == 21 and pipe.landed_volume == pytest.approx(21 * VOLUME)
    # each batch empties as e^(-t/τ) from the step it landed in: the last, 2600 steps
    # (3.71 time scales) before the end, has e^-3.71 of its volume left
    left = sum(7 * VOLUME * math.exp(-(3000 - s) * dt / 1.4) for s in (10, 11, 400))
    assert pipe.pipe_volume == pytest.approx(left, rel=1e-9)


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
