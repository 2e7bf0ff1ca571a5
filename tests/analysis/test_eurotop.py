"""EurOtop (2018) formulas against values worked by hand for the paper's case (SPEC §3):
H = 0.105 m, T = 1.4 s, crest freeboard Rc = 0.02 m, g = 9.81 m/s²."""

import math

import pytest

from isph.analysis import eurotop
from isph.scene import Scene

H, T, RC = 0.105, 1.4, 0.02
# √(g H³) = √(9.81 · 0.001157625) = √0.01135630 = 0.1065659 m²/s
SCALE = 0.1065659


def test_discharge_scale_and_deep_water_wavelength():
    assert eurotop.discharge_scale(H) == pytest.approx(SCALE, rel=1e-6)
    # L0 = g T²/(2π) = 9.81 · 1.96 / 6.283185 = 3.060168 m
    assert eurotop.deep_water_wavelength(T) == pytest.approx(3.060168, rel=1e-6)


def test_vertical_wall():
    # Rc/H = 0.1904762; q* = 0.05 exp(−2.78 · 0.1904762) = 0.05 exp(−0.5295238)
    #      = 0.05 · 0.5888853 = 0.02944427; q = q* · 0.1065659 = 3.137756e-3 m²/s
    assert eurotop.q_star_vertical_wall(RC, H) == pytest.approx(0.02944427, rel=1e-6)
    assert eurotop.mean_discharge("vertical_wall", RC, H, T) == pytest.approx(3.137756e-3,
                                                                              rel=1e-6)


def test_smooth_slope_is_capped_by_the_maximum():
    # tanα = 1/1.5; ξ = 0.6666667/√(0.105/3.060168) = 0.6666667/0.1852346 = 3.599040
    assert eurotop.iribarren(1 / 1.5, H, T) == pytest.approx(3.599040, rel=1e-6)
    # breaking: 0.023/√0.6666667 · ξ · exp[−(2.7·0.02/(ξ·0.105))^1.3]
    #         = 0.02816913 · 3.599040 · exp(−0.1428952^1.3) = 0.1013818 · exp(−0.0797119)
    #         = 0.09361420
    # cap: 0.09 exp[−(1.5 · 0.1904762)^1.3] = 0.09 exp(−0.2857143^1.3) = 0.09 exp(−0.1962057)
    #    = 0.07396589, the smaller one
    q_star = eurotop.q_star_smooth_slope(RC, H, T, 1 / 1.5)
    assert q_star == pytest.approx(0.07396589, rel=1e-6)
    assert eurotop.q_star_maximum(RC, H) == q_star
    assert eurotop.mean_discharge("smooth_slope", RC, H, T, tan_alpha=1 / 1.5) == \
        pytest.approx(7.882245e-3, rel=1e-6)


def test_smooth_slope_below_the_cap():
    # a gentle slope tanα = 0.1 and Rc = 0.1 m: ξ = 0.1/0.1852346 = 0.5398560,
    # breaking 0.023/√0.1 · ξ · exp[−(2.7·0.1/(ξ·0.105))^1.3]
    #   = 0.07273239 · 0.5398560 · exp(−4.763175^1.3) = 0.03926502 · exp(−7.607912)
    #   = 0.03926502 · 4.965076e-4 = 1.949538e-5; the cap, 0.09 exp(−1.428571^1.3) =
    #   0.01835496, is larger
    q_star = eurotop.q_star_smooth_slope(0.1, H, T, 0.1)
    assert q_star == pytest.approx(1.949538e-5, rel=1e-6)
    assert eurotop.q_star_maximum(0.1, H) == pytest.approx(0.01835496, rel=1e-6)


def test_armoured_crown_wall_with_a_permeable_core():
    # γf = 0.40: 0.09 exp[−(1.5 · 0.1904762 / 0.40)^1.3] = 0.09 exp(−0.7142857^1.3)
    #          = 0.09 exp(−0.6457041) = 0.04718639; q = 5.028463e-3 m²/s
    assert eurotop.q_star_armoured_crown_wall(RC, H) == pytest.approx(0.04718639, rel=1e-6)
    assert eurotop.mean_discharge("armoured_crown_wall", RC, H, T, gamma_f=0.40) == \
        pytest.approx(5.028463e-3, rel=1e-6)
    # an impermeable core (γf = 0.55) lets more water over than a permeable one
    assert eurotop.q_star_armoured_crown_wall(RC, H, gamma_f=0.55) > 0.04718639


def test_zero_freeboard_gives_the_formula_constants():
    assert eurotop.q_star_vertical_wall(0.0, H) == 0.05
    assert eurotop.q_star_maximum(0.0, H) == 0.09


def test_from_scene_reads_freeboard_wave_and_gravity():
    # the sections a validated scene has (a Scene of these keys alone, not validated)
    scene = Scene({"name": "s", "gravity": -9.81,
                   "overtopping": {"x": 0.18, "z_min": 0.02, "return": "none"},
                   "paddle": {"x": -5.12, "height": 0.105, "period": 1.4, "depth": 0.28,
                              "stroke": None, "ramp_periods": 2.0, "absorbing": False,
                              "order": 2}})
    assert eurotop.from_scene(scene, {"type": "vertical_wall"}) == \
        pytest.approx(3.137756e-3, rel=1e-6)
    assert math.isnan(eurotop.from_scene(scene, None))
    with pytest.raises(ValueError, match="scene 's' has no paddle section"):
        eurotop.from_scene(Scene({"name": "s", "gravity": -9.81,
                                  "overtopping": {"x": 0, "z_min": 0.02, "return": "none"}}),
                           {"type": "vertical_wall"})


@pytest.mark.parametrize("settings, message", [
    ({"type": "cliff"}, "type: 'cliff' is not a structure type"),
    ({"type": "vertical_wall", "gamma_f": 0.5}, "gamma_f: not a coefficient of vertical_wall"),
    ({"type": "smooth_slope"}, "tan_alpha: required for smooth_slope"),
])
def test_bad_settings_name_the_key(settings, message):
    with pytest.raises(ValueError, match=message):
        eurotop.check_settings(settings)


def test_negative_freeboard_is_refused():
    with pytest.raises(ValueError, match="freeboard"):
        eurotop.q_star_vertical_wall(-0.01, H)
