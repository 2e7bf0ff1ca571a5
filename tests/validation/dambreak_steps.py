"""The dam break's surge front against the time step: does a smaller step change it?

The Froude-scaled dam breaks of `tests/physics/test_extremes.py` (a column a × a in a
tank 4a long, to T = t √(g/a) = 2), the coarse one (a = 0.4 m, dx = 0.04 m, 10 × 10
particles) or the 20 × 20 one (``mid``: a = 0.2 m, dx = 0.01 m), each run with the
largest step ``dt_max`` set to every value given. Prints per run the mean step, the
front at T = 2 as the tests read it (the leading fluid particle below 0.1 a), the mean
of the five leading ones, at T = 1 and 2, and the fluid's kinetic energy at T = 2 over
the column's potential energy at the start, ρ g a³/2 per metre. A scheme whose answer
converges with the step gives fronts that settle as the step shrinks; one that loses
something each step, whatever the step's length, gives a front that slows and an energy
that falls.

    python -m tests.validation.dambreak_steps [coarse | mid] [DT ...]
        [--shift-surface none|tangential] [--no-shifting]

(defaults: coarse, steps 0.5, 1 and 2 ms. Seconds a run. The numbers:
docs/validation.md, stability at the extremes.)
"""

import argparse
import math

import numpy as np

from isph.particles import FLUID
from tests.conftest import tank
from tests.physics.test_extremes import G, Snapshots, dam_break, run

CASES = {"coarse": (0.4, 0.04), "mid": (0.2, 0.01)}


class Fronts(Snapshots):
    """`Snapshots` and, per snapshot, the mean x of the five leading fluid particles
    below 0.1 a and the fluid's kinetic energy (J per metre)."""

    def snapshot(self, t, P, status=None):
        super().snapshot(t, P, status)
        f = P.kind == FLUID
        low = f & (P.z < 0.1 * self.a)
        self.rows[-1]["front5"] = np.sort(P.x[low])[-5:].mean()
        self.rows[-1]["kinetic"] = 0.5 * P.mass * np.sum(P.u[f] ** 2 + P.w[f] ** 2)


def main(case, steps, shifting):
    a, dx = CASES[case]
    print(f"{case} dam break, a {a} m, dx {dx} m, shifting {shifting or 'as the scene'}")
    print("  dt_max (ms)  mean dt (ms)  front T=2 (a)  five leading T=1, T=2 (a)  "
          "kinetic / potential at start")
    for dt_max in steps:
        rec = Fronts(a=a)
        data = dam_break(tank, a, dx, time_step={"dt_max": dt_max},
                         **({"shifting": shifting} if shifting else {}))
        sim, n0 = run(data, rec)
        T = rec["t"] * math.sqrt(G / a)
        one = int(np.argmin(abs(T - 1.0)))
        potential = n0 * sim.particles.mass * G * a / 2
        print(f"  {dt_max * 1000:11.2f}  {sim.dt_sum / sim.n_steps * 1000:12.3f}  "
              f"{rec['front'][-1] / a:13.3f}  {rec['front5'][one] / a:12.3f}, "
              f"{rec['front5'][-1] / a:.3f}  {rec['kinetic'][-1] / potential:27.3f}")


if __name__ == "__main__":
    cli = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    cli.add_argument("case", nargs="?", choices=tuple(CASES), default="coarse")
    cli.add_argument("steps", type=float, nargs="*", default=[0.0005, 0.001, 0.002])
    cli.add_argument("--shift-surface", choices=("none", "tangential"), default=None)
    cli.add_argument("--no-shifting", action="store_true")
    a = cli.parse_args()
    shifting = {}
    if a.shift_surface:
        shifting["surface"] = a.shift_surface
    if a.no_shifting:
        shifting["enabled"] = False
    main(a.case, a.steps, shifting)
