"""Piston paddle: wavemaker theory and the prescribed motion of the paddle particles."""

import math
from pathlib import Path

import numpy as np
import pytest

from isph import particles, step_parts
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


@pytest.mark.parametrize("height", [0.005, 0.105])
def test_the_mass_transport_long_wave_is_the_waves_mean_flux_over_the_long_wave_speed(height):
    """ζ_M = −M/√(g d): M the period-mean of ∫ u dz from the bed to the surface under
    Fenton's wave (raschii's velocities, by quadrature over one wavelength here, not its
    flux Q), and for a small wave E/(ρc) = g k H²/(8ω) of linear theory (within 2 %). The
    absorbing paddle's target holds it as its mean, ramped in squared."""
    from raschii import FentonWave

    from isph.paddle import mass_transport_level, wavenumber

    depth, period, g = 0.28, 1.4, 9.81
    wave = FentonWave(height=height, depth=depth, period=period, N=20, g=g)
    xs = np.linspace(0.0, 2 * math.pi / wave.k, 64, endpoint=False)
    flux = []
    for x in xs:
        z = np.linspace(0.0, float(wave.surface_elevation(np.array([x]))[0]), 400)
        u = wave.velocity(np.full_like(z, x), z)[:, 0]
        flux.append(np.sum(0.5 * (u[1:] + u[:-1]) * np.diff(z)))
    level = mass_transport_level(height, period, depth, g)
    assert level == pytest.approx(-np.mean(flux) / math.sqrt(g * depth), rel=1e-3)
    if height < 0.01:
        omega = 2 * math.pi / period
        linear = g * wavenumber(period, depth, g) * height ** 2 / (8 * omega)
        assert level == pytest.approx(-linear / math.sqrt(g * depth), rel=0.02)
    p = Paddle(0.0, height, period, depth, ramp_periods=2, order=2, g=g,
               mass_transport_gain=1.0)
    assert p.mean_level == level
    after = p.ramp + period * np.arange(32) / 32  # one period after the ramp: its mean
    assert np.mean([p.target_eta(t) for t in after]) == pytest.approx(level, abs=1e-12)


def test_the_second_order_gain_scales_madsens_motion_and_not_the_bound_harmonic():
    """``second_order_gain`` g: X = X₁ + g A₂ sin 2ωt after the ramp, its velocity the
    derivative, the face's target elevation (the bound harmonic, which the wave carries
    whatever the paddle does) unchanged; the scene takes it for order 2 only, refusing it
    elsewhere and a non-positive one in one line naming the field."""
    from isph.paddle import second_order_stroke

    height, period, depth = 0.105, 1.4, 0.28
    omega = 2 * math.pi / period
    a2 = second_order_stroke(height, period, depth)
    p = Paddle(0.0, height, period, depth, ramp_periods=2, order=2, second_order_gain=2.1)
    madsen = Paddle(0.0, height, period, depth, ramp_periods=2, order=2)
    first = Paddle(0.0, height, period, depth, ramp_periods=2, order=1)
    for t in (2.5 * period, 3.1 * period, 4.77 * period):
        assert p.target_position(t) - first.target_position(t) == pytest.approx(
            2.1 * a2 * math.sin(2 * omega * t), abs=1e-12)
        assert p.target_velocity(t) - first.target_velocity(t) == pytest.approx(
            2.1 * a2 * 2 * omega * math.cos(2 * omega * t), abs=1e-12)
        assert p.target_eta(t) == madsen.target_eta(t)
    d = flume().data
    ok = scene_mod.from_dict(copy_with_paddle(d, order=2, second_order_gain=2.1))
    assert ok.paddle.second_order_gain == 2.1
    assert scene_mod.from_dict(copy_with_paddle(d, order=2)).paddle.second_order_gain is None
    for paddle, message in (
            ({"order": 2, "second_order_gain": 0}, "paddle.second_order_gain: 0 is less "
             "than or equal to the minimum of 0"),
            ({"order": 1, "second_order_gain": 2.0}, "paddle.second_order_gain: scales "
             "Madsen's second-order motion, which a paddle of order 1 does not have "
             "(paddle.order: 2)"),
            ({"height": 0.04, "period": 1.0, "second_order_gain": 2.0},
             "paddle.second_order_gain: scales Madsen's second-order motion, which a "
             "paddle of order 1 does not have (paddle.order: 2)")):
        with pytest.raises(scene_mod.SceneError) as err:
            scene_mod.from_dict(copy_with_paddle(d, **paddle))
        assert str(err.value) == message


def test_the_mass_transport_gain_scales_the_targets_long_wave_and_nothing_else():
    """``mass_transport_gain`` g: the target's mean g ζ_M (none without it), its motion
    unchanged; the scene passes it to the paddle, an order-1 paddle has no mean whatever
    it says (so a variant of a design may change the order alone), and a gain outside
    [0, 2] is refused in one line naming the field."""
    from isph.paddle import mass_transport_level

    height, period, depth = 0.105, 1.4, 0.28
    p = Paddle(0.0, height, period, depth, ramp_periods=2, order=2, mass_transport_gain=0.65)
    none = Paddle(0.0, height, period, depth, ramp_periods=2, order=2)
    level = mass_transport_level(height, period, depth)
    assert none.mean_level == 0.0 and p.mean_level == pytest.approx(0.65 * level)
    assert Paddle(0.0, height, period, depth, order=1, mass_transport_gain=1.0).mean_level == 0.0
    for t in (0.7, 2.5 * period, 4.77 * period):
        r = p._r(t)[0]
        assert p.target_eta(t) - none.target_eta(t) == pytest.approx(
            0.65 * r * r * level, abs=1e-15)
    d = flume().data
    ok = scene_mod.from_dict(copy_with_paddle(d, order=2, mass_transport_gain=0.65))
    assert ok.paddle.mass_transport_gain == 0.65
    wavemaker = step_parts.Wavemaker(ok, particles.from_scene(ok))
    assert wavemaker.paddle.mean_level == pytest.approx(
        0.65 * mass_transport_level(ok.paddle.height, ok.paddle.period, ok.paddle.depth))
    order_1 = scene_mod.from_dict(copy_with_paddle(d, order=1, mass_transport_gain=0.65))
    assert step_parts.Wavemaker(order_1, particles.from_scene(order_1)).paddle.mean_level == 0.0
    with pytest.raises(scene_mod.SceneError) as err:
        scene_mod.from_dict(copy_with_paddle(d, order=2, mass_transport_gain=2.5))
    assert str(err.value) == "paddle.mass_transport_gain: 2.5 is greater than the maximum of 2"


def test_second_order_velocity_is_the_derivative_of_the_position():
    p = Paddle(-5.12, 0.105, 1.4, 0.28, ramp_periods=2, order=2)
    h = 1e-6
    for t in (0.3, 1.4, 2.7, 2.8, 5.05):
        numeric = (p.target_position(t + h) - p.target_position(t - h)) / (2 * h)
        assert p.target_velocity(t) == pytest.approx(numeric, abs=1e-8)


# --- the stream-function paddle ---------------------------------------------------------

def _goring_harmonics(height, period, depth, g=9.81, n=4):
    """The first ``n`` complex harmonics (m) of the periodic motion dX/dt = c η/(d + η) − Ū
    with η Fenton's surface at the face, η = η_F(kX − ωt), from raschii's surface directly
    and scipy's DOP853, the start X(0) and the mean velocity Ū found by shooting (X(T) =
    X(0), mean X = 0): independent of the paddle's sampled profile and RK4."""
    from raschii import FentonWave
    from scipy.integrate import solve_ivp
    from scipy.optimize import fsolve

    wave = FentonWave(height=height, depth=depth, period=period, N=20, g=g)
    omega, k = 2 * math.pi / period, wave.k
    c = omega / k

    def orbit(params, dense=False):
        x0, mean_u = params

        def rate(t, x):
            e = wave.surface_elevation(np.atleast_1d((k * x[0] - omega * t) / k))[0] - depth
            return [c * e / (depth + e) - mean_u]

        return solve_ivp(rate, (0.0, period), [x0], method="DOP853", rtol=1e-11,
                         atol=1e-13, dense_output=dense)

    def conditions(params):
        sol = orbit(params, dense=True)
        t = np.linspace(0.0, period, 512, endpoint=False)
        return [sol.y[0, -1] - params[0], sol.sol(t)[0].mean()]

    params = fsolve(conditions, [0.0, 0.0], xtol=1e-12)
    t = np.linspace(0.0, period, 512, endpoint=False)
    x = orbit(params, dense=True).sol(t)[0]
    return [2 * np.mean(x * np.exp(-1j * m * omega * t)) for m in range(1, n + 1)]


def test_stream_function_motion_is_gorings_flux_motion_with_biesels_first_harmonic():
    """The paper's wave (H = 0.105 m, T = 1.4 s, d = 0.28 m): the paddle's harmonics are
    those of Goring's motion solved independently, the first scaled by k₁d/m₁ (0.839/0.831:
    full dispersion at first order) and the others unchanged, to 1e-6 m; its second
    harmonic is in phase with Madsen's A₂ sin 2ωt and larger (the bound harmonic of
    Fenton's wave, not Stokes')."""
    from isph.paddle import second_order_stroke, stream_function_motion

    height, period, depth = 0.105, 1.4, 0.28
    x_h, _, _ = stream_function_motion(height, period, depth)
    ref = _goring_harmonics(height, period, depth)
    scale = wavenumber(period, depth) * depth / biesel_ratio(period, depth)
    assert scale == pytest.approx(0.839 / 0.831, abs=2e-3)
    assert abs(x_h[0] - scale * ref[0]) < 1e-6
    for m in (1, 2, 3):
        assert abs(x_h[m] - ref[m]) < 1e-6, (m, x_h[m], ref[m])
    # X₂ = Im-part sin 2ωt: the coefficient −i|c₂| of e^{2iωt}, as Madsen's A₂ > 0
    assert x_h[1].real == pytest.approx(0.0, abs=1e-7) and -x_h[1].imag > 1.1 * \
        second_order_stroke(height, period, depth)


def test_stream_function_motion_of_a_small_wave_is_biesels():
    """H = 2 mm in d = 0.28 m (H/d = 0.007): the first harmonic of the motion is Biesel's
    S/2 = H/(2 m₁) and that of the face's elevation H/2, within 1 %; the second harmonic
    of the motion under 1 % of the first."""
    from isph.paddle import stream_function_motion

    height, period, depth = 0.002, 1.4, 0.28
    x_h, e_h, _ = stream_function_motion(height, period, depth)
    biesel = height / (2 * biesel_ratio(period, depth))
    assert abs(x_h[0]) == pytest.approx(biesel, rel=0.01)
    assert abs(e_h[0]) == pytest.approx(height / 2, rel=0.01)
    assert abs(x_h[1]) < 0.01 * abs(x_h[0])


def test_stream_function_paddle_starts_at_rest_and_moves_with_its_face_elevation():
    """Ramped in (the n-th harmonic with the ramp's n-th power), the paddle starts at rest
    at its rest position; its velocity is the derivative of its position; after the ramp
    the target elevation at the face is Fenton's surface at the face's phase k(X − x0) −
    ωt, from raschii, to 1e-5 m."""
    from raschii import FentonWave

    height, period, depth, x0 = 0.105, 1.4, 0.28, -5.12
    p = Paddle(x0, height, period, depth, ramp_periods=2, order="stream_function")
    assert p.target_position(0.0) == x0 and p.target_velocity(0.0) == 0.0
    h = 1e-6
    for t in (0.3, 1.4, 2.7, 2.8, 5.05):
        numeric = (p.target_position(t + h) - p.target_position(t - h)) / (2 * h)
        assert p.target_velocity(t) == pytest.approx(numeric, abs=1e-8)
    wave = FentonWave(height=height, depth=depth, period=period, N=20)
    omega = 2 * math.pi / period
    for t in (3.0, 3.37, 4.1, 5.5):
        phase = wave.k * (p.target_position(t) - x0) - omega * t
        eta = wave.surface_elevation(np.atleast_1d(phase / wave.k))[0] - depth
        assert p.target_eta(t) == pytest.approx(eta, abs=1e-5)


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
    assert str(err.value) == "paddle.order: 3 is not one of [1, 2, 'stream_function']"


def test_a_stream_function_paddle_is_kept_and_a_wave_beyond_breaking_refused():
    """``order: stream_function`` is kept as given; a wave of H = 0.25 m in d = 0.28 m
    (beyond the breaking limit H/d ≈ 0.78) has no Fenton solution and is refused before
    any work, in one line naming the field."""
    d = flume().data
    ok = scene_mod.from_dict(copy_with_paddle(d, order="stream_function"))
    assert ok.data["paddle"]["order"] == "stream_function"
    assert ok.paddle.order == "stream_function"
    with pytest.raises(scene_mod.SceneError) as err:
        scene_mod.from_dict(copy_with_paddle(d, order="stream_function", height=0.25))
    message = str(err.value)
    assert message.startswith("paddle.order: stream_function has no Fenton wave of height "
                              "0.25 m") and "\n" not in message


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
