"""Sharing the machine's cores between runs (`isph.core_share`): the seats count the live
runs of this host, a run's share is its part of the cores, and a run whose thread count
changes while it runs gives the same bits as one on a single thread."""

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numba

from isph.core_share import CoreShare

SCENE = Path(__file__).parents[1] / "config" / "scenes" / "dambreak.yaml"


def test_the_seats_count_the_live_runs_and_free_a_killed_runs_seat(tmp_path):
    pool = numba.config.NUMBA_NUM_THREADS
    before = numba.get_num_threads()
    share = CoreShare(tmp_path, cores=2)
    other = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    gone = subprocess.Popen([sys.executable, "-c", "pass"])
    gone.wait()
    try:
        (tmp_path / f"{share.host}-{other.pid}").touch()   # a run beside this one
        (tmp_path / f"{share.host}-{gone.pid}").touch()    # a run that was killed
        (tmp_path / f"elsewhere-{other.pid}").touch()      # a run on another machine
        with share:
            assert share.seats() == 2
            assert not (tmp_path / f"{share.host}-{gone.pid}").exists()
            assert share.threads == 1 and numba.get_num_threads() == 1
            other.kill()
            other.wait()
            share.update()
            assert share.seats() == 1
            assert share.threads == min(2, pool) == numba.get_num_threads()
            assert share.changes == (1 if pool >= 2 else 0)
        assert not share.seat.exists()  # left on exit
    finally:
        other.kill()
        numba.set_num_threads(before)


def test_a_run_whose_thread_count_changes_gives_the_same_bits_as_on_one_thread():
    """The dam break at dx = 0.04 m (1,250 fluid particles: several blocks of the pressure
    solve's sums) for 0.1 s, once on one thread and once switching between one and three
    threads at every step, in a process of its own with a pool of three."""
    code = textwrap.dedent(f"""
        import numba, numpy as np
        from isph import scene as scene_mod
        from isph.simulation import Simulation
        data = scene_mod.load({str(SCENE)!r}).data
        data.update(dx=0.04, duration=0.1, output_interval=0.1)
        def run(every):
            numba.set_num_threads(1)
            sim = Simulation(scene_mod.from_dict(data), progress=False)
            sim.run(None, every=every)
            P = sim.particles
            return sim.n_steps, b"".join(a.tobytes() for a in (P.x, P.z, P.u, P.w, P.p))
        seen = set()
        def switch(sim):
            numba.set_num_threads(3 if numba.get_num_threads() == 1 else 1)
            seen.add(numba.get_num_threads())
        steps, one = run([])
        steps2, switched = run([(0.0, switch)])
        print(steps, steps2, one == switched, sorted(seen) == [1, 3])
    """)
    env = dict(os.environ, NUMBA_NUM_THREADS="3")
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                         text=True, check=True, timeout=600).stdout.split()
    steps, steps2, same, both = out
    assert int(steps) > 20 and steps == steps2
    assert both == "True"  # the run did change its thread count
    assert same == "True"
