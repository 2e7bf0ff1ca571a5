"""The speed–accuracy study's functions on synthetic runs with known answers: the plan of
cases, the shared window, the convergence of each quantity (exact second order gives
p = 2 and the exact limit), what is reported when a series does not converge, the errors,
the Pareto front, the Markdown and the figure."""

import math

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from isph.analysis import convergence, figures, overtopping, study
from isph.analysis.overtopping import Window
from isph.sections import TimeStep

TIME_STEP = TimeStep(cfl=0.25, force_factor=0.25, dt_max=0.002, dt_min=1e-6)  # defaults


def default_plan():
    return study.plan([0.02, 0.015, 0.01], [0.5, 1.0, 2.0], [1e-4, 1e-6, 1e-8], 1e-6)


# --- the plan ---------------------------------------------------------------------------

def test_the_default_plan_names_and_orders_the_cases():
    cases = default_plan()
    assert [c.name for c in cases] == ["dx0.02", "dx0.015", "dx0.01", "dt0.5", "dt2",
                                       "tol1e-04", "tol1e-08"]
    assert [c.series for c in cases] == (["resolution"] * 3 + ["time_step"] * 2
                                         + ["tolerance"] * 2)
    # the time-step and tolerance series run at the coarsest spacing, the resolution
    # series at factor 1 and the scene's own tolerance
    assert [c.dx for c in cases] == [0.02, 0.015, 0.01, 0.02, 0.02, 0.02, 0.02]
    assert [c.time_step_factor for c in cases] == [1, 1, 1, 0.5, 2, 1, 1]
    assert [c.tolerance for c in cases] == [1e-6] * 5 + [1e-4, 1e-8]
    assert [c.source for c in cases] == [
        "resolutions[0]", "resolutions[1]", "resolutions[2]", "time_step_factors[0]",
        "time_step_factors[2]", "tolerances[0]", "tolerances[2]"]


def test_each_case_replaces_its_scene_keys():
    cases = {c.name: c for c in default_plan()}
    assert cases["dx0.015"].overrides(TIME_STEP) == {"dx": 0.015}
    # the factor scales cfl, force_factor and dt_max together
    assert cases["dt0.5"].overrides(TIME_STEP) == {
        "dx": 0.02, "time_step": {"cfl": 0.125, "force_factor": 0.125, "dt_max": 0.001}}
    assert cases["dt2"].overrides(TIME_STEP) == {
        "dx": 0.02, "time_step": {"cfl": 0.5, "force_factor": 0.5, "dt_max": 0.004}}
    assert cases["tol1e-08"].overrides(TIME_STEP) == {
        "dx": 0.02, "pressure_solver": {"tolerance": 1e-8}}
    # 0.3 × 0.1 is 0.03 in the scene, not 0.030000000000000002
    c = study.plan([0.1, 0.2, 0.3], [0.3], [], 1e-6)[-1]
    assert c.overrides(TimeStep(0.1, 0.1, 0.1, 1e-6))["time_step"] == {
        "cfl": 0.03, "force_factor": 0.03, "dt_max": 0.03}


def test_case_names_read_back_as_their_values():
    assert study.case_name("resolution", 0.0125) == "dx0.0125"
    assert study.case_name("time_step", 2.0) == "dt2"
    assert study.case_name("time_step", 0.75) == "dt0.75"
    assert study.case_name("tolerance", 1e-4) == "tol1e-04"
    assert study.case_name("tolerance", 2.5e-5) == "tol2.5e-05"
    with pytest.raises(ValueError, match="unknown series 'space'"):
        study.case_name("space", 1.0)


def test_the_resolutions_are_sorted_coarse_to_fine_and_the_defaults_not_repeated():
    cases = study.plan([0.01, 0.02, 0.015], [1.0], [1e-5], 1e-5)
    assert [c.name for c in cases] == ["dx0.02", "dx0.015", "dx0.01"]
    assert [c.source for c in cases] == ["resolutions[1]", "resolutions[2]", "resolutions[0]"]


@pytest.mark.parametrize("args, message", [
    (([0.02, 0.01], [], [], 1e-6), "resolutions: [0.02, 0.01] has fewer than three spacings"),
    (([0.02, 0.015, 0.02], [], [], 1e-6), "resolutions[2]: 0.02 is listed twice"),
    (([0.02, 0.015, 0.01], [2, 2.0], [], 1e-6), "time_step_factors[1]: 2.0 is listed twice"),
    (([0.02, 0.015, 0.01], [0.0], [], 1e-6), "time_step_factors[0]: 0.0 is not a positive"),
    (([0.02, 0.015, 0.01], [], ["tight"], 1e-6), "tolerances[0]: 'tight' is not a positive"),
])
def test_a_bad_plan_is_refused_naming_the_key(args, message):
    with pytest.raises(ValueError) as exc:
        study.plan(*args)
    assert str(exc.value).startswith(message)


# --- reading runs -----------------------------------------------------------------------

def test_a_run_is_read_from_its_benchmark_particles_and_gauges(tmp_path):
    (tmp_path / "benchmark.tsv").write_text(
        "s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\tmean_load\tcpu_time\n"
        "174.45\t0:02:54\t222.80\t464.58\t202.38\t211.20\t7.70\t12.97\t94.21\t164.80\n")
    assert study.read_benchmark(tmp_path / "benchmark.tsv") == {
        "cpu_time_s": 164.80, "wall_time_s": 174.45, "max_rss_mb": 222.80}
    (tmp_path / "short.tsv").write_text("s\th:m:s\tmax_rss\n0.5\t0:00:00\tNA\n")
    bench = study.read_benchmark(tmp_path / "short.tsv")
    assert bench["wall_time_s"] == 0.5 and math.isnan(bench["max_rss_mb"])
    assert math.isnan(bench["cpu_time_s"])
    particles = xr.Dataset({"x": (("time", "particle"), np.zeros((3, 17)))},
                           attrs={"n_steps": 1234, "wall_time_s": 56.5})
    particles.to_netcdf(tmp_path / "particles.nc")
    assert study.read_run(tmp_path / "particles.nc") == {
        "n_steps": 1234, "particles": 17, "solver_wall_time_s": 56.5}
    gauges = xr.Dataset({"overtopping_volume": ("time", [0.0, 0.0, 0.25])},
                        coords={"time": [0.0, 0.5, 1.0]})
    gauges.to_netcdf(tmp_path / "gauges.nc")
    t, v = study.read_volume(tmp_path / "gauges.nc")
    assert t.tolist() == [0.0, 0.5, 1.0] and v.tolist() == [0.0, 0.0, 0.25]


# --- the window -------------------------------------------------------------------------

def test_one_window_for_every_case_and_design():
    t = np.linspace(0.0, 10.0, 1001)
    # first overtopping at 3.0 s in one run and 2.5 s in another; one record ends at 9.5 s
    records = {("dx0.02", "porous"): (t, np.where(t >= 3.0, t - 2.9, 0.0)),
               ("dx0.01", "vertical"): (t, np.where(t >= 2.5, 2 * (t - 2.4), 0.0)),
               ("dt2", "porous"): (t[t <= 9.5], np.zeros((t <= 9.5).sum()))}
    w = overtopping.records_window(records, 1.4)
    # start = 2.5 − 1.4/2 = 1.8 s; floor((9.5 − 1.8)/1.4) = 5 whole periods -> 8.8 s
    assert (w.start, w.n_waves) == (pytest.approx(1.8), 5)
    assert w.end == pytest.approx(8.8)
    vol = study.window_volumes(records, w)
    assert vol[("dx0.02", "porous")] == pytest.approx(8.8 - 2.9)
    assert vol[("dx0.01", "vertical")] == pytest.approx(2 * (8.8 - 2.4))
    assert vol[("dt2", "porous")] == 0.0
    fixed = overtopping.records_window(records, 1.4, start=4.0)
    assert (fixed.start, fixed.n_waves, fixed.rule) == (4.0, 3, "fixed start")
    records[("tol1e-08", "porous")] = (t[:1], np.zeros(1))
    with pytest.raises(ValueError, match=r"^record \('tol1e-08', 'porous'\) has fewer than "
                                         "two overtopping samples$"):
        overtopping.records_window(records, 1.4)


# --- convergence ------------------------------------------------------------------------

def test_an_exact_second_order_series_gives_p_2_and_the_exact_limit():
    # V(h) = 0.03 − 20 h² on h = 0.02, 0.015, 0.01 (r21 = 1.5, r32 = 4/3, not constant):
    # p = 2 exactly, V_ext = 0.03, GCI = 1.25 |(V1 − V2)/V1| / (1.5² − 1)
    dx = [0.02, 0.015, 0.01]
    row = study.convergence_row("overtopping_volume_m2", "porous", dx,
                                [0.03 - 20 * h**2 for h in dx])
    assert row["convergence"] == "monotonic" and row["reference"] == "extrapolated"
    assert (row["dx_fine_m"], row["dx_medium_m"], row["dx_coarse_m"]) == (0.01, 0.015, 0.02)
    assert row["phi_fine"] == pytest.approx(0.028)
    assert row["r21"] == pytest.approx(1.5) and row["r32"] == pytest.approx(4 / 3)
    assert row["order"] == pytest.approx(2.0, abs=1e-9)
    assert row["extrapolated"] == pytest.approx(0.03, abs=1e-12)
    assert row["reference_value"] == row["extrapolated"]
    v1, v2 = 0.028, 0.03 - 20 * 0.015**2
    gci = 1.25 * abs((v1 - v2) / v1) / (1.5**2 - 1)
    assert row["gci_fine_pct"] == pytest.approx(100 * gci, rel=1e-9)
    assert row["uncertainty"] == pytest.approx(gci * 0.028, rel=1e-9)
    assert row["approx_error_pct"] == pytest.approx(100 * abs(v1 - v2) / v1, rel=1e-9)
    assert row["extrapolated_error_pct"] == pytest.approx(100 * 0.002 / 0.03, rel=1e-9)
    assert row["ratio"] == pytest.approx((v2 - v1) / (0.03 - 20 * 0.02**2 - v2))


def test_an_order_far_from_the_methods_is_noted():
    dx = [0.04, 0.02, 0.01]
    row = study.convergence_row("q", "porous", dx, [1 + 1e4 * h**4 for h in dx])
    assert row["order"] == pytest.approx(4.0, abs=1e-9)
    assert row["extrapolated"] == pytest.approx(1.0, abs=1e-12)
    assert row["note"] == ("monotonic convergence; the order 4 lies outside 0.5–3.0 (the "
                           "spacings may not yet be in the asymptotic range: a rough GCI)")
    row = study.convergence_row("q", "porous", dx, [1 + h for h in dx])
    assert row["note"] == "monotonic convergence"


def test_only_the_three_finest_spacings_are_used():
    # the coarsest of four is far off the power law; the three finest are exact, p = 1
    dx = [0.04, 0.02, 0.015, 0.01]
    row = study.convergence_row("q", "porous", dx, [5.0] + [1 + h for h in dx[1:]])
    assert row["dx_coarse_m"] == 0.02
    assert row["order"] == pytest.approx(1.0, abs=1e-9)
    assert row["extrapolated"] == pytest.approx(1.0, abs=1e-12)


@pytest.mark.parametrize("values, kind, note", [
    ([1.0, 1.1, 0.7], "oscillatory", "oscillatory (R = ε21/ε32 = -4)"),
    ([1.15, 1.1, 1.0], "divergent", "divergent (R = ε21/ε32 = 2)"),
    ([1.0, 1.0, 1.2], "undefined", "no order of convergence: two grids give the same"),
    ([0.0, 0.0, 0.0], "undefined", "no order of convergence: two grids give the same"),
    ([1.0, math.nan, 1.2], "undefined", "a value of the series is missing (NaN)"),
])
def test_a_series_that_does_not_converge_reports_nan_and_a_note(values, kind, note):
    # values on dx = 0.04, 0.02, 0.01 (coarse to fine): finest value last
    row = study.convergence_row("overtopping_volume_m2", "vertical", [0.04, 0.02, 0.01],
                                values)
    assert row["convergence"] == kind
    assert row["note"].startswith(note)
    for key in ("order", "extrapolated", "gci_fine_pct", "uncertainty"):
        assert math.isnan(row[key]), key
    # the errors of this quantity are then measured against the finest case
    assert row["reference"] == "finest" and row["reference_value"] == values[-1]


# --- the table, the front ---------------------------------------------------------------

def test_the_pareto_front():
    times = [1.0, 2.0, 3.0, 4.0, 2.0, 5.0, math.nan]
    errors = [10.0, 5.0, 6.0, 1.0, 5.0, -0.5, 0.0]
    # (3, 6) is beaten by (2, 5); (2, 5) twice: neither beats the other; |−0.5| is smallest
    assert study.pareto_front(times, errors).tolist() == [True, True, False, True, True,
                                                          True, False]


def synthetic_study():
    """Exact second order: porous V = 0.03 − 20 h², vertical V = 0.045 − 40 h², on the
    default plan; the time-step and tolerance cases off the dx0.02 value by a known
    amount."""
    cases = default_plan()
    dx_value = {"porous": lambda h: 0.03 - 20 * h**2, "vertical": lambda h: 0.045 - 40 * h**2}
    offset = {"dt0.5": 0.0005, "dt2": -0.001, "tol1e-04": 0.002, "tol1e-08": 0.0}
    volumes, costs = {}, {}
    for i, c in enumerate(cases):
        for j, d in enumerate(("porous", "vertical")):
            volumes[(c.name, d)] = dx_value[d](c.dx) + offset.get(c.name, 0.0)
            costs[(c.name, d)] = {"cpu_time_s": 100.0 * (i + 1) + j,
                                  "wall_time_s": 150.0 * (i + 1) + j, "max_rss_mb": 200.0 + i,
                                  "n_steps": 1000 * (i + 1), "particles": 4000 + i,
                                  "solver_wall_time_s": 90.0 * (i + 1)}
    window = Window(start=5.68, end=12.68, n_waves=5, period=1.4,
                    rule="half a period before the first overtopping")
    return cases, volumes, costs, window


def test_the_speed_accuracy_table_of_an_exact_second_order_study():
    cases, volumes, costs, window = synthetic_study()
    table, conv = study.speed_accuracy(cases, ["porous", "vertical"], "porous", volumes,
                                       costs, window)
    assert list(table.columns) == list(study.TABLE_COLUMNS)
    assert list(conv.columns) == list(study.CONVERGENCE_COLUMNS)
    assert len(table) == 14
    assert list(table["case"][::2]) == [c.name for c in cases]
    assert list(table["design"][:2]) == ["porous", "vertical"]
    rows = table.set_index(["case", "design"])
    # the costs as given
    assert rows.loc[("dt0.5", "vertical"), "cpu_time_s"] == 401.0
    assert rows.loc[("dt0.5", "vertical"), "wall_time_s"] == 601.0
    assert rows.loc[("dt0.5", "vertical"), "n_steps"] == 4000
    assert rows.loc[("dx0.01", "porous"), "particles"] == 4002
    assert rows.loc[("dx0.01", "porous"), "max_rss_mb"] == 202.0
    assert rows.loc[("dx0.01", "porous"), "solver_wall_time_s"] == 270.0
    assert (table["window_start_s"] == 5.68).all() and (table["n_waves"] == 5).all()
    # the volumes converge to 0.03 and 0.045 exactly at second order
    c = conv.set_index(["quantity", "design"])
    assert list(c.index) == [("overtopping_volume_m2", "porous"),
                             ("overtopping_volume_m2", "vertical"),
                             ("increase_pct", "vertical")]
    assert c.loc[("overtopping_volume_m2", "porous"), "order"] == pytest.approx(2, abs=1e-9)
    assert c.loc[("overtopping_volume_m2", "vertical"), "extrapolated"] == pytest.approx(0.045)
    # errors against the extrapolated values: dx0.01 porous 0.028 vs 0.03 is −6.667 %
    assert rows.loc[("dx0.01", "porous"), "volume_error_pct"] == pytest.approx(-20 / 3)
    assert rows.loc[("dx0.02", "vertical"), "volume_error_pct"] == pytest.approx(
        100 * (0.045 - 40 * 0.02**2 - 0.045) / 0.045)
    assert rows.loc[("tol1e-04", "porous"), "volume_error_pct"] == pytest.approx(
        100 * (0.03 - 20 * 0.02**2 + 0.002 - 0.03) / 0.03)
    # the increase of each case, over the baseline in the same case
    v_p, v_v = 0.03 - 20 * 0.015**2, 0.045 - 40 * 0.015**2
    assert rows.loc[("dx0.015", "vertical"), "increase_pct"] == pytest.approx(
        100 * (v_v / v_p - 1))
    assert rows.loc[("dx0.015", "porous"), "increase_pct"] == 0.0
    assert table.loc[table["design"] == "porous", "increase_error_pp"].isna().all()
    # the increase series and its errors, against its own three-grid study
    inc = [100 * ((0.045 - 40 * h**2) / (0.03 - 20 * h**2) - 1) for h in (0.01, 0.015, 0.02)]
    ref = convergence.grid_convergence([0.01, 0.015, 0.02], inc)
    assert ref.convergence == "monotonic"
    assert c.loc[("increase_pct", "vertical"), "extrapolated"] == pytest.approx(
        ref.extrapolated)
    assert c.loc[("increase_pct", "vertical"), "gci_fine_pct"] == pytest.approx(
        100 * ref.gci_fine)
    assert rows.loc[("dx0.01", "vertical"), "increase_error_pp"] == pytest.approx(
        inc[0] - ref.extrapolated)


def test_the_fronts_of_the_table():
    cases, volumes, costs, window = synthetic_study()
    table, _ = study.speed_accuracy(cases, ["porous", "vertical"], "porous", volumes,
                                    costs, window)
    porous = table[table["design"] == "porous"].set_index("case")
    # porous |errors|: dx0.02 4.0, dx0.015 1.5, dx0.01 0.67 (%), dt0.5 2.33, dt2 7.33,
    # tol1e-04 2.67, tol1e-08 4.0, at CPU times 100 … 700 s: only the first three are
    # not beaten by a cheaper, more accurate case
    assert list(porous.index[porous["on_volume_front"]]) == ["dx0.02", "dx0.015", "dx0.01"]
    per_case = study.case_costs(table, "porous")
    assert per_case.loc[per_case["case"] == "dt2", "cpu_time_s"].item() == 500 + 501
    on = table.drop_duplicates("case").set_index("case")["on_increase_front"]
    expected = study.pareto_front(per_case["cpu_time_s"], per_case["increase_error_pp"])
    assert on.tolist() == expected.tolist()
    assert on["dx0.02"] and on["dx0.01"]


def test_a_study_without_the_baseline_is_refused():
    cases, volumes, costs, window = synthetic_study()
    with pytest.raises(ValueError, match="baseline 'sloping' is not among"):
        study.speed_accuracy(cases, ["porous", "vertical"], "sloping", volumes, costs, window)


def test_the_markdown_and_the_figure(tmp_path):
    cases, volumes, costs, window = synthetic_study()
    table, conv = study.speed_accuracy(cases, ["porous", "vertical"], "porous", volumes,
                                       costs, window)
    md = study.to_markdown(table, conv, window, "porous", title="Speed and accuracy, quick")
    lines = md.splitlines()
    assert lines[0] == "## Speed and accuracy, quick"
    rows = [line for line in lines if line.startswith("| dx") or line.startswith("| dt")
            or line.startswith("| tol")]
    assert len(rows) == 14
    assert rows[4].startswith("| dx0.01 | resolution | porous | 0.01 | 1 | 1e-06 | 300.0 * |")
    assert "| -6.7 % | baseline | – |" in rows[4]
    assert sum(line.startswith("| overtopping_volume_m2 |") for line in lines) == 2
    assert "| increase_pct | vertical | 0.01 / 0.015 / 0.02 |" in md
    assert "Analysis window: 5.68–12.68 s" in md
    fig = figures.pareto_figure(table, "porous")
    ax_v, ax_i = fig.axes[:2]
    # one front per design in (a), the front of the increase in (b)
    assert [line.get_label() for line in ax_v.get_lines()] == ["porous: Pareto front",
                                                               "vertical: Pareto front"]
    assert [line.get_label() for line in ax_i.get_lines()] == ["increase: Pareto front"]
    front = ax_v.get_lines()[0]
    assert front.get_xdata().tolist() == [100.0, 200.0, 300.0]
    figures.save(fig, tmp_path / "pareto.png", dpi=60)
    assert (tmp_path / "pareto.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert (tmp_path / "pareto.pdf").read_bytes()[:5] == b"%PDF-"


def test_the_figure_of_a_study_without_any_error():
    cases, volumes, costs, window = synthetic_study()
    volumes = {k: 0.0 for k in volumes}  # nothing overtopped: no reference, no error
    table, conv = study.speed_accuracy(cases, ["porous", "vertical"], "porous", volumes,
                                       costs, window)
    assert table["volume_error_pct"].isna().all() and table["increase_error_pp"].isna().all()
    assert list(conv["convergence"]) == ["undefined"] * 3
    assert not table["on_volume_front"].any() and not table["on_increase_front"].any()
    fig = figures.pareto_figure(table, "porous")
    assert [t.get_text() for t in fig.axes[0].texts] == [
        "no finite error: no reference value\n(no overtopping, or see convergence.csv)"]
    assert isinstance(table, pd.DataFrame)


def test_the_finest_case_has_its_interval_over_its_waves_beside_the_gci():
    cases, volumes, costs, window = synthetic_study()
    rng = np.random.default_rng(5)
    share = rng.lognormal(0.0, 0.2, 5)  # five waves, each split alike in every design
    waves = {key: v * share / share.sum() * rng.lognormal(0.0, 0.05, 5)
             for key, v in volumes.items()}
    _, conv = study.speed_accuracy(cases, ["porous", "vertical"], "porous", volumes, costs,
                                   window, wave_volumes=waves)
    rows = conv.set_index(["quantity", "design"])
    vol = rows.loc[("overtopping_volume_m2", "porous")]
    mean = 5 * np.mean(waves[("dx0.01", "porous")])
    assert vol["fine_ci_low"] < mean < vol["fine_ci_high"]
    inc = rows.loc[("increase_pct", "vertical")]
    fine = 100 * (waves[("dx0.01", "vertical")].sum() / waves[("dx0.01", "porous")].sum() - 1)
    assert inc["fine_ci_low"] < fine < inc["fine_ci_high"]
    md = study.to_markdown(*study.speed_accuracy(cases, ["porous", "vertical"], "porous",
                                                 volumes, costs, window, waves), window,
                           "porous")
    assert "95 % interval, finest (its waves)" in md
