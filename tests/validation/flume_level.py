"""The flume's still-water level with and without the return of overtopped water.

One design at dx = 0.02 m, run twice, `overtopping.return: none` and `recirculate`, in
the shortened flume of `tests/physics/test_designs.py` (paddle 2.6 m from the wall) or,
with ``full``, in the design's own flume (paddle at x = −5.12 m, as the presets run it);
prints, per wave period, the mean surface elevation at each gauge (mm; the waves' set-down
included), the return's books and, in the design's own flume, the water missing from it
(overtopped and not yet pumped back) as a mean level over the 5.12 m from the paddle to
the structure's wall (mm).

    python -m tests.validation.flume_level [design] [duration_s] [short|full] [dx]

(design: porous, vertical or sloping, default sloping; duration default 13 s; default
short; dx default 0.02 m, the design's own flume only; the design files' steps.)
"""

import copy
import sys

import numpy as np

from isph import scene as scene_mod
from isph.simulation import Simulation
from tests.physics.recording import GaugeRecord
from tests.physics.test_designs import DESIGN_DIR, shortened

BOOKS = ("particles_overtopped", "overtopping_volume_m2", "particles_landed",
         "particles_returned", "returned_volume_m2", "return_pipe_volume_m2")


def run(design, mode, duration, full=False, dx=0.02):
    if full:
        d = scene_mod.load(DESIGN_DIR / f"{design}.yaml").data
        d["dx"] = dx
    else:
        d = copy.deepcopy(shortened(design).data)
    d["overtopping"]["return"] = mode
    d.update(duration=duration, output_interval=duration)
    scene = scene_mod.from_dict(d)
    sim = Simulation(scene, progress=False)
    rec = GaugeRecord()
    sim.run(rec)
    return scene, sim, rec


def main(design="sloping", duration=13.0, flume="short", dx=0.02):
    for mode in ("none", "recirculate"):
        scene, sim, rec = run(design, mode, duration, full=flume == "full", dx=dx)
        meta = sim.metadata()
        period = float(scene.section("paddle")["period"])
        print(f"{design}, return: {mode}: " + ", ".join(f"{k} {meta[k]}" for k in BOOKS
                                                       if k in meta))
        starts = np.arange(period, duration - period + 1e-9, period)
        for i, g in enumerate(scene.section("gauges")):
            eta = rec.eta(i)
            means = [np.nanmean(eta[(rec.t >= s) & (rec.t < s + period - 1e-9)]) for s in starts]
            print(f"  {g['name']:>8}: mean level per period " +
                  " ".join(f"{1000 * m:+.1f}" for m in means) + " mm")
        # the water missing from the flume: overtopped and not yet pumped back (in flight
        # behind the line or in the return pipe), as a mean level over the flume's length
        length = float(-scene.section("paddle")["x"]) if flume == "full" else None
        if length:
            missing = (rec.volume - np.asarray(rec.returned)) / length
            means = [missing[(rec.t >= s) & (rec.t < s + period - 1e-9)].mean()
                     for s in starts]
            print(f"  missing from the flume, over its {length:.2f} m, per period " +
                  " ".join(f"{1000 * m:.2f}" for m in means) + " mm")
        print(f"  paddle mean offset at the end {sim.paddle.offset:+.4f} m, face x "
              f"{sim.paddle.x:+.4f} m")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "sloping",
         float(sys.argv[2]) if len(sys.argv) > 2 else 13.0,
         sys.argv[3] if len(sys.argv) > 3 else "short",
         float(sys.argv[4]) if len(sys.argv) > 4 else 0.02)
