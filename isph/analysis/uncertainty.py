"""Confidence intervals of overtopping volumes and of the increase of one design over
another, by bootstrap over the per-wave volumes of all repeats (``scipy.stats.bootstrap``,
percentile intervals expanded for small samples).

The unit of resampling is one wave of one repeat: a design's mean window volume is
N_waves × the mean per-wave volume over all (repeat, wave) units, and the increase of a
design over the baseline is 100 (ΣV / ΣV_baseline − 1) % over the same units. The ratio is
paired: a unit is resampled with both designs' volumes, since the wave with the same index
in the same repeat is the same incident wave in every design (the designs share the
paddle, the flume and the repeat's lattice perturbation), and what it does to one design
it does to the other. The units are treated as independent: waves within one run are
assumed not to be correlated, which docs/validation.md checks against the spread of
repeats.

With the few units a run gives (five waves per repeat in the paper preset) the plain
percentile and BCa intervals are too narrow: on lognormal per-wave volumes the plain
percentile's nominal 95 % covers the true increase only 83 % of the time with 5 units and
91 % with 15 (the records of tests/analysis/test_uncertainty.py). The percentile interval is therefore taken at the
expanded level of Hesterberg (2015, Am. Stat. 69(4), "What teachers should know about the
bootstrap", §5): the level whose normal quantile is √(n/(n−1)) t_{n−1} of the nominal one,
which widens the interval as Student's t does a mean's (nominal 95 %: 99.8 % with 5 units,
97.4 % with 15, 96.2 % with 30). The coverage is then 90–96 % from 5 to 30 units.

Every interval is reproducible: the resampling draws from a fixed seed.
"""

import math
import warnings

import numpy as np
from scipy import stats

CONFIDENCE = 0.95
N_RESAMPLES = 9999
SEED = 20120101  # the resampling's seed: the same table on every machine
UNBOUNDED = 1e12  # an increase (%) past any finite one; reported as inf


def expanded_level(confidence, n):
    """The percentile level (0–1) that gives the nominal ``confidence`` with ``n`` units
    (module docstring): 2 Φ(√(n/(n−1)) t_{n−1}((1 + confidence)/2)) − 1."""
    t = stats.t.ppf(0.5 * (1.0 + confidence), n - 1) * math.sqrt(n / (n - 1))
    return float(2.0 * stats.norm.cdf(t) - 1.0)


def _bootstrap(samples, statistic, paired, confidence, n_resamples, seed):
    """(low, high) of ``statistic`` over ``samples``: NaN where the interval is undefined
    (fewer than two units); the statistic itself, twice, where no sample has any spread
    beyond round-off (every resample gives the same value)."""
    n = len(samples[0])
    if n < 2:
        return math.nan, math.nan
    if all(np.ptp(s) <= 1e-12 * np.max(np.abs(s)) for s in samples):
        value = float(statistic(*samples))
        return value, value
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # scipy's notes on degenerate resamples
        res = stats.bootstrap(samples, statistic, paired=paired, vectorized=True,
                              confidence_level=expanded_level(confidence, n),
                              n_resamples=n_resamples, method="percentile",
                              random_state=np.random.default_rng(seed))
    low, high = res.confidence_interval
    return float(low), float(high)


def volume_interval(wave_volumes, n_waves, confidence=CONFIDENCE, n_resamples=N_RESAMPLES,
                    seed=SEED):
    """Interval (m², low and high) of a design's mean window volume, N_waves × the mean of
    ``wave_volumes`` (m², one per wave of each repeat)."""
    v = np.asarray(wave_volumes, dtype=float)

    def window_mean(sample, axis=-1):
        return n_waves * np.mean(sample, axis=axis)

    return _bootstrap((v,), window_mean, False, confidence, n_resamples, seed)


def unit_interval(n_units, statistic, confidence=CONFIDENCE, n_resamples=N_RESAMPLES,
                  seed=SEED):
    """Interval of any ``statistic`` of ``n_units`` units resampled with replacement, at
    the expanded level as the volumes' (module docstring): ``statistic(indices)`` takes
    an integer array of unit indices, shape (..., n_units), and gives one value for each
    row (shape (...)), so that it can gather several records' values of the same units
    (the same wave periods at several gauges, say) and resample them together."""
    units = np.arange(n_units, dtype=float)

    def of_indices(sample, axis=-1):
        return statistic(np.moveaxis(sample, axis, -1).astype(np.int64))

    return _bootstrap((units,), of_indices, False, confidence, n_resamples, seed)


def increase(volumes, baseline_volumes):
    """Increase (%) of ΣV over ΣV_baseline: 100 (ΣV / ΣV_baseline − 1); NaN where the
    baseline has no volume."""
    total = float(np.sum(baseline_volumes))
    if not total > 0:
        return math.nan
    return 100.0 * (float(np.sum(volumes)) / total - 1.0)


def increase_interval(wave_volumes, baseline_wave_volumes, confidence=CONFIDENCE,
                      n_resamples=N_RESAMPLES, seed=SEED):
    """Interval (%, low and high) of `increase`, resampling the (repeat, wave) units in
    pairs: ``wave_volumes[i]`` and ``baseline_wave_volumes[i]`` (m²) are the same wave of
    the same repeat. NaN where the baseline has no volume."""
    v = np.asarray(wave_volumes, dtype=float)
    b = np.asarray(baseline_wave_volumes, dtype=float)
    if v.shape != b.shape:
        raise ValueError(f"paired volumes differ in length: {v.shape} and {b.shape}")
    if not np.sum(b) > 0:
        return math.nan, math.nan

    def ratio(sample, base, axis=-1):
        total = np.sum(base, axis=axis)
        with np.errstate(divide="ignore", invalid="ignore"):
            r = 100.0 * (np.sum(sample, axis=axis) / total - 1.0)
        # a resample whose baseline waves have no volume at all: no finite increase,
        # counted as larger than any (UNBOUNDED), so that it widens the upper end
        return np.where(total > 0, r, UNBOUNDED)

    low, high = _bootstrap((v, b), ratio, True, confidence, n_resamples, seed)
    return low if low < UNBOUNDED else math.inf, high if high < UNBOUNDED else math.inf


def inside(value, low, high):
    """Whether ``value`` lies in [low, high]; None where either is undefined (NaN)."""
    if any(isinstance(x, float) and math.isnan(x) for x in (value, low, high)):
        return None
    return bool(low <= value <= high)
