"""Incident and reflected regular waves from gauges at several positions (Goda & Suzuki
1976 for two gauges; least squares over N, after Mansard & Funke 1980).

At the wave frequency ω the record of gauge j at x_j is the sum of a wave travelling
landward (+x) and one travelling seaward:

    η_j(t) = Re[(a_I e^{−i k x_j} + a_R e^{+i k x_j}) e^{iωt}],

k from the linear dispersion relation. The complex amplitude of each gauge at ω over a
window of whole periods gives the two unknowns by least squares; |a_I|, |a_R| are the
amplitudes (m, half the heights) and K_r = |a_R| / |a_I| the reflection coefficient.
Gauges half a wavelength apart (or a multiple) cannot separate the two waves.
"""

import numpy as np

from ..paddle import wavenumber as linear_wavenumber


def complex_amplitude(t, eta, period):
    """Complex amplitude (m) of η(t) at ω = 2π/T over the whole periods in the record
    (t uniformly spaced, s); η has time as its last axis."""
    t = np.asarray(t, float)
    eta = np.asarray(eta, float)
    dt = t[1] - t[0]
    n = int(round(np.floor((t[-1] - t[0] + dt) / period + 1e-9) * period / dt))
    if n < 2:
        raise ValueError("the record is shorter than one wave period")
    tt, ee = t[:n], eta[..., :n]
    omega = 2 * np.pi / period
    ee = ee - ee.mean(axis=-1, keepdims=True)
    return 2.0 / n * (ee * np.exp(-1j * omega * tt)).sum(axis=-1)


def separate(t, eta, x, period, depth, g=9.81, wavenumber=None):
    """(a_I, a_R, K_r): the incident and reflected amplitudes (m) and their ratio from the
    records eta[j, :] of gauges at x[j] (m) over whole periods of the window t (s). The
    first harmonic travels with ``wavenumber`` (1/m; linear theory's for the period and
    depth if not given, Fenton's for a nonlinear wave)."""
    x = np.asarray(x, float)
    if x.size < 2:
        raise ValueError("at least two gauges are needed")
    k = linear_wavenumber(period, depth, g) if wavenumber is None else float(wavenumber)
    spacing = np.abs(np.diff(np.sort(x)))
    if np.all(np.abs(np.sin(k * spacing)) < 0.1):
        raise ValueError("gauges about half a wavelength apart cannot separate the waves")
    A = complex_amplitude(t, eta, period)
    M = np.column_stack([np.exp(-1j * k * x), np.exp(1j * k * x)])
    (ai, ar), *_ = np.linalg.lstsq(M, A, rcond=None)
    return abs(ai), abs(ar), abs(ar) / abs(ai)
