"""The flume's still-water level with and without the return of overtopped water.

One design at dx = 0.02 m, run twice, `overtopping.return: none` and `recirculate`, in
the shortened flume of `tests/physics/test_designs.py` (paddle 2.6 m from the wall) or,
with ``full``, in the design's own flume (paddle at x = −5.12 m, as the presets run it);
prints, per wave period, the mean surface elevation at each gauge (mm; the waves' set-down
included), the return's books and, in the design's own flume, the water missing from it
(overtopped and not yet pumped back) as a mean level over the 5.12 m from the paddle to
the structure's wall (mm); the absorbing paddle's drift per period (its face's mean
position less its target motion and the return's offset, mm, and as a level over the
flume); the flume's mean level from its water (the drift's level less the missing
water's, exact: the run's books, without a gauge's noise); and at the level gauge the
issue's measure, the last three periods' mean level less that of periods 2–5, with its
95 % interval over the periods (and the same measure on the flume's mean level). In the
design's own flume it also prints the deficit that the onset of overtopping makes in a
flume whose paddle absorbs long waves while the return comes in at the paddle,
q / (2 √(g d)), q the mean overtopping rate from the first overtopping to the end
(docs/validation.md, "The level's two long waves").

    python -m tests.validation.flume_level [design] [duration_s] [short|full] [dx]
        [spring=PERIODS] [long_wave=MM] [mass_transport=GAIN] [lead=R] [return=MODE]
        [crest=Z]

(design: porous, vertical or sloping, default sloping; duration default 13 s; default
short; dx default 0.02 m, the design's own flume only; the design files' steps.)
Settings for comparison, none of them the designs': ``spring``, the time scale of the
spring that holds the absorbing paddle's mean position, in periods (the paddle's is 4);
``long_wave``, a mean level (mm) taken from the absorber's target on top of its own,
ramped in as the ramp squared; ``mass_transport``, the scene's
``paddle.mass_transport_gain`` in place of the design's (0: no mean level in the target;
`tests.validation.face_level` measures the long wave at the face); ``lead``, the return
pump's lead ratio r in place of `isph.recirculation.LEAD_RATIO` (below 0: no lead);
``return``, one of the two runs only (none or recirculate); ``crest``, the
structure's ``breakwater.crest_level`` (m; 0.3 m: nothing overtops).
"""

import copy
import sys

import numpy as np
from scipy import stats

from isph import scene as scene_mod
from isph.recirculation import CrossingLead
from isph.simulation import Simulation
from tests.physics.recording import GaugeRecord
from tests.physics.test_designs import DESIGN_DIR, shortened

BOOKS = ("particles_overtopped", "overtopping_volume_m2", "particles_landed",
         "particles_returned", "returned_volume_m2", "return_pipe_volume_m2")


class LevelRecord(GaugeRecord):
    """The gauges' record, and with each sample the absorbing paddle's drift (m): its
    face's position less its target motion and the return's offset, the forward creep
    by which the absorber answers a mean level below its target's."""

    def __init__(self, sim):
        super().__init__()
        self.sim = sim
        self.drift = []

    def gauges(self, t, *args, **kwargs):
        super().gauges(t, *args, **kwargs)
        self.drift.append(self.sim.paddle_drift)


# the issue's measure: the last three periods' level against that of periods 2–5
FIRST, LAST = slice(1, 5), slice(-3, None)


def level_change(means, first=FIRST, last=LAST):
    """(change, low, high): the mean of the last three periods' levels less that of
    periods 2–5 (the issue's measure, m) and its 95 % interval (Welch's t,
    `scipy.stats.ttest_ind`: each period's level a sample, the scatter from period to
    period its error)."""
    a, b = np.asarray(means[last], float), np.asarray(means[first], float)
    ci = stats.ttest_ind(a, b, equal_var=False).confidence_interval(0.95)
    return a.mean() - b.mean(), float(ci.low), float(ci.high)


def run(design, mode, duration, full=False, dx=0.02, spring=None, long_wave=0.0,
        lead=None, mass_transport=None, crest=None):
    if full:
        d = scene_mod.load(DESIGN_DIR / f"{design}.yaml").data
        d["dx"] = dx
    else:
        d = copy.deepcopy(shortened(design).data)
    d["overtopping"]["return"] = mode
    if mass_transport is not None:
        d["paddle"]["mass_transport_gain"] = mass_transport
    if crest is not None:
        d["breakwater"]["crest_level"] = crest
    d.update(duration=duration, output_interval=duration)
    scene = scene_mod.from_dict(d)
    sim = Simulation(scene, progress=False)
    paddle = sim.paddle
    if spring is not None:
        paddle.drift_time = spring * paddle.period
    if lead is not None and sim.returns is not None:  # lead < 0: none
        sim.returns.lead = CrossingLead(sim.returns.lead.crossing_time if lead >= 0 else 0.0,
                                        max(lead, 0.0))
    if long_wave:
        # this paddle's own target (its mean level included), and lowered: less long_wave
        target_eta = paddle.target_eta

        def lowered(t):
            return target_eta(t) - paddle._r(t)[0] ** 2 * long_wave

        paddle.target_eta = lowered
    rec = LevelRecord(sim)
    sim.run(rec)
    return scene, sim, rec


def main(design="sloping", duration=13.0, flume="short", dx=0.02, spring=None,
         long_wave=0.0, lead=None, modes=("none", "recirculate"), mass_transport=None,
         crest=None):
    for mode in modes:
        scene, sim, rec = run(design, mode, duration, full=flume == "full", dx=dx,
                              spring=spring, long_wave=long_wave, lead=lead,
                              mass_transport=mass_transport, crest=crest)
        meta = sim.metadata()
        period = float(scene.section("paddle")["period"])
        print(f"{design}, return: {mode}: " + ", ".join(f"{k} {meta[k]}" for k in BOOKS
                                                       if k in meta))
        starts = np.arange(period, duration - period + 1e-9, period)

        def per_period(values):
            values = np.asarray(values, float)
            return np.array([np.nanmean(values[(rec.t >= s) & (rec.t < s + period - 1e-9)])
                             for s in starts])

        level = None
        for i, g in enumerate(scene.section("gauges")):
            means = per_period(rec.eta(i))
            if g.get("group") == "level":
                level = means
            print(f"  {g['name']:>8}: mean level per period " +
                  " ".join(f"{1000 * m:+.1f}" for m in means) + " mm")
        if level is not None and len(starts) >= 8:
            change, low, high = level_change(level)
            print(f"  level gauge, the last three periods against periods 2-5: "
                  f"{1000 * change:+.1f} mm [{1000 * low:+.1f}, {1000 * high:+.1f}] (95 %)")
        drift = per_period(rec.drift)
        print("  paddle's drift per period " + " ".join(f"{1000 * m:+.0f}" for m in drift)
              + " mm")
        # the water missing from the flume: overtopped and not yet pumped back (in flight
        # behind the line or in the return pipe), and the level the paddle's drift makes
        # up, each as a mean level over the flume's length
        length = float(-scene.section("paddle")["x"]) if flume == "full" else None
        if length:
            missing = per_period((rec.volume - np.asarray(rec.returned)) / length)
            print(f"  missing from the flume, over its {length:.2f} m, per period " +
                  " ".join(f"{1000 * m:.2f}" for m in missing) + " mm")
            depth = float(scene.section("paddle")["depth"])
            raised = drift * depth / length
            print("  the paddle's drift as a level over the flume, per period " +
                  " ".join(f"{1000 * m:+.2f}" for m in raised) + " mm")
            # the flume's own mean level, from its water: what the drift adds less what
            # is missing; the run's books, exact, with no gauge's noise in them
            flume_level = raised - missing
            print("  the flume's mean level from its water, per period " +
                  " ".join(f"{1000 * m:+.2f}" for m in flume_level) + " mm")
            if len(starts) >= 8:
                change = flume_level[LAST].mean() - flume_level[FIRST].mean()
                print(f"  the flume's mean level, the last three periods against periods "
                      f"2-5: {1000 * change:+.2f} mm")
            recorded = per_period(rec.flume_level)
            print(f"  the run's own record of it (gauges.nc flume_level, over the "
                  f"still-water surface's {sim.still_water_length:.2f} m), per period "
                  + " ".join(f"{1000 * m:+.2f}" for m in recorded) + " mm")
            first = np.flatnonzero(rec.volume > 0)
            if first.size and rec.t[-1] > rec.t[first[0]]:
                rate = rec.volume[-1] / (rec.t[-1] - rec.t[first[0]])
                print(f"  overtopping from {rec.t[first[0]]:.2f} s at a mean {rate:.5f} "
                      f"m^2/s: the onset's deficit q/(2 sqrt(g d)) "
                      f"{1000 * rate / (2 * np.sqrt(abs(scene.gravity) * depth)):.2f} mm")


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if "=" not in a]
    settings = dict(a.split("=", 1) for a in sys.argv[1:] if "=" in a)
    known = ("spring", "long_wave", "lead", "mass_transport", "return", "crest")
    unknown = set(settings) - set(known)
    if unknown:
        sys.exit(f"flume_level: unknown setting {sorted(unknown)[0]}; "
                 + ", ".join(f"{k}=" for k in known))
    main(args[0] if len(args) > 0 else "sloping",
         float(args[1]) if len(args) > 1 else 13.0,
         args[2] if len(args) > 2 else "short",
         float(args[3]) if len(args) > 3 else 0.02,
         spring=float(settings["spring"]) if "spring" in settings else None,
         long_wave=float(settings.get("long_wave", 0.0)) / 1000.0,
         lead=float(settings["lead"]) if "lead" in settings else None,
         modes=(settings["return"],) if "return" in settings else ("none", "recirculate"),
         mass_transport=(float(settings["mass_transport"]) if "mass_transport" in settings
                         else None),
         crest=float(settings["crest"]) if "crest" in settings else None)
