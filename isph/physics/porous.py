"""Porous drag inside the scene's permeable zones: a resistance per unit mass of fluid

    F = −(A + B |u|) u            (m/s²; A in 1/s, B in 1/m)

on the fluid particles inside a zone (a zone is not a wall: the fluid fills it and flows
through). Each zone's ``drag_model`` gives A and B from lengths of the armour itself,
never from the particle spacing, so the structure tested does not change with dx:

- ``paper`` (default): eq 5 of the source paper, F = −(3 C_D / (4 L)) |u| u, so A = 0 and
  B = 3 C_D / (4 L), with C_D the zone's ``drag_coefficient`` and L its ``drag_length``
  (m). The paper wrote L = ΔX at its one resolution, 0.01 m, where C_D = 1.25 was set;
  L = 0.01 m is the default, so that the paper's armour is the same at every dx.
- ``forchheimer``: Van Gent's (1995) Forchheimer resistance of a rock armour of porosity
  n and stone diameter D (``stone_diameter``, the D50, m), with the fluid's kinematic
  viscosity ν: A = α (1 − n)² ν / (n³ D²), B = β (1 − n) / (n³ D), α =
  ``forchheimer_alpha`` (default 1000) and β = ``forchheimer_beta`` (default 1.1). For the
  experiment's armour (n = 0.5, D = 0.05 m) B = 88 1/m, close to eq 5's 93.75 1/m with
  the paper's C_D and L; A = 0.8 1/s is small beside B|u| at the armour's speeds.

The drag is applied after the explicit forces by the exact flow map of
du/dt = −(A + B|u|) u over the step (the direction of u is kept, its magnitude s solves
ds/dt = −A s − B s²):

    s(t + Δt) = s e^{−AΔt} / (1 + B s (1 − e^{−AΔt}) / A)      (→ s / (1 + B s Δt) as A → 0),

so a very large C_D slows the flow without overshooting or reversing it, and never limits
the time step.
"""

import math

import numpy as np
from numba import njit, prange

from ..geometry import points_in_polygon


def zone_rates(zones, nu):
    """(polygon, A in 1/s, B in 1/m) of each porous zone of a scene (its `porous` entries,
    defaults filled), ``nu`` the fluid's kinematic viscosity (m²/s)."""
    out = []
    for zone in zones:
        polygon = np.asarray(zone["polygon"], dtype=float)
        if zone["drag_model"] == "forchheimer":
            n, d = float(zone["porosity"]), float(zone["stone_diameter"])
            a = float(zone["forchheimer_alpha"]) * (1.0 - n) ** 2 * nu / (n ** 3 * d * d)
            b = float(zone["forchheimer_beta"]) * (1.0 - n) / (n ** 3 * d)
        else:
            a = 0.0
            b = 3.0 * float(zone["drag_coefficient"]) / (4.0 * float(zone["drag_length"]))
        out.append((polygon, a, b))
    return out


def drag_rates(x, z, rates):
    """A (1/s) and B (1/m) per particle at (x, z): those of the zone it is in, 0 outside
    all. ``rates``: `zone_rates`; where zones overlap the later one wins."""
    a = np.zeros(x.shape[0])
    b = np.zeros(x.shape[0])
    for polygon, a_zone, b_zone in rates:
        inside = points_in_polygon(x, z, polygon)
        a[inside] = a_zone
        b[inside] = b_zone
    return a, b


@njit(cache=True, parallel=True)
def apply_drag(u, w, a, b, dt):
    """The drag's exact flow map over dt (s) on the velocities (m/s), in place, where
    A > 0 or B > 0."""
    for i in prange(u.shape[0]):
        if a[i] <= 0.0 and b[i] <= 0.0:
            continue
        s = math.sqrt(u[i] * u[i] + w[i] * w[i])
        decay = math.exp(-a[i] * dt)
        # (1 − e^{−AΔt}) / A, which is Δt when A Δt is negligible
        span = -math.expm1(-a[i] * dt) / a[i] if a[i] * dt > 1e-12 else dt
        f = decay / (1.0 + b[i] * s * span)
        u[i] *= f
        w[i] *= f
