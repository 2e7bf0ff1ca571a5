"""The overtopping analysis on synthetic gauge records whose volumes are known exactly.

Each synthetic design overtops once per wave period T = 1.4 s: a smooth ramp of the
cumulative volume V(t) by v_k (m²) over 0.2 s around t = c0 + k T. The gauges are sampled
every 0.01 s for 13 s, like the paper's runs."""

import math

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from isph.analysis import overtopping as ot
from isph.io import open_gauges

T = 1.4
DT = 0.01
DURATION = 13.0


def times(duration=DURATION, dt=DT):
    return np.round(np.arange(0.0, duration + 0.5 * dt, dt), 10)


def ramps(t, first_centre, volumes, width=0.2, period=T):
    """V(t): smoothstep ramps of ``volumes[k]`` centred at first_centre + k·period."""
    v = np.zeros_like(t)
    for k, vol in enumerate(volumes):
        s = np.clip((t - (first_centre + k * period)) / width + 0.5, 0.0, 1.0)
        v += vol * s * s * (3 - 2 * s)
    return v


def gauges_dataset(records):
    """A dataset like isph.io.open_gauges gives: overtopping_volume(design, time)."""
    t = next(iter(records.values()))[0]
    data = np.stack([v for _, v in records.values()])
    return xr.Dataset({"overtopping_volume": (("design", "time"), data)},
                      coords={"design": list(records), "time": t})


def three_designs():
    t = times()
    # first ramps start at 5.105 s (porous), 5.205 s (vertical), 5.305 s (sloping)
    return {
        "porous": (t, ramps(t, 5.205, [1.0e-3] * 7)),
        "vertical": (t, ramps(t, 5.305, [1.55e-3] * 7)),
        "sloping": (t, ramps(t, 5.405, [2.05e-3] * 7)),
    }


def test_window_starts_half_a_period_before_the_first_overtopping():
    t, v = three_designs()["porous"]
    # the porous ramp starts at 5.105 s: the first sample with V > 0 is 5.11 s
    assert ot.first_time_above(t, v) == pytest.approx(5.11)
    w = ot.analysis_window([5.11, 5.21, 5.31], T, 0.0, 13.0)
    # start 5.11 − 0.7 = 4.41 s; floor((13 − 4.41)/1.4) = 6 whole periods -> 12.81 s
    assert w.start == pytest.approx(4.41)
    assert w.n_waves == 6
    assert w.end == pytest.approx(12.81)
    assert w.length == pytest.approx(8.4)
    np.testing.assert_allclose(w.wave_edges(), 4.41 + 1.4 * np.arange(7))


def test_one_window_from_labelled_records():
    # 'a' first overtops at 5.11 s, 'b' at 5.21 s; b's record stops at 10 s (NaN after it)
    t = times()
    va = ramps(t, 5.205, [1e-3] * 7)
    vb = ramps(t, 5.305, [1e-3] * 7)
    vb[t > 10.0] = np.nan
    w = ot.records_window({"a": (t, va), "b": (t, vb)}, T)
    # start 5.11 − 0.7 = 4.41 s; floor((10 − 4.41)/1.4) = 3 whole periods -> 8.61 s
    assert (w.start, w.end) == (pytest.approx(4.41), pytest.approx(8.61))
    assert (w.n_waves, w.period, w.rule) == (3, T, "half a period before the first overtopping")
    # the rule from the first times and the common span, bit for bit; the same records
    # unlabelled and in the other order give the same window
    assert w == ot.analysis_window([5.11, 5.21], T, 0.0, 10.0)
    assert ot.records_window([(t, vb), (t, va)], T) == w
    # a threshold of 0.5 mm²: the first samples above it are 5.21 s (a) and 5.31 s (b)
    assert ot.records_window({"a": (t, va), "b": (t, vb)}, T, threshold=5e-4) == \
        ot.analysis_window([5.21, 5.31], T, 0.0, 10.0)
    fixed = ot.records_window({"a": (t, va), "b": (t, vb)}, T, start=2.0)
    assert (fixed.start, fixed.n_waves, fixed.rule) == (2.0, 5, "fixed start")


def test_a_record_of_one_sample_is_refused_naming_it():
    t = times()
    va = ramps(t, 5.205, [1e-3] * 7)
    with pytest.raises(ValueError, match=r"^design 'b' \(repeat 1\) has fewer than two "
                                         "overtopping samples$"):
        ot.records_window({"a": (t, va), "design 'b' (repeat 1)": (t[:1], va[:1])}, T)
    with pytest.raises(ValueError, match=r"^record \('dx0.02', 'porous'\) has fewer than two"):
        ot.records_window({("dx0.02", "porous"): ([0.0, 1.0], [0.0, np.nan])}, T)
    with pytest.raises(ValueError, match="^record 1 has fewer than two overtopping samples$"):
        ot.records_window([(t, va), (t[:1], va[:1])], T)
    with pytest.raises(ValueError, match="^no records to take the analysis window over$"):
        ot.records_window({}, T)
    # analyse names the design and the repeat (design b has one sample that is not NaN)
    data = gauges_dataset({"a": (t, va), "b": (t, np.where(t == 0.0, 0.0, np.nan))})
    with pytest.raises(ValueError, match=r"^design 'b' \(repeat 0\) has fewer than two"):
        ot.analyse(data, T, "a")


def test_volumes_discharges_and_increases_are_exact():
    summary, waves, window = ot.analyse(gauges_dataset(three_designs()), T, "porous")
    assert window == ot.records_window(three_designs(), T)  # the one window of the records
    rows = summary.set_index("design")
    # six events lie wholly inside the window (centres 5.205 … 12.205 s + lag, each
    # ±0.1 s, the last at 12.405 + 0.1 < 12.81 s); the 7th (13.6 s) is past the record
    assert rows.loc["porous", "overtopping_volume_m2"] == pytest.approx(6.0e-3, rel=1e-12)
    assert rows.loc["vertical", "overtopping_volume_m2"] == pytest.approx(9.3e-3, rel=1e-12)
    assert rows.loc["sloping", "overtopping_volume_m2"] == pytest.approx(12.3e-3, rel=1e-12)
    assert rows.loc["porous", "isph_q_m2_s"] == pytest.approx(6.0e-3 / 8.4, rel=1e-12)
    assert rows.loc["porous", "increase_pct"] == 0.0
    assert rows.loc["vertical", "increase_pct"] == pytest.approx(55.0, abs=1e-9)
    assert rows.loc["sloping", "increase_pct"] == pytest.approx(105.0, abs=1e-9)
    assert set(rows["window_start_s"]) == {window.start}
    assert rows.loc["vertical", "first_overtopping_s"] == pytest.approx(5.21)
    # per-wave volumes: one event in each of the six slots
    per = waves[waves["design"] == "vertical"]
    assert list(per["wave"]) == [1, 2, 3, 4, 5, 6]
    np.testing.assert_allclose(per["volume_m2"], 1.55e-3, rtol=1e-12)
    assert per["t_end_s"].iloc[-1] == pytest.approx(12.81)


def test_per_wave_volumes_follow_growing_waves():
    t = times()
    vols = [1e-4 * (k + 1) for k in range(7)]
    data = gauges_dataset({"a": (t, ramps(t, 5.205, vols)), "b": (t, ramps(t, 5.205, vols))})
    summary, waves, _ = ot.analyse(data, T, "a")
    np.testing.assert_allclose(waves[waves.design == "a"]["volume_m2"], vols[:6], rtol=1e-12)
    assert summary.set_index("design").loc["b", "increase_pct"] == pytest.approx(0.0)


def test_volume_in_the_unfinished_last_period_is_not_counted():
    # one extra event at 12.9 s (inside the record, after the window's end at 12.81 s)
    t = times()
    v = ramps(t, 5.205, [1e-3] * 6) + ramps(t, 12.9, [5e-3], width=0.1)
    summary, _, window = ot.analyse(gauges_dataset({"a": (t, v)}), T, "a")
    assert window.end == pytest.approx(12.81)
    assert summary["overtopping_volume_m2"].iloc[0] == pytest.approx(6e-3, rel=1e-12)


def test_a_fixed_start_and_interpolation_between_samples():
    # a linear volume V = 1e-3 t: over [2.005, 2.005 + 7·1.4] the volume is 9.8e-3
    t = times()
    data = gauges_dataset({"a": (t, 1e-3 * t)})
    summary, waves, window = ot.analyse(data, T, "a", start=2.005)
    assert window.start == 2.005 and window.n_waves == 7
    assert summary["overtopping_volume_m2"].iloc[0] == pytest.approx(9.8e-3, rel=1e-9)
    np.testing.assert_allclose(waves["volume_m2"], 1.4e-3, rtol=1e-9)
    assert summary["isph_q_m2_s"].iloc[0] == pytest.approx(1e-3, rel=1e-9)


def test_no_overtopping_gives_zero_volumes_and_no_increase():
    t = times(duration=2.0)
    data = gauges_dataset({"a": (t, np.zeros_like(t)), "b": (t, np.zeros_like(t))})
    summary, waves, window = ot.analyse(data, T, "a")
    assert window.start == 0.0 and window.end == pytest.approx(1.4) and window.n_waves == 1
    assert window.rule.startswith("start of the record")
    assert (summary["overtopping_volume_m2"] == 0).all()
    assert summary["increase_pct"].isna().all()
    assert math.isnan(summary["first_overtopping_s"].iloc[0])


def test_shorter_than_a_period_ends_at_the_record_end():
    t = times(duration=1.0)
    w = ot.analysis_window([math.nan], T, 0.0, 1.0)
    assert (w.start, w.end, w.n_waves) == (0.0, 1.0, 0)
    v = 2e-3 * t
    assert ot.window_volume(t, v, w) == pytest.approx(2e-3)
    assert len(ot.wave_volumes(t, v, w)) == 0


def test_records_of_different_length_share_the_common_span():
    # design b's record stops at 10 s (NaN after it, as open_mfdataset's outer join gives)
    t = times()
    va = ramps(t, 5.205, [1e-3] * 7)
    vb = va.copy()
    vb[t > 10.0] = np.nan
    summary, _, window = ot.analyse(gauges_dataset({"a": (t, va), "b": (t, vb)}), T, "a")
    # start 4.41 s; floor((10 − 4.41)/1.4) = 3 periods -> 8.61 s, three events each
    assert window.end == pytest.approx(8.61)
    np.testing.assert_allclose(summary["overtopping_volume_m2"], 3e-3, rtol=1e-12)


def test_bad_inputs_are_refused():
    data = gauges_dataset(three_designs())
    with pytest.raises(ValueError, match="baseline 'rubble'"):
        ot.analyse(data, T, "rubble")
    with pytest.raises(ValueError, match="period"):
        ot.analysis_window([1.0], 0.0, 0.0, 13.0)
    with pytest.raises(ValueError, match="outside the records"):
        ot.analysis_window([1.0], T, 0.0, 13.0, start=20.0)


def test_increase_pct():
    assert ot.increase_pct(1.55, 1.0) == pytest.approx(55.0)
    assert ot.increase_pct(0.5, 1.0) == pytest.approx(-50.0)
    assert math.isnan(ot.increase_pct(1.0, 0.0))


def test_summary_table_has_the_spec_columns_and_references():
    isph, _, window = ot.analyse(gauges_dataset(three_designs()), T, "porous")
    table = ot.summary_table(
        isph, "porous", references={"vertical": {"paper": 55, "liu": 45},
                                    "sloping": {"paper": 105, "liu": 100}},
        eurotop={"porous": ("armoured_crown_wall", 5.0e-3),
                 "vertical": ("vertical_wall", 3.0e-3), "sloping": (None, math.nan)})
    for col in ("design", "overtopping_volume_m2", "increase_pct", "paper_increase_pct",
                "liu_increase_pct", "eurotop_q_m2_s", "isph_q_m2_s"):
        assert col in table.columns
    rows = table.set_index("design")
    assert rows.loc["porous", "paper_increase_pct"] == 0.0
    assert rows.loc["sloping", "liu_increase_pct"] == 100.0
    assert rows.loc["vertical", "eurotop_increase_pct"] == pytest.approx(-40.0)
    assert math.isnan(rows.loc["sloping", "eurotop_q_m2_s"])
    md = ot.to_markdown(table, window, "porous")
    # every wave overtops the same volume: the intervals have no width
    assert ("| vertical | 0.0093 [0.0093, 0.0093] | +55 % [+55, +55] | +55 % | +45 % | "
            "0.00111 | 0.003 | -40 % |") in md
    assert ("| sloping | 0.0123 [0.0123, 0.0123] | +105 % [+105, +105] | +105 % | +100 % | "
            "0.00146 | – | – |") in md
    assert not rows.loc["vertical", "liu_inside_ci"]  # 45 % is outside [55, 55]
    assert "| porous | 0.006 [0.006, 0.006] | baseline | – | – | 0.000714 |" in md
    assert ("Liu et al.'s RANS increase lies outside the interval for vertical" in md)
    assert rows["paper_inside_ci"].isna()["porous"]  # the baseline is not compared
    assert "4.41–12.81 s" in md and "irregular waves" in md


def test_open_mfdataset_of_netcdf_files(tmp_path):
    """The path the workflow takes: gauges.nc files on disk, opened with dask through
    isph.io.open_gauges (xr.open_mfdataset), design names from the scene_name attribute."""
    dirs = []
    for name, (t, v) in three_designs().items():
        d = tmp_path / name
        d.mkdir()
        ds = xr.Dataset({"overtopping_volume": ("time", v),
                         "overtopping_rate": ("time", np.gradient(v, t))},
                        coords={"time": t}, attrs={"scene_name": name})
        ds.to_netcdf(d / "gauges.nc")
        dirs.append(d)
    gauges = open_gauges(dirs)
    assert gauges["overtopping_volume"].chunks is not None  # dask-backed
    summary, _, _ = ot.analyse(gauges, T, "porous")
    rows = summary.set_index("design")
    assert list(rows.index) == ["porous", "vertical", "sloping"]
    assert rows.loc["sloping", "increase_pct"] == pytest.approx(105.0, abs=1e-9)
    assert isinstance(summary, pd.DataFrame)


def test_the_spec_tables_carry_variant_beside_design():
    """overtopping.csv and per_wave.csv: SPEC §5/§6 call the design column `variant`; it
    stands right after `design`, the same names, and the rest keeps its order."""
    table = pd.DataFrame({"design": ["porous", "vertical"], "repeat": [0, 0],
                          "volume_m2": [0.01, 0.02]})
    out = ot.with_spec_names(table)
    assert list(out.columns) == ["design", "variant", "repeat", "volume_m2"]
    assert list(out["variant"]) == ["porous", "vertical"]
    assert list(table.columns) == ["design", "repeat", "volume_m2"]  # the input untouched
