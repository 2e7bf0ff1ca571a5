"""Piston paddle: wavemaker theory and the prescribed motion of the paddle particles."""

import math
from pathlib import Path

import numpy as np
import pytest

from isph import scene as scene_mod
from isph.paddle import Paddle, biesel_ratio, wavenumber
from isph.particles import PADDLE
from isph.simulation import Simulation


def test_biesel_transfer_function_hand_checked():
    """SPEC §2: T = 1.4 s, d = 0.28 m: L = 2.097 m, kd = 0.839, H/S = 0.831."""
    k = wavenumber(1.4, 0.28)
    assert 2 * math.pi / k == pytest.approx(2.097, abs=5e-4)
    assert k * 0.28 == pytest.approx(0.839, abs=5e-4)
    assert biesel_ratio(1.4, 0.28) == pytest.approx(0.831, abs=5e-4)
    assert Paddle(0.0, 0.105, 1.4, 0.28).stroke == pytest.approx(0.126, abs=5e-4)
    # limits: shallow water H/S → kd, deep water H/S → 2
    assert biesel_ratio(60.0, 0.1) == pytest.approx(wavenumber(60.0, 0.1) * 0.1, rel=1e-3)
    assert biesel_ratio(0.5, 5.0) == pytest.approx(2.0, rel=1e-6)


def test_position_is_the_integral_of_the_velocity():
    p = Paddle(-5.12, 0.105, 1.4, 0.28, ramp_periods=2)
    t = np.linspace(0.0, 8.0, 800001)
    u = np.array([p.target_velocity(s) for s in t])
    x = p.x0 + np.concatenate([[0.0], np.cumsum(0.5 * (u[1:] + u[:-1]) * np.diff(t))])
    for s in (0.7, 2.0, 2.8, 4.1, 7.9):
        i = int(round(s / 1e-5))
        assert p.target_position(s) == pytest.approx(x[i], abs=1e-9)
    assert p.target_velocity(0.0) == 0.0 and p.target_position(0.0) == p.x0
    # after the ramp: full stroke about the rest position
    late = np.array([p.target_position(s) for s in np.linspace(3.0, 4.4, 1401)])
    assert late.max() - late.min() == pytest.approx(p.stroke, rel=1e-4)


def flume(absorbing=False, duration=0.3, dx=0.02):
    d = scene_mod.load(Path(__file__).parents[1] / "config" / "scenes" / "flume.yaml").data
    d.update(dx=dx, duration=duration)
    d["paddle"]["absorbing"] = absorbing
    return scene_mod.from_dict(d)


def test_paddle_particles_follow_the_prescribed_motion():
    sc = flume()
    sim = Simulation(sc, progress=False)
    P = sim.particles
    pad = P.kind == PADDLE
    x0 = P.x[pad].copy()
    times, xs, us = [], [], []

    class Record:
        def snapshot(self, t, particles, status=None):
            m = particles.kind == PADDLE
            times.append(t)
            xs.append(particles.x[m] - x0)
            us.append(particles.u[m].copy())

        def gauges(self, *args):
            pass

    sim.run(Record())
    for t, dxp, up in zip(times, xs, us):
        shift = sim.paddle.target_position(t) - sim.paddle.x0
        np.testing.assert_allclose(dxp, shift, atol=1e-12)  # rigid, exact
        np.testing.assert_allclose(up, sim.paddle.target_velocity(t), atol=1e-12)
    assert xs[-1][0] > 0  # it has started to push
    # the paddle is a column from the bed to above the water, three layers thick
    assert np.isclose(P.z[pad].min(), -0.27) and P.z[pad].max() > 0.3
    assert len(set(np.round(P.x[pad], 9))) == 3


def test_gauge_on_a_still_flat_surface_reads_the_level(tank_scene):
    from isph.diagnostics import surface_elevation

    sc = scene_mod.from_dict(tank_scene(dx=0.02, depth=0.3))
    sim = Simulation(sc, progress=False)
    f = sim.particles.kind == 0
    eta = surface_elevation(sim.particles.x[f], sim.particles.z[f], [0.1, 0.5, 0.99], sc.dx)
    np.testing.assert_allclose(eta, 0.3, atol=sc.dx / 4)


def test_gauge_reads_a_sloping_surface_without_bias():
    """Columns of particles under a surface η = 0.3 + 0.09 x (a wave's steepest slope),
    the top particle of each column dx/2 below η: the gauge reads η at its x exactly
    (linear interpolation between the columns on either side), not η + slope·dx."""
    from isph.diagnostics import surface_elevation

    dx = 0.02
    cols = np.arange(0.0, 1.0, dx) + 0.013
    eta = 0.3 + 0.09 * cols
    x = np.repeat(cols, 10)
    z = (eta[:, None] - 0.5 * dx - dx * np.arange(10)[None, :]).ravel()
    gauges = [0.25, 0.5, 0.731]
    np.testing.assert_allclose(surface_elevation(x, z, gauges, dx),
                               0.3 + 0.09 * np.array(gauges), atol=1e-12)


# --- second order ---------------------------------------------------------------------

def _dispersion_by_bisection(omega, depth, g=9.81):
    """k of ω² = g k tanh kd by bisection (independent of isph.paddle's Newton)."""
    lo, hi = 1e-9, 1e4
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if g * mid * math.tanh(mid * depth) > omega * omega:
            hi = mid
        else:
            lo = mid
    return 0.5 * (lo + hi)


@pytest.mark.parametrize("kd", [0.5, 0.84, 1.3, 2.5])
def test_second_order_motion_is_madsens_transfer_function(kd):
    """Madsen (1971), in the form of Altomare et al. (2017, eq 9) for a piston:
    X₂ = H²/(32 d) (3 cosh kd / sinh³ kd − 2/m₁) sin 2ωt, m₁ = 2 sinh² kd / (sinh kd
    cosh kd + kd), computed here from the dispersion relation solved by bisection; the
    paddle's amplitude and its bound-harmonic target (Stokes: H²k cosh kd (2 + cosh 2kd)
    / (16 sinh³ kd)) agree to 1e-9."""
    from isph.paddle import bound_second_harmonic, second_order_stroke

    depth, height, g = 0.28, 0.05, 9.81
    k = kd / depth
    omega = math.sqrt(g * k * math.tanh(kd))
    period = 2 * math.pi / omega
    assert _dispersion_by_bisection(omega, depth, g) == pytest.approx(k, rel=1e-12)
    sh, ch = math.sinh(kd), math.cosh(kd)
    m1 = 2 * sh * sh / (sh * ch + kd)
    a2 = height ** 2 / (32 * depth) * (3 * ch / sh ** 3 - 2 / m1)
    assert second_order_stroke(height, period, depth, g) == pytest.approx(a2, rel=1e-9)
    bound = height ** 2 * k * ch * (2 + math.cosh(2 * kd)) / (16 * sh ** 3)
    assert bound_second_harmonic(height, period, depth, g) == pytest.approx(bound, rel=1e-9)
    # the paddle moves with it, ramped in squared: after the ramp X = X₁ + A₂ sin 2ωt
    p = Paddle(0.0, height, period, depth, ramp_periods=2, order=2, g=g)
    first = Paddle(0.0, height, period, depth, ramp_periods=2, order=1, g=g)
    for t in (2.5 * period, 3.1 * period, 4.77 * period):
        assert p.target_position(t) - first.target_position(t) == pytest.approx(
            a2 * math.sin(2 * omega * t), abs=1e-12)
        assert p.target_eta(t) - first.target_eta(t) == pytest.approx(
            bound * math.cos(2 * omega * t), abs=1e-12)


def test_second_order_velocity_is_the_derivative_of_the_position():
    p = Paddle(-5.12, 0.105, 1.4, 0.28, ramp_periods=2, order=2)
    h = 1e-6
    for t in (0.3, 1.4, 2.7, 2.8, 5.05):
        numeric = (p.target_position(t + h) - p.target_position(t - h)) / (2 * h)
        assert p.target_velocity(t) == pytest.approx(numeric, abs=1e-8)


def test_the_default_order_follows_the_ursell_number():
    """Ursell H L²/d³ (linear L): the paper's wave 21 → order 2; the small wave of the
    wave-height test (H = 0.04 m, T = 1 s, d = 0.28 m) 3.3 → order 1; a stroke given by
    the scene keeps its first-order motion; a bad order is refused naming the field."""
    from isph.paddle import SECOND_ORDER_URSELL, ursell_number

    assert ursell_number(0.105, 1.4, 0.28) == pytest.approx(21.03, abs=0.01)
    assert ursell_number(0.04, 1.0, 0.28) == pytest.approx(3.31, abs=0.01)
    assert SECOND_ORDER_URSELL == 5.0
    d = flume().data
    assert d["paddle"]["order"] == 2
    small = copy_with_paddle(d, height=0.04, period=1.0)
    assert scene_mod.from_dict(small).data["paddle"]["order"] == 1
    stroked = copy_with_paddle(d, stroke=0.126)
    assert scene_mod.from_dict(stroked).data["paddle"]["order"] == 1
    with pytest.raises(scene_mod.SceneError) as err:
        scene_mod.from_dict(copy_with_paddle(d, order=3))
    assert str(err.value) == "paddle.order: 3 is not one of [1, 2]"


def copy_with_paddle(data, **paddle):
    import copy

    d = copy.deepcopy(data)
    d["paddle"].pop("order")
    d["paddle"].update(paddle)
    return d


def test_gauge_reads_the_surface_when_a_column_stands_at_its_x():
    """Columns of particles under a flat surface η = 0.3 m, one of them at the gauge's x
    with its top three particles a hair to the right of it and the rest a hair to the
    left, the next column to the left just beyond dx: the gauge reads the surface, not
    the split column's lower part (3 dx low, the one-sample dips of the records)."""
    from isph.diagnostics import surface_elevation

    dx = 0.01
    xg = 0.5
    cols = xg + dx * np.arange(-10, 11)
    cols[9] -= 1e-4  # the column left of the gauge, just beyond dx
    x = np.repeat(cols, 10)
    z = (0.3 - 0.5 * dx - dx * np.arange(10)[None, :] + 0 * cols[:, None]).ravel()
    at_gauge = np.isclose(x, xg)
    x[at_gauge] += np.where(np.arange(10) < 3, 1e-6, -1e-6)
    np.testing.assert_allclose(surface_elevation(x, z, [xg], dx), 0.3, atol=1e-12)


def test_gauge_ignores_a_particle_thrown_off_the_surface():
    """Columns of particles under a flat surface η = 0.3 m, and above them a detached
    particle 3 dx up and a droplet of two particles 2.5 dx up: the gauge reads the
    surface, not the spray (which gave one-sample spikes in the records)."""
    from isph.diagnostics import surface_elevation

    dx = 0.02
    cols = np.arange(0.0, 1.0, dx) + 0.01
    x = np.repeat(cols, 10)
    z = (0.3 - 0.5 * dx - dx * np.arange(10)[None, :] + 0 * cols[:, None]).ravel()
    spray_x = np.array([0.251, 0.731, 0.745])
    spray_z = np.array([0.29 + 3 * dx, 0.29 + 2.5 * dx, 0.29 + 2.5 * dx + 0.6 * dx])
    eta = surface_elevation(np.concatenate([x, spray_x]), np.concatenate([z, spray_z]),
                            [0.25, 0.74], dx)
    np.testing.assert_allclose(eta, 0.3, atol=1e-12)
    # a crest a spacing above its neighbours is still read: no gap above 2 dx
    z_crest = z.copy()
    z_crest[np.isclose(x, 0.25) & np.isclose(z, 0.29)] += dx
    assert surface_elevation(x, z_crest, [0.25], dx)[0] > 0.3 + 0.5 * dx
