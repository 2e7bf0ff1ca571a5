"""The parametric structure of a scene's ``breakwater`` section (isph.geometry.
breakwater_parts): the three designs written with it give exactly the particles, zones and
overtopping line of the polygons they were drawn with before, its dimensions move the
geometry as they say, and a structure that cannot be built is refused naming the key."""

import copy
from pathlib import Path

import numpy as np
import pytest
import yaml

from isph import geometry
from isph import scene as scene_mod

DESIGN_DIR = Path(__file__).parents[1] / "config" / "designs"
BED = [[-5.3, -0.35], [0.7, -0.35], [0.7, -0.28], [-5.3, -0.28]]
CAISSON = [[0.0, -0.28], [0.18, -0.28], [0.18, 0.02], [0.0, 0.02]]
ARMOUR = [[-0.50, -0.28], [0.0, -0.28], [0.0, 0.02], [-0.05, 0.02]]
# the designs as polygons, as they were drawn before the breakwater section
DRAWN = {
    "porous": {"solids": [BED, CAISSON], "porous": [ARMOUR]},
    "vertical": {"solids": [BED, CAISSON], "porous": []},
    "sloping": {"solids": [BED, CAISSON, ARMOUR], "porous": []},
}


def raw(name):
    return yaml.safe_load((DESIGN_DIR / f"{name}.yaml").read_text())


def as_drawn(name, dx):
    """The design's scene with its breakwater replaced by the literal polygons."""
    d = raw(name)
    del d["breakwater"]
    d["dx"] = dx
    d["solids"] = [{"polygon": p} for p in DRAWN[name]["solids"]]
    d["porous"] = [{"polygon": p, "drag_coefficient": 1.25, "drag_length": 0.01,
                    "porosity": 0.5} for p in DRAWN[name]["porous"]]
    d["overtopping"] = {"x": 0.18, "z_min": 0.02, "return": "recirculate"}
    return scene_mod.from_dict(d)


def with_breakwater(name, dx=0.02, **changes):
    d = raw(name)
    d["dx"] = dx
    d["breakwater"].update(changes)
    return scene_mod.from_dict(d)


def strip(items):
    return [{k: v for k, v in item.items() if k != "source"} for item in items]


@pytest.mark.parametrize("dx", [0.02, 0.01])
@pytest.mark.parametrize("name", ["porous", "vertical", "sloping"])
def test_the_designs_give_the_particles_of_their_polygons(name, dx):
    built, drawn = with_breakwater(name, dx), as_drawn(name, dx)
    a, b = geometry.build(built), geometry.build(drawn)
    for key in a:
        np.testing.assert_array_equal(a[key], b[key], err_msg=key)
    assert strip(built.data["porous"]) == drawn.data["porous"]
    ot = {k: v for k, v in built.data["overtopping"].items() if k != "source"}
    assert ot == drawn.data["overtopping"]
    assert built.data["gauges"] == drawn.data["gauges"]  # the designs' own toe gauges


def test_a_written_scene_loads_to_the_same_scene():
    sc = with_breakwater("porous")
    again = scene_mod.from_dict(yaml.safe_load(sc.to_yaml()))
    assert again.data == sc.data
    assert len(again.data["solids"]) == 2 and len(again.data["porous"]) == 1


def test_the_dimensions_move_the_structure():
    # a crest 4 cm higher with the wall fixed: the armour's toe moves 1.5 × 0.04 m seaward
    sc = with_breakwater("porous", crest_level=0.06)
    armour = sc.data["porous"][0]["polygon"]
    assert armour[0] == [pytest.approx(-0.56), -0.28]
    assert armour[3] == [pytest.approx(-0.05), 0.06]
    assert sc.data["overtopping"]["z_min"] == 0.06 and sc.data["overtopping"]["x"] == 0.18
    # a gentler slope, 1:3: toe at -(3 × 0.30 + 0.05) = -0.95 m
    sc = with_breakwater("porous", armour_slope=3.0)
    assert sc.data["porous"][0]["polygon"][0][0] == pytest.approx(-0.95)
    # the toe placed instead of the wall: the wall follows, 0.50 m landward of the toe
    d = raw("porous")
    del d["breakwater"]["wall_x"]
    d["breakwater"]["toe_x"] = -0.3
    sc = scene_mod.from_dict(d)
    assert sc.data["solids"][1]["polygon"][0] == [pytest.approx(0.2), -0.28]
    assert sc.data["overtopping"]["x"] == pytest.approx(0.38)
    # the armour's drag from the section
    sc = with_breakwater("porous", drag_coefficient=2.5, porosity=0.4)
    assert sc.data["porous"][0]["drag_coefficient"] == 2.5
    assert sc.data["porous"][0]["porosity"] == 0.4


def test_toe_gauges_are_added_where_the_scene_has_none():
    d = raw("porous")
    d["gauges"] = [g for g in d["gauges"] if g.get("group") != "toe"]
    sc = scene_mod.from_dict(d)
    toe = [g for g in sc.data["gauges"] if g.get("group") == "toe"]
    assert [g["x"] for g in toe] == pytest.approx([-1.4, -1.1, -0.8])


@pytest.mark.parametrize("changes, message", [
    ({"crest_level": -0.01}, "breakwater.crest_level: -0.01 m puts the crest below"),
    ({"toe_x": -0.4}, "breakwater.toe_x: .* the armour would run through the caisson"),
    ({"toe_x": -0.6}, "breakwater.toe_x: .* stop short of it"),
    ({"caisson_width": 0.8}, "breakwater.caisson_width: the caisson's rear"),
    ({"armour_slope": 30.0}, "breakwater.armour_slope: the structure's toe"),
    ({"crest_level": 0.9}, "breakwater.crest_level: 0.9 m lies above the domain"),
    ({"type": "rubble_mound"}, "breakwater.type"),
    ({"berm_width": -0.1}, "breakwater.berm_width"),
])
def test_a_structure_that_cannot_be_built_is_refused_naming_the_key(changes, message):
    with pytest.raises(scene_mod.SceneError, match=message):
        with_breakwater("porous", **changes)


def test_the_overtopping_line_is_not_given_twice():
    d = raw("vertical")
    d["overtopping"]["x"] = 0.2
    with pytest.raises(scene_mod.SceneError, match="overtopping.x: the breakwater section"):
        scene_mod.from_dict(d)
    d = copy.deepcopy(raw("vertical"))
    del d["breakwater"]
    with pytest.raises(scene_mod.SceneError, match="overtopping.x: required"):
        scene_mod.from_dict(d)
