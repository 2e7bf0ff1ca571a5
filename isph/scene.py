"""Read a YAML scene file, validate it and return a typed, immutable `Scene`.

Validation happens here, once, before any work: a bad scene raises `SceneError` with one
line that names the field (``fluid.rho0: -1 is less than or equal to the minimum of 0``)
or, for an unknown key, the closest valid one.
"""

import copy
import difflib
from dataclasses import dataclass
from functools import cached_property
from importlib import resources
from pathlib import Path

import jsonschema
import numpy as np
import yaml

from . import sections
from .geometry import points_in_polygon


class SceneError(ValueError):
    """A scene file that cannot be run; the message is one line naming the field."""


def _schema():
    text = resources.files("isph").joinpath("schemas/scene.schema.yaml").read_text()
    return yaml.safe_load(text)


SCHEMA = _schema()
MAX_LATTICE_NODES = 5e6  # domain area / dx²; the paper's flume at dx = 0.0025 m has 1.1e6


def _path(error):
    parts = []
    for p in error.absolute_path:
        parts.append(f"[{p}]" if isinstance(p, int) else (("." if parts else "") + str(p)))
    return "".join(parts) or "(top level)"


def _subschema(schema, path):
    """The schema that applies at ``path`` (follows properties, items and $ref)."""
    node = schema
    for p in path:
        if "$ref" in node:
            node = SCHEMA["$defs"][node["$ref"].split("/")[-1]]
        node = node["items"] if isinstance(p, int) else node.get("properties", {}).get(p, {})
    if "$ref" in node:
        node = SCHEMA["$defs"][node["$ref"].split("/")[-1]]
    return node


def _message(error):
    where = _path(error)
    if error.validator == "additionalProperties":
        allowed = list(_subschema(SCHEMA, list(error.absolute_path)).get("properties", {}))
        extra = sorted(set(error.instance) - set(allowed))
        key = extra[0] if extra else "?"
        prefix = "" if where == "(top level)" else where + "."
        hint = difflib.get_close_matches(key, allowed, n=1)
        tip = f" (did you mean '{hint[0]}'?)" if hint else f" (allowed: {', '.join(allowed)})"
        return f"{prefix}{key}: unknown key{tip}"
    if error.validator == "required":
        missing = error.message.split("'")[1] if "'" in error.message else error.message
        prefix = "" if where == "(top level)" else where + "."
        return f"{prefix}{missing}: required key is missing"
    return f"{where}: {error.message}"


def _fill_defaults(schema, data):
    """Insert the schema's defaults for absent keys (recursively, in place)."""
    if "$ref" in schema:
        schema = SCHEMA["$defs"][schema["$ref"].split("/")[-1]]
    if isinstance(data, dict):
        for key, sub in schema.get("properties", {}).items():
            if key not in data and "default" in sub:
                data[key] = copy.deepcopy(sub["default"])
            if key in data:
                _fill_defaults(sub, data[key])
    elif isinstance(data, list) and "items" in schema:
        for item in data:
            _fill_defaults(schema["items"], item)


def _check_finite(node, where=""):
    """NaN and infinity pass the schema's bounds (YAML writes them .nan, .inf): refuse."""
    items = node.items() if isinstance(node, dict) else enumerate(node)
    for k, v in items:
        here = f"{where}[{k}]" if isinstance(k, int) else (f"{where}.{k}" if where else k)
        if isinstance(v, float) and not np.isfinite(v):
            raise SceneError(f"{here}: {v} is not a finite number")
        if isinstance(v, (dict, list)):
            _check_finite(v, here)


def _check_consistency(d):
    _check_finite(d)
    dom = d["domain"]
    if dom["xmax"] <= dom["xmin"]:
        raise SceneError("domain.xmax: must be greater than domain.xmin")
    if dom["zmax"] <= dom["zmin"]:
        raise SceneError("domain.zmax: must be greater than domain.zmin")
    # the spacing first: the lattice's counts below need a finite number of nodes
    if d["dx"] * 4 > min(dom["xmax"] - dom["xmin"], dom["zmax"] - dom["zmin"]):
        raise SceneError(f"dx: {d['dx']} is too large for the domain")
    nodes = (dom["xmax"] - dom["xmin"]) / d["dx"] * (dom["zmax"] - dom["zmin"]) / d["dx"]
    if nodes > MAX_LATTICE_NODES:
        raise SceneError(f"dx: {d['dx']} puts {nodes:.2g} lattice nodes in the domain, more "
                         f"than the {MAX_LATTICE_NODES:.0e} this solver is meant for")
    for i, reg in enumerate(d["fluid_regions"]):
        x0, z0, x1, z1 = reg["box"]
        if x1 <= x0 or z1 <= z0:
            raise SceneError(f"fluid_regions[{i}].box: x1 > x0 and z1 > z0 are required")
        if x0 < dom["xmin"] or x1 > dom["xmax"] or z0 < dom["zmin"] or z1 > dom["zmax"]:
            raise SceneError(f"fluid_regions[{i}].box: lies outside the domain")
        if _lattice_nodes(x0, x1, d["dx"]) == 0 or _lattice_nodes(z0, z1, d["dx"]) == 0:
            raise SceneError(f"fluid_regions[{i}].box: {reg['box']} holds no particle of "
                             f"the lattice (nodes at (i + 1/2) dx, dx = {d['dx']} m)")
    for name in ("gauges", "probes"):
        for i, g in enumerate(d[name]):
            if not dom["xmin"] <= g["x"] <= dom["xmax"]:
                raise SceneError(f"{name}[{i}].x: {g['x']} lies outside the domain")
            if "z" in g and not dom["zmin"] <= g["z"] <= dom["zmax"]:
                raise SceneError(f"{name}[{i}].z: {g['z']} lies outside the domain")
    for name in ("solids", "porous"):
        for i, item in enumerate(d[name]):
            _check_polygon(f"{name}[{i}].polygon", item["polygon"], d["dx"])
    for i, zone in enumerate(d["porous"]):
        if zone["drag_model"] == "forchheimer" and "stone_diameter" not in zone:
            raise SceneError(f"porous[{i}].stone_diameter: required by drag_model "
                             f"forchheimer (the armour's D50, m)")
    solids = [item["polygon"] for item in d["solids"]]
    for i, pr in enumerate(d["probes"]):
        if _inside_any(pr["x"], pr["z"], solids):
            raise SceneError(f"probes[{i}]: ({pr['x']}, {pr['z']}) lies inside a solid")
    pad = d.get("paddle")
    if pad:
        if not dom["xmin"] < pad["x"] < dom["xmax"]:
            raise SceneError(f"paddle.x: {pad['x']} lies outside the domain")
        face = pad["x"] + 0.5 * d["dx"]
        if not any(r["box"][0] <= face < r["box"][2] for r in d["fluid_regions"]):
            raise SceneError(f"paddle.x: {pad['x']}: no fluid region in front of the paddle")
        mid_depth = max(r["box"][3] for r in d["fluid_regions"]) - 0.5 * pad["depth"]
        if _inside_any(pad["x"] + 0.5 * d["dx"], mid_depth, solids):
            raise SceneError(f"paddle.x: {pad['x']} puts the paddle's face inside a solid")
        try:
            order = _paddle_order(pad, abs(float(d["gravity"])))
        except (OverflowError, ZeroDivisionError, ValueError):  # e.g. a subnormal depth
            raise SceneError(f"paddle: period {pad['period']} s in depth {pad['depth']} m is "
                             f"outside what linear wavemaker theory can evaluate") from None
        if "second_order_gain" in pad and order != 2:
            raise SceneError(f"paddle.second_order_gain: scales Madsen's second-order "
                             f"motion, which a paddle of order {order} does not have "
                             f"(paddle.order: 2)")
        _check_paddle_travel(pad, d, mid_depth, solids)
    ot = d.get("overtopping")
    for key in ("x", "z_min"):
        if ot and key not in ot:
            raise SceneError(f"overtopping.{key}: required (or a breakwater section, which "
                             "sets it)")
    if ot and not dom["xmin"] < ot["x"] < dom["xmax"]:
        raise SceneError(f"overtopping.x: {ot['x']} lies outside the domain")
    if ot and ot["return"] == "recirculate" and not pad:
        raise SceneError("overtopping.return: recirculate needs a paddle (the water is "
                         "pumped back through the paddle's face)")


def _lattice_nodes(a, b, dx):
    """How many lattice coordinates (i + 1/2) dx lie in [a, b) (m)."""
    return max(0, int(np.ceil(b / dx - 0.5)) - int(np.ceil(a / dx - 0.5)))


def _paddle_excursion(pad, g):
    """(lowest, highest) x of the paddle's face over its target motion, m: sampled over
    the ramp and the period after it (64 samples a period, at most 20,000), where the
    motion is periodic. Corrections of an absorbing paddle come on top of it."""
    from .paddle import Paddle

    paddle = Paddle(pad["x"], pad["height"], pad["period"], pad["depth"],
                    stroke=pad.get("stroke"), ramp_periods=pad["ramp_periods"], g=g,
                    order=_paddle_order(pad, g),
                    second_order_gain=pad.get("second_order_gain", 1.0))
    n = int(min(20000, max(256, 64 * (pad["ramp_periods"] + 1))))
    t = np.linspace(0.0, paddle.ramp + paddle.period, n)
    x = np.array([paddle.target_position(ti) for ti in t])
    if paddle.x_harmonics is not None:  # the stream-function motion's own stroke
        return float(x.min()), float(x.max()), float(x.max() - x.min())
    return float(x.min()), float(x.max()), paddle.stroke


# the shortest paddle wave a scene may ask for, in particle spacings (the presets' wave is
# 220 of them long at dx = 0.01 m, the steep wave of the extremes 98)
MIN_WAVELENGTH_SPACINGS = 10


def _check_paddle_travel(pad, d, mid_depth, solids):
    """The paddle's wave must be at least `MIN_WAVELENGTH_SPACINGS` spacings long (a
    period of 1e-14 s drove the face at 5e11 m/s, and the neighbour search of the first
    step ran out of memory). The face's travel [x − S/2, x + S/2] (the target motion's,
    ramp included) must stay half a spacing inside the domain, a spacing short of the far
    end of the fluid and out of the solids: a face at the domain's end pulls the fluid
    that follows it (which the walls keep no closer than the face) out of the domain, and
    one that reaches a solid or the fluid's end squeezes the water through it."""
    g = abs(float(d["gravity"]))
    if g == 0.0:
        raise SceneError("gravity: 0 leaves the paddle's wave undefined (linear wavemaker "
                         "theory needs gravity)")
    from raschii import RaschiiError

    from .paddle import biesel_ratio
    try:
        lo, hi, stroke = _paddle_excursion(pad, g)
    except RaschiiError:  # the stream-function paddle: Fenton's wave has no solution
        height = pad["height"]
        if "stroke" in pad:
            height = pad["stroke"] * biesel_ratio(pad["period"], pad["depth"], g)
        raise SceneError(f"paddle.order: stream_function has no Fenton wave of height "
                         f"{height:.3g} m and period {pad['period']} s in depth "
                         f"{pad['depth']} m (beyond the breaking limit, or the solution "
                         f"does not converge)") from None
    except (OverflowError, ZeroDivisionError, ValueError):
        raise SceneError(f"paddle: period {pad['period']} s in depth {pad['depth']} m is "
                         f"outside what linear wavemaker theory can evaluate") from None
    from .paddle import wavenumber
    length = 2.0 * np.pi / wavenumber(pad["period"], pad["depth"], g)
    if not length >= MIN_WAVELENGTH_SPACINGS * d["dx"]:
        raise SceneError(f"paddle.period: {pad['period']} s makes a wave {length:.3g} m "
                         f"long in depth {pad['depth']} m, shorter than "
                         f"{MIN_WAVELENGTH_SPACINGS} spacings (dx = {d['dx']} m): the "
                         f"particles cannot resolve it")
    if "stroke" in pad:
        what = f"paddle.stroke: {pad['stroke']} m moves"
    else:
        what = (f"paddle.height: {pad['height']} m needs a stroke of {stroke:.3g} m "
                f"(wavemaker theory of order {_paddle_order(pad, g)}), which moves")
    dom, dx = d["domain"], d["dx"]
    if lo < dom["xmin"] + 0.5 * dx:  # the fluid following the face must stay inside
        raise SceneError(f"{what} the paddle's face back to x = {lo:.3g} m, less than half "
                         f"a spacing inside the domain (xmin = {dom['xmin']} m)")
    end = max(r["box"][2] for r in d["fluid_regions"])
    if hi + dx > min(end, dom["xmax"]):
        raise SceneError(f"{what} the paddle's face forward to x = {hi:.3g} m, within a "
                         f"spacing of the fluid's far end (x = {min(end, dom['xmax'])} m)")
    xs = np.arange(lo + 0.5 * dx, hi + 0.5 * dx + 0.25 * dx, 0.25 * dx)
    for k, poly in enumerate(solids):
        hit = points_in_polygon(xs, np.full(xs.size, mid_depth), poly)
        if np.any(hit):
            raise SceneError(f"{what} the paddle's face from x = {lo:.3g} to {hi:.3g} m, "
                             f"into solids[{k}] (at x = {xs[hit][0]:.3g} m)")


def _check_polygon(where, poly, dx):
    """A polygon is closed implicitly (a repeated first point is accepted) and must
    enclose an area of at least dx²/4 with no repeated consecutive vertex."""
    pts = [tuple(map(float, p)) for p in poly]
    if len(pts) > 3 and pts[0] == pts[-1]:
        pts = pts[:-1]
    if len(pts) < 3:
        raise SceneError(f"{where}: needs at least 3 distinct points")
    for k in range(len(pts)):
        if pts[k] == pts[k - 1]:
            raise SceneError(f"{where}[{k}]: repeats the previous point")
    area = 0.5 * abs(sum(x0 * z1 - x1 * z0
                         for (x0, z0), (x1, z1) in zip(pts, pts[1:] + pts[:1])))
    if area < 0.25 * dx * dx:
        raise SceneError(f"{where}: is degenerate (area {area:.3g} m², points on a line?)")


def _inside_any(x, z, polygons):
    return any(bool(points_in_polygon(np.array([x]), np.array([z]), p)[0]) for p in polygons)


def _typed(cls, key, optional=False, items=False, **renamed):
    """A cached property of `Scene`: its section ``key`` as a ``cls`` (`isph.sections`),
    built once; ``optional``: None where the scene has no such section; ``items``: a list
    section, a tuple of ``cls`` (empty where absent). ``renamed``: field = scene key."""
    def typed(self):
        if items:
            return tuple(sections.build(cls, item) for item in self.data.get(key, []))
        data = self.data.get(key) if optional else self.data[key]
        return sections.build(cls, data, **renamed) if data else None

    typed.__doc__ = f"The scene's ``{key}`` as `sections.{cls.__name__}`" + (
        " (a tuple)." if items else ", or None where absent." if optional else ".")
    return cached_property(typed)


@dataclass(frozen=True)
class Scene:
    """A validated scene. Lengths in m, times in s, densities in kg/m³.

    ``data`` holds the complete scene with defaults filled in (what the outputs record);
    the attributes are the typed views the solver uses.
    """

    data: dict
    source: str = "<dict>"

    @property
    def name(self):
        return self.data["name"]

    @property
    def dx(self):
        return float(self.data["dx"])

    @property
    def h(self):
        """Smoothing length h = h_factor·dx, m."""
        return float(self.data["h_factor"]) * self.dx

    @property
    def duration(self):
        return float(self.data["duration"])

    @property
    def output_interval(self):
        """Time between snapshots, s."""
        return float(self.data["output_interval"])

    @property
    def gauge_interval(self):
        """Time between gauge and probe samples, s."""
        return float(self.data["gauge_interval"])

    @property
    def checkpoint_interval(self):
        """Simulated time between checkpoints (s), or None: every few minutes of wall time."""
        value = self.data.get("checkpoint_interval")
        return float(value) if value else None

    @property
    def rho0(self):
        """Reference density ρ0, kg/m³."""
        return self.fluid.rho0

    @property
    def nu(self):
        """Kinematic viscosity ν, m²/s."""
        return self.fluid.nu

    @property
    def gravity(self):
        return float(self.data["gravity"])

    @property
    def domain(self):
        return dict(self.data["domain"])

    @property
    def fluid_regions(self):
        return [tuple(r["box"]) for r in self.data["fluid_regions"]]

    @property
    def solids(self):
        """The solid bodies' polygons, each a list of (x, z) vertices (m)."""
        return [[tuple(p) for p in s["polygon"]] for s in self.data["solids"]]

    @property
    def porous_polygons(self):
        """The porous zones' polygons, each a list of (x, z) vertices (m)."""
        return [[tuple(p) for p in s["polygon"]] for s in self.data.get("porous", [])]

    @property
    def still_water_level(self):
        """z (m) of the still water: the highest top of the fluid regions."""
        return max(box[3] for box in self.fluid_regions)

    # --- the typed sections (`isph.sections`), built once ---
    fluid = _typed(sections.Fluid, "fluid")
    time_step = _typed(sections.TimeStep, "time_step")
    pressure_solver = _typed(sections.PressureSolver, "pressure_solver")
    free_surface = _typed(sections.FreeSurface, "free_surface")
    shifting = _typed(sections.Shifting, "shifting")
    physics = _typed(sections.Physics, "physics")
    paddle = _typed(sections.PaddleSection, "paddle", optional=True)
    overtopping = _typed(sections.OvertoppingSection, "overtopping", optional=True,
                         return_mode="return")
    gauges = _typed(sections.Gauge, "gauges", items=True)
    probes = _typed(sections.Probe, "probes", items=True)

    def section(self, key):
        """A copy of one section of the scene (dict or list), defaults filled."""
        return copy.deepcopy(self.data.get(key))

    def to_yaml(self):
        return yaml.safe_dump(self.data, sort_keys=False)


def from_dict(data, source="<dict>"):
    """Validate a scene given as a dict; raises SceneError."""
    if not isinstance(data, dict):
        raise SceneError(f"{source}: a scene must be a mapping of keys to values")
    data = copy.deepcopy(data)
    validator = jsonschema.Draft202012Validator(SCHEMA)
    errors = sorted(validator.iter_errors(data), key=lambda e: (len(e.absolute_path), e.path))
    if errors:
        raise SceneError(_message(errors[0]))
    if "breakwater" in data:
        _build_breakwater(data)
        errors = sorted(validator.iter_errors(data),
                        key=lambda e: (len(e.absolute_path), e.path))
        if errors:
            raise SceneError(f"breakwater: what it builds is not valid: {_message(errors[0])}")
    _fill_defaults(SCHEMA, data)
    _check_consistency(data)
    _fill_paddle_order(data)
    scene = Scene(data=data, source=source)
    from .geometry import thin_solid_problem

    problem = thin_solid_problem(scene)
    if problem is not None:
        raise SceneError(problem)
    return scene


def _build_breakwater(d):
    """Replace what an earlier load built from ``d["breakwater"]`` (items with ``source:
    breakwater``) by what it builds now (isph.geometry.breakwater_parts), in place: the
    caisson and slope after the scene's own solids, the armour after its porous zones,
    the overtopping line's x and z_min, and three toe gauges where the scene has none."""
    from .geometry import BreakwaterError, breakwater_parts

    bw = copy.deepcopy(d["breakwater"])
    _fill_defaults(SCHEMA["properties"]["breakwater"], bw)
    ot = d.get("overtopping") or {}
    if ot.get("source") != "breakwater":
        for key in ("x", "z_min"):
            if key in ot:
                raise SceneError(f"overtopping.{key}: the breakwater section sets it (the "
                                 "caisson's rear crest edge); leave it out")
    bed = bw.get("bed_level")
    if bed is None:
        if not d.get("paddle"):
            raise SceneError("breakwater.bed_level: required in a scene without a paddle")
        bed = -float(d["paddle"]["depth"])
    try:
        parts = breakwater_parts(bw, float(bed), d["domain"])
    except BreakwaterError as exc:
        raise SceneError(str(exc)) from None

    def own(items):
        return [item for item in items if item.get("source") != "breakwater"]

    d["solids"] = own(d.get("solids", [])) + parts["solids"]
    d["porous"] = own(d.get("porous", [])) + parts["porous"]
    gauges = own(d.get("gauges", []))
    if not any(g.get("group") == "toe" for g in gauges):
        gauges += parts["toe_gauges"]
    d["gauges"] = gauges
    d["overtopping"] = {**{k: v for k, v in ot.items() if k not in ("x", "z_min")},
                        **parts["overtopping"], "source": "breakwater"}


def _paddle_order(pad, g):
    """The paddle's ``order``, or where the scene gives none: 2 for a wave whose Ursell
    number exceeds `isph.paddle.SECOND_ORDER_URSELL`, 1 for a smaller one and for a paddle
    driven by its ``stroke`` (the motion the user gave is not changed unasked)."""
    from .paddle import default_order

    if "order" in pad:
        return pad["order"] if isinstance(pad["order"], str) else int(pad["order"])
    if "stroke" in pad:
        return 1
    return default_order(pad["height"], pad["period"], pad["depth"], g)


def _fill_paddle_order(d):
    pad = d.get("paddle")
    if pad:
        pad["order"] = _paddle_order(pad, abs(float(d["gravity"])))


def load(path):
    """Read and validate the scene file at ``path``; raises SceneError."""
    path = Path(path)
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise SceneError(f"{path}: no such scene file") from None
    except OSError as exc:
        raise SceneError(f"{path}: cannot be read ({exc.strerror})") from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or "invalid YAML"
        raise SceneError(f"{path}: YAML syntax error{where}: {problem}") from None
    try:
        return from_dict(data, source=str(path))
    except SceneError as exc:
        raise SceneError(f"{path}: {exc}") from None
