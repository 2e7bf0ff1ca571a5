"""The adaptive time step: the smallest of the advective (CFL), force and viscous bounds,
capped by ``dt_max``:

    Δt = min(C_cfl h / max|u|,  C_f √(h / max|a|),  0.125 h² / max ν,  dt_max)   (s)
"""

import math


def stable_dt(h, u_max, a_max, nu_max, cfl=0.25, force_factor=0.25, dt_max=0.002):
    """Time step (s) from the largest speed (m/s), acceleration (m/s²) and viscosity (m²/s)."""
    dt = dt_max
    if u_max > 0.0:
        dt = min(dt, cfl * h / u_max)
    if a_max > 0.0:
        dt = min(dt, force_factor * math.sqrt(h / a_max))
    if nu_max > 0.0:
        dt = min(dt, 0.125 * h * h / nu_max)
    return dt
