# The parametric design studies' points and run folders (config `sweeps:`), for the rules
# of sweep.smk: planned by isph.analysis.sweep.plan on top of a preset and checked when the
# workflow is planned, before any job; an unknown parameter path, a value the scene schema
# refuses or a structure that cannot be built stops with one line naming the sweep and the
# parameter. Functions only (no rules).

from functools import cache

from isph.analysis import sweep as isph_sweep

SWEEPS = config.get("sweeps") or {}


def sweep_scene(preset, point, repeat=0):
    """The validated scene of a sweep point (its design + preset + the point's values),
    named for the point, with the repeat's seed (`named_scene`)."""
    data = point.apply(design_data(point.design, preset))
    return named_scene(data, point.name, repeat, point.design)


@cache
def sweep_plan(preset, name):
    """(points, comparisons) of sweep ``name`` (isph.analysis.sweep.plan), every point's
    scene checked; a bad entry stops the workflow naming the sweep and the parameter."""
    spec = SWEEPS[name]
    raw = {d: design_data(d, preset) for d in DESIGN_NAMES}
    try:
        points, comparisons = isph_sweep.plan(name, spec, raw)
    except isph_sweep.SweepError as exc:
        config_error(str(exc))
    for p in isph_sweep.runs(points, comparisons):
        try:
            sweep_scene(preset, p)
        except (isph_sweep.SweepError, isph_scene.SceneError) as exc:
            where = ", ".join(f"{k} = {v!r}" for k, v in p.values.items()) or "as it stands"
            config_error(f"sweeps.{name}.parameters ({where}, point {p.name}) with preset "
                         f"'{preset}': {exc}")
    return points, comparisons


def sweep_point(preset, name, point_name):
    """The Point named ``point_name`` among the runs of sweep ``name``."""
    points, comparisons = sweep_plan(preset, name)
    for p in isph_sweep.runs(points, comparisons):
        if p.name == point_name:
            return p
    raise WorkflowError(f"sweep '{name}' has no point '{point_name}'")


def write_sweep_scene(preset, name, point_name, repeat, out, log):
    """Write the scene of a sweep point's repeat (defaults filled) to ``out`` and what was
    applied to ``log``."""
    point = sweep_point(preset, name, point_name)
    sc = sweep_scene(preset, point, repeat)
    note = (f"sweep '{name}' point '{point.name}': design '{point.design}' with preset "
            f"'{preset}' and {point.values}, repeat {repeat}")
    header = f"# Scene of {note} (written by the workflow).\n"
    Path(out).write_text(f"{header}{sc.to_yaml()}")
    Path(log).write_text(f"prepare_sweep_scene: {note} -> {out}\n")


def sweep_run_dir(preset, name, point):
    """The folder (without r{k}) of a point's runs: the design's own run,
    results/{preset}/{design}, where the point's scene is the design's as it stands, else
    results/{preset}/sweeps/{name}/{point}."""
    base = design_data(point.design, preset)
    if point.apply(base) == base:
        return f"results/{preset}/{point.design}"
    return f"results/{preset}/sweeps/{name}/{point.name}"


def sweep_runs(preset, name):
    """[{point, design, dir}] of every run of a sweep (points, then their comparisons)."""
    points, comparisons = sweep_plan(preset, name)
    return [{"point": p.name, "design": p.design, "values": p.values,
             "dir": sweep_run_dir(preset, name, p)}
            for p in isph_sweep.runs(points, comparisons)]


def sweep_run_files(preset, name, filename):
    """``filename`` of every run of a sweep, run by run, each with its repeats."""
    return [f"{r['dir']}/r{k}/{filename}" for r in sweep_runs(preset, name)
            for k in range(repeats(preset))]


def sweep_files(preset):
    return [f"results/{preset}/sweeps/{name}.{ext}" for name in SWEEPS
            for ext in ("csv", "png", "pdf")]


for _name in SWEEPS:  # check the sweeps with the rest, before any job
    sweep_plan(PRESET, _name)
