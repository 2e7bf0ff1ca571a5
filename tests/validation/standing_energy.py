"""Does the standing wave keep its energy? The tank of the standing-wave test, run long.

The tank of `tests/physics/test_standing_wave.py` (one wavelength, T = 1 s, d = 0.28 m,
walls at both ends, the mode's potential flow at t = 0 over a flat surface) run for
``periods`` periods. A standing wave's kinetic energy averaged over a period is half its
energy E0, which is all kinetic at t = 0, so 2⟨KE⟩/E0 stays 1 while the wave keeps its
energy and the particles stay in order; it grows where the arrangement's disorder turns
into motion (the surface "boils") and falls where the scheme damps the wave. Prints per
period 2⟨KE⟩/E0, the mode's amplitude W/(aω) (its first harmonic over the period, as
the test measures it) and the fluid's mean height above its start (mm: the lattice
loosening), and the no-penetration guard's corrections over the run.

    python -m tests.validation.standing_energy [dx] [periods] [amplitude]
        [--dt-max DT] [--shift-surface none|tangential]

(defaults 0.02 m, 8 periods, 0.025 m, the scene's steps (2 ms) and surface particles not
shifted, `shifting.surface: none`.) Seconds a run at dx = 0.02 m, half a minute at
0.01 m. The numbers: docs/validation.md, standing wave.
"""

import argparse

import numpy as np

from isph.paddle import wavenumber
from isph.particles import FLUID
from tests.physics.test_standing_wave import (DEPTH, PERIOD, first_harmonic_per_period,
                                              mode_amplitude, periods_of,
                                              run_sampling_every_step,
                                              standing_wave_simulation)


def run(dx=0.02, periods=8, amplitude=0.025, dt_max=None, shift_surface=None):
    """Per period: (2⟨KE⟩/E0, W/(aω), mean height rise in m); and the guard's count."""
    sections = {}
    if dt_max is not None:
        sections["time_step"] = {"dt_max": dt_max}
    if shift_surface is not None:
        sections["shifting"] = {"surface": shift_surface}
    sim, k, peak = standing_wave_simulation(dx=dx, periods=periods, amplitude=amplitude,
                                            **sections)
    P = sim.particles
    f = P.kind == FLUID
    energy0 = 0.5 * np.sum(P.u[f] ** 2 + P.w[f] ** 2)  # per unit mass; all kinetic
    z0 = np.mean(P.z[f])

    def sample(t, Q):
        q = Q.kind == FLUID
        return (t, 0.5 * np.sum(Q.u[q] ** 2 + Q.w[q] ** 2), mode_amplitude(Q, k) / peak,
                np.mean(Q.z[q]) - z0)

    t, ke, w, rise = run_sampling_every_step(sim, sample).T
    mode = first_harmonic_per_period(t, w, periods)
    energy = [2 * np.sum(ke[m] * dt) / PERIOD / energy0 for m, dt in periods_of(t, periods)]
    level = [float(np.mean(rise[m])) for m, _ in periods_of(t, periods)]
    out = np.column_stack([energy, mode, level])
    return out, sim.stepper.wall_hits


def main(dx, periods, amplitude, dt_max, shift_surface):
    out, hits = run(dx, periods, amplitude, dt_max, shift_surface)
    print(f"dx {dx} m, a {amplitude} m (ka {amplitude * wavenumber(PERIOD, DEPTH):.2f}), "
          f"{periods} periods, dt_max {dt_max or 'scene'}, shifting.surface "
          f"{shift_surface or 'none'}; guard corrections {hits}")
    print("  period  2<KE>/E0  W/(a omega)  mean rise (mm)")
    for p, (e, mode, rise) in enumerate(out):
        print(f"  {p + 1:6d}  {e:8.3f}  {mode:11.3f}  {rise * 1000:14.2f}")


if __name__ == "__main__":
    cli = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    cli.add_argument("dx", type=float, nargs="?", default=0.02)
    cli.add_argument("periods", type=int, nargs="?", default=8)
    cli.add_argument("amplitude", type=float, nargs="?", default=0.025)
    cli.add_argument("--dt-max", type=float, default=None)
    cli.add_argument("--shift-surface", choices=("none", "tangential"), default=None)
    a = cli.parse_args()
    main(a.dx, a.periods, a.amplitude, a.dt_max, a.shift_surface)
