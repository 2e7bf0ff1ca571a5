"""Where and how much the no-penetration guard acts in a design's flume.

The shortened flume of `tests/physics/test_designs.py` (paddle 2.6 m from the wall,
dx = 0.02 m) with one design, run for ``duration`` s; with ``full``, the design's own flume
(paddle at x = −5.12 m, as the presets run it) at spacing ``dx``. Every correction of the guard
(`isph.boundaries.no_penetration`, which the projection step calls last) is recorded: the
particle, where it was, how far it was put back and whether it was on the free surface.
Prints the count (it equals the run's `wall_guard_corrections`), how many distinct
particles it concerned (the run's `wall_guard_particles`), the depth of the corrections (percentiles, mm), the share on the
free surface, on the structure and at the paddle, the main direction of the push, and the
count per second of simulated time, and the corrections and particles in front of the
structure's face, on its crest, at the paddle and elsewhere, so that the four add up to
the count (the first fluid row's distance from the guard on each face: `python -m
tests.validation.wall_margins`).

    python -m tests.validation.wall_guard [design] [duration_s] [dx full]

(design: porous, vertical or sloping, default sloping; duration default 6 s; the design's
scene steps, not a preset's.)
"""

import copy
import sys

import numpy as np

from isph import boundaries, integrator
from isph import scene as scene_mod
from isph.simulation import Simulation
from tests.physics.test_designs import DESIGN_DIR, shortened


def run(design, duration, dx=None):
    if dx is None:
        d = copy.deepcopy(shortened(design).data)
    else:
        d = scene_mod.load(DESIGN_DIR / f"{design}.yaml").data
        d["dx"] = dx
    d.update(duration=duration, output_interval=duration)
    sim = Simulation(scene_mod.from_dict(d), progress=False)
    guard = boundaries.no_penetration
    rows = []  # per step: (t, id, x, z, push_x, push_z, on the free surface) per correction

    def observed(x, z, u, w, *rest):
        x0, z0 = x.copy(), z.copy()
        hit = guard(x, z, u, w, *rest)
        a = np.flatnonzero(hit)
        # the step's free-surface flags are set after the guard: these are the last step's
        free = sim.stepper.free[a].astype(float)
        rows.append(np.column_stack([np.full(a.size, sim.t), sim.particles.ids[a], x0[a],
                                     z0[a], x[a] - x0[a], z[a] - z0[a], free]))
        return hit

    integrator.boundaries.no_penetration = observed
    try:
        sim.run(None)
    finally:
        integrator.boundaries.no_penetration = guard
    return sim, np.concatenate(rows) if rows else np.zeros((0, 7))


def main(design="sloping", duration=6.0, dx=None):
    sim, r = run(design, duration, dx)
    meta = sim.metadata()
    print(f"{design}, {duration:g} s at dx = {sim.scene.dx} m: {len(r)} corrections "
          f"(wall_guard_corrections {meta['wall_guard_corrections']}), "
          f"{len(np.unique(r[:, 1])) if len(r) else 0} distinct particles "
          f"(wall_guard_particles {meta['wall_guard_particles']})")
    if not len(r):
        return
    t, _, x, z, px, pz, free = r.T
    push = np.hypot(px, pz) * 1000.0
    print("  depth put back (mm), 50/90/99/100 %: "
          + ", ".join(f"{v:.3f}" for v in np.percentile(push, [50, 90, 99, 100])))
    pad = sim.paddle.x0 if sim.paddle else -np.inf
    structure = x > sim.scene.overtopping.x - 1.0 if sim.scene.overtopping else x > np.inf
    print(f"  on the free surface {np.mean(free == 1):.0%}; within 1 m of the overtopping "
          f"line {np.mean(structure):.0%}; within 0.2 m of the paddle's rest position "
          f"{np.mean(np.abs(x - pad) < 0.2):.0%}")
    print(f"  pushed mostly up {np.mean(pz > np.abs(px)):.0%}, landward "
          f"{np.mean(px > np.abs(pz)):.0%}, seaward {np.mean(-px > np.abs(pz)):.0%}")
    per_s = np.histogram(t, np.arange(0.0, duration + 1.0, 1.0))[0]
    print("  per second of simulated time: " + " ".join(str(n) for n in per_s))
    bw = sim.scene.data.get("breakwater")
    if bw:
        wall, crest = float(bw["wall_x"]), float(bw["crest_level"])
        ids = r[:, 1]
        regions = {"in front of the structure's face, below its crest":
                   (x < wall) & (x > wall - 1.0) & (z < crest - 0.5 * sim.scene.dx),
                   "on the crest and above it": (x >= wall - 0.1) & (z >= crest - 0.5 * sim.scene.dx),
                   "at the paddle": np.abs(x - pad) < 0.2}
        named = np.zeros(len(x), bool)
        for on in regions.values():
            named |= on
        # the rest: the bed behind the structure, below its crest, or the flume's bed
        # between the paddle and the structure
        regions["elsewhere"] = ~named
        if bw.get("type") == "sloping_wall":
            # distance before the correction from the slope's true face (its polygon's
            # edge through the berm's seaward end, 1:armour_slope), in spacings
            m = float(bw["armour_slope"])
            xb = wall - float(bw.get("berm_width", 0.0))
            dist = ((xb - x) + (z - crest) * m) / np.hypot(1.0, m) / sim.scene.dx
            on = (x < xb) & (x > wall - 1.0) & (z < crest - 0.5 * sim.scene.dx)
            if on.any():
                print("  on the slope, distance from its true face before the correction "
                      "(dx), 1/50/99 %: " + ", ".join(
                          f"{v:.2f}" for v in np.percentile(dist[on], [1, 50, 99])))
        for name, on in regions.items():
            print(f"  {name}: {on.sum()} corrections, {len(np.unique(ids[on]))} particles, "
                  f"depth put back median / 90 % {np.median(push[on]) if on.any() else 0:.3f}"
                  f" / {np.percentile(push[on], 90) if on.any() else 0:.3f} mm, on the free "
                  f"surface {np.mean(free[on] == 1) if on.any() else 0:.0%}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "sloping",
         float(sys.argv[2]) if len(sys.argv) > 2 else 6.0,
         float(sys.argv[3]) if len(sys.argv) > 4 and sys.argv[4] == "full" else None)
