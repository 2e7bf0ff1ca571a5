"""The mean level at the paddle's face under the wave it generates, before anything comes
back from the structure.

The paddle moves with its target motion only (not absorbing, no return), in the design's
own flume. Per wave period the script prints the mean of the face's gauge (the
absorber's own, `isph.step_parts.Wavemaker.face_eta`, 1.5 dx in front of the face), of
the absorber's target without its mean level (`Paddle.target_eta` less the mass
transport's long wave, `Paddle.mean_level`) and of their difference: the long wave at the
face, the mean error that an absorbing paddle without it in its target answers by
creeping forward; and the mean level at fixed gauges 0.3–1.1 m in front of the paddle's
rest position. It prints beside them two mean levels of theory:

- the long wave by which a paddle with no mean velocity sends out the wave's mass
  transport, −M / √(g d), with M the mass transport of Fenton's wave at zero Eulerian
  mean current (m²/s; `isph.paddle.mass_transport_level`, M = c d − Q);
- the wave's set-down, −k H² / (8 sinh 2kd) (Fenton's k).

The first reflection from the structure reaches the face 2 L / √(g d) after the waves
start (L the paddle's distance to the structure's wall); the script says which periods
come before it. Over periods 3 on it prints the difference at the face over −M/√(g d):
the measured `paddle.mass_transport_gain` the design files give.

    python -m tests.validation.face_level [design] [periods] [dx]

(design: porous, vertical or sloping, default sloping; 4 periods; dx default 0.02 m.)
"""

import math
import sys

import numpy as np

from isph import diagnostics
from isph import scene as scene_mod
from isph.analysis import waves
from isph.paddle import mass_transport_level
from isph.particles import FLUID
from isph.simulation import Simulation
from tests.physics.test_designs import DESIGN_DIR


# fixed gauges this far in front of the paddle's rest position (m): the long wave's mean
# level away from the face
FIXED = (0.3, 0.5, 0.8, 1.1)


class FaceRecord:
    """At each gauge sample: the time (s), the face's η, the absorber's target without
    its mean level (the mass transport's long wave, `Paddle.mean_level`) and η at the
    `FIXED` gauges (m)."""

    def __init__(self, sim):
        self.sim = sim
        self.rows = []

    def snapshot(self, t, particles, status=None):
        pass

    def gauges(self, t, *args, **kwargs):
        w, P = self.sim.wavemaker, self.sim.particles
        p = w.paddle
        f = P.kind == FLUID
        fixed = diagnostics.surface_elevation(P.x[f], P.z[f], [p.x0 + x for x in FIXED],
                                              self.sim.scene.dx)
        self.rows.append((t, w.face_eta(P), p.target_eta(t) - p._r(t)[0] ** 2 * p.mean_level,
                          *(np.asarray(fixed) - self.sim.scene.still_water_level)))


def main(design="sloping", periods=4, dx=0.02):
    d = scene_mod.load(DESIGN_DIR / f"{design}.yaml").data
    d["dx"] = dx
    d["overtopping"]["return"] = "none"
    d["paddle"]["absorbing"] = False
    pad = d["paddle"]
    period = float(pad["period"])
    duration = periods * period
    d.update(duration=duration, output_interval=duration)
    scene = scene_mod.from_dict(d)
    sim = Simulation(scene, progress=False)
    rec = FaceRecord(sim)
    sim.run(rec)
    rows = np.array(rec.rows)
    t, eta, target, fixed = rows[:, 0], rows[:, 1], rows[:, 2], rows[:, 3:]

    g = abs(scene.gravity)
    depth, height = float(pad["depth"]), float(pad["height"])
    c0 = math.sqrt(g * depth)
    level = mass_transport_level(height, period, depth, g)  # −M/√(g d)
    k = 2.0 * math.pi / waves.fenton(height, period, depth, g).length
    back = 2.0 * (-float(pad["x"])) / c0
    print(f"{design}, dx = {dx} m, paddle not absorbing; the first reflection is back at "
          f"the face after 2 L / sqrt(g d) = {back:.2f} s ({back / period:.1f} periods)")
    for i in range(periods):
        s = (t >= i * period) & (t < (i + 1) * period - 1e-9)
        print(f"  period {i + 1}: the face's mean level {1000 * eta[s].mean():+.2f} mm, "
              f"the target's without the long wave {1000 * target[s].mean():+.2f} mm, the "
              f"difference {1000 * (eta[s] - target[s]).mean():+.2f} mm; at "
              + ", ".join(f"{x:.1f}" for x in FIXED) + " m from the paddle "
              + " ".join(f"{1000 * m:+.2f}" for m in fixed[s].mean(axis=0)) + " mm")
    print(f"  Fenton's mass transport M = {-level * c0:.5f} m^2/s: the long wave "
          f"-M/sqrt(g d) = {1000 * level:+.2f} mm; the set-down -kH^2/(8 sinh 2kd) = "
          f"{-1000 * k * height ** 2 / (8 * math.sinh(2 * k * depth)):+.2f} mm")
    late = (t >= 2 * period) & (t < periods * period - 1e-9)
    if late.any():
        print(f"  periods 3-{periods}: the difference at the face over -M/sqrt(g d), the "
              f"designs' paddle.mass_transport_gain: "
              f"{(eta[late] - target[late]).mean() / level:.3f}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "sloping",
         int(sys.argv[2]) if len(sys.argv) > 2 else 4,
         float(sys.argv[3]) if len(sys.argv) > 3 else 0.02)
