"""Benchmark: the ISPH step on the still-water tank (config/scenes/still_water.yaml,
about 12,700 particles at dx = 0.01 m).

Prints particle-steps per second and the share of each stage of the step. Asserts
nothing about time. Run: ``python benchmarks/still_water.py [--steps 300] [--dx 0.01]``;
set NUMBA_NUM_THREADS to choose the number of threads.
"""

import argparse
import os
import time
from pathlib import Path

import numba

from isph import scene as scene_mod
from isph.simulation import Simulation
from stages import print_stage_shares

SCENE = Path(__file__).parents[1] / "config" / "scenes" / "still_water.yaml"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=300, help="timed steps (default 300)")
    ap.add_argument("--dx", type=float, default=None, help="override the scene's dx (m)")
    ap.add_argument("--method", choices=["two_level", "cg", "amg"], default=None, help="PPE solver")
    args = ap.parse_args()
    data = scene_mod.load(SCENE).data
    if args.dx:
        data["dx"] = args.dx
    if args.method:
        data["pressure_solver"]["method"] = args.method
    sc = scene_mod.from_dict(data)
    sim = Simulation(sc, progress=False)
    st = sim.stepper
    for _ in range(5):  # compile and settle
        st.step(sim.next_dt())
    st.timers.clear()
    iterations = 0
    t0 = time.perf_counter()
    for _ in range(args.steps):
        st.step(sim.next_dt())
        iterations += st.last_solve.iterations
    wall = time.perf_counter() - t0
    n = sim.particles.n
    print(f"scene {sc.name}: dx = {sc.dx} m, {n} particles ({sim.particles.n_fluid} fluid), "
          f"{args.steps} steps, {numba.get_num_threads()} threads "
          f"(NUMBA_NUM_THREADS={os.environ.get('NUMBA_NUM_THREADS', 'unset')}), "
          f"PPE solver {sc.data['pressure_solver']['method']}")
    print(f"wall time {wall:.2f} s: {args.steps / wall:.1f} steps/s, "
          f"{n * args.steps / wall:.3e} particle-steps/s, "
          f"{iterations / args.steps:.1f} PPE iterations per step")
    print_stage_shares(st.timers, wall, args.steps)


if __name__ == "__main__":
    main()
