"""Piston wave paddle: wavemaker theory (Biesel; Madsen's second order; a stream-function
motion), motion and active absorption.

Wavemaker theory for a piston in depth d (SPEC §2):

    ω² = g k tanh(k d),        H/S = 2 (cosh 2kd − 1) / (sinh 2kd + 2kd),

S the full stroke (m). The paddle velocity is U(t) = r(t) (S ω / 2) cos(ω t) with the ramp
r(t) = ½ (1 − cos(π t / T_r)) over the first ``ramp_periods`` periods (1 after), so the
paddle starts from rest, and the position X(t) = ∫ U dt is exact (closed form below). The
progressive wave generated at the paddle face is η₀(t) = r(t) (H/2) cos(ω t): in phase
with the paddle velocity (Dean & Dalrymple; in shallow water η = (d/c) U).

Absorption (Hayashi et al.; Schäffer & Klopman): the paddle velocity is corrected with the
estimate of the reflected wave,

    U = U_target − G (η_measured − η_target),   G = ω / (H/S),

η measured at the paddle face, so that waves coming back from a structure leave through
the paddle. G is the ratio of paddle velocity to surface elevation of a wave of the
design period in linear theory; in shallow water it tends to the long-wave gain √(g/d) of
SPEC §2 (5.92 1/s for d = 0.28 m, where G = 5.40 1/s at T = 1.4 s). The corrected velocity is integrated, and a weak spring (time scale
``drift_periods`` periods) pulls the paddle back to its target position so that its mean
position does not drift.

Second order (``order`` 2; Madsen 1971, as in Schäffer 1996 without the evanescent
modes). A piston moved with the first-order motion alone sheds, besides the wave and its
bound second harmonic, a free second harmonic of the same size as the bound one, which
travels at its own, slower speed: the two beat, and the crest height changes along the
flume with the beat length 2π/(k₂ − 2k), k₂ the free wavenumber at 2ω. The paddle motion
that cancels the free wave adds

    X₂(t) = r(t)² A₂ sin 2ωt,   A₂ = H²/(32 d) · (3 cosh kd / sinh³ kd − 2/m₁),

m₁ = H/S the Biesel ratio, and the target elevation at the face adds the bound harmonic of
Stokes' second-order wave, a₂ cos 2ωt with a₂ = (H² k/16) cosh kd (2 + cosh 2kd)/sinh³ kd.
The ramp enters squared, as an amplitude squared does. (With ``stroke`` given, H is the
stroke's first-order wave m₁ S.) Where it matters: the bound harmonic is about U/105 of
the first one in shallow water (U = H L²/d³, the Ursell number), so the default order is 2
where U exceeds `SECOND_ORDER_URSELL` = 5 (a bound harmonic of 5 % and more), 1 below.
Beyond U ≈ 26 Stokes' second-order theory itself no longer holds (`STOKES_URSELL_LIMIT`),
and near it the correction removes only part of the free harmonic (about half for the
paper's wave, U = 21).

The free second harmonic is linear in X₂ (the paddle's own transfer at 2ω), so the motion
that cancels it can be measured where the theory falls short: with F₁ the free wave of the
first-order motion and ΔF what Madsen's A₂ adds to it (complex amplitudes, the two
runs' least-squares split over gauges along the flume), A₂ times −F₁/ΔF cancels it (a
real factor, where its phase is small). For the paper's wave at dx = 0.01 m that factor
is about 2 (``second_order_gain``, a scene key; docs/validation.md, the beat): twice
Madsen's A₂ removes nearly all of the free wave there.

The mean level (``order`` 2 and stream function). A paddle with no mean velocity sends
the wave's mass transport M out as a long wave, ζ_M = −M/√(g d) (`mass_transport_level`,
Fenton's M; −4.91 mm for the paper's wave), which an absorber whose target has no mean
answers by creeping forward: +28 mm of the paddle by the third period, 1.6 mm of the
designs' flume level, before anything overtops. The absorber's target holds it, ramped in
squared, times ``mass_transport_gain`` (a scene key, 0 without it: none; an order-1
paddle, whose target is linear, has none whatever the key). At the face of the
designs' paddle the long wave is 65 % of ζ_M (−3.2 mm at dx = 0.02 and 0.01 m, `python -m
tests.validation.face_level sloping 4`; 0.3–1.1 m out −4.2 ± 0.6 mm), so the
design files give 0.65.

Stream function (``order`` "stream_function", opt-in; Zhang & Schäffer 2007). Beyond
Stokes' second order the bound harmonics are those of the fully nonlinear wave: the
paddle moves as the water column under Fenton's wave in Goring's flux method, its first
harmonic scaled to Biesel's full dispersion (`stream_function_motion`), and the
absorber's target is Fenton's surface at the moving face.

Return flow (`offset`): the paddle's mean position can be moved by an inflow velocity
(m/s) on top of its motion, forward as the flume is given back the water that has
overtopped and back while the pump gives back its lead (`isph.recirculation`);
`step_back` moves it back by a spacing when a column of returned water is put in front
of it.
"""

import math
from functools import lru_cache

import numpy as np
from numba import njit


def wavenumber(period, depth, g=9.81):
    """k (1/m) of the linear dispersion relation ω² = g k tanh(k d) (Newton)."""
    omega = 2.0 * math.pi / period
    k = omega * omega / g / math.sqrt(math.tanh(omega * omega * depth / g))  # Eckart
    for _ in range(50):
        f = g * k * math.tanh(k * depth) - omega * omega
        th = math.tanh(k * depth)
        df = g * th + g * k * depth * (1.0 - th * th)  # sech² without cosh's overflow
        step = f / df
        k -= step
        if abs(step) < 1e-14 * k:
            break
    return k


def biesel_ratio(period, depth, g=9.81):
    """H/S of a piston wavemaker (dimensionless)."""
    kd = wavenumber(period, depth, g) * depth
    if kd > 20.0:  # deep water: the limit 2 within 1e-15 (cosh would overflow further on)
        return 2.0
    return 2.0 * (math.cosh(2 * kd) - 1.0) / (math.sinh(2 * kd) + 2 * kd)


# default order: 2 where the Ursell number H L²/d³ (L of linear theory) exceeds this
SECOND_ORDER_URSELL = 5.0
# beyond this Ursell number Stokes' second-order theory no longer describes the wave
STOKES_URSELL_LIMIT = 26.0


def ursell_number(height, period, depth, g=9.81):
    """H L² / d³ with L from linear theory."""
    length = 2.0 * math.pi / wavenumber(period, depth, g)
    return height * length ** 2 / depth ** 3


def default_order(height, period, depth, g=9.81):
    """The paddle's order when the scene gives none: 2 above `SECOND_ORDER_URSELL`."""
    return 2 if ursell_number(height, period, depth, g) > SECOND_ORDER_URSELL else 1


def second_order_stroke(height, period, depth, g=9.81):
    """A₂ (m), the amplitude of the second-order paddle motion A₂ sin 2ωt (Madsen 1971) for
    a first-order wave of height H (m)."""
    kd = wavenumber(period, depth, g) * depth
    # 3 cosh kd / sinh³ kd = 3 / (sinh² kd · tanh kd), negligible in deep water
    local = 0.0 if kd > 20.0 else 3.0 / (math.sinh(kd) ** 2 * math.tanh(kd))
    return height * height / (32.0 * depth) * (local - 2.0 / biesel_ratio(period, depth, g))


def bound_second_harmonic(height, period, depth, g=9.81):
    """a₂ (m), the amplitude of the bound second harmonic of Stokes' second-order wave of
    height H (m): η = (H/2) cos θ + a₂ cos 2θ."""
    k = wavenumber(period, depth, g)
    kd = k * depth
    if kd > 20.0:
        return height * height * k / 8.0  # deep water: (H²k/16)·2 in the limit
    return (height * height * k / 16.0 * math.cosh(kd) * (2.0 + math.cosh(2 * kd))
            / math.sinh(kd) ** 3)


@lru_cache(maxsize=16)
def mass_transport_level(height, period, depth, g=9.81):
    """ζ_M = −M/√(g d) (m): the long wave by which a paddle with no mean velocity sends out
    the mass transport M (m²/s) of the wave of height H (m) and period T (s) in depth d (m)
    it generates, the mean level at its face under that wave (SPEC §2's long-wave speed).
    M = c d − Q of Fenton's stream-function wave at zero Eulerian mean current (raschii;
    Q its volume flux in the frame of the wave, c = ω/k its speed), E/(ρc) = g k H²/(8ω) of
    linear theory where Fenton's wave has no solution. −4.91 mm for the paper's wave (M =
    0.00814 m²/s; −5.46 mm in linear theory)."""
    from raschii import FentonWave, RaschiiError

    try:
        wave = FentonWave(height=float(height), depth=float(depth), period=float(period),
                          N=20, g=float(g))
        transport = wave.c * depth - float(wave.data["Q"])
    except (RaschiiError, ValueError, ArithmeticError):
        omega = 2.0 * math.pi / period
        transport = g * wavenumber(period, depth, g) * height ** 2 / (8.0 * omega)
    return -transport / math.sqrt(g * depth)


@njit(cache=True)
def _profile_at(profile, theta):
    """The periodic profile (samples over [0, 2π)) at phase theta, interpolated linearly."""
    n = profile.shape[0]
    u = (theta / (2.0 * math.pi)) % 1.0 * n
    i = int(u)
    f = u - i
    return profile[i % n] * (1.0 - f) + profile[(i + 1) % n] * f


@njit(cache=True)
def _goring_period(profile, k, omega, c, depth, x0, mean_u, dt, samples):
    """X(t) − x0 (m) at samples + 1 steps of dt over one period, RK4, of
    dX/dt = c η/(d + η) − Ū with η = profile(kX − ωt)."""
    x = np.empty(samples + 1)
    x[0] = x0
    r = np.empty(4)  # the four stages' rates
    for i in range(samples):
        t = i * dt
        xs = x[i]
        for j in range(4):
            tt = t + (0.0, 0.5, 0.5, 1.0)[j] * dt
            xx = xs + (0.0, 0.5, 0.5, 1.0)[j] * dt * (r[j - 1] if j else 0.0)
            e = _profile_at(profile, k * xx - omega * tt)
            r[j] = c * e / (depth + e) - mean_u
        x[i + 1] = xs + dt / 6.0 * (r[0] + 2.0 * r[1] + 2.0 * r[2] + r[3])
    return x


# the ``order`` of the stream-function paddle (`stream_function_motion`)
STREAM_FUNCTION = "stream_function"
# harmonics of the stream-function paddle's motion and face elevation that are kept
STREAM_FUNCTION_HARMONICS = 12


@lru_cache(maxsize=16)
def stream_function_motion(height, period, depth, g=9.81, samples=2048):
    """The stream-function paddle's periodic motion (Zhang & Schäffer 2007's approximate
    stream-function wavemaker theory) for the wave of height H (m) and period T (s) in
    depth d (m): ``(x_harmonics, eta_harmonics, eta_mean)``, complex amplitudes c_n (m),
    n = 1 … `STREAM_FUNCTION_HARMONICS`, of X(t) − x0 = Re Σ c_n e^{inωt} and of the
    elevation at the face η₀(t) = e_0 + Re Σ e_n e^{inωt}, and its mean e_0 (m).

    The wave is Fenton's stream-function solution η_F(kx − ωt) (``raschii``, k and c = ω/k
    its own), and the paddle moves as the fluid column in front of it in Goring's
    nonlinear shallow-water wavemaker theory, with the flux of a steady wave:

        dX/dt = c η₀ / (d + η₀) − Ū,   η₀ = η_F(k (X − x0) − ωt),

    Ū the mean (the paddle has no mean velocity). Its first harmonic is then scaled by
    the ratio k₁d / m₁ of the shallow-water and Biesel transfer functions (k₁ of linear
    theory at ω), so that the first harmonic has full dispersion (ASFWMT); the higher
    harmonics, bound to the wave, are those of the nonlinear shallow-water motion. The
    face's elevation is Fenton's surface at the face as it then moves, η_F(k(X − x0) − ωt),
    the target of the absorbing paddle's correction; its mean e_0 is not zero (the face
    moves with the crests and against the troughs and so stays longer under the crest:
    +4.5 mm for the paper's wave)."""
    from raschii import FentonWave

    wave = FentonWave(height=float(height), depth=float(depth), period=float(period),
                      N=20, g=float(g))
    omega = 2.0 * math.pi / period
    k = wave.k
    c = omega / k
    phase = np.linspace(0.0, 2.0 * math.pi, 4096, endpoint=False)
    profile = wave.surface_elevation(phase / k) - depth

    dt = period / samples
    t = np.arange(samples) * dt
    mean_u = 0.0
    x0 = 0.0
    for _ in range(100):  # the periodic orbit: its start and the mean velocity
        x = _goring_period(profile, k, omega, c, depth, x0, mean_u, dt, samples)
        gap = x[-1] - x[0]
        mean_u += gap / period
        shift = x[:-1].mean()
        x0 -= shift
        if abs(gap) < 1e-14 and abs(shift) < 1e-14:
            break
    n = np.arange(1, STREAM_FUNCTION_HARMONICS + 1)
    basis = np.exp(-1j * np.outer(n, omega * t))
    x_h = 2.0 * (basis @ x[:-1]) / samples
    x_h[0] *= wavenumber(period, depth, g) * depth / biesel_ratio(period, depth, g)
    # the face moves as the paddle will: the elevation there, at the scaled motion
    x = (x_h @ np.conj(basis)).real
    face = np.interp(np.mod(k * x - omega * t, 2.0 * math.pi), phase, profile,
                     period=2.0 * math.pi)
    return x_h, 2.0 * (basis @ face) / samples, float(face.mean())


class Paddle:
    """The motion of a piston paddle. Times in s, lengths in m.

    ``x0``: rest position of the paddle face; ``height`` H and ``period`` T of the target
    wave in ``depth`` d; ``stroke`` S (full stroke) from Biesel unless given; ``order`` 1
    (Biesel) or 2 (Madsen's second-order motion on top); ``second_order_gain``: a factor
    on Madsen's A₂ (order 2 only; 1 is the theory's, a larger one a measured calibration,
    see the module's docstring); ``mass_transport_gain``: a factor on the mass
    transport's long wave in the absorber's target (`mass_transport_level`; order above
    1; 0, the default, none; 1 the theory's; the designs' 0.65 measured at the face).
    """

    def __init__(self, x0, height, period, depth, stroke=None, ramp_periods=2.0,
                 absorbing=False, g=9.81, drift_periods=4.0, order=1, second_order_gain=1.0,
                 mass_transport_gain=0.0):
        self.x0 = float(x0)
        self.height = float(height)
        self.period = float(period)
        self.depth = float(depth)
        self.g = abs(float(g))
        self.omega = 2.0 * math.pi / self.period
        self.k = wavenumber(self.period, self.depth, self.g)
        self.stroke = float(stroke) if stroke else self.height / biesel_ratio(
            self.period, self.depth, self.g)
        self.ramp = float(ramp_periods) * self.period
        self.absorbing = bool(absorbing)
        self.drift_time = drift_periods * self.period
        # U/η of the generated wave in linear theory: ω / (H/S); √(g/d) in shallow water
        self.gain = self.omega / biesel_ratio(self.period, self.depth, self.g)
        if order not in (1, 2, STREAM_FUNCTION):
            raise ValueError(f"paddle.order: {order} is not 1, 2 or {STREAM_FUNCTION}")
        self.order = order if order == STREAM_FUNCTION else int(order)
        first = self.stroke * biesel_ratio(self.period, self.depth, self.g)
        self.x_harmonics = self.eta_harmonics = None
        if self.order == STREAM_FUNCTION:
            self.x_harmonics, self.eta_harmonics, self.eta_mean = stream_function_motion(
                first, self.period, self.depth, self.g)
        if self.order == 2:
            self.stroke2 = second_order_gain * second_order_stroke(first, self.period,
                                                                   self.depth, self.g)
            self.bound2 = bound_second_harmonic(first, self.period, self.depth, self.g)
        else:
            self.stroke2 = self.bound2 = 0.0
        # the mean level at the face under the generated wave, second order in H: the long
        # wave of its mass transport (absent from linear theory; where the scene asks)
        self.mean_level = (mass_transport_gain * mass_transport_level(
            first, self.period, self.depth, self.g)
            if self.order != 1 and mass_transport_gain > 0.0 else 0.0)
        # state: its own position and velocity, and the forward offset of the return flow
        self.x = self.x0
        self.u = 0.0
        self.offset = 0.0

    # --- the prescribed motion ---
    def _r(self, t):
        if self.ramp <= 0.0 or t >= self.ramp:
            return 1.0, 0.0
        if t <= 0.0:
            return 0.0, 0.0
        a = math.pi / self.ramp
        return 0.5 * (1.0 - math.cos(a * t)), 0.5 * a * math.sin(a * t)

    def _harmonics(self, t, amplitudes):
        """Re Σ r(t)ⁿ c_n e^{inωt} and its time derivative, for the ramp r: the n-th
        harmonic enters with the ramp to the n-th power, as an amplitude to the n-th."""
        r, dr = self._r(t)
        value = rate = 0.0
        for n, c in enumerate(amplitudes, start=1):
            e = c * complex(math.cos(n * self.omega * t), math.sin(n * self.omega * t))
            rn = r ** n
            value += rn * e.real
            rate += n * r ** (n - 1) * dr * e.real - rn * n * self.omega * e.imag
        return value, rate

    def target_velocity(self, t):
        """U_target(t), m/s."""
        if self.x_harmonics is not None:
            return self._harmonics(t, self.x_harmonics)[1]
        r, dr = self._r(t)
        u = r * 0.5 * self.stroke * self.omega * math.cos(self.omega * t)
        if self.stroke2:
            w2 = 2.0 * self.omega * t
            u += self.stroke2 * (2.0 * r * dr * math.sin(w2)
                                 + 2.0 * self.omega * r * r * math.cos(w2))
        return u

    def target_position(self, t):
        """X(t) = x0 + ∫₀ᵗ U_target dt', in closed form, m (the return flow's offset is
        not part of it)."""
        if self.x_harmonics is not None:
            return self.x0 + self._harmonics(t, self.x_harmonics)[0]
        x = self._first_order_position(t)
        if self.stroke2:
            r, _ = self._r(t)
            x += self.stroke2 * r * r * math.sin(2.0 * self.omega * t)
        return x

    def _first_order_position(self, t):
        amp = 0.5 * self.stroke
        w = self.omega
        if self.ramp <= 0.0:
            return self.x0 + amp * math.sin(w * t)
        a = math.pi / self.ramp

        def ramped(t):  # ∫₀ᵗ ½(1 − cos a s) ω cos ω s ds, closed form
            s = 0.5 * math.sin(w * t)
            if abs(w - a) > 1e-12:
                s -= 0.25 * w * (math.sin((w - a) * t) / (w - a) + math.sin((w + a) * t) / (w + a))
            else:
                s -= 0.25 * w * (t + math.sin(2 * w * t) / (2 * w))
            return s

        if t <= self.ramp:
            return self.x0 + amp * ramped(t)
        return self.x0 + amp * (ramped(self.ramp) + math.sin(w * t) - math.sin(w * self.ramp))

    def target_eta(self, t):
        """η₀(t) at the paddle face that the target motion generates, m (with the bound
        second harmonic for a second-order paddle, with all of the stream-function wave's
        harmonics for that paddle, and for either the mass transport's long wave,
        `mean_level`, ramped in squared)."""
        r, _ = self._r(t)
        mean = r * r * self.mean_level  # second order, ramped in squared
        if self.eta_harmonics is not None:
            return r * r * self.eta_mean + mean + self._harmonics(t, self.eta_harmonics)[0]
        eta = r * 0.5 * self.height * math.cos(self.omega * t) + mean
        if self.bound2:
            eta += r * r * self.bound2 * math.cos(2.0 * self.omega * t)
        return eta

    # --- one step of the paddle ---
    def advance(self, t, dt, eta_measured=None, inflow_velocity=0.0):
        """Move the paddle from t to t + dt. Returns (displacement, U(t+dt), a) in m, m/s,
        m/s²: exact for the prescribed motion; for the absorbing paddle the corrected
        velocity, integrated with the trapezoidal rule. ``inflow_velocity`` (m/s) moves
        the paddle's mean position forward on top of that (the return flow)."""
        self.offset += inflow_velocity * dt
        if not self.absorbing or eta_measured is None or not np.isfinite(eta_measured):
            x_new = self.target_position(t + dt) + self.offset
            u_new = self.target_velocity(t + dt) + inflow_velocity
            disp = x_new - self.x
            a = (u_new - self.u) / dt
        else:
            correction = self.gain * (eta_measured - self.target_eta(t + dt))
            spring = (self.x - self.target_position(t + dt) - self.offset) / self.drift_time
            u_new = self.target_velocity(t + dt) - correction - spring + inflow_velocity
            disp = 0.5 * (self.u + u_new) * dt
            a = (u_new - self.u) / dt
            x_new = self.x + disp
        self.x = x_new
        self.u = u_new
        return disp, u_new, a

    def step_back(self, distance):
        """Move the paddle back by ``distance`` (m) at once, offset included (a column of
        returned water takes its place)."""
        self.offset -= distance
        self.x -= distance
