"""The return of overtopped water to the flume (`overtopping.return: recirculate`).

Water that has overtopped and landed behind the structure leaves the computation (it no
longer takes part in the flow). Without a return the flume loses it and its still-water
level falls: by 13 s of the paper's case, 6–12 mm of the 20-mm freeboard, more for the
design that overtops more. A laboratory keeps its level with a return pump; here the
landed water goes into a return pipe and is pumped back through the paddle face, where it
disturbs the wave least: as a slow inflow, the paddle's mean position moving forward by

    U_r = q_r / h,   q_r = V_pipe / τ   (m/s; m²/s),

on top of its wave motion, h the depth of water at the face (m) and V_pipe the volume in
the pipe (m², per metre of width), which empties with the time scale τ of one wave
period: the pump follows the per-wave pulses of overtopping smoothly. (A steady
overtopping discharge q needs a mean flow q/h along the flume towards the structure
whichever way the water is given back; this is that flow.)

Each time the forward offset reaches a spacing dx, a column of fluid particles is put in
the spacing in front of the paddle, where the paddle's front layer stood, up to the level
of the water beside it, and the paddle steps back by dx: the column takes the place the
paddle's forward motion made, so the level is unchanged by it and the paddle's mean
position stays within about a spacing of its own. The column's particles are landed ones
(their ids, first landed first), so the particle ids of a run stay those it started with.

The books: landed volume = returned volume + volume in the pipe, at every step (m², per
metre of crest); the returned volume is what the paddle's forward motion has displaced,
q_r integrated exactly over each step.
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
        self.queue.extend(ids)
        self.n_landed += len(ids)

    def pump(self, dt, depth):
        """The paddle's inflow velocity (m/s) over the next step of dt (s) for a depth of
        water ``depth`` (m) at its face: the pipe empties by V (1 − e^{−dt/τ}) over the
        step, and that volume is what the paddle's forward motion displaces."""
        if self.pipe_volume <= 0.0 or not depth > 0.0:
            return 0.0
        volume = self.pipe_volume * -math.expm1(-dt / self.time_scale)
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
                "return_queue": np.array(self.queue, dtype=np.int64)}

    def restore(self, st):
        self.n_landed = int(st["return_landed"])
        self.n_inserted = int(st["return_inserted"])
        self.returned_volume = float(st["return_volume"])
        self.queue = [int(i) for i in st["return_queue"]]
