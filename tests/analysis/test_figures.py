"""Figure helpers: geometry from scenes, instants picked from data, shared colour limits,
and files written as PNG and PDF."""

import numpy as np
import pandas as pd
import pytest
import xarray as xr
from pathlib import Path

from isph.analysis import figures
from isph.analysis.overtopping import Window
from isph.particles import ACTIVE, FLUID, LEFT_DOMAIN, OVERTOPPED, WALL

DESIGN_DIR = Path(__file__).parents[2] / "config" / "designs"


def scene(name):
    """A design's scene as the workflow writes it (its breakwater built)."""
    from isph.scene import load

    return load(DESIGN_DIR / f"{name}.yaml")


def test_still_water_crossing_of_the_designs():
    # porous/sloping: the slope (−0.50, −0.28)–(−0.05, 0.02) meets z = 0 at
    # x = −0.50 + 0.45 · 0.28/0.30 = −0.08 m; vertical: the caisson's front wall at x = 0
    assert figures.still_water_crossing(scene("porous")) == pytest.approx(-0.08)
    assert figures.still_water_crossing(scene("sloping")) == pytest.approx(-0.08)
    assert figures.still_water_crossing(scene("vertical")) == pytest.approx(0.0)


def test_colour_limits_are_shared_and_rounded_up():
    a, b = np.linspace(0, 0.5, 101), np.linspace(0, 1.234, 101)
    c = np.linspace(0, 50.0, 101)  # one noisy panel
    lo, hi = figures.colour_limits([a, b, c], "velocity")
    # the median of the 99th percentiles (0.495, 1.22166, 49.5) is 1.22166 -> 1.3
    assert (lo, hi) == (0.0, 1.3)
    assert figures.colourbar_extend([a, b, c], (lo, hi)) == "max"
    assert figures.colourbar_extend([a], (lo, hi)) == "neither"
    lo, hi = figures.colour_limits([np.linspace(-0.1, 0.3, 401)], "pressure")
    # 1st percentile −0.096 -> −0.096 rounded away from zero; 99th 0.296 -> 0.3
    assert lo == pytest.approx(-0.096) and hi == pytest.approx(0.3)
    # values reach down to −0.1 < −0.096, and up to exactly the upper limit 0.3
    assert figures.colourbar_extend([np.linspace(-0.1, 0.3, 401)], (lo, hi)) == "min"
    assert figures.colour_limits([np.zeros(10)], "turbulence") == (0.0, 1.0)
    assert figures.colour_limits([], "velocity") == (0.0, 1.0)


def synthetic_particles(x_c=0.0, dx=0.02, peak=0.7):
    """A column of 5 fluid particles at x_c whose top rises to 0.1 m at t = ``peak``, one
    particle far away (higher, but not at the structure), one wall particle."""
    t = np.round(np.arange(0.0, 2.01, 0.1), 10)
    n = 7
    x = np.full((len(t), n), x_c)
    x[:, 5] = -2.0
    z = np.tile(np.linspace(-0.2, 0.0, 5), (len(t), 1))
    z = np.concatenate([z, np.full((len(t), 1), 0.5), np.full((len(t), 1), -0.3)], axis=1)
    z[:, 4] = 0.1 * np.exp(-((t - peak) / 0.2) ** 2)
    status = np.full((len(t), n), ACTIVE, np.int8)
    kind = np.array([FLUID] * 6 + [WALL], np.int8)
    zeros = np.zeros((len(t), n))
    return xr.Dataset({"x": (("time", "particle"), x), "z": (("time", "particle"), z),
                       "u": (("time", "particle"), zeros), "w": (("time", "particle"), zeros),
                       "p": (("time", "particle"), zeros), "nu_t": (("time", "particle"), zeros),
                       "status": (("time", "particle"), status), "kind": ("particle", kind)},
                      coords={"time": t, "particle": np.arange(n)})


def flat_scene(**extra):
    """A Scene of the keys the figures read (not validated)."""
    from isph.scene import Scene

    data = {"dx": 0.02, "domain": {"xmin": -3, "xmax": 1, "zmin": -0.5, "zmax": 1},
            "solids": [{"polygon": [[0, -0.3], [0.2, -0.3], [0.2, 0.05], [0, 0.05]]}],
            "paddle": {"x": -2.5, "height": 0.1, "period": 1.4, "depth": 0.3, "stroke": None,
                       "ramp_periods": 2.0, "absorbing": False, "order": 2},
            "overtopping": {"x": 0.2, "z_min": 0.05, "return": "none"}}
    return Scene(dict(data, **extra))


def test_instants_are_the_peak_rate_and_the_highest_level_before_it():
    parts = synthetic_particles(peak=0.7)
    t = np.round(np.arange(0.0, 2.001, 0.01), 10)
    # overtopping: a ramp of the volume centred on 1.0 s (the largest rate there)
    s = np.clip((t - 1.0) / 0.3 + 0.5, 0, 1)
    volume = 1e-3 * s * s * (3 - 2 * s)
    inst = figures.pick_instants(parts, t, volume, flat_scene(), (0.3, 1.7))
    assert inst == {"interaction": pytest.approx(0.7), "overtopping": pytest.approx(1.0),
                    "overtopped": True}
    np.testing.assert_allclose(figures.structure_level(parts, flat_scene(), [0.7]), [0.1])


def test_instants_without_overtopping():
    parts = synthetic_particles(peak=1.2)
    t = np.round(np.arange(0.0, 2.001, 0.01), 10)
    inst = figures.pick_instants(parts, t, np.zeros_like(t), flat_scene(), (0.3, 1.7))
    # the highest level at 1.2 s, then a quarter period (0.35 s) later: nearest 1.5 s
    assert inst == {"interaction": pytest.approx(1.2), "overtopping": pytest.approx(1.5),
                    "overtopped": False}


def test_fluid_mask_leaves_out_walls_and_removed_particles():
    parts = synthetic_particles()
    parts["status"][:, 0] = LEFT_DOMAIN
    parts["status"][:, 1] = OVERTOPPED  # crossed the line, still in flight: shown
    parts["x"][:, 2] = np.nan           # no longer simulated
    snap = figures.snapshot(parts, 0.52)
    assert snap["time"] == pytest.approx(0.5)
    assert figures.fluid_mask(snap).tolist() == [False, True, False, True, True, True, False]
    snap["p"][:] = 9810.0
    np.testing.assert_allclose(figures.field_values(snap, "pressure", 1000.0, -9.81, 1e-6), 1.0)


def test_choose_wave_takes_the_largest_summed_volume():
    waves = pd.DataFrame({"design": ["a", "a", "a", "b", "b", "b"], "wave": [1, 2, 3] * 2,
                          "t_start_s": [1.0, 2.4, 3.8] * 2, "t_end_s": [2.4, 3.8, 5.2] * 2,
                          "volume_m2": [1, 5, 2, 2, 1, 2]})
    window = Window(1.0, 5.2, 3, 1.4, "test")
    assert figures.choose_wave(waves, window) == (2.4, 3.8)  # 6 against 3 and 4
    waves["volume_m2"] = 0.0
    assert figures.choose_wave(waves, window) == (3.8, 5.2)  # none: the last wave


def test_figures_are_written_as_png_and_pdf(tmp_path):
    scenes = {name: scene(name) for name in ("porous", "vertical", "sloping")}
    fig = figures.plot_setups(scenes, {"xmin": -1.0, "xmax": 0.7, "zmin": -0.3, "zmax": 0.35})
    assert len(fig.axes) == 6  # flume and structure per design
    figures.save(fig, tmp_path / "fig01.png", dpi=50)
    png = (tmp_path / "fig01.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    # width and height in the PNG header: figsize (11 in, 1.9·3 + 0.8 in) at 50 dpi
    assert int.from_bytes(png[16:20], "big") == 550
    assert int.from_bytes(png[20:24], "big") == 325
    assert (tmp_path / "fig01.pdf").read_bytes()[:5] == b"%PDF-"


def test_field_figure_uses_the_given_colour_limits(tmp_path):
    parts = synthetic_particles()
    snaps = {k: figures.snapshot(parts, t) for k, t in (("interaction", 0.7),
                                                        ("overtopping", 1.0))}
    sc = flat_scene(fluid={"rho0": 1000.0, "nu": 1e-6}, gravity=-9.81)
    fig = figures.plot_field(snaps, "velocity", (0.0, 0.4), sc,
                             {"xmin": -1, "xmax": 0.5, "zmin": -0.3, "zmax": 0.3}, "test")
    colorbar = fig.axes[-1]
    assert colorbar.get_ylim() == pytest.approx((0.0, 0.4))
    assert [ax.get_title(loc="left")[:3] for ax in fig.axes[:2]] == ["(a)", "(b)"]


def test_repeat_range_of_waves_whose_repeats_agree_is_zero_not_negative():
    """Three repeats that overtop the same particles in wave 2 (0.01240301013 m³/m each,
    as the vertical design's did in one paper run, where the figure's bar then failed):
    their mean is a rounding below them, and the bar below it is 0, not negative, the
    one above a rounding; where the repeats differ the bars reach their smallest and
    largest."""
    v = 0.01240301013
    waves = pd.DataFrame({"wave": [1, 1, 1, 2, 2, 2],
                          "volume_m2": [0.01, 0.02, 0.03, v, v, v]})
    assert waves[waves["wave"] == 2]["volume_m2"].mean() < v  # the rounding
    mean, below, above = figures.repeat_range(waves)
    assert below[2] == 0.0 and 0.0 <= above[2] < 1e-15
    assert below[1] == pytest.approx(0.01) and above[1] == pytest.approx(0.01)
    assert mean[1] == pytest.approx(0.02)
