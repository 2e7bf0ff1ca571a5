"""The run outputs against the CF conventions, as the IOOS compliance checker
(``compliance-checker``, check ``cf:1.10``, the version the files declare) sees them, with
the network cut off: the checker must use its packaged standard-name table."""

import socket
import warnings

import pytest
import yaml

from isph import __version__, cli, io

CHECK = "cf:1.10"
# what the checker still says about gauges.nc, all medium priority: the overtopping records,
# the volume returned to the flume and the flume's level from its water are one series per
# run (no gauge dimension), which §9.1 reads as points of a timeSeries
GAUGES_MEDIUM = {
    "§9.1 Features and feature types": [
        "overtopping_volume is not a timeseries, it is detected as a point",
        "overtopping_rate is not a timeseries, it is detected as a point",
        "returned_volume is not a timeseries, it is detected as a point",
        "flume_level is not a timeseries, it is detected as a point",
    ],
}


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory, tank_scene):
    """A run of 0.02 s of a small tank with two gauges and a probe."""
    tmp = tmp_path_factory.mktemp("cf")
    scene = tank_scene(dx=0.025, width=0.5, depth=0.2, duration=0.02,
                       gauges=[{"name": "mid", "x": 0.25}, {"name": "side", "x": 0.05}],
                       probes=[{"name": "mid_depth", "x": 0.25, "z": 0.1}])
    scene["output_interval"] = 0.01
    scene["gauge_interval"] = 0.01
    (tmp / "tank.yaml").write_text(yaml.safe_dump(scene))
    cli.run(tmp / "tank.yaml", tmp / "run", progress=False)
    return tmp / "run"


@pytest.fixture
def offline(monkeypatch):
    """No connection can be opened while the test runs."""
    def refuse(*args, **kwargs):
        raise OSError("network access in an offline test")

    monkeypatch.setattr(socket.socket, "connect", refuse)
    monkeypatch.setattr(socket, "create_connection", refuse)


def failures(path):
    """The checker's report on ``path``: ``(structure, errors)`` where ``structure`` is its
    aggregate (``high_count``, ``medium_count``, ``low_count`` of failed checks and the
    checks by priority) and ``errors`` the checks that raised."""
    from compliance_checker.runner import CheckSuite

    suite = CheckSuite()
    with warnings.catch_warnings():  # the IOOS SOS checkers, loaded too, are deprecated
        warnings.simplefilter("ignore", DeprecationWarning)
        suite.load_all_available_checkers()
    ds = suite.load_dataset(str(path))
    try:
        results, errors = suite.run_all(ds, [CHECK], skip_checks=[])[CHECK]
        return suite.build_structure(CHECK, results, str(path), 1), errors
    finally:
        ds.close()


def failed_messages(checks):
    """{check name: its messages} of the failed ``checks`` (checker Results)."""
    return {r.name: list(r.msgs) for r in checks if r.value[0] < r.value[1]}


@pytest.mark.parametrize("name", ["particles.nc", "gauges.nc"])
def test_no_high_priority_cf_problem(run_dir, offline, name):
    report, errors = failures(run_dir / name)
    assert errors == {}
    assert report["high_count"] == 0, failed_messages(report["high_priorities"])
    assert report["low_count"] == 0, failed_messages(report["low_priorities"])
    medium = failed_messages(report["medium_priorities"])
    assert medium == ({} if name == "particles.nc" else GAUGES_MEDIUM)


def test_the_time_units_and_history_the_checker_asked_for(run_dir):
    import netCDF4

    for name in ("particles.nc", "gauges.nc"):
        with netCDF4.Dataset(run_dir / name) as ds:
            assert ds["time"].units == "seconds since 2000-01-01 00:00:00" == io.TIME_UNITS
            assert "not calendar time" in ds["time"].comment
            when, _, rest = ds.history.partition(": ")
            assert len(when) == 20 and when.endswith("Z") and when[10] == "T"
            assert rest.startswith(f"isph {__version__} run of scene 'tank' (command: ")
