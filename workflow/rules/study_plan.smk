# The speed–accuracy study's cases and run folders (issue #7), for the rules of study.smk:
# planned by isph.analysis.study.plan from config `study:` on top of a preset and checked
# when the workflow is planned, before any job; a bad entry stops with one line naming its
# key. Functions only (no rules), so that the rule files hold rules alone.

from functools import cache

from isph.analysis import study as isph_study

STUDY = config["study"]
# a case name is dx<number>, dt<number> or tol<number>; it never contains a "/"
STUDY_CASE_PATTERN = r"(dx|dt|tol)[0-9.e+-]+"


@cache
def study_cases(preset):
    """{name: Case} of the study on top of ``preset`` (isph.analysis.study.plan), every
    case's scene checked; a bad config entry stops the workflow naming its key."""
    for i, d in enumerate(STUDY["designs"]):
        if d not in DESIGN_NAMES:
            config_error(f"study.designs[{i}]: '{d}' is not one of the designs "
                         f"({', '.join(DESIGN_NAMES)})")
    if config["baseline"] not in STUDY["designs"]:
        config_error(f"study.designs: {STUDY['designs']} must include the baseline "
                     f"'{config['baseline']}' (the increases are over it)")
    base = {d: design_scene(d, preset) for d in STUDY["designs"]}
    tolerances = {d: sc.pressure_solver.tolerance for d, sc in base.items()}
    if len(set(tolerances.values())) != 1:
        config_error(f"study.designs: the designs' pressure_solver.tolerance differ "
                     f"({tolerances}) with preset '{preset}'; the study needs one")
    try:
        cases = isph_study.plan(STUDY["resolutions"], STUDY["time_step_factors"],
                                STUDY["tolerances"], next(iter(tolerances.values())))
    except ValueError as exc:
        config_error(f"study.{exc}")
    for case in cases:
        for d in STUDY["designs"]:
            try:
                design_scene(d, preset, case.overrides(base[d].time_step))
            except isph_scene.SceneError as exc:
                config_error(f"study.{case.source} (case {case.name}) applied to "
                             f"{DESIGN_DIR}/{d}.yaml with preset '{preset}': {exc}")
    return {c.name: c for c in cases}


def study_overrides(preset, design, case):
    """The scene keys study case ``case`` replaces in the design's preset scene."""
    base = design_scene(design, preset)
    return study_cases(preset)[case].overrides(base.time_step)


@cache
def study_run_dir(preset, design, case):
    """The folder of the run of ``case`` and design ``design``: a preset's own run of the
    design when its scene is exactly the case's (and `study.reuse_runs`), else
    results/{preset}/study/{design}/{case}."""
    if STUDY["reuse_runs"]:
        scene = design_scene(design, preset, study_overrides(preset, design, case)).data
        for other in [preset] + [p for p in config["presets"] if p != preset]:
            try:
                if design_scene(design, other).data == scene:
                    return f"results/{other}/{design}/r0"
            except isph_scene.SceneError:
                continue
    return f"results/{preset}/study/{design}/{case}"


def study_runs(preset):
    """[{case, design, dir}] of every run of the study, cases in plan order."""
    return [{"case": c, "design": d, "dir": study_run_dir(preset, d, c)}
            for c in study_cases(preset) for d in STUDY["designs"]]


def study_files(preset):
    return [f"results/{preset}/study/{name}"
            for name in ("speed_accuracy.csv", "speed_accuracy.md", "convergence.csv",
                         "pareto.png", "pareto.pdf")]


study_cases(PRESET)  # check the study's config with the rest, before any job
