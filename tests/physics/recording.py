"""A writer for validation runs that keeps the gauge samples in memory."""

import numpy as np


class GaugeRecord:
    """Takes what `Simulation.run` sends a writer; keeps, per gauge sample, the time (s),
    the gauges' η (m), the overtopping volume (m²) and rate (m²/s), the volume returned
    to the flume (m²) and the flume's level from its water (m). Snapshots are dropped."""

    def __init__(self):
        self.rows = []
        self.returned = []  # volume returned to the flume, m²
        self.flume_level = []  # the flume's level from its water, m

    def snapshot(self, t, particles, status=None):
        pass

    def gauges(self, t, eta, probe_p, volume=0.0, rate=0.0, returned=0.0,
               flume_level=float("nan")):
        self.rows.append((t, *eta, volume, rate))
        self.returned.append(returned)
        self.flume_level.append(flume_level)

    @property
    def table(self):
        """Rows [t, η_0 … η_n−1, volume, rate] as one array."""
        return np.array(self.rows)

    @property
    def t(self):
        return self.table[:, 0]

    def eta(self, i=0):
        return self.table[:, 1 + i]

    @property
    def volume(self):
        return self.table[:, -2]

    @property
    def rate(self):
        return self.table[:, -1]
