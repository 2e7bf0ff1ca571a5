"""Piston wave paddle: wavemaker theory (Biesel; Madsen's second order), motion and active
absorption.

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
Beyond U ≈ 26 Stokes' second-order theory itself no longer holds (`STOKES_URSELL_LIMIT`):
the correction still removes most of the free harmonic there, but not all of it.

Return flow (`offset`): the paddle's mean position can be moved forward by an inflow
velocity (m/s) on top of its motion, which is how the flume is given back the water that
has overtopped (`isph.recirculation`); `step_back` moves it back by a spacing when a
column of returned water is put in front of it.
"""

import math

import numpy as np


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


class Paddle:
    """The motion of a piston paddle. Times in s, lengths in m.

    ``x0``: rest position of the paddle face; ``height`` H and ``period`` T of the target
    wave in ``depth`` d; ``stroke`` S (full stroke) from Biesel unless given; ``order`` 1
    (Biesel) or 2 (Madsen's second-order motion on top).
    """

    def __init__(self, x0, height, period, depth, stroke=None, ramp_periods=2.0,
                 absorbing=False, g=9.81, drift_periods=4.0, order=1):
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
        if order not in (1, 2):
            raise ValueError(f"paddle.order: {order} is not 1 or 2")
        self.order = int(order)
        first = self.stroke * biesel_ratio(self.period, self.depth, self.g)
        if self.order == 2:
            self.stroke2 = second_order_stroke(first, self.period, self.depth, self.g)
            self.bound2 = bound_second_harmonic(first, self.period, self.depth, self.g)
        else:
            self.stroke2 = self.bound2 = 0.0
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

    def target_velocity(self, t):
        """U_target(t), m/s."""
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
        second harmonic for a second-order paddle)."""
        r, _ = self._r(t)
        eta = r * 0.5 * self.height * math.cos(self.omega * t)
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
