"""The paper's wave along a long, empty flume: first- against second-order paddle.

A flume 14 m long with a vertical wall at its end, the paddle of the paper's wave
(H = 0.105 m, T = 1.4 s, d = 0.28 m), and seven gauges 1 m from the paddle onward,
spread over one beat length 2π/(k₂ − 2k) of the free second harmonic (k₂ the linear
wavenumber at 2ω, k Fenton's). The window is ``--periods`` periods (3 unless given)
from 7 s: the wave has reached the last gauge (its front travels at the group velocity,
about 1.3 m/s), and up to five periods the wave reflected at the far wall is not back at
any gauge (its front, at √(gd) = 1.66 m/s, is back at the last one at 14.8 s). Prints,
per gauge, the crest-to-trough height H (the mean of single periods', and that of the
mean period, whose samples are averaged over the periods, so that the particles' noise
at a gauge does not raise it), the crest, the trough, the first-harmonic height and the
second harmonic's amplitude (which the beat moves), and Fenton's values; the spread over
the gauges, (max − min)/mean, of both heights and of the first harmonic, that of the mean
period's H at the first, middle and last gauge (with its 95 % interval over the window's
periods, resampled), the second harmonic split into the part
bound to the wave and the free wave the paddle shed
(`isph.analysis.waves.second_harmonic_split`), and the first harmonic's loss per metre
along the gauges.

    python -m tests.validation.paddle_beat ORDER [dx] [window_start_s] [--save FILE.npz]
        [--surface] [--periods N] [--length L] [--span S] [--gauges N] [--dt-max DT]
        [--shift-surface none|tangential] [--designs] [--seeds S …] [--second-order-gain G]
    python -m tests.validation.paddle_beat ORDER [dx] [window_start_s] --load FILE.npz
        [--periods N]

(ORDER 1, 2 or stream_function; dx default 0.02 m; ``--save`` keeps the gauges' records,
t and η;
``--surface``: with the designs' collisions of surface particles, surface particles
shifted along the surface and negative pressures next to it set to zero, as
``tests.validation.waterline --surface``; ``--length`` the flume's length, 14 m unless
given, ``--span`` the gauges' span from x = 1 m, one beat length unless given,
``--gauges`` their number, 7 unless given: a window must end before the far wall's
reflection, whose front travels at √(gd), is back at the last gauge; ``--dt-max`` the
largest time step, s, the scene's default 2 ms unless given; ``--shift-surface``
`shifting.surface` alone, without ``--surface``'s collisions and clipping;
``--designs``: the ``free_surface`` and ``shifting`` sections as the design files declare
them; ``--seeds``: one run a seed, the lattice perturbed as a repeat's (scene key
``seed``), and the spread at 0, ½ and 1 span over the runs with its interval;
``--second-order-gain``: the paddle's ``second_order_gain`` (ORDER 2), the factor on
Madsen's A₂; with
``--save``, one file a seed, FILE-seedS.npz; ``--load``: the statistics of a file that
``--save`` wrote, over the window given, without a run; ORDER must be the file's, dx
is the file's.)
"""

import argparse
import math

import numpy as np

from isph import scene as scene_mod
from isph.analysis import uncertainty, waves
from isph.paddle import STREAM_FUNCTION, wavenumber
from isph.simulation import Simulation
from tests.physics.recording import GaugeRecord

H, T, D = 0.105, 1.4, 0.28
LENGTH = 14.0
N_GAUGES = 7


def beat_length(ref):
    """2π/(k₂ − 2k) (m): k₂ free at 2ω (linear), k the wave's (Fenton)."""
    return 2.0 * math.pi / (wavenumber(T / 2.0, D) - 2.0 * ref.wavenumber)


def flume(order, dx, gauges_x, duration, surface=False, length=LENGTH, dt_max=None,
          shift_surface=None, designs=False, seed=None, gain=None):
    t3 = 3 * dx
    extra = {} if dt_max is None else {"time_step": {"dt_max": dt_max}}
    if seed is not None:
        extra["seed"] = seed
    from tests.validation.waterline import sections
    if designs:
        extra.update(zip(("free_surface", "shifting"), sections("designs")))
    if surface:
        extra.update(zip(("free_surface", "shifting"), sections("designs", surface=True)))
    if shift_surface is not None:
        extra["shifting"] = {**extra.get("shifting", {}), "surface": shift_surface}
    paddle = {"x": 0.0, "height": H, "period": T, "depth": D, "ramp_periods": 2,
              "order": order}
    if gain is not None:
        paddle["second_order_gain"] = gain
    return scene_mod.from_dict({**extra,
        "name": f"beat-order-{order}", "dx": dx, "duration": duration,
        "output_interval": duration, "gauge_interval": 0.01,
        "domain": {"xmin": -0.2, "xmax": length + t3, "zmin": -t3, "zmax": 0.8},
        "fluid_regions": [{"box": [0.0, 0.0, length, D]}],
        "solids": [{"polygon": [[-0.2, -t3], [length + t3, -t3], [length + t3, 0.75],
                                [length, 0.75], [length, 0.0], [-0.2, 0.0]]}],
        "paddle": paddle,
        "gauges": [{"name": f"g{x:.2f}", "x": x} for x in gauges_x]})


def spread(values):
    """(max − min)/mean of a sequence of heights."""
    values = np.asarray(values, float)
    return float((values.max() - values.min()) / values.mean())


def main(order, dx=0.02, start=7.0, save=None, surface=False, periods=3, length=None,
         span=None, n_gauges=N_GAUGES, dt_max=None, shift_surface=None, designs=False,
         seeds=(None,), gain=None):
    """One run a seed (None: the lattice as drawn); with more than one, the issue's
    measure over the runs: the spread of the mean period's H over the gauges at 0, ½ and
    1 span (n_gauges odd), the free second harmonic over the bound one and the first
    harmonic, each run's value and their mean with its 95 % interval (Student's t)."""
    def saved(seed):  # one file a seed when there are several
        if not save or len(seeds) == 1:
            return save
        return f"{save.removesuffix('.npz')}-seed{seed}.npz"

    runs = [run(order, dx, start, saved(seed), surface, periods, length, span, n_gauges,
                dt_max, shift_surface, designs, seed, gain) for seed in seeds]
    if len(runs) > 1:
        from scipy.stats import ttest_1samp
        print(f"over {len(runs)} runs (seeds {', '.join(map(str, seeds))}):")
        for key, what in (("three", "spread of the mean period's H at 0, ½, 1 span"),
                          ("free_ratio", "free / bound second harmonic"),
                          ("first_harmonic", "first harmonic / Fenton's, gauges' mean")):
            v = np.array([r[key] for r in runs])
            ci = ttest_1samp(v, 0.0).confidence_interval(0.95)
            print(f"  {what}: {', '.join(f'{x:.3f}' for x in v)}; mean {v.mean():.3f} "
                  f"[{ci.low:.3f}, {ci.high:.3f}]")


def run(order, dx, start, save, surface, periods, length, span, n_gauges, dt_max,
        shift_surface, designs, seed, gain=None):
    """One flume: prints the gauges' statistics; returns the measures `main` sums up."""
    span = beat_length(waves.fenton(H, T, D)) if span is None else span
    xs = [1.0 + i * span / (n_gauges - 1) for i in range(n_gauges)]
    sim = Simulation(flume(order, dx, xs, start + periods * T + 0.2, surface,
                           length or LENGTH, dt_max, shift_surface, designs, seed, gain),
                     progress=False)
    rec = GaugeRecord()
    sim.run(rec)
    eta = np.stack([rec.eta(i) for i in range(len(xs))])
    if save:
        np.savez(save, t=rec.t, eta=eta, x=np.array(xs), order=order, dx=dx)
    return report(order, dx, seed, rec.t, eta, xs, start, periods)


def report(order, dx, seed, t, records, xs, start, periods):
    """Prints the gauges' statistics over the window of ``periods`` periods from
    ``start`` (s), ``records`` η (m, one row a gauge at ``xs``) on the times t; returns
    the measures `main` sums up."""
    ref = waves.fenton(H, T, D)
    lb = beat_length(ref)
    n_gauges = len(xs)
    t = np.asarray(t, float)
    records = np.asarray(records, float)
    m = (t >= start - 1e-9) & (t < start + periods * T - 1e-9)
    print(f"order {order}, dx {dx} m, seed {seed}, beat length {lb:.2f} m, window "
          f"{start}–{start + periods * T:.1f} s; Fenton: H {H:.4f}, crest "
          f"{ref.crest:+.4f}, trough {ref.trough:+.4f}, first harmonic "
          f"{ref.first_harmonic:.4f} m")
    stats = []
    for i, x in enumerate(xs):
        s = waves.record_statistics(t[m], records[i][m], T, still_water_level=D)
        stats.append(s)
        print(f"  x = {x:5.2f} m: H {s['height']:.4f} ({s['height'] / H:.3f} of Fenton's), "
              f"mean period's H {s['mean_period_height']:.4f} "
              f"({s['mean_period_height'] / H:.3f}), crest {s['crest']:+.4f}, trough "
              f"{s['trough']:+.4f}, first harmonic {s['first_harmonic']:.4f} "
              f"({s['first_harmonic'] / ref.first_harmonic:.3f}), second harmonic "
              f"{second_harmonic(t[m], records[i][m]):.4f}")
    for what, key in (("H", "height"), ("the mean period's H", "mean_period_height"),
                      ("the first harmonic", "first_harmonic")):
        print(f"  spread of {what} over the gauges (max − min)/mean: "
              f"{spread([s[key] for s in stats]):.3f}")
    ends = (0, n_gauges // 2, n_gauges - 1)
    three = [stats[i]["mean_period_height"] for i in ends]
    low, high, n_periods = spread_interval(t[m], records[list(ends)][:, m])
    print(f"  spread of the mean period's H at x = {xs[0]:.2f}, {xs[n_gauges // 2]:.2f}, "
          f"{xs[-1]:.2f} m: {spread(three):.3f} [{low:.3f}, {high:.3f}] (95 %, the "
          f"{n_periods} periods resampled)")
    decay, error = first_harmonic_decay(xs, [s["first_harmonic"] for s in stats])
    print(f"  first harmonic's decay along the gauges (fit of ln H₁ on x): {decay:.2%} a "
          f"metre ± {error:.2%} (standard error)")
    split = waves.second_harmonic_split(t[m], records[:, m] - D, xs, T, ref.wavenumber,
                                        wavenumber(T / 2.0, D))
    bound, free = abs(split["bound"]), abs(split["free"])
    fenton2 = 2.0 * abs(np.mean(ref.profile * np.exp(-2j * ref.phase)))
    print(f"  second harmonic's amplitude over the gauges: bound {bound:.4f} m (Fenton's "
          f"{fenton2:.4f}), free {free:.4f} ± {split['free_error']:.4f} m (standard error; "
          f"rms misfit {split['residual']:.4f} m), free/bound {free / bound:.2f}")
    return {"three": spread(three), "free_ratio": free / bound,
            "first_harmonic": float(np.mean([s["first_harmonic"] for s in stats]))
            / ref.first_harmonic}


def spread_interval(t, records):
    """(low, high, n): the 95 % interval of the spread of the mean period's H over the
    gauges' ``records`` (η, m, on the times t), their n whole periods resampled together
    (the same periods at every gauge; `isph.analysis.uncertainty.unit_interval`): how far
    one window's few periods pin the spread down."""
    periods = waves.whole_periods(t, T)
    cut = [np.stack([np.asarray(eta, float)[i] for i in periods]) for eta in records]

    def spread_of(idx):  # idx (..., n): the periods of each resample
        heights = np.stack([np.nanmax(mp, axis=-1) - np.nanmin(mp, axis=-1)
                            for mp in (np.nanmean(c[idx], axis=-2) for c in cut)])
        return (heights.max(axis=0) - heights.min(axis=0)) / heights.mean(axis=0)

    low, high = uncertainty.unit_interval(len(periods), spread_of)
    return low, high, len(periods)


def second_harmonic(t, eta):
    """|a(2ω)| (m), the second harmonic's amplitude in a gauge's record over whole periods:
    the part of the wave the free second harmonic's beat with the bound one moves along
    the flume: half the first-harmonic height `waves.record_statistics` reads at T/2."""
    return waves.record_statistics(t, eta, T / 2.0)["first_harmonic"] / 2.0


def first_harmonic_decay(xs, heights):
    """(rate, standard error): the relative loss of the first harmonic per metre along
    the flume, −d ln H₁/dx (1/m), from a straight-line fit of ln H₁ on x."""
    slope, cov = np.polyfit(np.asarray(xs, float), np.log(heights), 1, cov=True)
    return float(-slope[0]), float(np.sqrt(cov[0, 0]))


if __name__ == "__main__":
    cli = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    cli.add_argument("order", type=lambda v: v if v == STREAM_FUNCTION else int(v),
                     choices=(1, 2, STREAM_FUNCTION))
    cli.add_argument("dx", type=float, nargs="?", default=0.02)
    cli.add_argument("start", type=float, nargs="?", default=7.0)
    cli.add_argument("--save", default=None)
    cli.add_argument("--surface", action="store_true")
    cli.add_argument("--periods", type=int, default=3)
    cli.add_argument("--length", type=float, default=LENGTH)
    cli.add_argument("--span", type=float, default=None)
    cli.add_argument("--gauges", type=int, default=N_GAUGES)
    cli.add_argument("--dt-max", type=float, default=None)
    cli.add_argument("--shift-surface", choices=("none", "tangential"), default=None)
    cli.add_argument("--designs", action="store_true")
    cli.add_argument("--seeds", type=int, nargs="+", default=[None])
    cli.add_argument("--load", default=None)
    cli.add_argument("--second-order-gain", type=float, default=None)
    a = cli.parse_args()
    if a.load:  # the statistics of saved records, without a run
        saved = np.load(a.load)
        if str(saved["order"].item()) != str(a.order):
            cli.error(f"--load: {a.load} holds a run of order {saved['order'].item()}, "
                      f"not {a.order}")
        report(saved["order"].item(), float(saved["dx"]), None, saved["t"], saved["eta"],
               list(saved["x"]), a.start, a.periods)
        raise SystemExit
    main(a.order, a.dx, a.start, a.save, a.surface, a.periods, a.length, a.span, a.gauges,
         a.dt_max, a.shift_surface, a.designs, a.seeds, a.second_order_gain)
