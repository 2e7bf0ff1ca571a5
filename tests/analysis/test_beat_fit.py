"""The beat's variation along the flume that `tests.validation.paddle_beat.beat_fit` reads
from seven gauges: on records whose height along the flume is known (a beat of ±5 % over
a loss of 2 % a metre), it gives the beat's peak-to-peak 0.10 and takes the loss out."""

import math

import numpy as np
import pytest

from tests.validation.paddle_beat import T, beat_fit

LENGTH = 2.36  # m, the paper wave's beat length
XS = np.linspace(1.0, 1.0 + LENGTH, 7)
t = np.arange(0.0, 5 * T, T / 280)  # five periods, 280 samples a period


def records(height, rng=None, noise=0.0):
    """η (m) at the gauges XS: a sine of crest-to-trough height(x), plus white noise."""
    eta = 0.5 * height(XS)[:, None] * np.cos(2.0 * math.pi * t / T)[None, :]
    if rng is not None:
        eta = eta + noise * rng.standard_normal(eta.shape)
    return eta


def test_a_known_beat_over_a_loss_along_the_flume():
    beat = lambda x: 0.1 * (1.0 - 0.02 * x) * (1.0 + 0.05 * np.cos(2 * math.pi * x / LENGTH))
    value, low, high, n = beat_fit(t, records(beat), XS, LENGTH)
    assert n == 5
    # the fit's line is the loss to first order: the beat's ±5 % on a height that falls
    # 5 % over the span, read to the product's second-order remainder
    assert value == pytest.approx(0.10, abs=2e-3)
    assert low == pytest.approx(value, abs=1e-9) and high == pytest.approx(value, abs=1e-9)
    loss_only = lambda x: 0.1 * (1.0 - 0.02 * x)
    assert beat_fit(t, records(loss_only), XS, LENGTH)[0] < 1e-9


def test_the_interval_holds_the_beat_under_the_gauges_noise():
    # 2 mm of noise on every sample (the particles' noise at a gauge): the periods
    # resampled give an interval that is not empty and holds the true 0.10
    beat = lambda x: 0.1 * (1.0 + 0.05 * np.cos(2 * math.pi * x / LENGTH))
    value, low, high, _ = beat_fit(t, records(beat, np.random.default_rng(7), 0.002),
                                   XS, LENGTH)
    assert low < value < high
    assert low <= 0.10 <= high
    with pytest.raises(ValueError, match="five or more"):
        beat_fit(t, records(beat)[:4], XS[:4], LENGTH)
