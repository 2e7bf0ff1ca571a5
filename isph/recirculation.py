"""The return of overtopped water to the flume (`overtopping.return: recirculate`).

Water that has overtopped and landed behind the structure leaves the computation (it no
longer takes part in the flow). Without a return the flume loses it and its still-water
level falls: by 13 s of the paper's case, 6–12 mm of the 20-mm freeboard, more for the
design that overtops more. A laboratory keeps its level with a return pump; here the
landed water goes into a return pipe and is pumped back through the paddle face, where it
disturbs the wave least: as a slow inflow, the paddle's mean position moving forward by

    U_r = q_r / h   (m/s),   q_r(t) = Σ_i V_i / τ  over the batches i with t_i < t < t_i + τ,

on top of its wave motion, h the depth of water at the face (m): each batch V_i (m², per
metre of width) that landed at t_i is pumped back at the constant rate V_i/τ over the
time scale τ of one wave period (a moving average of the landings over the last period).
Overtopping comes in one pulse a wave, so this pump's flow is steady when the waves are,
and it has no part at the wave's frequency or its harmonics that would beat with the
generated wave; it holds on average half a period's landings (a mean delay of τ/2).
(A pipe emptying as e^{−t/τ} with the same τ, the return before 2026-12-22, held twice as
much, a whole period's, and passed 16 % of each wave's pulse on at the wave frequency.)
A steady overtopping discharge q needs a mean flow q/h along the flume towards the
structure whichever way the water is given back; this is that flow.

Each time the forward offset reaches a spacing dx, a column of fluid particles is put in
the spacing in front of the paddle, where the paddle's front layer stood, up to the level
of the water beside it, and the paddle steps back by dx: the column takes the place the
paddle's forward motion made, so the level is unchanged by it and the paddle's mean
position stays within about a spacing of its own. The column's particles are landed ones
(their ids, first landed first), so the particle ids of a run stay those it started with.

The books: landed volume = returned volume + volume in the pipe, at every step (m², per
metre of crest); the returned volume is what the paddle's forward motion has displaced,
q_r integrated exactly over each step, and each batch is back in full τ after it landed.
"""

import math

import numpy as np


class ReturnFlow:
    """The return pipe: what has landed, what has been pumped back (m²), and the landed
    particles' ids waiting to re-enter at the paddle. ``particle_volume``: m² per
    particle; ``time_scale`` τ (s)."""

    def __init__(self, particle_volume, time_scale):
        self.particle_volume = float(particle_volume)
        self.time_scale = float(time_scale)
        self.returned_volume = 0.0
        self.queue = []       # ids of landed particles not yet put back, first landed first
        self.n_landed = 0
        self.n_inserted = 0
        self.t = 0.0          # the pump's clock (s): the end of the last step pumped
        # the batches still being pumped back: landing time (s), volume (m²)
        self.batch_t = []
        self.batch_volume = []
        self.waiting = 0.0    # their sum (m²)

    @property
    def landed_volume(self):
        """Volume that has landed behind the structure, m²."""
        return self.n_landed * self.particle_volume

    @property
    def pipe_volume(self):
        """Volume landed and not yet pumped back, m²."""
        return self.landed_volume - self.returned_volume

    def land(self, ids):
        """Particles (ids) that have landed behind the structure go into the pipe."""
        ids = [int(i) for i in ids]
        if not ids:
            return
        self.queue.extend(ids)
        self.n_landed += len(ids)
        self.batch_t.append(self.t)
        self.batch_volume.append(len(ids) * self.particle_volume)
        self.waiting += len(ids) * self.particle_volume

    def pump(self, dt, depth):
        """The paddle's inflow velocity (m/s) over the next step of dt (s) for a depth of
        water ``depth`` (m) at its face: each batch in the pipe gives up its volume over
        the step at the rate V_i/τ, for as much of the step as lies within τ of its
        landing, and that volume is what the paddle's forward motion displaces. With no
        water at the face the pump waits: the batches' schedules move on by dt.

        Every batch waiting landed before the step (t_i ≤ t), so the step returns
        (Σ_i V_i · dt − Σ_{t_i + τ < t + dt} V_i (t + dt − t_i − τ)) / τ: the sum of what is
        waiting, kept as batches land and leave, less the part of the step after each
        finishing batch is back, the batches in landing order (O(1) a step)."""
        if not self.batch_t:
            self.t += dt
            return 0.0
        if not depth > 0.0:
            self.batch_t = [t + dt for t in self.batch_t]
            self.t += dt
            return 0.0
        tau, t1 = self.time_scale, self.t + dt
        over = 0.0
        n_done = 0
        for tb, vb in zip(self.batch_t, self.batch_volume):
            if tb + tau >= t1:
                break
            over += vb * (t1 - tb - tau)
            n_done += 1
        volume = (self.waiting * dt - over) / tau
        self.t = t1
        if n_done:
            self.waiting -= math.fsum(self.batch_volume[:n_done])
            del self.batch_t[:n_done]
            del self.batch_volume[:n_done]
        if not self.batch_t:  # the last batch out leaves nothing behind, not a round-off
            volume = self.pipe_volume
            self.waiting = 0.0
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
                "return_waiting": self.waiting}

    def restore(self, st):
        self.n_landed = int(st["return_landed"])
        self.n_inserted = int(st["return_inserted"])
        self.returned_volume = float(st["return_volume"])
        self.queue = [int(i) for i in st["return_queue"]]
        if "return_t" in st:
            self.t = float(st["return_t"])
            self.batch_t = [float(t) for t in st["return_batch_t"]]
            self.batch_volume = [float(v) for v in st["return_batch_volume"]]
            # the running sum as it was, not summed again: a resumed run keeps its bits
            self.waiting = float(st["return_waiting"])
        else:  # a checkpoint of the exponential pipe: what it held is pumped from now
            self.t = 0.0
            held = self.pipe_volume
            self.batch_t, self.batch_volume = ([0.0], [held]) if held > 0.0 else ([], [])
            self.waiting = math.fsum(self.batch_volume)
