"""Planning the workflow: the default and named presets, the validation scenes, bad
configurations refused with a message naming the key or the file, and a new design that
takes a scene file and one config line."""

import re

import pytest
import yaml

from .helpers import ROOT, job_counts, snakemake, workflow_copy

CONFIG = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
DESIGNS = [d if isinstance(d, str) else d["name"] for d in CONFIG["designs"]]


def test_the_default_preset_is_paper_and_plans_every_design():
    assert CONFIG["preset"] == "paper" and CONFIG["baseline"] == "porous"
    assert DESIGNS == ["porous", "vertical", "sloping"]
    proc = snakemake("-n", "--forceall", "--cores", "2")
    assert proc.returncode == 0, proc.output
    for name in DESIGNS:
        for repeat in ("r0", "r1", "r2"):  # the paper preset's three repeats
            for f in ("scene.yaml", "particles.nc", "gauges.nc", "simulate.log",
                      "benchmark.tsv"):
                assert f"results/paper/{name}/{repeat}/{f}" in proc.output
    assert "results/paper/summary/overtopping.csv" in proc.output
    assert "results/paper/figures/fig11_overtopping.pdf" in proc.output
    assert job_counts(proc.output) == {"prepare_scene": 9, "simulate": 9, "analyse": 1,
                                       "figure_setups": 1, "figures": 1, "all": 1}


def test_a_preset_chosen_on_the_command_line():
    proc = snakemake("-n", "--forceall", "--cores", "2", "--config", "preset=quick")
    assert proc.returncode == 0, proc.output
    assert "results/quick/vertical/r2/particles.nc" in proc.output
    assert "results/paper/" not in proc.output


def test_a_change_of_the_paddles_order_alone_plans():
    """config/changes/: a preset that sets the designs' paddle to order 1 and nothing else
    (their mass-transport gain then has nothing to scale) is planned, its scenes valid."""
    proc = snakemake("-n", "--forceall", "--cores", "2", "--configfile",
                     "config/config.yaml", "config/changes/config.yaml", "--config",
                     "preset=quick_order_1")
    assert proc.returncode == 0, proc.output
    assert "results/quick_order_1/vertical/r2/particles.nc" in proc.output


def test_validation_scenes_are_a_separate_target():
    scenes = sorted(p.stem for p in (ROOT / "config" / "scenes").glob("*.yaml"))
    proc = snakemake("-n", "--forceall", "--cores", "2", "validation")
    assert proc.returncode == 0, proc.output
    for scene in scenes:
        assert f"results/scenes/{scene}/particles.nc" in proc.output
    assert job_counts(proc.output) == {"run_scene": len(scenes), "validation": 1}


BAD_CONFIGS = [
    ({"preset": "fast"}, "config: preset: 'fast' is not one of the presets (paper, quick)"),
    ({"threads": {"simulate": "two"}},
     "config: threads.simulate: 'two' is not of type 'integer'"),
    ({"presset": "paper"}, "config: presset: unknown key (did you mean 'preset'?)"),
    ({"baseline": "rubble"},
     "config: baseline: 'rubble' is not one of the designs (porous, vertical, sloping)"),
    ({"presets": {"paper": {"dx": "fine"}}},
     "config: presets.paper applied to config/designs/porous.yaml: dx: 'fine' is not of "
     "type 'number'"),
    ({"presets": {"paper": {"dx": 0.01, "duration": -1}}},
     "config: presets.paper applied to config/designs/porous.yaml: duration: -1 is less "
     "than or equal to the minimum of 0"),
    ({"designs": ["porous", {"name": "vertical", "eurotop": {"type": "cliff"}}]},
     "config: designs[1].eurotop.type: 'cliff' is not one of"),
    ({"designs": [{"name": "porous", "eurotop": {"type": "vertical_wall", "gamma_f": 0.4}}]},
     "config: designs[0].eurotop.gamma_f: not a coefficient of vertical_wall"),
    ({"analysis": {"window_start": "soon"}},
     "config: analysis.window_start: 'soon' is not valid"),
]


@pytest.mark.parametrize("bad, message", BAD_CONFIGS,
                         ids=[next(iter(b)) + str(i) for i, (b, _) in enumerate(BAD_CONFIGS)])
def test_a_bad_config_is_refused_naming_the_key(tmp_path, bad, message):
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(bad))
    proc = snakemake("-n", "--cores", "2", "--configfile", str(path))
    assert proc.returncode != 0
    assert message in proc.output, proc.output
    assert "rule simulate" not in proc.output


def test_a_missing_design_file_is_refused_naming_the_file(tmp_path):
    path = tmp_path / "missing.yaml"
    path.write_text("designs: [porous, vertical, rubble]\n")
    proc = snakemake("-n", "--cores", "2", "--configfile", str(path))
    assert proc.returncode != 0
    assert ("config: designs[2]: design 'rubble' has no scene file "
            "config/designs/rubble.yaml") in proc.output, proc.output


def test_adding_a_design_is_a_scene_file_and_one_config_line(tmp_path):
    wf = workflow_copy(tmp_path / "wf")
    scene = (wf / "config/designs/porous.yaml").read_text()
    scene = scene.replace("name: porous", "name: rubble").replace(
        "drag_coefficient: 1.25", "drag_coefficient: 2.5")
    (wf / "config/designs/rubble.yaml").write_text(scene)
    config = (wf / "config/config.yaml").read_text()
    last = [m for m in re.finditer(r"^  - \{name: .*\}\n", config, re.M)][-1]
    line = "  - {name: rubble, eurotop: {type: armoured_crown_wall, gamma_f: 0.55}}\n"
    (wf / "config/config.yaml").write_text(config[:last.end()] + line + config[last.end():])

    proc = snakemake("-n", "--cores", "2", cwd=wf)
    assert proc.returncode == 0, proc.output
    assert "results/paper/rubble/r0/particles.nc" in proc.output
    # four designs: velocity Figs. 2-5, then pressure from Fig. 6
    assert "results/paper/figures/fig05_velocity_rubble.png" in proc.output
    assert "results/paper/figures/fig06_pressure_porous.png" in proc.output
    assert job_counts(proc.output)["simulate"] == 4 * 3  # four designs, three repeats each

    # the new design's scene is made and validated with the preset applied
    proc = snakemake("--cores", "1", "results/paper/rubble/r0/scene.yaml", cwd=wf)
    assert proc.returncode == 0, proc.output
    made = yaml.safe_load((wf / "results/paper/rubble/r0/scene.yaml").read_text())
    assert made["name"] == "rubble" and made["dx"] == 0.01 and made["duration"] == 13.0
    assert made["porous"][0]["drag_coefficient"] == 2.5
    assert made["time_step"]["cfl"] == 0.375  # the preset's step
    assert made["time_step"]["dt_min"] == 1.0e-6  # defaults filled in
