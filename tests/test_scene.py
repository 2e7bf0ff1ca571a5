import dataclasses
from pathlib import Path

import pytest
import yaml

from isph import scene


def test_defaults_are_filled(tank_scene):
    sc = scene.from_dict(tank_scene())
    assert sc.h == pytest.approx(1.2 * sc.dx)
    assert sc.rho0 == 1000.0 and sc.nu == 1e-6 and sc.gravity == -9.81
    assert sc.data["free_surface"]["divergence_threshold"] == 1.5


@pytest.mark.parametrize("mutate, message", [
    (lambda d: d.pop("dx"), "dx: required key is missing"),
    (lambda d: d.update(dxx=0.1), "dxx: unknown key (did you mean 'dx'?)"),
    (lambda d: d["domain"].update(xmni=0), "domain.xmni: unknown key (did you mean 'xmin'?)"),
    (lambda d: d.update(dx=-0.01), "dx: -0.01 is less than or equal to the minimum of 0"),
    (lambda d: d.update(dx="fine"), "dx: 'fine' is not of type 'number'"),
    # a subnormal paddle depth (the fuzz test's find): the Ursell number's d³ is 0
    (lambda d: d.update(paddle={"x": 0.1, "height": 0.03, "period": 1.0, "depth": 5e-324}),
     "paddle: period 1.0 s in depth 5e-324 m is outside what linear wavemaker theory can "
     "evaluate"),
    # a subnormal spacing (the fuzz test's find): refused before the lattice is counted
    (lambda d: d.update(dx=2.225073858507203e-309), "dx: 2.225073858507203e-309 puts inf "
     "lattice nodes in the domain, more than the 5e+06 this solver is meant for"),
    (lambda d: d.update(fluid={"rho0": 0}), "fluid.rho0: 0 is less than or equal to the minimum of 0"),
    (lambda d: d["fluid_regions"][0].update(box=[0, 0, 1]), "fluid_regions[0].box: [0, 0, 1] is too short"),
    (lambda d: d["domain"].update(xmax=-1.0), "domain.xmax: must be greater than domain.xmin"),
    (lambda d: d.update(gauges=[{"name": "g", "x": 99.0}]), "gauges[0].x: 99.0 lies outside the domain"),
    (lambda d: d.update(porous=[{"polygon": [[0, 0], [0.2, 0], [0.2, 0.2]], "drag_length": 0}]),
     "porous[0].drag_length: 0 is less than or equal to the minimum of 0"),
    (lambda d: d.update(porous=[{"polygon": [[0, 0], [0.2, 0], [0.2, 0.2]], "drag_model": "ergun"}]),
     "porous[0].drag_model: 'ergun' is not one of ['paper', 'forchheimer']"),
    (lambda d: d.update(porous=[{"polygon": [[0, 0], [0.2, 0], [0.2, 0.2]],
                                 "drag_model": "forchheimer"}]),
     "porous[0].stone_diameter: required by drag_model forchheimer (the armour's D50, m)"),
])
def test_bad_scenes_get_one_line_naming_the_field(tank_scene, mutate, message):
    d = tank_scene()
    mutate(d)
    with pytest.raises(scene.SceneError) as err:
        scene.from_dict(d)
    assert str(err.value) == message
    assert "\n" not in str(err.value)


def test_file_errors(tmp_path):
    with pytest.raises(scene.SceneError, match="no such scene file"):
        scene.load(tmp_path / "missing.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\ndx: [0.1\n")
    with pytest.raises(scene.SceneError, match="YAML syntax error at line 3"):
        scene.load(bad)


def test_shipped_scenes_validate():
    from pathlib import Path

    for path in sorted(Path(__file__).parents[1].glob("config/**/*.yaml")):
        if path.name == "config.yaml":
            continue
        scene.load(path)


@pytest.mark.parametrize("change, message", [
    (lambda d: d["solids"].append({"polygon": [[0, 0], [1, 0], [2, 0]]}),
     "solids[1].polygon: is degenerate"),
    (lambda d: d["solids"].append({"polygon": [[0, 0], [0, 0], [1, 1], [0, 1]]}),
     "solids[1].polygon[1]: repeats the previous point"),
    (lambda d: d.update(probes=[{"name": "p", "x": 0.5, "z": -0.03}]),
     "probes[0]: (0.5, -0.03) lies inside a solid"),
    (lambda d: d.update(overtopping={"x": 9.0, "z_min": 0.1}),
     "overtopping.x: 9.0 lies outside the domain"),
    (lambda d: d.update(paddle={"x": -0.03, "height": 0.02, "period": 1.0, "depth": 0.3}),
     "paddle.x: -0.03: no fluid region in front of the paddle"),
    (lambda d: d.update(paddle={"x": 0.4, "height": 0.02, "period": 1.0, "depth": 0.3},
                        solids=d["solids"] + [{"polygon": [[0.3, 0], [0.5, 0], [0.5, 0.3],
                                                           [0.3, 0.3]]}]),
     "paddle.x: 0.4 puts the paddle's face inside a solid"),
])
def test_geometry_errors_name_the_field(tank_scene, change, message):
    d = tank_scene()
    change(d)
    with pytest.raises(scene.SceneError) as err:
        scene.from_dict(d)
    assert str(err.value).startswith(message)
    assert "\n" not in str(err.value)


def test_a_closed_polygon_with_its_first_point_repeated_is_accepted(tank_scene):
    d = tank_scene()
    d["solids"].append({"polygon": [[0.4, 0.0], [0.6, 0.0], [0.6, 0.12], [0.4, 0.12],
                                   [0.4, 0.0]]})
    assert len(scene.from_dict(d).solids) == 2


def paddle_tank(tank_scene, **paddle):
    """The tank with a paddle 0.1 m from its left wall (x = 0): S/2 ≤ 0.1 m of room."""
    d = tank_scene()
    d["paddle"] = {"x": 0.1, "height": 0.02, "period": 1.0, "depth": 0.3, **paddle}
    return d


def test_the_paddle_may_travel_up_to_the_wall_behind_it(tank_scene):
    # the face must keep fluid (half a spacing) in front of it clear of the wall: x − S/2
    # + dx/2 > 0 with dx = 0.02 m, so S < 0.22 m
    scene.from_dict(paddle_tank(tank_scene, stroke=0.218))
    with pytest.raises(scene.SceneError) as err:
        scene.from_dict(paddle_tank(tank_scene, stroke=0.222))
    assert str(err.value).startswith("paddle.stroke: 0.222 m moves the paddle's face from "
                                     "x = -0.011 to 0.211 m, into solids[0]")


@pytest.mark.parametrize("change, message", [
    (lambda d: d.update(solids=[{"polygon": [[-0.06, -0.06], [1.06, -0.06], [1.06, 0.0],
                                             [-0.06, 0.0]]}],  # only the bed
                        paddle={**d["paddle"], "stroke": 0.4}),
     "paddle.stroke: 0.4 m moves the paddle's face back to x = -0.1 m, less than half a "
     "spacing inside the domain (xmin = -0.06 m)"),
    (lambda d: d["paddle"].update(x=0.9),
     "paddle.stroke: 0.2 m moves the paddle's face forward to x = 1 m, within a spacing "
     "of the fluid's far end (x = 1.0 m)"),
    (lambda d: d["paddle"].pop("stroke") and d["paddle"].update(height=0.5),
     "paddle.height: 0.5 m needs a stroke of 0.385 m (wavemaker theory of order 2), which "
     "moves the paddle's face back to x = -0.0945 m, less than half a spacing inside the "
     "domain (xmin = -0.06 m)"),
    (lambda d: d.update(gravity=0.0),
     "gravity: 0 leaves the paddle's wave undefined (linear wavemaker theory needs gravity)"),
])
def test_a_paddle_travelling_out_of_the_flume_is_refused(tank_scene, change, message):
    d = paddle_tank(tank_scene, stroke=0.2)
    change(d)
    with pytest.raises(scene.SceneError) as err:
        scene.from_dict(d)
    assert str(err.value).startswith(message)
    assert "\n" not in str(err.value)


def test_a_fluid_region_holding_no_particle_is_refused(tank_scene):
    """A box 1e-9 m tall (a fuzzed scene's) lies between two rows of the lattice: it
    holds no particle, and is refused before any work; one a row tall holds one."""
    d = tank_scene(dx=0.02)
    d["fluid_regions"] = [{"box": [0.0, 0.0, 1.0, 1e-9]}]
    with pytest.raises(scene.SceneError) as err:
        scene.from_dict(d)
    assert str(err.value) == ("fluid_regions[0].box: [0.0, 0.0, 1.0, 1e-09] holds no "
                              "particle of the lattice (nodes at (i + 1/2) dx, dx = 0.02 m)")
    d["fluid_regions"] = [{"box": [0.0, 0.0, 1.0, 0.011]}]
    scene.from_dict(d)


@pytest.mark.parametrize("period, length", [(1e-14, "1.56e-28"), (0.2, "0.0625")])
def test_a_paddle_wave_shorter_than_ten_spacings_is_refused(tank_scene, period, length):
    """A period of 1e-14 s (which a fuzzed scene had) would drive the face at 5e11 m/s;
    0.2 s makes a wave of 0.0625 m = 3 spacings at dx = 0.02 m (deep water, gT²/2π):
    neither can be resolved, and both are refused before any work."""
    d = paddle_tank(tank_scene, stroke=0.2)
    d["paddle"]["period"] = period
    with pytest.raises(scene.SceneError) as err:
        scene.from_dict(d)
    msg = str(err.value)
    assert msg.startswith(f"paddle.period: {period} s makes a wave {length} m long") and (
        "shorter than 10 spacings (dx = 0.02 m)" in msg), msg
    assert "\n" not in msg


def test_the_typed_sections_carry_the_schemas_defaults(tank_scene):
    """Each section's dataclass holds what the schema's defaults fill in, typed; a
    section the scene lacks is None; the key `return` is the field `return_mode`."""
    from isph import sections

    schema = yaml.safe_load((Path(scene.__file__).parent / "schemas"
                             / "scene.schema.yaml").read_text())["properties"]
    sc = scene.from_dict(tank_scene())
    for attr, cls in (("fluid", sections.Fluid), ("time_step", sections.TimeStep),
                      ("pressure_solver", sections.PressureSolver),
                      ("free_surface", sections.FreeSurface),
                      ("shifting", sections.Shifting), ("physics", sections.Physics)):
        section = getattr(sc, attr)
        assert isinstance(section, cls), attr
        for key, sub in schema[attr]["properties"].items():
            assert getattr(section, key) == sub["default"], (attr, key)
            assert type(getattr(section, key)) is type(sub["default"]), (attr, key)
    assert sc.rho0 == 1000.0 and sc.nu == 1e-6
    assert sc.paddle is None and sc.overtopping is None and sc.gauges == ()
    d = tank_scene(overtopping={"x": 0.5, "z_min": 0.2},
                   gauges=[{"name": "g1", "x": 0.3}], probes=[{"name": "p", "x": 0.2, "z": 0.1}])
    sc = scene.from_dict(d)
    assert sc.overtopping == sections.OvertoppingSection(x=0.5, z_min=0.2, return_mode="none")
    assert sc.gauges == (sections.Gauge(name="g1", x=0.3, group=None),)
    assert sc.probes[0].z == 0.1
    with pytest.raises(dataclasses.FrozenInstanceError):
        sc.fluid.rho0 = 1025.0
    # a section not filled by the loader is refused, naming the missing key
    with pytest.raises(KeyError, match="Fluid: the key 'nu' is missing"):
        sections.build(sections.Fluid, {"rho0": 1000.0})
