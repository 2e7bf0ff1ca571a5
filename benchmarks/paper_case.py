"""Benchmark: the paper's case, the porous design of config/designs/porous.yaml
(dx = 0.01 m, about 16,500 particles), stepped with its paddle, SPS and porous drag.

Prints particle-steps per second, the share of each stage and term of the step, and the
wall time a whole 13-s run would take at this rate. Asserts nothing about time. Run:
``python benchmarks/paper_case.py [--steps 200] [--dx 0.01] [--start 0] [--method M] [--state F]
[--functions]``;
``--start`` first simulates that many seconds untimed (e.g. 7 to time the wave at the
structure); ``--state F.npz`` saves the state reached there to F, or starts from F when it
exists, so that several versions of the solver are timed from the same state.
``--functions`` also prints the milliseconds a step of each function that the step calls
through its modules (the stages broken down further; the wrappers add a few µs a call).
Set NUMBA_NUM_THREADS to choose the number of threads (the target is one), and
OPENBLAS_NUM_THREADS=1 (as Snakemake does for a one-thread job): numpy's BLAS threads
spinning on the solver's vector operations otherwise double its time on a busy machine.
"""

import argparse
import collections
import os
import time
from pathlib import Path

import numba
import numpy as np

from isph import scene as scene_mod
from isph.progress import resident_memory_mb
from isph.simulation import Simulation
from stages import print_stage_shares

SCENE = Path(__file__).parents[1] / "config" / "designs" / "porous.yaml"


def time_functions():
    """Wrap every function of the step's modules with a timer; returns the Counter of
    seconds per ``module.function`` that the wrapped calls fill."""
    from isph import (boundaries, coarse_grid, diagnostics, free_surface, integrator,
                      operators, pressure_poisson)
    from isph.physics import collision, porous, shifting, turbulence, viscosity

    seconds = collections.Counter()

    def wrap(module, name):
        f = getattr(module, name)
        key = f"{module.__name__.rsplit('.', 1)[-1]}.{name}"

        def timed(*args, **kwargs):
            t0 = time.perf_counter()
            out = f(*args, **kwargs)
            seconds[key] += time.perf_counter() - t0
            return out

        setattr(module, name, timed)

    for module in (operators, pressure_poisson, coarse_grid, free_surface, boundaries,
                   diagnostics, collision, porous, shifting, turbulence, viscosity):
        for name, obj in list(vars(module).items()):
            if (not name.startswith("__") and callable(obj) and not isinstance(obj, type)
                    and getattr(obj, "__module__", None) == module.__name__):
                wrap(module, name)
    wrap(integrator, "kernel_pairs")
    wrap(integrator, "has_neighbour")
    return seconds


def advance(sim, n):
    """n steps of the time loop; returns the PPE iterations they took."""
    iterations = 0
    for _ in range(n):
        dt = sim.stable_dt_now = sim.next_dt()
        sim.advance(dt)
        iterations += sim.stepper.last_solve.iterations
    return iterations


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=200, help="timed steps (default 200)")
    ap.add_argument("--dx", type=float, default=None, help="override the scene's dx (m)")
    ap.add_argument("--start", type=float, default=0.0, help="untimed seconds first")
    ap.add_argument("--method", choices=["two_level", "cg", "amg"], default=None,
                    help="PPE solver (default: the scene's)")
    ap.add_argument("--state", type=Path, default=None,
                    help="an .npz state to start from, written first if it does not exist")
    ap.add_argument("--functions", action="store_true",
                    help="also print the ms a step of each function the step calls")
    args = ap.parse_args()
    seconds = time_functions() if args.functions else None
    data = scene_mod.load(SCENE).data
    if args.dx:
        data["dx"] = args.dx
    if args.method:
        data.setdefault("pressure_solver", {})["method"] = args.method
    sc = scene_mod.from_dict(data)
    sim = Simulation(sc, progress=False)
    if args.state is not None and args.state.exists():
        with np.load(args.state) as saved:
            sim.restore(dict(saved))
    else:
        while sim.t < args.start:
            advance(sim, 50)
        if args.state is not None:
            np.savez(args.state, **sim.state())
    advance(sim, 5)  # compile (from a saved state) and settle
    st = sim.stepper
    st.timers.clear()
    if seconds is not None:
        seconds.clear()
    n_before, dt_before = sim.n_steps, sim.dt_sum
    memory_before = resident_memory_mb()
    t0 = time.perf_counter()
    iterations = advance(sim, args.steps)
    wall = time.perf_counter() - t0
    n = sim.particles.n
    dt_mean = (sim.dt_sum - dt_before) / (sim.n_steps - n_before)
    print(f"scene {sc.name}: dx = {sc.dx} m, {n} particles ({sim.particles.n_fluid} fluid), "
          f"t = {sim.t:.2f} s, {args.steps} steps, {numba.get_num_threads()} threads "
          f"(NUMBA_NUM_THREADS={os.environ.get('NUMBA_NUM_THREADS', 'unset')}), "
          f"terms: {' '.join(st.terms)}")
    print(f"wall time {wall:.2f} s: {args.steps / wall:.1f} steps/s, "
          f"{n * args.steps / wall:.3e} particle-steps/s, "
          f"{iterations / args.steps:.1f} PPE iterations per step ({st.method}), "
          f"mean dt {dt_mean:.2e} s")
    print(f"a {sc.duration:g}-s run at this rate: "
          f"{sc.duration / dt_mean * wall / args.steps / 60:.1f} min")
    print(f"resident memory {memory_before:.0f} MB before the timed steps, "
          f"{resident_memory_mb():.0f} MB after")
    print_stage_shares(st.timers, wall, args.steps)
    if seconds is not None:
        print("functions, ms a step (nested calls counted in each):")
        for key, value in seconds.most_common():
            if value * 1e3 / args.steps >= 0.05:
                print(f"  {key:45s} {value * 1e3 / args.steps:6.2f}")


if __name__ == "__main__":
    main()
