"""Typed sections of a scene: frozen dataclasses built once by `isph.scene` from the
validated scene (its defaults filled from the schema, `isph/schemas/scene.schema.yaml`,
the one place each default lives) and read alike by the solver, the analysis and the
figures. Lengths in m, times in s, densities in kg/m³, kinematic viscosities in m²/s.
"""

from dataclasses import dataclass, fields
from typing import Optional


def build(cls, data, **renamed):
    """A ``cls`` from the dict ``data`` (a section with its defaults filled): each field
    from the key of its name, or from the key ``renamed[field]``; a field's type converts
    the value. A key missing for an optional field gives None; for any other field it is
    an error naming the key (a section not filled by `isph.scene`)."""
    values = {}
    for f in fields(cls):
        key = renamed.get(f.name, f.name)
        v = data.get(key)
        kind = f.type
        if v is None and kind not in (Optional[float], Optional[str]):
            raise KeyError(f"{cls.__name__}: the key {key!r} is missing")
        if v is not None and kind in (float, int, bool, str):
            v = kind(v)
        elif v is not None and kind == Optional[float]:
            v = float(v)
        values[f.name] = v
    return cls(**values)


@dataclass(frozen=True)
class Fluid:
    """``rho0``: the reference density ρ0 (kg/m³); ``nu``: the kinematic viscosity ν
    (m²/s)."""

    rho0: float
    nu: float


@dataclass(frozen=True)
class TimeStep:
    """The adaptive step (`isph.timestep`): CFL and force factors, the cap ``dt_max`` and
    the floor ``dt_min`` (s) below which a run stops."""

    cfl: float
    force_factor: float
    dt_max: float
    dt_min: float


@dataclass(frozen=True)
class PressureSolver:
    """The pressure Poisson solve (`isph.pressure_poisson`): ``method``, the relative
    ``tolerance``, ``max_iterations``, the weight of the density-invariant source
    ``density_weight`` and the pressure ``gradient`` (``renormalised`` or ``symmetric``)."""

    method: str
    tolerance: float
    max_iterations: int
    density_weight: float
    gradient: str


@dataclass(frozen=True)
class FreeSurface:
    """Free-surface detection (`isph.free_surface`): the ∇·r and ρ/ρ0 thresholds, the
    surface-collision distance between particles and the one from a solid's face, in
    units of dx (0: off), and whether negative pressures next to the surface are set to
    zero."""

    divergence_threshold: float
    density_threshold: float
    collision_distance: float
    wall_collision_distance: float
    clip_negative_pressure: bool


@dataclass(frozen=True)
class Shifting:
    """Particle shifting (`isph.physics.shifting`): on or off, its coefficient, the
    largest shift per step as a fraction of dx, and what surface particles get
    (``none`` or ``tangential``)."""

    enabled: bool
    coefficient: float
    max_fraction: float
    surface: str


@dataclass(frozen=True)
class Physics:
    """Optional terms: ``turbulence`` (``none`` or ``sps``) and the Smagorinsky constant."""

    turbulence: str
    smagorinsky: float


@dataclass(frozen=True)
class PaddleSection:
    """The piston wavemaker (`isph.paddle`): its rest position ``x`` (m), the target wave
    height (m), period (s) and depth at the paddle (m), an explicit ``stroke`` (m) or
    None, the ramp-up in periods, whether it absorbs, its order (1, 2 or
    ``"stream_function"``, as the scene gives it), for order 2 the factor on Madsen's
    second-order motion (None: 1), and for an order above 1 the factor on the mass
    transport's long wave in the absorber's target (None: 0, none)."""

    x: float
    height: float
    period: float
    depth: float
    stroke: Optional[float]
    ramp_periods: float
    absorbing: bool
    order: object
    second_order_gain: Optional[float] = None
    mass_transport_gain: Optional[float] = None


@dataclass(frozen=True)
class OvertoppingSection:
    """The overtopping line x = ``x`` above ``z_min`` (m) and what becomes of landed water
    (``return_mode``: ``none`` or ``recirculate``; the scene key ``return``)."""

    x: float
    z_min: float
    return_mode: str


@dataclass(frozen=True)
class Gauge:
    """A surface-elevation gauge at ``x`` (m); ``group``: e.g. ``toe`` for the gauges of
    the reflection analysis, or None."""

    name: str
    x: float
    group: Optional[str]


@dataclass(frozen=True)
class Probe:
    """A pressure probe at (``x``, ``z``) (m)."""

    name: str
    x: float
    z: float
