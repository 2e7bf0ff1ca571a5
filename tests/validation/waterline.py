"""Does fluid leave the surface at a wall's waterline? The standing wave, run long.

The tank of `tests/physics/test_standing_wave.py` (one wavelength, T = 1 s, d = 0.28 m,
walls at both ends, the mode's potential flow at t = 0), run for ``periods`` periods at
spacing ``dx`` with amplitude ``amplitude``. After every step each fluid particle's
nearest fluid neighbour is found; a particle **has left the surface** when that neighbour
is farther than 1.5 dx (on the fluid's lattice it is dx away, in a compressed surface
less). Prints, for the whole tank and for the strips within 3 dx of either wall: the first
time a particle left, how many particle-steps and distinct particles were detached, the
fastest fluid particle over the run against the wave's orbital speed aω, and the no-
penetration guard's corrections.

    python -m tests.validation.waterline [dx] [periods] [amplitude] [designs | pairs]
        [--runs N] [--surface]

(defaults 0.02 m, 8 periods, 0.01 m; ``designs``: with the collisions of surface particles,
with each other and with the walls, and the shifting, as the designs' files declare them;
``pairs``: with those between surface particles only; ``--runs N``: N runs with amplitudes
spread over 0.8–1.2 times the given one, and the number per run that leaves at a wall
with its 95 % interval; ``--surface``: with `shifting.surface: tangential` and
`free_surface.clip_negative_pressure: true`). Under a minute a run at dx = 0.02 and
0.01 m alike (one thread, numba's cache warm). The numbers: docs/validation.md, standing
wave.
"""

import argparse

import numpy as np
from scipy.spatial import cKDTree

from isph.particles import FLUID
from tests.physics.test_designs import designs_collisions, designs_section
from tests.physics.test_standing_wave import standing_wave_simulation

DETACHED = 1.5  # nearest fluid neighbour farther than this many spacings: off the surface
WALL_STRIP = 3.0  # spacings from a wall's face


def run(dx, periods, amplitude, free_surface=None, shifting=None):
    sim, k, peak = standing_wave_simulation(dx=dx, periods=periods, amplitude=amplitude,
                                            free_surface=free_surface or {},
                                            shifting=shifting or {})
    length = 2 * np.pi / k
    step = sim.stepper.step
    found = {"first": np.nan, "first_wall": np.nan, "steps": 0, "steps_wall": 0,
             "ids": set(), "ids_wall": set(), "speed": 0.0}

    def step_and_look(dt, moving=None):
        out = step(dt, moving)
        P = sim.particles
        f = P.kind == FLUID
        xy = np.column_stack([P.x[f], P.z[f]])
        gap = cKDTree(xy).query(xy, k=2)[0][:, 1]
        off = gap > DETACHED * dx
        near_wall = (P.x[f] < WALL_STRIP * dx) | (P.x[f] > length - WALL_STRIP * dx)
        t = sim.t + dt
        found["speed"] = max(found["speed"], float(np.hypot(P.u[f], P.w[f]).max()))
        if off.any():
            if np.isnan(found["first"]):
                found["first"] = t
            found["steps"] += int(off.sum())
            found["ids"].update(P.ids[f][off].tolist())
        if (off & near_wall).any():
            if np.isnan(found["first_wall"]):
                found["first_wall"] = t
            found["steps_wall"] += int((off & near_wall).sum())
            found["ids_wall"].update(P.ids[f][off & near_wall].tolist())
        return out

    sim.stepper.step = step_and_look
    sim.run(None)
    return sim, peak, found


def main(dx=0.02, periods=8, amplitude=0.01, collisions=None, surface=False):
    free_surface, shifting = sections(collisions, surface)
    sim, peak, r = run(dx, periods, amplitude, free_surface, shifting)
    print(f"standing wave, dx = {dx} m, {periods} periods, a = {amplitude} m "
          f"(aω = {peak:.4f} m/s), {sim.n_steps} steps, free_surface {free_surface}, "
          f"shifting {shifting}")
    print(f"  anywhere: first left at t = {r['first']:.3f} s, {r['steps']} particle-steps, "
          f"{len(r['ids'])} particles")
    print(f"  within {WALL_STRIP:g} dx of a wall: first left at t = {r['first_wall']:.3f} s, "
          f"{r['steps_wall']} particle-steps, {len(r['ids_wall'])} particles")
    print(f"  fastest fluid particle {r['speed']:.4f} m/s = {r['speed'] / peak:.2f} aω; "
          f"guard corrections {sim.stepper.wall_hits}")


def sections(collisions, surface=False):
    """The ``free_surface`` and ``shifting`` sections: the collisions for ``designs``
    (and the designs' shifting), ``pairs`` or none (None); with ``surface``, surface
    particles shifted along the surface and negative pressures next to it set to zero."""
    designs = designs_collisions()
    free_surface = dict({"designs": designs,
                         "pairs": {"collision_distance": designs["collision_distance"]}
                         }.get(collisions) or {})
    shifting = designs_section("shifting") if collisions == "designs" else {}
    if surface:
        free_surface["clip_negative_pressure"] = True
        shifting["surface"] = "tangential"
    return free_surface, shifting


def poisson_interval(count, level=0.95):
    """The exact (Garwood) interval of a Poisson mean from one observed ``count``."""
    from scipy.stats import chi2
    alpha = 1.0 - level
    low = 0.0 if count == 0 else 0.5 * chi2.ppf(alpha / 2, 2 * count)
    return low, 0.5 * chi2.ppf(1 - alpha / 2, 2 * count + 2)


def rate(dx=0.02, periods=8, amplitude=0.01, collisions=None, surface=False, runs=9):
    """``runs`` standing waves with amplitudes spread evenly over 0.8–1.2 ``amplitude``
    (each run is one sample of the waterline's disorder): per run the particles that left
    within 3 dx of a wall and anywhere; then their totals with the 95 % interval of the
    mean number per run that leaves at a wall (Poisson, exact)."""
    free_surface, shifting = sections(collisions, surface)
    at_wall = anywhere = 0
    print(f"standing wave, dx = {dx} m, {periods} periods, {runs} runs, free_surface "
          f"{free_surface}, shifting {shifting}")
    for a in np.linspace(0.8 * amplitude, 1.2 * amplitude, runs):
        sim, peak, r = run(dx, periods, float(a), free_surface, shifting)
        at_wall += len(r["ids_wall"])
        anywhere += len(r["ids"])
        print(f"  a = {a:.4f} m: at a wall {len(r['ids_wall'])} (first {r['first_wall']:.2f} s)"
              f", anywhere {len(r['ids'])}, fastest {r['speed'] / peak:.1f} aω, guard "
              f"{sim.stepper.wall_hits}")
    low, high = poisson_interval(at_wall)
    print(f"  in all: {at_wall} particles left at a wall, {anywhere} anywhere; per run at a "
          f"wall {at_wall / runs:.2f} [{low / runs:.2f}, {high / runs:.2f}] (95 %)")


if __name__ == "__main__":
    cli = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    cli.add_argument("dx", type=float, nargs="?", default=0.02)
    cli.add_argument("periods", type=int, nargs="?", default=8)
    cli.add_argument("amplitude", type=float, nargs="?", default=0.01)
    cli.add_argument("collisions", nargs="?", choices=("designs", "pairs"), default=None)
    cli.add_argument("--runs", type=int, default=None)
    cli.add_argument("--surface", action="store_true")
    a = cli.parse_args()
    values = (a.dx, a.periods, a.amplitude, a.collisions)
    if a.runs:
        rate(*values, surface=a.surface, runs=a.runs)
    else:
        main(*values, surface=a.surface)
