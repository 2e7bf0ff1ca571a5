import os

# one BLAS thread, as the workflow's jobs have: numpy's BLAS threads spinning on the PPE
# solver's vector operations beside numba's threads made the dx = 0.01 m flume of the
# wave-height test take 321 s instead of 101 s on 2 cores (set before numpy loads)
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
# the suite runs on two pytest-xdist workers (pyproject's addopts): one numba thread each,
# or the two workers' thread pools share the two cores four ways (set before numba loads)
if "PYTEST_XDIST_WORKER" in os.environ:
    os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import copy

import pytest

# the files holding the long runs (minutes each on one core), longest first: they go to
# the workers first, so that the two workers finish together rather than one waiting out
# a long run alone at the end (pyproject's addopts keep xdist from reordering them)
LONG_RUNS = ("physics/test_wave_height.py", "physics/test_absorbing_paddle.py",
             "physics/test_designs.py", "workflow/test_end_to_end.py",
             "workflow/test_study.py", "workflow/test_executors.py",
             "workflow/test_sweep.py")


def pytest_collection_modifyitems(config, items):
    def rank(item):
        path = item.path.as_posix()
        for i, name in enumerate(LONG_RUNS):
            if path.endswith(name):
                return i
        return len(LONG_RUNS)

    items.sort(key=rank)  # stable: the rest keep their order


def tank(width=1.0, depth=0.3, dx=0.02, duration=0.1, wall_height=0.5, **extra):
    """A closed rectangular tank filled to ``depth`` (a scene dict)."""
    t = 3 * dx
    scene = {
        "name": "tank",
        "dx": dx,
        "duration": duration,
        "output_interval": max(duration / 4, 0.01),
        "domain": {"xmin": -t, "xmax": width + t, "zmin": -t, "zmax": wall_height + t},
        "fluid_regions": [{"box": [0.0, 0.0, width, depth]}],
        "solids": [{"polygon": [[-t, -t], [width + t, -t], [width + t, wall_height],
                                [width, wall_height], [width, 0.0], [0.0, 0.0],
                                [0.0, wall_height], [-t, wall_height]]}],
    }
    for key, value in extra.items():
        if isinstance(value, dict) and isinstance(scene.get(key), dict):
            scene[key].update(value)
        else:
            scene[key] = value
    return copy.deepcopy(scene)


@pytest.fixture(scope="session")
def tank_scene():
    return tank
