"""Overtopping: the water that crosses a control line landward (SPEC §4, `overtopping`).

The control line is the vertical x = x_line above z = z_min (for a caisson: through its
rear crest edge, above the crest). A fluid particle is counted once, the first time it
crosses the line landward above z_min − ``margin`` (the height at the crossing is
interpolated along its step); one that crosses back and over again is not counted a second
time. Each counted particle adds its volume per metre of crest, m/ρ0 (m²), to the
cumulative volume. The solver sets ``margin`` to half a spacing: a particle's volume
reaches dx/2 below its centre, and water flowing over a crest has its lowest centres dx/2
above it, sometimes a little less where it leaves the edge.

Counted particles that have landed behind the structure (landward of the line and a full
``2·margin`` below z_min) leave the computation: `landed` says which. Where the scene
returns that water to the flume (`isph.recirculation`), a landed particle re-enters at
the paddle and may overtop again: `release` clears its flag, and it is then counted
again, so ``n_counted`` is the count of crossings, not of flagged ids.
"""

import numpy as np


class OvertoppingCounter:
    """Cumulative overtopping volume per metre of crest (m²) across x = x_line, z > z_min."""

    def __init__(self, x_line, z_min, particle_volume, n_total, margin=0.0):
        self.x_line = float(x_line)
        self.z_min = float(z_min)
        self.margin = float(margin)  # m
        self.particle_volume = float(particle_volume)  # m² per particle (2-D)
        self.counted = np.zeros(n_total, bool)  # by particle id, since it last entered
        self.n_counted = 0                      # crossings counted, cumulative

    @property
    def volume(self):
        """Cumulative overtopping volume per metre of crest (m²)."""
        return self.n_counted * self.particle_volume

    def update(self, ids, x_old, z_old, x_new, z_new):
        """Count the particles (ids) whose step from (x_old, z_old) to (x_new, z_new)
        crosses the line landward above z_min. Returns the volume added (m²)."""
        crossing = (x_old < self.x_line) & (x_new >= self.x_line) & ~self.counted[ids]
        if not np.any(crossing):
            return 0.0
        xo, zo, xn, zn = x_old[crossing], z_old[crossing], x_new[crossing], z_new[crossing]
        s = (self.x_line - xo) / (xn - xo)
        z_cross = zo + s * (zn - zo)
        over = z_cross > self.z_min - self.margin
        new_ids = ids[crossing][over]
        self.counted[new_ids] = True
        self.n_counted += new_ids.size
        return new_ids.size * self.particle_volume

    def landed(self, ids, x, z):
        """True for counted particles now landward of the line and below
        z_min − 2·margin."""
        return self.counted[ids] & (x > self.x_line) & (z < self.z_min - 2.0 * self.margin)

    def release(self, ids):
        """Particles (ids) put back into the flume: they may be counted again."""
        self.counted[ids] = False

    def state(self):
        return {"overtopping_counted": self.counted.copy(), "overtopping_n": self.n_counted}

    def restore(self, st):
        self.counted = np.array(st["overtopping_counted"], dtype=bool)
        self.n_counted = int(st["overtopping_n"])
