"""The wave each design was tested with: the incident and reflected wave at the structure's
toe, the mean water level over the analysis window, and the wave the paddle sent out
against Fenton's nonlinear wave (`isph.analysis.waves`). One row per run,
``summary/waves.csv``.

Gauges are picked by the ``group`` a scene gives them:

- ``toe``: three or more gauges in front of the structure's toe. Over the analysis window
  their records give, by least squares at the wave frequency (`reflection.separate`, with
  Fenton's wavenumber: the first harmonic of a nonlinear wave travels at its speed), the
  incident and reflected first harmonics: ``incident_height_m`` = 2|a_I| (m; compared with
  Fenton's first harmonic, ``fenton_first_harmonic_m``, not with H), ``reflected_height_m``
  and ``reflection_coefficient`` = |a_R|/|a_I|.
- ``level``: one gauge far from the structure (if none is marked, the gauge nearest the
  paddle). The mean of η over the first and the last whole period of the window gives
  ``mean_level_start_m``, ``mean_level_end_m`` (about the still-water level, the top of
  the fluid regions) and ``mean_level_drift_m`` (end − start):
  whether the flume kept its water. Over the whole periods that pass it after the ramped
  wave has arrived and before the structure's reflection is back (fronts travelling at the
  linear group velocity; ``incident_window_start_s``, ``incident_window_end_s``), it also
  gives the incident wave as a gauge sees it: mean crest and trough elevations, mean
  crest-to-trough height and first harmonic (``gauge_*``), beside Fenton's (``fenton_*``).

The flume's level from its water (``gauges.nc`` ``flume_level``, `isph.diagnostics.
flume_level`: the paddle's drift and the water overtopped and not yet pumped back, the
run's books, without a gauge's noise), over the whole periods of the analysis window:
its mean ``flume_level_mean_m`` and the lowest and highest of its means per period,
``flume_level_min_m`` and ``flume_level_max_m`` (m, about the still-water level): the
freeboard the design was tested at is Rc less that level.

A quantity that the scene's gauges or the record cannot give is NaN.
"""

import math

import numpy as np

from ..paddle import wavenumber
from . import waves
from .reflection import separate

COLUMNS = (
    "design", "incident_height_m", "reflected_height_m", "reflection_coefficient",
    "fenton_first_harmonic_m", "incident_error_pct", "level_gauge", "mean_level_start_m",
    "mean_level_end_m", "mean_level_drift_m", "incident_window_start_s",
    "incident_window_end_s", "gauge_crest_m", "gauge_trough_m", "gauge_height_m",
    "gauge_first_harmonic_m", "fenton_crest_m", "fenton_trough_m", "fenton_height_m",
    "fenton_length_m", "linear_length_m", "flume_level_mean_m", "flume_level_min_m",
    "flume_level_max_m",
)


def group_velocity(period, depth, g=9.81):
    """Linear group velocity c_g = (c/2)(1 + 2kd/sinh 2kd), m/s."""
    k = wavenumber(period, depth, g)
    kd = k * depth
    c = 2 * math.pi / period / k
    return 0.5 * c * (1.0 + (2 * kd / math.sinh(2 * kd) if kd < 20 else 0.0))


def structure_x(scene):
    """The seaward end of the structure (m): the smallest x of the solids and porous zones
    that rise above the bed of the paddle's water, or the overtopping line's x."""
    bed = scene.paddle.x, min(r[1] for r in scene.fluid_regions)
    xs = []
    for poly in scene.solids + scene.porous_polygons:
        pts = np.asarray(poly, float)
        above = pts[:, 1] > bed[1] + 1e-9
        if np.any(above) and pts[:, 0].min() > bed[0]:
            xs.append(pts[:, 0].min())
    if xs:
        return float(min(xs))
    return scene.overtopping.x if scene.overtopping else math.nan


def _gauges(scene, group):
    return [i for i, g in enumerate(scene.gauges) if g.group == group]


def level_gauge(scene):
    """Index of the ``level`` gauge, or of the gauge nearest the paddle; None if none."""
    marked = _gauges(scene, "level")
    if marked:
        return marked[0]
    if not scene.gauges:
        return None
    return int(np.argmin([abs(g.x - scene.paddle.x) for g in scene.gauges]))


def _window_mask(t, start, end):
    return (t >= start - 1e-9) & (t < end - 1e-9)


def flume_level_statistics(t, level, window):
    """(mean, lowest, highest) of the flume's level ``level`` (m, sampled at ``t``, s)
    over the whole periods of ``window``: the mean of the samples, and the extremes of
    the means per period. NaN where the window holds no period or the record no level."""
    nan = (math.nan, math.nan, math.nan)
    if level is None or window.n_waves < 1:
        return nan
    level = np.asarray(level, float)
    edges = window.wave_edges()
    means = []
    for a, b in zip(edges[:-1], edges[1:]):
        m = _window_mask(t, a, b)
        if not np.any(m) or not np.all(np.isfinite(level[m])):
            return nan
        means.append(float(level[m].mean()))
    whole = _window_mask(t, edges[0], edges[-1])
    return float(level[whole].mean()), min(means), max(means)


def report(name, t, eta, scene, window, flume_level=None):
    """The row (a dict, keys `COLUMNS`) of one run: ``t`` (s) and ``eta`` (gauge × time,
    m) its gauge records, ``scene`` its `isph.scene.Scene` (the wave, the gauges, g),
    ``window`` the analysis `overtopping.Window`, ``flume_level`` (m, at ``t``; None for a
    record without it) the flume's level from its water."""
    t = np.asarray(t, float)
    eta = np.asarray(eta, float)
    pad, g = scene.paddle, abs(scene.gravity)
    H, T, d = pad.height, pad.period, pad.depth
    ref = waves.fenton(H, T, d, g)
    swl = scene.still_water_level  # m
    row = dict.fromkeys(COLUMNS, math.nan)
    row.update(design=name, fenton_first_harmonic_m=ref.first_harmonic,
               fenton_crest_m=ref.crest, fenton_trough_m=ref.trough, fenton_height_m=H,
               fenton_length_m=ref.length, linear_length_m=2 * math.pi / wavenumber(T, d, g),
               level_gauge="")
    mean, low, high = flume_level_statistics(t, flume_level, window)
    row.update(flume_level_mean_m=mean, flume_level_min_m=low, flume_level_max_m=high)
    toe = _gauges(scene, "toe")
    whole = _window_mask(t, window.start, window.end)
    if len(toe) >= 3 and window.n_waves >= 1:
        x = np.array([scene.gauges[i].x for i in toe])
        rec = eta[toe][:, whole]
        if np.all(np.isfinite(rec)):
            a_i, a_r, k_r = separate(t[whole], rec, x, T, d, g, wavenumber=ref.wavenumber)
            row.update(incident_height_m=2 * a_i, reflected_height_m=2 * a_r,
                       reflection_coefficient=k_r,
                       incident_error_pct=100 * (2 * a_i / ref.first_harmonic - 1))
    lv = level_gauge(scene)
    if lv is None:
        return row
    row["level_gauge"] = scene.gauges[lv].name
    if window.n_waves >= 1:
        first = _window_mask(t, window.start, window.start + T)
        last = _window_mask(t, window.end - T, window.end)
        row.update(mean_level_start_m=float(np.nanmean(eta[lv, first])) - swl,
                   mean_level_end_m=float(np.nanmean(eta[lv, last])) - swl)
        row["mean_level_drift_m"] = row["mean_level_end_m"] - row["mean_level_start_m"]
    cg = group_velocity(T, d, g)
    x_g, x_p = scene.gauges[lv].x, pad.x
    arrive = pad.ramp_periods * T + (x_g - x_p) / cg + 0.5 * T
    back = (2 * structure_x(scene) - x_p - x_g) / cg
    end = min(back, float(t[-1]) + 0.5 * (t[-1] - t[-2])) if t.size > 1 else arrive
    # whole periods after the wave has arrived, before the reflection is back and within
    # the record (a short run may end before either)
    n = int(math.floor((end - arrive) / T + 1e-9)) if math.isfinite(end) else 0
    if n >= 1:
        row.update(incident_window_start_s=arrive, incident_window_end_s=arrive + n * T)
        m = _window_mask(t, arrive, arrive + n * T)
        stats = waves.record_statistics(t[m], eta[lv, m], T, still_water_level=swl)
        row.update(gauge_crest_m=stats["crest"], gauge_trough_m=stats["trough"],
                   gauge_height_m=stats["height"],
                   gauge_first_harmonic_m=stats["first_harmonic"])
    return row
