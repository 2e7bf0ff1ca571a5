"""The return of overtopped water to the flume (`overtopping.return: recirculate`).

Water that has overtopped and landed behind the structure leaves the computation (it no
longer takes part in the flow). Without a return the flume loses it and its still-water
level falls: by 13 s of the paper's case, 6–12 mm of the 20-mm freeboard, more for the
design that overtops more. A laboratory keeps its level with a return pump; here the
landed water goes into a return pipe and is pumped back through the paddle face, where it
disturbs the wave least: as a slow inflow, the paddle's mean position moving forward by
U_r = q_r / h (m/s), q_r its schedule below run ahead by the flume's crossing (further
below). The schedule is

    q_s(t) = 2 M_τ(t) − M_2τ(t),
    M_w(t) = Σ_i V_i / w  over the batches i with t_i < t < t_i + w,

on top of its wave motion, h the depth of water at the face (m), each batch V_i (m², per
metre of width) landed at t_i, and τ one wave period: M_w is the moving average of the
landings over the last w seconds. q_s is the landing rate of the present, extrapolated
along a straight line through the means over the last period and the last two, centred
τ/2 and τ ago. Its response to one batch puts back 1.5 V_i, spread evenly over the first
period after it landed and −0.5 V_i over the second: the schedule runs ahead of the
landings and then gives the lead back, and each batch is back by it in full 2τ after it
landed.

Overtopping comes in one pulse a wave, so the schedule's flow is steady when the waves are
(V/τ, `RESPONSE`'s two windows both average a whole number of periods), with no part at
the wave's frequency or its harmonics that would beat with the generated wave, and it
has no mean delay: under a steady overtopping it holds nothing on average (between
+V/2 and −V/2 over a period; below zero it is ahead, the water it has put back not yet
landed, as a laboratory's pump draws on the sump behind the structure). The pumps with a
response of one sign that pass nothing at those frequencies hold at least half a
period's landings, a mean delay of τ/2: the one-period moving average, the return from
2026-12-22 to 2026-12-25, held 1.4–1.8 mm of the sloping design's flume level at
dx = 0.02 m (docs/validation.md). A pipe emptying as e^{−t/τ}, the return before that,
held a whole period's and passed 16 % of each wave's pulse on at the wave frequency.
Between the harmonics the lead costs a gain: a landing rate that varies slowly, from
wave to wave or over a wave group, is passed on up to 1.49 times (at 0.34/τ; 1.27 at
half the wave frequency, 0.43 and less above it), where the moving average passed it at
most once. A steady overtopping discharge q needs a mean flow q/h along the flume
towards the structure whichever way the water is given back; this is that flow.

On top of that schedule the pump runs ahead by the flume's long-wave crossing time
τ_c = L/√(g d) (`CrossingLead`; L the still-water surface's length, 3.0–3.1 s in the
designs' flume): a steady return q that starts at t₀ comes back as q(1 + b(−r)^k) in the
k-th crossing after t₀, b = 1/(2 − r), r = `LEAD_RATIO` = 0.75. The reason is the
absorbing paddle: for long waves it is the open end of a flume that goes on behind it,
and of the pump's inflow at its face it passes on about half and lets the rest out
behind, until the structure's draw-down has crossed the flume and it takes that in. A
pump that follows the landings therefore leaves the flume about q/(2√(g d)) low for one
crossing (3 mm for the sloping design); with the lead the water stays within
(1 − r)/(2 − r) of that, ±0.6 mm, and settles by r a crossing (docs/validation.md, "The
pump run ahead by the flume's crossing"). The lead of a batch sums to nothing, so every
batch still comes back in full, to within r^k of it k crossings after its schedule ends.
Under a steady overtopping q the lead settles at b q τ_c / (1 + r), 0.46 q τ_c: the pump
stands that far ahead of the landings (about one wave's landing; 0.017 m³/m for the
sloping design at dx = 0.01 m, the paddle 6 cm forward while the column waits for it),
and up to b q τ_c in the first crossing (11 cm there).

Each time the forward offset reaches a spacing dx, a column of fluid particles is put in
the spacing in front of the paddle, where the paddle's front layer stood, up to the level
of the water beside it, and the paddle steps back by dx: the column takes the place the
paddle's forward motion made, so the level is unchanged by it and the paddle's mean
position stays within about a spacing of its own while landed particles are waiting.
The column's particles are landed ones (their ids, first landed first), so the particle
ids of a run stay those it started with; while the pump is ahead of the landings the
column waits for them, and the paddle stands forward by what it has pumped ahead. Where
a column went in from the lead and the pump then gives the lead back (a small landing
after a large one), the paddle stands behind its own position by what it gives back,
until the pump catches up; the scene's check of the paddle's travel does not count this.

The books: landed volume = returned volume + volume in the pipe, at every step (m², per
metre of crest); the returned volume is what the paddle's motion has displaced, q_r
integrated exactly over each step (the schedule's part exactly, the lead's by its
history at the steps' ends, linear in between).
"""

import bisect
import math

import numpy as np


# The pump's flow as moving averages of the landings: (weight, width in time scales τ),
# each batch spread evenly over a window's width. Twice the mean over the last period
# less the mean over the last two: the landing rate extrapolated to the present.
RESPONSE = ((2.0, 1.0), (-1.0, 2.0))


# The lead's ratio r: each crossing of the flume gives back r of the last one's lead.
LEAD_RATIO = 0.75


class CrossingLead:
    """The pump run ahead of its schedule by the flume's long-wave crossing time
    τ_c = L/√(g d) (s): on top of the schedule's cumulative volume P(t) (m²) it pumps

        E(t) = b [P(t) − P(t − τ_c)] − r E(t − τ_c),   b = 1/(2 − r),

    so that a steady return q that starts at t₀ comes back as q(1 + b(−r)^k) in the
    k-th crossing after t₀: ahead by b q in the first, then giving back r of each
    crossing's lead in the next. E of one batch sums to nothing (b(1 − 1)/(1 + r)), so
    every batch still comes back in full, its lead gone by r^k. Why: the absorbing
    paddle passes on about half of the pump's flow at its face and lets the rest out
    behind until the structure's draw-down has crossed the flume, so a pump that
    follows the landings leaves the flume about q/(2√(g d)) low for a crossing; the lead
    keeps it within (1 − r)/(2 − r) of that (docs/validation.md, "The level's two long
    waves"). ``crossing_time`` ≤ 0: no lead.

    The history of (t, P, E) over the last crossing is kept at each step's end, P and E
    at t − τ_c linearly interpolated between the steps that hold it, and before the
    first entry the first entry's values (nothing pumped before the pump's start)."""

    def __init__(self, crossing_time, ratio=LEAD_RATIO):
        self.crossing_time = float(crossing_time)
        self.ratio = float(ratio)
        self.gain = 1.0 / (2.0 - self.ratio)
        self.t, self.base, self.extra = [0.0], [0.0], [0.0]

    @property
    def volume(self):
        """E now: what the pump has put back ahead of its schedule (m²)."""
        return self.extra[-1]

    def _at(self, t):
        """(P, E) at time t (s), from the history."""
        ts = self.t
        if t <= ts[0]:
            return self.base[0], self.extra[0]
        i = bisect.bisect_right(ts, t) - 1
        if i >= len(ts) - 1:
            return self.base[-1], self.extra[-1]
        w = (t - ts[i]) / (ts[i + 1] - ts[i])
        return (self.base[i] + w * (self.base[i + 1] - self.base[i]),
                self.extra[i] + w * (self.extra[i + 1] - self.extra[i]))

    def step(self, t1, base_volume, p1):
        """The step ending at t1 (s) pumps ``base_volume`` (m²) by the schedule, P(t1) =
        ``p1`` (m²) in all: the volume (m²) to pump over it with the lead."""
        if not self.crossing_time > 0.0:
            return base_volume
        p_then, e_then = self._at(t1 - self.crossing_time)
        e1 = self.gain * (p1 - p_then) - self.ratio * e_then
        volume = base_volume + (e1 - self.extra[-1])
        self.t.append(t1)
        self.base.append(p1)
        self.extra.append(e1)
        # keep the last entry at or before t1 − τ_c and everything after it
        old = bisect.bisect_right(self.t, t1 - self.crossing_time) - 1
        if old > 256:
            del self.t[:old], self.base[:old], self.extra[:old]
        return volume

    def wait(self, dt):
        """The pump waits dt (s): its history waits with it."""
        self.t = [t + dt for t in self.t]

    def state(self):
        return {"return_lead_t": np.array(self.t, dtype=np.float64),
                "return_lead_base": np.array(self.base, dtype=np.float64),
                "return_lead_extra": np.array(self.extra, dtype=np.float64)}

    def restore(self, st, t, scheduled):
        """From a checkpoint; one of a pump without the lead: none, from its clock t (s)
        and what its schedule has returned (m²)."""
        if "return_lead_t" in st:
            self.t = [float(v) for v in st["return_lead_t"]]
            self.base = [float(v) for v in st["return_lead_base"]]
            self.extra = [float(v) for v in st["return_lead_extra"]]
        else:
            self.t, self.base, self.extra = [float(t)], [float(scheduled)], [0.0]


class ReturnFlow:
    """The return pipe: what has landed, what has been pumped back (m²), and the landed
    particles' ids waiting to re-enter at the paddle. ``particle_volume``: m² per
    particle; ``time_scale`` τ (s); ``crossing_time`` τ_c (s) of the flume's
    `CrossingLead` (0: none)."""

    def __init__(self, particle_volume, time_scale, crossing_time=0.0):
        self.particle_volume = float(particle_volume)
        self.time_scale = float(time_scale)
        self.lead = CrossingLead(crossing_time)
        self.scheduled_volume = 0.0  # m², what the schedule alone has pumped back
        self.returned_volume = 0.0
        self.queue = []       # ids of landed particles not yet put back, first landed first
        self.n_landed = 0
        self.n_inserted = 0
        self.t = 0.0          # the pump's clock (s): the end of the last step pumped
        # the batches still being pumped back: landing time (s), volume (m²)
        self.batch_t = []
        self.batch_volume = []
        # per window of RESPONSE: the first batch still within it, and the sum of the
        # batches from there on (m²)
        self.start = [0] * len(RESPONSE)
        self.waiting = [0.0] * len(RESPONSE)

    @property
    def landed_volume(self):
        """Volume that has landed behind the structure, m²."""
        return self.n_landed * self.particle_volume

    @property
    def pipe_volume(self):
        """Volume landed and not yet pumped back, m² (below zero while the pump is ahead
        of the landings)."""
        return self.landed_volume - self.returned_volume

    def land(self, ids):
        """Particles (ids) that have landed behind the structure go into the pipe."""
        ids = [int(i) for i in ids]
        if not ids:
            return
        self.queue.extend(ids)
        self.n_landed += len(ids)
        volume = len(ids) * self.particle_volume
        self.batch_t.append(self.t)
        self.batch_volume.append(volume)
        self.waiting = [w + volume for w in self.waiting]

    def pump(self, dt, depth):
        """The paddle's inflow velocity (m/s, below zero while the pump gives back its
        lead) over the next step of dt (s) for a depth of water ``depth`` (m) at its
        face: the schedule's volume over the step with the `CrossingLead`'s on top. With
        no water at the face the pump waits: the batches' schedules and the lead's
        history move on by dt.

        Every batch landed before the step (t_i ≤ t), so the moving average over a window
        of width w returns (Σ_i V_i · dt − Σ_{t_i + w < t + dt} V_i (t + dt − t_i − w)) / w
        over the step: the sum over the batches still within the window, kept as batches
        land and leave it, less the part of the step after each batch leaves it (O(1) a
        step); the step's volume is the windows' weighted sum."""
        if not depth > 0.0:
            self.batch_t = [t + dt for t in self.batch_t]
            self.lead.wait(dt)
            self.t += dt
            return 0.0
        if not self.batch_t:
            self.t += dt
            volume = self.lead.step(self.t, 0.0, self.scheduled_volume)
            self.returned_volume += volume
            return volume / (dt * depth)
        t1, n = self.t + dt, len(self.batch_t)
        volume = 0.0
        for k, (weight, width) in enumerate(RESPONSE):
            span = width * self.time_scale
            i, over = self.start[k], 0.0
            while i < n and self.batch_t[i] + span < t1:
                over += self.batch_volume[i] * (t1 - self.batch_t[i] - span)
                i += 1
            volume += weight * (self.waiting[k] * dt - over) / span
            if i > self.start[k]:
                self.waiting[k] = (self.waiting[k] - math.fsum(
                    self.batch_volume[self.start[k]:i])) if i < n else 0.0
                self.start[k] = i
        self.t = t1
        gone = min(self.start)
        if gone:
            del self.batch_t[:gone]
            del self.batch_volume[:gone]
            self.start = [s - gone for s in self.start]
        if not self.batch_t:  # the schedule's last batch out leaves nothing, not a round-off
            volume = self.landed_volume - self.scheduled_volume
        self.scheduled_volume += volume
        volume = self.lead.step(t1, volume, self.scheduled_volume)
        self.returned_volume += volume
        return volume / (dt * depth)

    def take_ids(self, n):
        """The ids of the next ``n`` landed particles to put back, or None if fewer are
        waiting."""
        if len(self.queue) < n:
            return None
        ids, self.queue = self.queue[:n], self.queue[n:]
        self.n_inserted += n
        return np.array(ids, dtype=np.int64)

    def state(self):
        return {"return_landed": self.n_landed, "return_inserted": self.n_inserted,
                "return_volume": self.returned_volume,
                "return_queue": np.array(self.queue, dtype=np.int64),
                "return_t": self.t,
                "return_batch_t": np.array(self.batch_t, dtype=np.float64),
                "return_batch_volume": np.array(self.batch_volume, dtype=np.float64),
                "return_start": np.array(self.start, dtype=np.int64),
                "return_waiting": np.array(self.waiting, dtype=np.float64),
                "return_scheduled": self.scheduled_volume,
                **self.lead.state()}

    def restore(self, st):
        self.n_landed = int(st["return_landed"])
        self.n_inserted = int(st["return_inserted"])
        self.returned_volume = float(st["return_volume"])
        self.queue = [int(i) for i in st["return_queue"]]
        if "return_start" in st:
            self.t = float(st["return_t"])
            self.batch_t = [float(t) for t in st["return_batch_t"]]
            self.batch_volume = [float(v) for v in st["return_batch_volume"]]
            # the running sums as they were, not summed again: a resumed run keeps its bits
            self.start = [int(s) for s in st["return_start"]]
            self.waiting = [float(w) for w in st["return_waiting"]]
        else:  # a checkpoint of an earlier pump: what it held is one batch from now
            self.t = float(st.get("return_t", 0.0))
            held = self.pipe_volume
            self.batch_t, self.batch_volume = ([self.t], [held]) if held > 0.0 else ([], [])
            self.start = [0] * len(RESPONSE)
            self.waiting = [math.fsum(self.batch_volume)] * len(RESPONSE)
        self.scheduled_volume = float(st.get("return_scheduled", self.returned_volume))
        self.lead.restore(st, self.t, self.scheduled_volume)
