"""EurOtop (2018) empirical mean overtopping discharge (SPEC §3).

All discharges are per metre of crest: q in m³/s per m (m²/s); the dimensionless
discharge is q* = q / √(g Hm0³). Lengths in m, periods in s.

These formulas were fitted to *irregular* waves (Hm0, Tm−1,0). The workflow applies them to
the regular waves of the simulations with the wave height H in place of Hm0 and the
period T in place of Tm−1,0, as SPEC §3 asks; the estimate is a guide to the order of
magnitude, not a like-for-like reference.

Structure types:

- ``vertical_wall``: vertical wall with foreshore influence and no breaking,
  q* = 0.05 exp(−2.78 Rc/Hm0).
- ``smooth_slope``: q* = 0.023/√tanα · γb ξ · exp[−(2.7 Rc/(ξ Hm0 γb γf γβ γv))^1.3],
  capped at q* = 0.09 exp[−(1.5 Rc/(Hm0 γf γβ))^1.3]; ξ = tanα/√(Hm0/L0), L0 = g T²/(2π).
- ``armoured_crown_wall``: rock armour in front of a crown wall, the capped form with
  γf = 0.40 (two layers on a permeable core) to 0.55 (impermeable core).
"""

import math

G = 9.81
TYPES = ("vertical_wall", "smooth_slope", "armoured_crown_wall")
# the coefficients each structure type takes (required ones in REQUIRED)
PARAMETERS = {
    "vertical_wall": (),
    "smooth_slope": ("tan_alpha", "gamma_b", "gamma_f", "gamma_beta", "gamma_v"),
    "armoured_crown_wall": ("gamma_f", "gamma_beta"),
}
REQUIRED = {"smooth_slope": ("tan_alpha",)}


def deep_water_wavelength(period, g=G):
    """L0 = g T²/(2π), m, for a period T in s."""
    return g * period**2 / (2.0 * math.pi)


def iribarren(tan_alpha, height, period, g=G):
    """Breaker parameter ξ = tanα / √(H/L0) (dimensionless)."""
    return tan_alpha / math.sqrt(height / deep_water_wavelength(period, g))


def discharge_scale(height, g=G):
    """√(g H³), m²/s: the discharge that q* is made dimensionless with."""
    return math.sqrt(g * height**3)


def _check(freeboard, height):
    if height <= 0:
        raise ValueError(f"wave height must be positive, got {height} m")
    if freeboard < 0:
        raise ValueError(f"crest freeboard Rc must not be negative, got {freeboard} m")


def q_star_vertical_wall(freeboard, height):
    """q* = 0.05 exp(−2.78 Rc/Hm0): vertical wall, foreshore influence, no breaking."""
    _check(freeboard, height)
    return 0.05 * math.exp(-2.78 * freeboard / height)


def q_star_maximum(freeboard, height, gamma_f=1.0, gamma_beta=1.0):
    """The cap of the sloping-structure formula, q* = 0.09 exp[−(1.5 Rc/(Hm0 γf γβ))^1.3]."""
    _check(freeboard, height)
    return 0.09 * math.exp(-((1.5 * freeboard / (height * gamma_f * gamma_beta)) ** 1.3))


def q_star_smooth_slope(freeboard, height, period, tan_alpha, gamma_b=1.0, gamma_f=1.0,
                        gamma_beta=1.0, gamma_v=1.0, g=G):
    """Smooth (or rough, with γf < 1) slope: the breaking-wave formula, capped by
    `q_star_maximum`. tan_alpha is the slope (vertical/horizontal)."""
    _check(freeboard, height)
    if tan_alpha <= 0:
        raise ValueError(f"tan_alpha must be positive, got {tan_alpha}")
    xi = iribarren(tan_alpha, height, period, g)
    breaking = (0.023 / math.sqrt(tan_alpha) * gamma_b * xi
                * math.exp(-((2.7 * freeboard
                              / (xi * height * gamma_b * gamma_f * gamma_beta * gamma_v)) ** 1.3)))
    return min(breaking, q_star_maximum(freeboard, height, gamma_f, gamma_beta))


def q_star_armoured_crown_wall(freeboard, height, gamma_f=0.40, gamma_beta=1.0):
    """Rock armour in front of a crown wall: the capped form with the armour's γf
    (0.40 for two layers on a permeable core, 0.55 for an impermeable core)."""
    return q_star_maximum(freeboard, height, gamma_f, gamma_beta)


def check_settings(settings):
    """Raise ValueError, naming the key, when ``settings`` ({type: ..., coefficients})
    has an unknown type, a coefficient its type does not take, or lacks a required one."""
    kind = settings.get("type")
    if kind not in PARAMETERS:
        raise ValueError(f"type: '{kind}' is not a structure type ({', '.join(TYPES)})")
    for key in settings:
        if key != "type" and key not in PARAMETERS[kind]:
            allowed = ", ".join(PARAMETERS[kind]) or "none"
            raise ValueError(f"{key}: not a coefficient of {kind} (allowed: {allowed})")
    for key in REQUIRED.get(kind, ()):
        if key not in settings:
            raise ValueError(f"{key}: required for {kind}")


def mean_discharge(kind, freeboard, height, period, g=G, **params):
    """Mean discharge q (m²/s, i.e. m³/s per m) of structure type ``kind`` (one of
    `TYPES`) with crest freeboard Rc = ``freeboard`` (m), wave height H (m, for Hm0) and
    period T (s); ``params`` are the type's coefficients (tan_alpha, gamma_f, ...)."""
    check_settings({"type": kind, **params})
    if kind == "vertical_wall":
        q_star = q_star_vertical_wall(freeboard, height, **params)
    elif kind == "smooth_slope":
        q_star = q_star_smooth_slope(freeboard, height, period, g=g, **params)
    elif kind == "armoured_crown_wall":
        q_star = q_star_armoured_crown_wall(freeboard, height, **params)
    else:
        raise ValueError(f"unknown EurOtop structure type '{kind}' (one of {', '.join(TYPES)})")
    return q_star * discharge_scale(height, g)


def from_scene(scene, settings, still_water_level=0.0):
    """The EurOtop mean discharge (m²/s) for a scene (`isph.scene.Scene`, SPEC §4) and the
    design's ``settings`` (``{type: ..., coefficients...}``), or NaN when ``settings`` is
    empty.

    Rc = overtopping.z_min − still-water level (0 by the axes of SPEC §3), H and T from
    the paddle, g from the scene's gravity; for a smooth slope whose scene has a
    sloping_wall breakwater, tan α = 1/armour_slope of that section (the settings'
    tan_alpha is for a slope drawn as a polygon)."""
    if not settings:
        return float("nan")
    params = {k: v for k, v in settings.items() if k != "type"}
    bw = scene.data.get("breakwater") or {}
    if settings["type"] == "smooth_slope" and bw.get("type") == "sloping_wall":
        # the structure's own slope, 1:armour_slope, in place of the settings' tan_alpha
        params["tan_alpha"] = 1.0 / float(bw["armour_slope"])
    for key in ("overtopping", "paddle"):
        if getattr(scene, key) is None:
            raise ValueError(f"scene '{scene.name}' has no {key} section, which the EurOtop "
                             "estimate needs")
    freeboard = scene.overtopping.z_min - still_water_level
    g = abs(scene.gravity)
    return mean_discharge(settings["type"], freeboard, scene.paddle.height,
                          scene.paddle.period, g=g, **params)
