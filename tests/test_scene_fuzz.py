"""Property-based tests of the scene loader (hypothesis): a random mutation of a valid scene
is either accepted, and then the solver sets it up and runs a step, or refused with a
one-line `SceneError` — never another exception."""

import copy
import math

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from isph import scene as scene_mod
from isph.simulation import Simulation


def base_scene():
    t = 0.15
    return {
        "name": "fuzz", "dx": 0.05, "duration": 0.05, "output_interval": 0.05,
        "gauge_interval": 0.01,
        "domain": {"xmin": -t, "xmax": 1.0 + t, "zmin": -t, "zmax": 0.8},
        "fluid_regions": [{"box": [0.0, 0.0, 1.0, 0.3]}],
        "solids": [{"polygon": [[-t, -t], [1.0 + t, -t], [1.0 + t, 0.7], [1.0, 0.7],
                                [1.0, 0.0], [0.0, 0.0], [0.0, 0.7], [-t, 0.7]]}],
        "porous": [{"polygon": [[0.6, 0.0], [1.0, 0.0], [1.0, 0.2], [0.6, 0.2]],
                    "drag_coefficient": 1.25}],
        "paddle": {"x": 0.1, "height": 0.03, "period": 1.0, "depth": 0.3, "absorbing": True},
        "gauges": [{"name": "g", "x": 0.5}],
        "probes": [{"name": "p", "x": 0.5, "z": 0.1}],
        "overtopping": {"x": 0.9, "z_min": 0.25},
        "physics": {"turbulence": "sps"},
        "time_step": {"cfl": 0.25},
    }


def paths(node, prefix=()):
    """Every key path of the nested scene (dict keys and list indices)."""
    out = []
    items = node.items() if isinstance(node, dict) else enumerate(node)
    for k, v in items:
        out.append(prefix + (k,))
        if isinstance(v, (dict, list)):
            out.extend(paths(v, prefix + (k,)))
    return out


VALUES = st.one_of(
    st.sampled_from([0, -1, 1e-9, 0.01, 0.3, 2.0, 1e6, -1e6, math.nan, math.inf, True,
                     None, "", "abc", [], {}, [0, 0], [0, 0, 1, 1], {"x": 1}]),
    st.floats(min_value=-10, max_value=10, allow_nan=False),
    st.integers(min_value=-5, max_value=5),
)


@st.composite
def mutated_scenes(draw):
    d = base_scene()
    for _ in range(draw(st.integers(1, 3))):
        all_paths = paths(d)
        if not all_paths:
            break
        path = draw(st.sampled_from(all_paths))
        parent = d
        for k in path[:-1]:
            parent = parent[k]
        action = draw(st.sampled_from(["replace", "replace", "delete", "unknown"]))
        if action == "replace":
            # a copy: sampled_from hands out the same list object each time, and one
            # placed inside itself made a scene that nests forever
            parent[path[-1]] = copy.deepcopy(draw(VALUES))
        elif action == "delete":
            del parent[path[-1]]
        elif isinstance(parent, dict):
            parent["rho00"] = 1.0
    return d


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mutated_scenes())
def test_a_mutated_scene_runs_a_step_or_is_refused_in_one_line(data):
    try:
        sc = scene_mod.from_dict(copy.deepcopy(data))
    except scene_mod.SceneError as err:
        msg = str(err)
        assert msg and "\n" not in msg and "Traceback" not in msg
        return
    sim = Simulation(sc, progress=False)
    sim.stepper.step(min(sim.next_dt(), 1e-3), sim.wavemaker.before_step(sim, 1e-3) if sim.wavemaker else None)
    assert np.all(np.isfinite(sim.particles.x))
