"""Progress of a run: a bar on a terminal (tqdm), a log line every few seconds otherwise
(a Snakemake log), with the step, the pressure solve's iterations and the memory."""

import logging
import math
import sys
import time

log = logging.getLogger("isph")


def resident_memory_mb():
    """The resident memory of this process now (MB), NaN where psutil is missing."""
    try:
        import psutil
    except ImportError:
        return math.nan
    return psutil.Process().memory_info().rss / 2**20


class Progress:
    """A bar on a terminal (tqdm), a log line every ``every_s`` seconds otherwise."""

    def __init__(self, duration, enabled=True, every_s=5.0):
        self.duration = duration
        self.every_s = every_s
        self.enabled = enabled
        self.bar = None
        self.t_wall0 = time.perf_counter()
        self.last = self.t_wall0
        if enabled and sys.stderr.isatty():
            from tqdm import tqdm

            self.bar = tqdm(total=duration, unit="s sim", bar_format=(
                "{l_bar}{bar}| {n:.3f}/{total:.3f} s [{elapsed}<{remaining}{postfix}]"))
        self._shown = 0.0

    def update(self, t, dt, iterations, n_particles):
        if not self.enabled:
            return
        now = time.perf_counter()
        if self.bar is not None:
            self.bar.update(t - self._shown)
            self._shown = t
            self.bar.set_postfix_str(f"dt={dt:.2e} ppe={iterations} n={n_particles}",
                                     refresh=False)
        elif now - self.last >= self.every_s:
            self.last = now
            elapsed = now - self.t_wall0
            eta = elapsed * (self.duration - t) / max(t, 1e-12)
            log.info("t=%.3f/%.3f s  dt=%.2e s  ppe_iterations=%d  particles=%d  eta=%.0f s  "
                     "memory=%.0f MB", t, self.duration, dt, iterations, n_particles, eta,
                     resident_memory_mb())

    def close(self):
        if self.bar is not None:
            self.bar.close()
