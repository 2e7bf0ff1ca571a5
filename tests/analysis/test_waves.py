"""The nonlinear reference wave and what gauge records say about a wave, on records made
from known waves (`isph.analysis.waves`, `isph.analysis.wave_report`)."""

import math

import numpy as np
import pytest

from isph.analysis import wave_report, waves
from isph.analysis.overtopping import Window
from isph.scene import Scene

H, T, D = 0.105, 1.4, 0.28  # the paper's wave


def test_fenton_reference_of_the_papers_wave():
    """SPEC §6: L ≈ 2.205 m, crest ≈ +0.068 m, first harmonic ≈ 0.0955 m = 0.91 H; the
    crest-to-trough height is H; linear theory: L = 2.097 m, crest H/2, first harmonic H."""
    ref = waves.fenton(H, T, D)
    assert ref.length == pytest.approx(2.205, abs=1e-3)
    assert ref.crest == pytest.approx(0.068, abs=1e-3)
    assert ref.first_harmonic == pytest.approx(0.0955, abs=2e-4)
    assert ref.first_harmonic / H == pytest.approx(0.91, abs=0.005)
    assert ref.crest - ref.trough == pytest.approx(H, rel=1e-6)
    assert ref.ursell == pytest.approx(H * ref.length ** 2 / D ** 3)
    lin = waves.linear(H, T, D)
    assert lin.length == pytest.approx(2.097, abs=1e-3)
    assert lin.crest == pytest.approx(H / 2, rel=1e-6)
    assert lin.first_harmonic == pytest.approx(H, rel=1e-6)


def gauge(ref, x, t):
    """η(t) at x of a wave travelling landward with the reference's profile."""
    omega = 2 * math.pi / ref.period
    return ref.eta(ref.wavenumber * x - omega * t)


def test_record_statistics_recover_the_wave():
    ref = waves.fenton(H, T, D)
    t = np.arange(0.0, 5 * T, 0.005)
    stats = waves.record_statistics(t, gauge(ref, 0.3, t) + 0.28, T, still_water_level=0.28)
    assert stats["crest"] == pytest.approx(ref.crest, abs=2e-4)
    assert stats["trough"] == pytest.approx(ref.trough, abs=2e-4)
    assert stats["height"] == pytest.approx(H, abs=3e-4)
    assert stats["first_harmonic"] == pytest.approx(ref.first_harmonic, rel=1e-3)
    assert stats["mean_level"] == pytest.approx(0.0, abs=1e-4)
    assert len(stats["heights"]) == 5
    assert stats["mean_period_height"] == pytest.approx(H, abs=3e-4)


def test_the_mean_periods_height_averages_out_a_gauges_noise():
    """Fenton's wave read with independent noise of σ = 4 mm on every sample (a gauge
    among particles, 200 samples a period): the single periods' crest-to-trough heights
    take the noise's extremes and read high by more than 3 σ; the mean period's, its
    samples averaged over the 8 periods (σ/√8), errs by less than half as much (a
    quarter to two fifths of it over the first five seeds)."""
    ref = waves.fenton(H, T, D)
    t = np.arange(0.0, 8 * T, T / 200)
    noise = np.random.default_rng(1).normal(0.0, 0.004, t.size)
    stats = waves.record_statistics(t, gauge(ref, 0.3, t) + noise, T)
    single, mean_period = stats["height"] - H, stats["mean_period_height"] - H
    assert single > 0.012, single
    assert abs(mean_period) < 0.5 * single, (mean_period, single)


def test_second_harmonic_split_recovers_a_bound_and_a_free_harmonic():
    """Records made of a first harmonic, a bound second harmonic (2k) of 12 mm and a free
    one (k₂, 4 mm, another phase) at seven gauges over one beat length, plus 1 mm of
    a third harmonic: both amplitudes and phases come back to 1e-12 m; with no free wave,
    |F| is zero to round-off; with 1 mm of scatter added at 2ω, |F| is within four of its
    standard errors, which are of the scatter's size over √(gauges)."""
    from isph.analysis.waves import second_harmonic_split

    period, k, k2 = 1.4, 2.85, 8.3
    omega = 2 * np.pi / period
    x = 1.0 + np.linspace(0.0, 2 * np.pi / (k2 - 2 * k), 7)
    t = np.arange(0.0, 3 * period, 0.01)
    bound, free = 0.012 * np.exp(0.3j), 0.004 * np.exp(-1.1j)

    def records(free_amplitude):
        eta = [0.045 * np.cos(k * xj - omega * t)
               + (bound * np.exp(-2j * k * xj + 2j * omega * t)).real
               + (free_amplitude * np.exp(-1j * k2 * xj + 2j * omega * t)).real
               + 0.001 * np.cos(3 * (k * xj - omega * t)) for xj in x]
        return np.array(eta)

    split = second_harmonic_split(t, records(free), x, period, k, k2)
    assert abs(split["bound"] - bound) < 1e-12 and abs(split["free"] - free) < 1e-12
    assert split["residual"] < 1e-12 and split["free_error"] < 1e-12
    split = second_harmonic_split(t, records(0.0), x, period, k, k2)
    assert abs(split["bound"] - bound) < 1e-12 and abs(split["free"]) < 1e-12
    # 1 mm of scatter at 2ω from gauge to gauge: |F| within a few of its standard errors
    rng = np.random.default_rng(3)
    noisy = records(free)
    kick = 0.001 * rng.standard_normal((x.size, 2))
    noisy += (kick[:, :1] * np.cos(2 * omega * t) + kick[:, 1:] * np.sin(2 * omega * t))
    split = second_harmonic_split(t, noisy, x, period, k, k2)
    assert 2e-4 < split["free_error"] < 2e-3
    assert abs(abs(split["free"]) - abs(free)) < 4 * split["free_error"]


def test_wavelength_between_two_gauges():
    ref = waves.fenton(H, T, D)
    t = np.arange(0.0, 4 * T, 0.01)
    length = waves.wavelength_between(t, gauge(ref, -4.0, t), gauge(ref, -2.6, t), 1.4, T,
                                      guess=2.097)
    assert length == pytest.approx(ref.length, rel=2e-3)


def toe_scene():
    """The keys of a scene the wave report reads (a dict; `Scene` of it, not validated)."""
    return {"gravity": -9.81, "paddle": {"x": -5.12, "height": H, "period": T, "depth": D,
                                         "stroke": None, "ramp_periods": 2,
                                         "absorbing": False, "order": 2},
            "fluid_regions": [{"box": [-5.12, -0.28, 0.0, 0.0]}],
            "solids": [{"polygon": [[0.0, -0.28], [0.18, -0.28], [0.18, 0.02], [0.0, 0.02]]}],
            "gauges": [{"name": "g-4.0", "x": -4.0, "group": "level"},
                       {"name": "toe-1.4", "x": -1.4, "group": "toe"},
                       {"name": "toe-1.1", "x": -1.1, "group": "toe"},
                       {"name": "toe-0.8", "x": -0.8, "group": "toe"}]}


def test_report_separates_the_incident_and_reflected_waves_and_measures_the_level():
    """Linear incident (first harmonic 0.09 m) and reflected (0.036 m, K_r = 0.4) waves at
    the toe gauges, with Fenton's wavenumber; the level gauge's mean level falls by 5 mm
    over the window; its wave before the reflection returns is Fenton's."""
    ref = waves.fenton(H, T, D)
    k, omega = ref.wavenumber, 2 * math.pi / T
    t = np.arange(0.0, 13.0, 0.01)
    scene = toe_scene()
    window = Window(start=5.5, end=5.5 + 5 * T, n_waves=5, period=T, rule="fixed")
    eta = np.zeros((4, t.size))
    for i, g in enumerate(scene["gauges"]):
        x = g["x"]
        if g["group"] == "toe":
            eta[i] = (0.045 * np.cos(k * x - omega * t + 0.3)
                      + 0.018 * np.cos(-k * x - omega * t + 1.1))
        else:
            eta[i] = gauge(ref, x, t) - 0.005 * np.clip((t - 5.5) / (5 * T), 0, 1)
    row = wave_report.report("porous", t, eta, Scene(scene), window)
    assert set(row) == set(wave_report.COLUMNS)
    assert row["incident_height_m"] == pytest.approx(0.09, rel=1e-6)
    assert row["reflected_height_m"] == pytest.approx(0.036, rel=1e-6)
    assert row["reflection_coefficient"] == pytest.approx(0.4, rel=1e-6)
    assert row["incident_error_pct"] == pytest.approx(100 * (0.09 / ref.first_harmonic - 1))
    assert row["level_gauge"] == "g-4.0"
    # the first period's mean is within its ramp's first 20 %, the last within its last
    assert row["mean_level_start_m"] == pytest.approx(-0.0005, abs=1e-4)
    assert row["mean_level_end_m"] == pytest.approx(-0.0045, abs=1e-4)
    assert row["mean_level_drift_m"] == pytest.approx(-0.004, abs=1e-4)
    # the level gauge before the reflection (from the caisson at x = 0) returns
    assert row["incident_window_end_s"] < (2 * 0.0 + 5.12 + 4.0) / wave_report.group_velocity(
        T, D) + 1e-9
    assert row["gauge_crest_m"] == pytest.approx(ref.crest, abs=5e-4)
    assert row["gauge_height_m"] == pytest.approx(H, abs=5e-4)
    assert row["fenton_first_harmonic_m"] == ref.first_harmonic


def test_report_without_toe_gauges_leaves_the_incident_wave_empty():
    scene = toe_scene()
    scene["gauges"] = scene["gauges"][:1]
    t = np.arange(0.0, 13.0, 0.01)
    row = wave_report.report("x", t, np.zeros((1, t.size)), Scene(scene),
                             Window(5.5, 12.5, 5, T, "fixed"))
    assert math.isnan(row["incident_height_m"]) and row["level_gauge"] == "g-4.0"
    assert row["mean_level_drift_m"] == 0.0


def test_report_gives_the_flume_level_over_the_window_by_period():
    """The flume's level from its water, +1, −2 and +0.5 mm over the window's three
    periods, with an oscillation at the wave period on top that each period averages
    out: the report's mean is the periods' mean, its extremes those of the periods'
    means, whatever the level does outside the window; a record without the level gives
    NaN."""
    scene = toe_scene()
    scene["gauges"] = scene["gauges"][:1]
    t = np.arange(0.0, 13.0, 0.01)
    window = Window(start=5.6, end=5.6 + 3 * T, n_waves=3, period=T, rule="fixed")
    step = np.select([t < 5.6, t < 5.6 + T, t < 5.6 + 2 * T, t < 5.6 + 3 * T],
                     [-0.02, 0.001, -0.002, 0.0005], 0.03)
    level = step + 0.003 * np.sin(2 * math.pi * (t - 5.6) / T)
    eta = np.zeros((1, t.size))
    row = wave_report.report("sloping", t, eta, Scene(scene), window, flume_level=level)
    assert row["flume_level_mean_m"] == pytest.approx((0.001 - 0.002 + 0.0005) / 3, abs=1e-9)
    assert row["flume_level_min_m"] == pytest.approx(-0.002, abs=1e-9)
    assert row["flume_level_max_m"] == pytest.approx(0.001, abs=1e-9)
    row = wave_report.report("sloping", t, eta, Scene(scene), window)
    assert all(math.isnan(row[k]) for k in ("flume_level_mean_m", "flume_level_min_m",
                                            "flume_level_max_m"))
