"""Still water in tanks whose walls are drawn as users draw them: the whole matrix.

Wall and bed thickness (in spacings), the faces' offset from the lattice, two depths and
two spacings, each tank run for 10 s (`tests/physics/tanks.py`); prints per tank the
fastest fluid particle over the run as a fraction of √(g d), the largest departure of the
pressure from hydrostatic at depths of 3 dx and more at the end, the fluid lost and the
wall guard's corrections. `tests/physics/test_still_water_walls.py` runs its cheap corner.

    python -m tests.validation.still_water_matrix [dx ...]
    python -m tests.validation.still_water_matrix beaches [dx ...]
    python -m tests.validation.still_water_matrix beach_density [dx ...]
    python -m tests.validation.still_water_matrix fitted_variants
    python -m tests.validation.still_water_matrix density_history

(default spacings 0.04 and 0.02 m; with ``beaches``, 0.02 m: tanks with a beach of 1:1,
1:1.5, 1:2 and 1:3, each with its walls from the lattice and fitted to its face, 4 s;
with ``beach_density``, the same tanks' fitted beaches as set up, no time step: the
summation density of the fluid beside the face; with ``fitted_variants``, the fitted
1:1.5 beach at 0.5 dx off the lattice, d 0.30 m, 10 s at 0.02 m, which grows and breaks
up, and the same beach on the staircase, run again with one setting of the solver changed
at a time; with ``density_history``, the same two tanks for 4 s: the least and largest
summation density of the fluid off the free surface, and where the least is.)
"""

import sys

from tests.physics.tanks import density_beside_the_beach, run_still, still_tank

THICKNESS = (1.0, 1.5, 2.5, 3.0, 5.0, 10.0)  # spacings
OFFSET = (0.0, 0.3, 0.5)                     # spacings off the lattice
DEPTH = (0.30, 0.31)                         # m: on and off the lattice


def main(spacings=(0.04, 0.02)):
    worst = 0.0
    for dx in spacings:
        for thickness in THICKNESS:
            for offset in OFFSET:
                for depth in DEPTH:
                    try:
                        r = run_still(still_tank(dx, thickness, depth, offset), depth)
                    except ValueError as err:  # a wall the fluid needs both sides of
                        print(f"dx {dx} thickness {thickness} dx offset {offset} dx "
                              f"d {depth}: refused: {err}")
                        continue
                    worst = max(worst, r["speed"])
                    print(f"dx {dx} thickness {thickness} dx offset {offset} dx d {depth}: "
                          f"fastest {r['speed']:.2e} √(gd), pressure {r['pressure']:.3f} "
                          f"from hydrostatic, lost {r['lost']}, guard {r['guard']}",
                          flush=True)
    print(f"fastest of all the tanks: {worst:.2e} √(gd)")


SLOPES = (1.0, 1.5, 2.0, 3.0)  # beaches of 1:s against the right-hand wall
BEACH_DURATION = 4.0           # s


def beaches(spacings=(0.02,), duration=BEACH_DURATION):
    """Tanks with a beach (walls and bed 3 dx thick), each slope, offset and depth, its walls
    built from the lattice (a staircase) and fitted to the face (`walls.sloped_faces`),
    each run for ``duration`` s."""
    for dx in spacings:
        for slope in SLOPES:
            for offset in OFFSET:
                for depth in DEPTH:
                    for kind in ("lattice", "fitted"):
                        r = run_still(still_tank(dx, 3.0, depth, offset, duration,
                                                 slope=slope, sloped_faces=kind), depth)
                        print(f"dx {dx} beach 1:{slope:g} {kind} offset {offset} dx d {depth}: "
                              f"fastest {r['speed']:.2e} √(gd), pressure {r['pressure']:.3f} "
                              f"from hydrostatic, lost {r['lost']}, guard {r['guard']}",
                              flush=True)


def beach_density(spacings=(0.02,)):
    """The fitted beaches of `beaches` as set up: the summation density of the fluid within
    3 dx of the face, from 3 dx above the bed to 3 dx below the surface (as
    `tests/test_geometry.py` selects it), its least and largest departure from ρ0 (%)."""
    for dx in spacings:
        for slope in SLOPES:
            for offset in OFFSET:
                for depth in DEPTH:
                    sc = still_tank(dx, 3.0, depth, offset, 1.0, slope=slope,
                                    sloped_faces="fitted")
                    bed = offset * dx
                    _, beside, departure = density_beside_the_beach(
                        sc, bed + 3 * dx, bed + depth - 3 * dx)
                    err = 100.0 * departure
                    print(f"dx {dx} beach 1:{slope:g} fitted offset {offset} dx d {depth}: "
                          f"density beside the face {err.min():+.1f} % to {err.max():+.1f} % "
                          f"({beside.sum()} particles)", flush=True)


VARIANTS = {"as the scene has it": {},
            "density_weight 0": {"pressure_solver": {"density_weight": 0.0}},
            "density_weight 0.2": {"pressure_solver": {"density_weight": 0.2}},
            "gradient symmetric": {"pressure_solver": {"gradient": "symmetric"}},
            "shifting off": {"shifting": {"enabled": False}}}


def fitted_variants(slope=1.5, offset=0.5, depth=0.30, dx=0.02, duration=10.0):
    """The fitted beach that breaks up over 10 s, and the same beach on the lattice's
    staircase, each of `VARIANTS` (one scene section's key changed): the fastest particle,
    the pressure's departure, the guard, or where the run stopped."""
    from isph import scene as scene_mod

    for name, change in VARIANTS.items():
        for kind in ("fitted", "lattice"):
            data = dict(still_tank(dx, 3.0, depth, offset, duration, slope=slope,
                                   sloped_faces=kind).data)
            for key, value in change.items():
                data[key] = {**data.get(key, {}), **value}
            label = f"beach 1:{slope:g} {kind} offset {offset} dx d {depth}, {name}"
            try:
                r = run_still(scene_mod.from_dict(data), depth)
            except Exception as err:  # an unstable run stops with the solver's reason
                print(f"{label}: stopped: {err}", flush=True)
                continue
            print(f"{label}: fastest {r['speed']:.2e} √(gd), pressure {r['pressure']:.3f} "
                  f"from hydrostatic, lost {r['lost']}, guard {r['guard']}", flush=True)


class DensityHistory:
    """A writer that prints, per snapshot, the least and largest summation density (ρ/ρ0
    less one, %) of the fluid off the free surface, where the least is, and how many
    depart by more than 1 %."""

    def __init__(self, label, stepper):
        self.label, self.stepper = label, stepper

    def snapshot(self, t, P, status=None):
        import numpy as np

        from isph.particles import FLUID

        off = np.flatnonzero((P.kind == FLUID) & ~self.stepper.free)
        e = 100.0 * (P.rho[off] / self.stepper.rho0 - 1.0)
        k = int(np.argmin(e))
        print(f"{self.label}, t {t:.1f} s: density {e[k]:+.2f} % at ({P.x[off][k]:.3f}, "
              f"{P.z[off][k]:.3f}) m to {e.max():+.2f} %, {int(np.sum(np.abs(e) > 1))} "
              f"beyond 1 %", flush=True)

    def gauges(self, *args, **kwargs):
        pass


def density_history(slope=1.5, offset=0.5, depth=0.30, dx=0.02, duration=4.0):
    """The tank of `fitted_variants`, fitted and on the staircase: `DensityHistory`."""
    from isph.simulation import Simulation

    for kind in ("fitted", "lattice"):
        sim = Simulation(still_tank(dx, 3.0, depth, offset, duration, slope=slope,
                                    sloped_faces=kind), progress=False)
        sim.run(DensityHistory(f"beach 1:{slope:g} {kind} offset {offset} dx d {depth}",
                               sim.stepper))


if __name__ == "__main__":
    # a mode's spacings from the command line, or its own defaults
    modes = {"beaches": lambda dxs: beaches(dxs or (0.02,)),
             "beach_density": lambda dxs: beach_density(dxs or (0.02,)),
             "fitted_variants": lambda dxs: fitted_variants(),
             "density_history": lambda dxs: density_history()}
    mode = next((a for a in sys.argv[1:] if a in modes), None)
    spacings = tuple(float(a) for a in sys.argv[1:] if a != mode)
    modes.get(mode, lambda dxs: main(dxs or (0.04, 0.02)))(spacings)
