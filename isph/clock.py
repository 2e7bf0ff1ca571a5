"""The run's clock and its schedules: simulated time, step statistics and the next times
at which snapshots, gauge samples and checkpoints are due.

One dataclass, so that what a checkpoint keeps and what a restart restores come from the
one list of its fields.
"""

import math
from dataclasses import dataclass, fields


def next_multiple(t, every):
    """The first multiple of ``every`` (s) after t (s)."""
    return (math.floor(t / every + 1e-6) + 1) * every


@dataclass
class Clock:
    """Simulated time (s), the steps taken and the schedules.

    ``dt_sum``: the sum of the steps (s), for their mean; ``dt_min``: the smallest stable
    step met (s); ``wall_time_s``: wall-clock seconds of stepping, over restarts;
    ``next_out``/``next_gauge``/``next_checkpoint``: the simulated times (s) at which the
    next snapshot, gauge sample and checkpoint are due; ``last_out``: the time of the last
    snapshot (−1 before the first)."""

    t: float = 0.0
    n_steps: int = 0
    dt_sum: float = 0.0
    dt_min: float = math.inf
    wall_time_s: float = 0.0
    next_out: float = 0.0
    next_gauge: float = 0.0
    last_out: float = -1.0
    next_checkpoint: float = 0.0

    def tick(self, dt, stable_dt, t_end=None):
        """Count one step of dt (s); the time becomes ``t_end`` when given (a step that
        lands exactly on a schedule), else t + dt. ``stable_dt``: the stable step (s) the
        step was cut from."""
        self.t = t_end if t_end is not None else self.t + dt
        self.n_steps += 1
        self.dt_sum += dt
        self.dt_min = min(self.dt_min, stable_dt)

    @property
    def dt_mean(self):
        """Mean step (s), 0 before the first."""
        return self.dt_sum / max(self.n_steps, 1)

    def state(self):
        """The fields as a dict of scalars (checkpoint keys = field names)."""
        return {f.name: getattr(self, f.name) for f in fields(self)}

    def restore(self, st):
        """Set every field from a `state` dict."""
        for f in fields(self):
            setattr(self, f.name, int(st[f.name]) if f.type is int else float(st[f.name]))
