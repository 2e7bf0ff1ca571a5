"""A film of water landing on a bed: does the pressure hold it off the wall guard?

The crest's film is most of what the guard still corrects in the designs' flume at
dx = 0.01 m (docs/validation.md, the wall guard in the designs' flume). Here, in a closed
tank (`tests.physics.tanks.still_tank`, walls and bed 3 dx thick), a film of one or two
rows of particles starts at rest on the lattice (its lowest row half a spacing above the
bed's face, where the guard's plane is) or lower, or falls on the bed at a speed, and runs
for 1 s. Printed per case: the lowest row's height above the face (dx) after the landing
and at the end, the guard's corrections (particle-steps) and the fastest particle at the
end (m/s).

    python -m tests.validation.film [dx [wall_collision_distance]]

(dx default 0.02 m; the scene's `free_surface.wall_collision_distance`, in dx, default
0.) The numbers: docs/validation.md, the wall guard in the designs' flume.
"""

import sys

import numpy as np

from isph.particles import FLUID
from isph.simulation import Simulation
from tests.physics.tanks import still_tank

CASES = [  # rows, the lowest row's starting height above the face (dx), falling speed (m/s)
    (1, 0.5, 0.0), (1, 0.2, 0.0), (1, 0.5, 0.3), (1, 0.5, 1.0), (1, 0.5, 2.0),
    (2, 0.5, 0.0), (2, 0.5, 0.3), (2, 0.5, 1.0), (2, 0.5, 2.0)]


class LowestRow:
    """A writer that keeps, per snapshot, the lowest fluid particle's height (dx) above
    the bed's face (z = 0)."""

    def __init__(self, dx):
        self.dx, self.heights = dx, []

    def snapshot(self, t, particles, status=None):
        f = particles.kind == FLUID
        self.heights.append(float(particles.z[f].min()) / self.dx)

    def gauges(self, *args, **kwargs):
        pass


def land(dx, rows, height, speed, duration=1.0, wall_collision=0.0):
    """Run one case, with ``wall_collision`` as the scene's
    `free_surface.wall_collision_distance` (dx); returns (the height at the third of the
    20 snapshots, a tenth of ``duration`` in, the height at the end, guard corrections,
    fastest speed at the end)."""
    sim = Simulation(still_tank(dx, 3.0, rows * dx, 0.0, duration=duration,
                                free_surface={"wall_collision_distance": wall_collision}),
                     progress=False)
    P = sim.particles
    f = P.kind == FLUID
    P.z[f] += (height - 0.5) * dx
    P.w[f] = -speed
    rec = LowestRow(dx)
    sim.run(rec)
    P = sim.particles
    f = P.kind == FLUID
    after = rec.heights[min(2, len(rec.heights) - 1)]  # snapshots every duration/20
    return after, rec.heights[-1], int(sim.stepper.wall_hits), \
        float(np.hypot(P.u[f], P.w[f]).max())


def main(argv):
    dx = float(argv[1]) if len(argv) > 1 else 0.02
    wall_collision = float(argv[2]) if len(argv) > 2 else 0.0
    print(f"dx = {dx} m, 1 s, free_surface.wall_collision_distance {wall_collision}; "
          "heights of the lowest row above the bed's face, in dx")
    print("| rows | start (dx) | falling at (m/s) | at 0.1 s | at 1 s | guard | fastest at 1 s (m/s) |")
    print("|---:|---:|---:|---:|---:|---:|---:|")
    for rows, height, speed in CASES:
        after, end, guard, fastest = land(dx, rows, height, speed,
                                          wall_collision=wall_collision)
        print(f"| {rows} | {height} | {speed} | {after:.3f} | {end:.3f} | {guard} | "
              f"{fastest:.2g} |", flush=True)


if __name__ == "__main__":
    main(sys.argv)
