"""The 95 % intervals of overtopping volumes and increases (isph.analysis.uncertainty):
their coverage on synthetic per-wave records whose true values are known, their pairing,
and the summary's interval columns over several repeats.

The synthetic records model what a flume gives: every wave k of repeat r has an incident
factor a (lognormal, σ = 0.2, mean 1) shared by the designs, since they see the same wave,
times a design's own factor (lognormal, σ = 0.15, mean 1). The true mean per-wave volumes
are then exactly 7.0e-3 m² (baseline) and 8.5e-3 m² (design), the true increase
100 (8.5/7.0 − 1) = 21.43 %."""

import math

import numpy as np
import pytest

from isph.analysis import overtopping as ot
from isph.analysis import uncertainty as unc

from .test_overtopping import T, gauges_dataset, ramps, times

BASE, DESIGN = 7.0e-3, 8.5e-3
TRUE_INCREASE = 100.0 * (DESIGN / BASE - 1.0)


def lognormal(rng, sigma, n):
    """Lognormal factors of mean exactly 1."""
    return rng.lognormal(-0.5 * sigma * sigma, sigma, n)


def synthetic(rng, n):
    """(design, baseline) per-wave volumes (m²) of ``n`` paired (repeat, wave) units."""
    a = lognormal(rng, 0.2, n)
    return DESIGN * a * lognormal(rng, 0.15, n), BASE * a * lognormal(rng, 0.15, n)


@pytest.mark.parametrize("n_units", [5, 15])
def test_the_interval_covers_the_true_increase_in_about_95_of_400_draws(n_units):
    # 5 units: one run of the paper preset (five waves); 15: three repeats of it
    rng = np.random.default_rng(2026)
    hits_increase = hits_volume = 0
    for draw in range(400):
        v, b = synthetic(rng, n_units)
        low, high = unc.increase_interval(v, b, n_resamples=2000, seed=draw)
        hits_increase += low <= TRUE_INCREASE <= high
        low, high = unc.volume_interval(b, 5, n_resamples=2000, seed=draw)
        hits_volume += low <= 5 * BASE <= high
    assert 0.90 <= hits_increase / 400 <= 0.99
    assert 0.90 <= hits_volume / 400 <= 0.99


def test_pairing_removes_the_shared_incident_wave_from_the_interval():
    # the same units resampled unpaired (the design's waves shuffled against the
    # baseline's) give a wider interval: the incident factor no longer cancels
    rng = np.random.default_rng(7)
    v, b = synthetic(rng, 15)
    paired = unc.increase_interval(v, b, seed=1)
    unpaired = unc.increase_interval(rng.permutation(v), b, seed=1)
    assert paired[1] - paired[0] < 0.8 * (unpaired[1] - unpaired[0])
    assert paired[0] < unc.increase(v, b) < paired[1]


def test_expanded_level_widens_small_samples_and_tends_to_the_nominal():
    assert unc.expanded_level(0.95, 5) == pytest.approx(0.9981, abs=1e-4)
    assert unc.expanded_level(0.95, 15) == pytest.approx(0.9736, abs=1e-4)
    assert unc.expanded_level(0.95, 10000) == pytest.approx(0.95, abs=1e-3)


def test_undefined_intervals_are_nan():
    assert all(math.isnan(x) for x in unc.increase_interval([1.0, 2.0], [0.0, 0.0]))
    assert all(math.isnan(x) for x in unc.volume_interval([1.0], 1))  # one unit
    # no spread: every resample gives the same value, the interval is that value
    assert unc.volume_interval([2e-3] * 6, 6) == pytest.approx((1.2e-2, 1.2e-2), rel=1e-12)
    assert unc.inside(55.0, math.nan, 60.0) is None
    assert unc.inside(55.0, 16.0, 60.0) is True and unc.inside(55.0, 16.0, 40.0) is False
    assert unc.increase([3.0, 3.0], [2.0, 2.0]) == pytest.approx(50.0)
    with pytest.raises(ValueError, match="paired"):
        unc.increase_interval([1.0, 2.0], [1.0, 2.0, 3.0])


def test_a_baseline_with_dry_waves_leaves_the_interval_open_above():
    # two of five baseline waves overtop nothing: some resamples have no baseline volume
    v = np.array([2.0, 3.0, 2.5, 1.0, 1.5]) * 1e-3
    b = np.array([1.0, 0.0, 0.0, 0.5, 1.5]) * 1e-3
    low, high = unc.increase_interval(v, b)
    assert high == math.inf and math.isfinite(low) and low < unc.increase(v, b)


def test_the_interval_is_reproducible():
    v, b = synthetic(np.random.default_rng(3), 10)
    assert unc.increase_interval(v, b) == unc.increase_interval(v, b)


def test_resampling_unit_indices_is_resampling_the_units():
    # the same draws: an interval over indices into the units, gathered by the statistic,
    # is the volume's interval to the last bit, and two records indexed together are
    # resampled as pairs (their difference has no spread, the interval is its value)
    v, b = synthetic(np.random.default_rng(11), 9)
    assert unc.unit_interval(9, lambda i: 5 * v[i].mean(axis=-1)) == \
        unc.volume_interval(v, 5)
    shifted = v + 1e-3
    low, high = unc.unit_interval(9, lambda i: (shifted[i] - v[i]).mean(axis=-1))
    assert low == pytest.approx(1e-3, rel=1e-9) and high == pytest.approx(1e-3, rel=1e-9)
    assert all(math.isnan(x) for x in unc.unit_interval(1, lambda i: v[i].mean(axis=-1)))


def repeat_records(rng, volumes_base, volumes_design):
    """One repeat's gauge dataset: two designs overtopping once per period from 5.205 s
    with the given per-event volumes (m²)."""
    t = times()
    return gauges_dataset({"porous": (t, ramps(t, 5.205, volumes_base)),
                           "vertical": (t, ramps(t, 5.205, volumes_design))})


def test_summary_over_repeats_pools_their_waves():
    rng = np.random.default_rng(11)
    runs, pooled_v, pooled_b = [], [], []
    for _ in range(3):
        v, b = synthetic(rng, 7)
        runs.append(repeat_records(rng, b, v))
        pooled_v.append(v[:6])  # six whole periods fit in the window (4.41–12.81 s)
        pooled_b.append(b[:6])
    summary, waves, window = ot.analyse(runs, T, "porous")
    assert window.n_waves == 6
    rows = summary.set_index("design")
    assert (rows["n_repeats"] == 3).all()
    assert list(waves.columns) == list(ot.PER_WAVE_COLUMNS)
    assert len(waves) == 2 * 3 * 6 and set(waves["repeat"]) == {0, 1, 2}
    np.testing.assert_allclose(
        waves[waves.design == "vertical"]["volume_m2"], np.ravel(pooled_v), rtol=1e-9)
    # the volume is the mean over repeats of each repeat's window volume
    assert rows.loc["porous", "overtopping_volume_m2"] == pytest.approx(
        np.mean([np.sum(b) for b in pooled_b]), rel=1e-9)
    assert rows.loc["vertical", "increase_pct"] == pytest.approx(
        unc.increase(np.ravel(pooled_v), np.ravel(pooled_b)), rel=1e-9)
    low, high = rows.loc["vertical", ["increase_ci_low_pct", "increase_ci_high_pct"]]
    assert low < rows.loc["vertical", "increase_pct"] < high
    low, high = rows.loc["porous", ["volume_ci_low_m2", "volume_ci_high_m2"]]
    assert low < rows.loc["porous", "overtopping_volume_m2"] < high
    table = ot.summary_table(summary, "porous", references={"vertical": {"paper": 55,
                                                                         "liu": 45}})
    r = table.set_index("design").loc["vertical"]
    assert r["paper_inside_ci"] == (low_high_contains(r, 55.0))
    md = ot.to_markdown(table, window, "porous")
    text = ot.format_interval(r["increase_pct"], r["increase_ci_low_pct"],
                              r["increase_ci_high_pct"], "pct")
    assert f"| {text} |" in md and "3 repeat(s) × 6" in md


def low_high_contains(row, value):
    return row["increase_ci_low_pct"] <= value <= row["increase_ci_high_pct"]


def test_an_increase_prints_with_its_interval():
    assert ot.format_interval(25.2, 16.4, 39.6, "pct") == "+25 % [+16, +40]"
    assert ot.format_interval(-3.0, -12.0, 4.0, "pct") == "-3 % [-12, +4]"
    assert ot.format_interval(0.0348, 0.0301, 0.0395, "sci") == "0.0348 [0.0301, 0.0395]"
    assert ot.format_interval(25.2, math.nan, math.nan, "pct") == "+25 %"


def test_repeats_with_different_designs_are_refused():
    t = times()
    a = gauges_dataset({"porous": (t, ramps(t, 5.2, [1e-3] * 7))})
    b = gauges_dataset({"vertical": (t, ramps(t, 5.2, [1e-3] * 7))})
    with pytest.raises(ValueError, match="repeat 1"):
        ot.analyse([a, b], T, "porous")
