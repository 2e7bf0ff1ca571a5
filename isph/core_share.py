"""Runs on one machine share its cores: a run takes the cores that the runs beside it
leave idle, and gives them back when more runs start.

Each run that shares holds a seat in a common folder, a file named after the host and its
process id, for as long as it runs. Every ``every_s`` seconds of wall time the run counts
the seats of live processes on its host and sets numba's thread count to its share of
``cores``: ``max(1, cores // seats)``. Three designs on two cores run two side by side at
one thread each, and the last one takes both cores once the others have finished.

Each kernel gives the same bits on any number of threads (the pressure solve adds its
partial sums in a fixed order, `isph.pressure_poisson`), so a run's result does not depend
on when its thread count changed. The thread count can only go up to the pool numba was
started with (``NUMBA_NUM_THREADS``).
"""

import logging
import os
import socket
from pathlib import Path

log = logging.getLogger("isph")


def _alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # someone else's process: alive
        return True
    return True


class CoreShare:
    """A seat in ``folder`` for this process; `update` sets its thread count (a callback
    for `Simulation.run`'s ``every``). ``cores``: the cores the runs share, at most and by
    default numba's pool. Use as a context manager: the seat is left on exit."""

    def __init__(self, folder, cores=None, every_s=2.0):
        import numba

        self.folder = Path(folder)
        pool = numba.config.NUMBA_NUM_THREADS
        self.cores = max(1, min(int(cores or pool), pool))
        self.every_s = every_s
        self.host = socket.gethostname()
        self.seat = self.folder / f"{self.host}-{os.getpid()}"
        self.threads = None
        self.changes = 0  # how many times the thread count changed

    def __enter__(self):
        self.folder.mkdir(parents=True, exist_ok=True)
        self.seat.touch()
        self.update()
        return self

    def __exit__(self, *exc):
        self.seat.unlink(missing_ok=True)
        return False

    def seats(self):
        """Live runs on this host holding a seat (this one included)."""
        n = 0
        for f in self.folder.glob(f"{self.host}-*"):
            try:
                pid = int(f.name.rsplit("-", 1)[1])
            except ValueError:
                continue
            if pid == os.getpid() or _alive(pid):
                n += 1
            else:  # a run that was killed: its seat is free
                f.unlink(missing_ok=True)
        return max(n, 1)

    def update(self, sim=None):
        """Set numba's thread count to this run's share (called every ``every_s`` s)."""
        import numba

        seats = self.seats()
        n = max(1, self.cores // seats)
        if n != self.threads:
            numba.set_num_threads(n)
            log.info("threads: %d (%d run%s sharing %d cores)", n, seats,
                     "s" if seats > 1 else "", self.cores)
            if self.threads is not None:
                self.changes += 1
            self.threads = n
