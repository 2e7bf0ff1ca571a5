"""The planning and the table of a parametric sweep (isph.analysis.sweep): points of a
grid or of zipped lists, their names, the comparison each gets, and the increases of a
synthetic sweep whose volumes are known exactly."""

import numpy as np
import pytest

from isph.analysis import figures
from isph.analysis import overtopping as ot
from isph.analysis import sweep

from .test_overtopping import T, gauges_dataset, ramps, times

RAW = {"porous": {"breakwater": {"crest_level": 0.02, "armour_slope": 1.5},
                  "paddle": {"height": 0.105}},
       "vertical": {"breakwater": {"crest_level": 0.02}, "paddle": {"height": 0.105}}}


def test_a_grid_takes_every_combination_and_zip_the_lists_side_by_side():
    spec = {"design": "porous", "parameters": {"breakwater.crest_level": [0.0, 0.04],
                                               "paddle.height": [0.09, 0.12]}}
    grid = sweep.combinations("s", spec)
    assert grid == [{"breakwater.crest_level": c, "paddle.height": h}
                    for c in (0.0, 0.04) for h in (0.09, 0.12)]
    zipped = sweep.combinations("s", {**spec, "combine": "zip"})
    assert zipped == [{"breakwater.crest_level": 0.0, "paddle.height": 0.09},
                      {"breakwater.crest_level": 0.04, "paddle.height": 0.12}]
    with pytest.raises(sweep.SweepError, match="sweeps.s.parameters: zipped lists differ"):
        sweep.combinations("s", {**spec, "combine": "zip", "parameters": {
            "a.b": [1, 2], "c": [1]}})


def test_points_are_named_for_their_values_and_compared_at_the_same_values():
    spec = {"design": "vertical", "parameters": {"breakwater.crest_level": [0.0, 0.04]},
            "compare_with": "porous"}
    points, cmp = sweep.plan("freeboard", spec, RAW)
    assert [p.name for p in points] == ["vertical@crest_level=0", "vertical@crest_level=0.04"]
    assert cmp["vertical@crest_level=0.04"].name == "porous@crest_level=0.04"
    assert points[1].apply(RAW["vertical"])["breakwater"]["crest_level"] == 0.04
    assert RAW["vertical"]["breakwater"]["crest_level"] == 0.02  # the input is unchanged
    # the caisson sets no armour slope: the porous points are compared with it as it stands
    points, cmp = sweep.plan("slope", {"design": "porous", "compare_with": "vertical",
                                       "parameters": {"breakwater.armour_slope": [2.0]}}, RAW)
    assert cmp["porous@armour_slope=2"] == sweep.Point("vertical", "vertical", {})
    # no compare_with: the design as it stands
    points, cmp = sweep.plan("slope", {"design": "porous",
                                       "parameters": {"breakwater.armour_slope": [2.0]}}, RAW)
    assert cmp["porous@armour_slope=2"] == sweep.Point("porous", "porous", {})
    assert [p.name for p in sweep.runs(points, cmp)] == ["porous@armour_slope=2", "porous"]


def test_set_path_reaches_into_lists_and_refuses_missing_items():
    data = {"porous": [{"porosity": 0.5}], "paddle": {}}
    sweep.set_path(data, "porous.0.porosity", 0.4)
    sweep.set_path(data, "paddle.height", 0.1)
    assert data == {"porous": [{"porosity": 0.4}], "paddle": {"height": 0.1}}
    assert sweep.has_path(data, "porous.0.porosity") and not sweep.has_path(data, "porous.1")
    with pytest.raises(sweep.SweepError, match="porous.3: no such list item"):
        sweep.set_path(data, "porous.3.porosity", 0.4)


def test_the_table_gives_each_point_its_increase_over_its_comparison():
    # the caisson overtops 1.55, 1.3 and 1.1 times what the porous design does at crest
    # levels 0, 0.02 and 0.04 m, the porous design 2, 1.5 and 1.2 mm³/m per wave
    t = times()
    spec = {"design": "vertical", "compare_with": "porous",
            "parameters": {"breakwater.crest_level": [0.0, 0.02, 0.04]}}
    points, cmp = sweep.plan("freeboard", spec, RAW)
    records = {}
    for p, base, ratio in zip(points, (2e-3, 1.5e-3, 1.2e-3), (1.55, 1.3, 1.1)):
        rng = np.random.default_rng(len(records))
        per = base * rng.lognormal(0.0, 0.2, 7)  # the same waves reach both designs
        records[cmp[p.name].name] = (t, ramps(t, 5.205, per))
        records[p.name] = (t, ramps(t, 5.205, ratio * per))
    summary, waves, window = ot.analyse(gauges_dataset(records), T, points[0].name)
    table = sweep.sweep_table(points, cmp, summary, waves, {p.name: 1e-3 for p in points})
    assert list(table.columns) == ["breakwater.crest_level", *sweep.SWEEP_COLUMNS]
    np.testing.assert_allclose(table["increase_pct"], [55.0, 30.0, 10.0], atol=1e-9)
    # every wave is the same multiple of the compared one: the interval has no width
    np.testing.assert_allclose(table["increase_ci_low_pct"], [55.0, 30.0, 10.0], atol=1e-6)
    assert (table["volume_ci_low_m2"] < table["overtopping_volume_m2"]).all()
    assert table["compare_volume_m2"].iloc[2] == pytest.approx(
        table["overtopping_volume_m2"].iloc[2] / 1.1, rel=1e-9)
    fig = figures.sweep_figure(table, ["breakwater.crest_level"])
    assert fig.axes[0].get_xlabel() == "breakwater.crest_level (m)"


def test_a_sweep_of_an_unknown_design_or_a_workflow_key_is_refused():
    with pytest.raises(sweep.SweepError, match="sweeps.s.design: 'rubble' is not one of"):
        sweep.plan("s", {"design": "rubble", "parameters": {"paddle.height": [0.1]}}, RAW)
    with pytest.raises(sweep.SweepError, match="sweeps.s.compare_with: 'rubble'"):
        sweep.plan("s", {"design": "porous", "compare_with": "rubble",
                         "parameters": {"paddle.height": [0.1]}}, RAW)
    with pytest.raises(sweep.SweepError, match="sweeps.s.parameters.seed: the workflow"):
        sweep.plan("s", {"design": "porous", "parameters": {"seed": [1, 2]}}, RAW)
