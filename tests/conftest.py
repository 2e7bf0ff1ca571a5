import os

# one BLAS thread, as the workflow's jobs have: numpy's BLAS threads spinning on the PPE
# solver's vector operations beside numba's threads made the dx = 0.01 m flume of the
# wave-height test take 321 s instead of 101 s on 2 cores (set before numpy loads)
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import copy

import pytest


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
