# Configuration checks and helpers shared by the rules. Everything here runs when the
# workflow is planned, before any job: a bad config stops with one message naming the key.

import copy
import re
from functools import cache
from pathlib import Path

import yaml
from snakemake.utils import validate

from isph import scene as isph_scene
from isph.analysis import eurotop

DESIGN_DIR = Path("config/designs")
SCENE_DIR = Path("config/scenes")


def config_error(message):
    """Stop the workflow with one line about the config."""
    raise WorkflowError(f"config: {message}")


def _json_path(path):
    """designs[2].eurotop.type from the path parts of a schema error."""
    out = ""
    for p in path:
        if isinstance(p, int):
            out = f"{out}[{p}]"
        else:
            out = f"{out}.{p}" if out else str(p)
    return out or "(top level)"


def validate_config(cfg):
    """snakemake.utils.validate against workflow/schemas/config.schema.yaml (fills the
    defaults), with the schema's error turned into one line naming the key."""
    try:
        validate(cfg, "../schemas/config.schema.yaml")
    except WorkflowError as exc:
        import jsonschema

        err = exc.__context__
        if not isinstance(err, jsonschema.ValidationError):
            raise
        if err.validator in ("anyOf", "oneOf") and "description" in err.schema:
            config_error(f"{_json_path(err.absolute_path)}: {err.instance!r} is not valid "
                         f"(expected {err.schema['description']})")
        # the deepest error says most, e.g. inside designs[2].eurotop
        while err.context:
            err = max(err.context, key=lambda e: len(e.absolute_path))
        where = _json_path(err.absolute_path)
        if err.validator == "additionalProperties":
            import difflib

            allowed = list(err.schema.get("properties", {}))
            key = sorted(set(err.instance) - set(allowed))[0]
            hint = difflib.get_close_matches(key, allowed, n=1)
            tip = f"did you mean '{hint[0]}'?" if hint else f"allowed: {', '.join(allowed)}"
            prefix = "" if where == "(top level)" else f"{where}."
            config_error(f"{prefix}{key}: unknown key ({tip})")
        config_error(f"{where}: {err.message}")


def normalise_designs(cfg):
    """The designs as a list of dicts {name, label, eurotop, reference}."""
    out = []
    for item in cfg["designs"]:
        d = {"name": item} if isinstance(item, str) else dict(item)
        d.setdefault("label", d["name"])
        d.setdefault("eurotop", None)
        d.setdefault("reference", {})
        out.append(d)
    return out


def merge(base, overrides):
    """``base`` with ``overrides`` applied: mappings merge key by key, anything else
    replaces (a copy; neither argument changes)."""
    out = copy.deepcopy(base)
    for key, value in overrides.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = merge(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


PRESET_WORKFLOW_KEYS = ("repeats",)  # preset keys for the workflow, not scene keys


def preset_overrides(preset):
    """The scene keys a preset overrides (its workflow keys, such as repeats, left out)."""
    return {k: v for k, v in config["presets"][preset].items()
            if k not in PRESET_WORKFLOW_KEYS}


def repeats(preset):
    """How many repeats of every design a preset runs (presets.NAME.repeats, default 1)."""
    return int(config["presets"][preset].get("repeats", 1))


@cache
def _design_file(design):
    """A design's scene file as read (cached: callers get copies through `merge`)."""
    return yaml.safe_load((DESIGN_DIR / f"{design}.yaml").read_text())


def design_data(design, preset):
    """A design's scene file as a dict with the preset's scene keys applied (a copy)."""
    return merge(_design_file(design), preset_overrides(preset))


def named_scene(data, name, repeat, design):
    """The validated scene of ``data`` named ``name`` (so that outputs are labelled by
    design or sweep point); repeat k > 0 has ``seed: k`` (its lattice perturbed,
    isph.particles.perturbed_lattice), repeat 0 is the scene as drawn."""
    data["name"] = name
    if int(repeat) > 0:
        data["seed"] = int(repeat)
    return isph_scene.from_dict(data, source=str(DESIGN_DIR / f"{design}.yaml"))


def design_scene(design, preset, extra=None, repeat=0):
    """The validated scene (isph.scene.Scene) of a design with a preset applied, and then
    the scene keys ``extra`` (a study case's), named for the design, with the repeat's
    seed (`named_scene`)."""
    path = DESIGN_DIR / f"{design}.yaml"
    isph_scene.from_dict(_design_file(design), source=str(path))  # the file alone
    return named_scene(merge(design_data(design, preset), extra or {}), design, repeat,
                       design)


def write_scene(design, preset, out, log=None, extra=None, case=None, repeat=0):
    """Write the scene a simulation runs (design + preset [+ a study case's keys
    ``extra``] [+ the repeat's seed], defaults filled) to ``out``, and what was applied
    to ``log``."""
    sc = design_scene(design, preset, extra, repeat)
    note = (f"design '{design}' with preset '{preset}': {DESIGN_DIR}/{design}.yaml with "
            f"presets.{preset} = {preset_overrides(preset)} applied")
    if extra:
        note += f", then study case '{case}' = {extra}"
    if int(repeat) > 0:
        note += f", repeat {repeat} (seed {repeat})"
    header = (f"# Scene of {note},\n"
              "# validated and with every default filled in (written by the workflow).\n")
    Path(out).write_text(header + sc.to_yaml())
    if log:
        Path(log).write_text(f"prepare_scene: {note} -> {out}\n")


def check_config(cfg):
    """The checks the schema cannot make; each failure names the key or the file."""
    names = [d["name"] for d in DESIGNS]
    for i, name in enumerate(names):
        if name in names[:i]:
            config_error(f"designs[{i}]: '{name}' is listed twice")
    if cfg["baseline"] not in names:
        config_error(f"baseline: '{cfg['baseline']}' is not one of the designs "
                     f"({', '.join(names)})")
    if cfg["preset"] not in cfg["presets"]:
        config_error(f"preset: '{cfg['preset']}' is not one of the presets "
                     f"({', '.join(cfg['presets'])})")
    for name, keys in cfg["presets"].items():
        if "seed" in keys:
            config_error(f"presets.{name}.seed: the workflow sets each repeat's seed "
                         "(repeat k has seed k, repeat 0 none); use presets.NAME.repeats")
    for i, d in enumerate(DESIGNS):
        path = DESIGN_DIR / f"{d['name']}.yaml"
        if not path.is_file():
            config_error(f"designs[{i}]: design '{d['name']}' has no scene file {path}")
        try:
            isph_scene.load(path)
        except isph_scene.SceneError as exc:
            config_error(f"designs[{i}]: {exc}")
        if "seed" in _design_file(d["name"]):
            config_error(f"designs[{i}]: {path} sets seed; the workflow sets each repeat's "
                         "seed (repeat k has seed k, repeat 0 none)")
        try:
            sc = design_scene(d["name"], cfg["preset"])
        except isph_scene.SceneError as exc:
            config_error(f"presets.{cfg['preset']} applied to {path}: {exc}")
        if d["eurotop"]:
            try:
                eurotop.check_settings(d["eurotop"])
                eurotop.from_scene(sc, d["eurotop"])
            except ValueError as exc:
                config_error(f"designs[{i}].eurotop.{exc}")


validate_config(config)
DESIGNS = normalise_designs(config)
DESIGN_NAMES = [d["name"] for d in DESIGNS]
check_config(config)
PRESET = config["preset"]
VALIDATION_SCENES = sorted(p.stem for p in SCENE_DIR.glob("*.yaml"))

# where the simulations of one machine hold their seats (`isph.core_share`)
CORE_SHARE_FOLDER = "results/.core_share"


def shared_cores(wildcards, threads):
    """The cores a simulation may take once the jobs beside it leave them idle: --cores
    when Snakemake runs the jobs on this machine and threads.share_idle_cores is on, else
    the job's own threads (a cluster job has only what it was given)."""
    if (config["threads"]["share_idle_cores"] and workflow.local_exec
            and not workflow.remote_exec):
        try:
            return max(threads, int(workflow.cores))
        except WorkflowError:  # no --cores (a report, a dry run of the plan)
            pass
    return threads


def _alternatives(names):
    return "|".join(re.escape(n) for n in names)


wildcard_constraints:
    preset=_alternatives(config["presets"]),
    design=_alternatives(DESIGN_NAMES),
    repeat=r"\d+",


FIELD_KINDS = ("velocity", "pressure", "turbulence")


def figure_stems():
    """{key: file stem} of the figures in the paper's order: 1 set-ups; then for each
    design in config order velocity, pressure and turbulence (Figs. 2–4, 5–7, 8–10 for
    three designs); then overtopping history, gauges, probes and the incident wave."""
    stems = {"setups": "fig01_setups"}
    n = 1
    for kind in FIELD_KINDS:
        for name in DESIGN_NAMES:
            n += 1
            stems[f"{kind}_{name}"] = f"fig{n:02d}_{kind}_{name}"
    for key in ("overtopping", "gauges", "probes", "incident"):
        n += 1
        stems[key] = f"fig{n:02d}_{key}"
    return stems


FIGURE_STEMS = figure_stems()


def figure_files(preset):
    """Every figure file (PNG and PDF) of a preset."""
    return [f"results/{preset}/figures/{stem}.{ext}"
            for stem in FIGURE_STEMS.values() for ext in ("png", "pdf")]


def run_dirs(preset):
    """The run folders results/{preset}/{design}/r{k} of every design and repeat, design
    by design."""
    return [f"results/{preset}/{name}/r{k}" for name in DESIGN_NAMES
            for k in range(repeats(preset))]


def run_files(preset, filename, repeat=None):
    """``filename`` (gauges.nc, scene.yaml, …) of every design's runs, all repeats
    (design-major) or only ``repeat``."""
    if repeat is not None:
        return [f"results/{preset}/{name}/r{repeat}/{filename}" for name in DESIGN_NAMES]
    return [f"{d}/{filename}" for d in run_dirs(preset)]


def summary_files(preset):
    return [f"results/{preset}/summary/{name}"
            for name in ("overtopping.csv", "overtopping.md", "per_wave.csv", "waves.csv")]


FIGURE_CAPTIONS = {
    "setups": ("setups.rst", "Set-ups"),
    "velocity": ("velocity.rst", "Velocity"),
    "pressure": ("pressure.rst", "Pressure"),
    "turbulence": ("turbulence.rst", "Turbulence"),
    "overtopping": ("overtopping.rst", "Overtopping"),
    "gauges": ("gauges.rst", "Gauges"),
    "probes": ("probes.rst", "Gauges"),
    "incident": ("incident.rst", "Waves"),
}


def figure_outputs(keys):
    """Named outputs {key: PNG flagged for the report, key_pdf: PDF} of figure ``keys``;
    the report labels each PNG with its figure number and design."""
    out = {}
    for key in keys:
        stem = FIGURE_STEMS[key]
        kind, _, design = key.partition("_")
        caption, category = FIGURE_CAPTIONS[kind]
        labels = {"figure": f"Fig. {int(stem[3:5])}", "design": design or "all"}
        out[key] = report(f"results/{{preset}}/figures/{stem}.png",
                          caption=f"../report/{caption}", category=category, labels=labels)
        out[f"{key}_pdf"] = f"results/{{preset}}/figures/{stem}.pdf"
    return out
