"""A linear standing wave in a closed tank keeps its period and its amplitude.

Tank one wavelength long (L = 1.345 m for T = 1 s in d = 0.28 m, kd = 1.31), walls at both
ends, started from a flat surface with the potential-flow velocity of the mode
η = a cos kx sin ωt, a = 0.01 m (ka = 0.05):

    u = −aω cosh kz / sinh kd · sin kx,   w = aω sinh kz / sinh kd · cos kx   (z from the bed).

The measure is the mode's amplitude in the vertical velocity of all fluid particles,
W(t) = Σ w φ / Σ φ², φ = sinh kz / sinh kd · cos kx, which linear theory gives as aω cos ωt;
it does not depend on how a gauge reads the particles of the surface. Its first harmonic
over each period, and the times where W changes sign, are compared with the theory.

At dx = 0.02 m the kernel-corrected pressure gradient keeps W within 6 % of aω over three
periods (1.019, 1.036, 1.054: the coarse lattice gains a little; at 0.01 m 0.996, 0.988,
0.985 and at 0.005 m 0.994, 0.994, 0.999) and its zero crossings within 3 ms of theory.
Eq 11 inside the fluid (`pressure_solver.gradient: symmetric`) lost 8–15 % a period here
and at dx = 0.01 and 0.005 m alike (0.92, 0.63, 0.65 at 0.02 m), and ran 4 % fast (the
sixth crossing 0.11 s early): in the rows below the surface, whose kernel support the air
cuts, eq 11 is not zero for a uniform pressure. The second test asserts that failure, so that it stays
measured.

Run longer and steeper (a = 0.024–0.026 m, ka = 0.12, eight periods, dx = 0.01 m), the wave
keeps its energy only where the surface particles are shifted along the surface
(`shifting.surface: tangential`): a standing wave's kinetic energy averaged over a period is
half its energy E0 (all kinetic at t = 0), and over three runs 2⟨KE⟩/E0 stays within
0.982–1.058 and W within 0.955–0.997 of aω. With the surface particles not shifted
(`none`, the default) the surface's disorder, started at the walls' waterline, turns into
motion: 2⟨KE⟩/E0 reaches 1.75 and W falls to 0.82 in the run at a = 0.025 m (4.9 and 0.82
at dx = 0.02 m; `python -m tests.validation.standing_energy`, docs/validation.md; measured
with the waterline's earlier tolerance of 0.5 dx).
"""

import math

import numpy as np
import pytest

from isph import scene as scene_mod
from isph.paddle import wavenumber
from isph.particles import FLUID
from isph.simulation import Simulation

from .recording import GaugeRecord

DEPTH, PERIOD, AMPLITUDE, DX = 0.28, 1.0, 0.01, 0.02
PERIODS = 3


def standing_wave_simulation(gradient="renormalised", dx=DX, periods=PERIODS,
                             amplitude=AMPLITUDE, **sections):
    """The tank of one wavelength with the mode's potential-flow velocity set: returns
    (Simulation, k in 1/m, aω in m/s). ``sections``: scene sections to add (e.g.
    ``free_surface={...}``). ``tests.validation.waterline`` runs it longer."""
    k = wavenumber(PERIOD, DEPTH)
    length = 2 * math.pi / k
    omega = 2 * math.pi / PERIOD
    t3 = 3 * dx
    scene = scene_mod.from_dict({
        "name": "standing_wave", "dx": dx, "duration": periods * PERIOD,
        "output_interval": periods * PERIOD,
        "domain": {"xmin": -t3, "xmax": length + t3, "zmin": -t3, "zmax": 0.6},
        "fluid_regions": [{"box": [0.0, 0.0, length, DEPTH]}],
        "solids": [{"polygon": [[-t3, -t3], [length + t3, -t3], [length + t3, 0.55],
                                [length, 0.55], [length, 0.0], [0.0, 0.0], [0.0, 0.55],
                                [-t3, 0.55]]}],
        "pressure_solver": {"gradient": gradient},
        **sections,
    })
    sim = Simulation(scene, progress=False)
    P = sim.particles
    f = P.kind == FLUID
    peak = amplitude * omega
    P.u[f] = -peak * np.cosh(k * P.z[f]) / np.sinh(k * DEPTH) * np.sin(k * P.x[f])
    P.w[f] = peak * np.sinh(k * P.z[f]) / np.sinh(k * DEPTH) * np.cos(k * P.x[f])
    return sim, k, peak


def mode_amplitude(P, k):
    """W = Σ w φ / Σ φ² over the fluid particles of P (m/s), φ the mode's shape."""
    q = P.kind == FLUID
    phi = np.sinh(k * P.z[q]) / np.sinh(k * DEPTH) * np.cos(k * P.x[q])
    return float(np.sum(P.w[q] * phi) / np.sum(phi * phi))


def run_sampling_every_step(sim, sample):
    """Run ``sim``, calling ``sample(t, particles)`` after every step; returns the
    samples as an array, one row a step."""
    rows = []
    step = sim.stepper.step

    def step_and_sample(dt, moving=None):
        out = step(dt, moving)
        rows.append(sample(sim.t + dt, sim.particles))
        return out

    sim.stepper.step = step_and_sample
    sim.run(GaugeRecord())
    return np.array(rows)


def standing_wave(gradient):
    """(t, W(t)/(aω)) of the tank's mode over three periods, sampled every step."""
    sim, k, peak = standing_wave_simulation(gradient)
    return run_sampling_every_step(sim, lambda t, P: (t, mode_amplitude(P, k) / peak)).T


def periods_of(t, periods=PERIODS):
    """Per whole period: (mask of the samples t in it, each sample's step), t in s not
    uniformly spaced, the sample standing for the step that ends at it."""
    for p in range(periods):
        m = (t > p * PERIOD) & (t <= (p + 1) * PERIOD + 1e-9)
        yield m, np.diff(np.concatenate([[t[m][0] - (t[m][1] - t[m][0])], t[m]]))


def first_harmonic_per_period(t, w, periods=PERIODS):
    """|first harmonic| of w(t) over each whole period (t not uniformly spaced)."""
    omega = 2 * math.pi / PERIOD
    out = []
    for m, dt in periods_of(t, periods):
        out.append(abs(np.sum(w[m] * np.exp(-1j * omega * t[m]) * dt)) * 2 / PERIOD)
    return np.array(out)


def zero_crossings(t, w):
    """Times (s) where w changes sign, interpolated linearly."""
    i = np.flatnonzero(np.sign(w[:-1]) != np.sign(w[1:]))
    return t[i] - w[i] * (t[i + 1] - t[i]) / (w[i + 1] - w[i])


@pytest.mark.slow
def test_the_standing_wave_keeps_its_amplitude_and_period():
    t, w = standing_wave("renormalised")
    amplitude = first_harmonic_per_period(t, w)
    assert np.all(np.abs(amplitude - 1.0) < 0.07), amplitude
    # W = cos ωt changes sign at T/4 + n T/2
    crossings = zero_crossings(t, w)
    expected = PERIOD / 4 + PERIOD / 2 * np.arange(len(crossings))
    assert len(crossings) == 2 * PERIODS, crossings
    assert np.max(np.abs(crossings - expected)) < 0.01, crossings - expected


@pytest.mark.slow
def test_eq_11_inside_the_fluid_damps_the_standing_wave():
    t, w = standing_wave("symmetric")
    amplitude = first_harmonic_per_period(t, w)
    assert amplitude[-1] < 0.85, amplitude


@pytest.mark.slow
def test_surface_shifted_along_the_surface_keeps_the_steep_standing_waves_energy():
    """Per period, the mean over three runs (a = 0.024, 0.025 and 0.026 m): one run's
    last periods are one sample of the surface's disorder, its mode in the eighth period
    0.95-0.98 at the same settings (0.95 ± 0.02 over the three at every waterline
    tolerance from 0.5 to 0.9 spacings, docs/validation.md)."""
    from tests.validation.standing_energy import run
    runs = [run(dx=0.01, periods=8, amplitude=a, shift_surface="tangential")[0]
            for a in (0.024, 0.025, 0.026)]
    per_period = np.mean(runs, axis=0)
    energy, mode = per_period[:, 0], per_period[:, 1]
    assert np.all(np.abs(energy - 1.0) < 0.15), energy
    assert np.all(np.abs(mode - 1.0) < 0.05), mode


@pytest.mark.slow
def test_no_particle_leaves_the_surface_at_a_wall():
    """#17's waterline: a = 0.009 m, eight periods at dx = 0.02 m with the designs'
    collisions and shifting. No fluid particle within 3 dx of either wall ever has its
    nearest fluid neighbour farther than 1.5 dx, and the wall guard never acts. With the
    waterline's tolerance at half a spacing, as it was, four particles left the surface at
    the wall in this run, from 5.3 s. The one followed in docs/validation.md, at 7.1 s:
    the top particle beside the wall, at P = 0, was pushed up the wall by the particle
    under it (at 1.6–4.2 times hydrostatic), at 0.5 g and then, once the wall beside it
    was more than 0.5 dx below it and solved as wet, at up to 3 g (the rate over many
    runs: `python -m tests.validation.waterline 0.02 8 0.01 designs --runs 9`)."""
    from tests.validation.waterline import run, sections
    free_surface, shifting = sections("designs")
    sim, _, found = run(0.02, 8, 0.009, free_surface, shifting)
    assert not found["ids_wall"], (found["first_wall"], sorted(found["ids_wall"]))
    assert sim.stepper.wall_hits == 0
