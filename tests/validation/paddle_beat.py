"""The paper's wave along a long, empty flume: first- against second-order paddle.

A flume 14 m long with a vertical wall at its end, the paddle of the paper's wave
(H = 0.105 m, T = 1.4 s, d = 0.28 m), and seven gauges 1 m from the paddle onward,
spread over one beat length 2π/(k₂ − 2k) of the free second harmonic (k₂ the linear
wavenumber at 2ω, k Fenton's). The window is the three periods from 7 s: the wave has reached the last gauge
(its front travels at the group velocity, about 1.3 m/s), and the wave reflected at the
far wall is not back at any gauge. Prints, per gauge, the
crest-to-trough height H (the mean of single periods', and that of the mean period,
whose samples are averaged over the three periods, so that the particles' noise at a
gauge does not raise it), the crest, the trough and the first-harmonic height, and
Fenton's values, and the spread over the gauges, (max − min)/mean, of both heights and
of the first harmonic.

    python -m tests.validation.paddle_beat ORDER [dx] [window_start_s] [--save FILE.npz]

(ORDER 1 or 2; dx default 0.02 m; ``--save`` keeps the gauges' records, t and η.)
"""

import argparse
import math

import numpy as np

from isph import scene as scene_mod
from isph.analysis import waves
from isph.paddle import wavenumber
from isph.simulation import Simulation
from tests.physics.recording import GaugeRecord

H, T, D = 0.105, 1.4, 0.28
LENGTH = 14.0
N_GAUGES = 7


def beat_length(ref):
    """2π/(k₂ − 2k) (m): k₂ free at 2ω (linear), k the wave's (Fenton)."""
    return 2.0 * math.pi / (wavenumber(T / 2.0, D) - 2.0 * ref.wavenumber)


def flume(order, dx, gauges_x, duration):
    t3 = 3 * dx
    return scene_mod.from_dict({
        "name": f"beat-order-{order}", "dx": dx, "duration": duration,
        "output_interval": duration, "gauge_interval": 0.01,
        "domain": {"xmin": -0.2, "xmax": LENGTH + t3, "zmin": -t3, "zmax": 0.8},
        "fluid_regions": [{"box": [0.0, 0.0, LENGTH, D]}],
        "solids": [{"polygon": [[-0.2, -t3], [LENGTH + t3, -t3], [LENGTH + t3, 0.75],
                                [LENGTH, 0.75], [LENGTH, 0.0], [-0.2, 0.0]]}],
        "paddle": {"x": 0.0, "height": H, "period": T, "depth": D, "ramp_periods": 2,
                   "order": order},
        "gauges": [{"name": f"g{x:.2f}", "x": x} for x in gauges_x]})


def spread(values):
    """(max − min)/mean of a sequence of heights."""
    values = np.asarray(values, float)
    return float((values.max() - values.min()) / values.mean())


def main(order, dx=0.02, start=7.0, save=None):
    ref = waves.fenton(H, T, D)
    lb = beat_length(ref)
    xs = [1.0 + i * lb / (N_GAUGES - 1) for i in range(N_GAUGES)]
    sim = Simulation(flume(order, dx, xs, start + 3 * T + 0.2), progress=False)
    rec = GaugeRecord()
    sim.run(rec)
    if save:
        np.savez(save, t=rec.t, eta=np.stack([rec.eta(i) for i in range(len(xs))]),
                 x=np.array(xs), order=order, dx=dx)
    m = (rec.t >= start - 1e-9) & (rec.t < start + 3 * T - 1e-9)
    print(f"order {order}, dx {dx} m, beat length {lb:.2f} m, window {start}–"
          f"{start + 3 * T:.1f} s; Fenton: H {H:.4f}, crest {ref.crest:+.4f}, trough "
          f"{ref.trough:+.4f}, first harmonic {ref.first_harmonic:.4f} m")
    stats = []
    for i, x in enumerate(xs):
        s = waves.record_statistics(rec.t[m], rec.eta(i)[m], T, still_water_level=D)
        stats.append(s)
        print(f"  x = {x:5.2f} m: H {s['height']:.4f} ({s['height'] / H:.3f} of Fenton's), "
              f"mean period's H {s['mean_period_height']:.4f} "
              f"({s['mean_period_height'] / H:.3f}), crest {s['crest']:+.4f}, trough "
              f"{s['trough']:+.4f}, first harmonic {s['first_harmonic']:.4f} "
              f"({s['first_harmonic'] / ref.first_harmonic:.3f})")
    for what, key in (("H", "height"), ("the mean period's H", "mean_period_height"),
                      ("the first harmonic", "first_harmonic")):
        print(f"  spread of {what} over the gauges (max − min)/mean: "
              f"{spread([s[key] for s in stats]):.3f}")


if __name__ == "__main__":
    cli = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    cli.add_argument("order", type=int, choices=(1, 2))
    cli.add_argument("dx", type=float, nargs="?", default=0.02)
    cli.add_argument("start", type=float, nargs="?", default=7.0)
    cli.add_argument("--save", default=None)
    a = cli.parse_args()
    main(a.order, a.dx, a.start, a.save)
