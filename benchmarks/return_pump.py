"""The return pump's cost a step (`isph.recirculation.ReturnFlow.pump`), with and without
the lead by the flume's crossing (`CrossingLead`), measured side by side.

A landing every ``--every`` steps of ``--dt`` s (a landing every step, the default, is
more than any design has: the sloping design lands a batch on a few steps of each wave
period), τ = 1.4 s, the crossing 3.02 s (the sloping design's flume at dx = 0.02 m).
Prints µs a step for each, twice, and the batches and history entries held at the end.

    python benchmarks/return_pump.py [--steps N] [--every K] [--dt S]
"""

import argparse
import time

from isph.recirculation import ReturnFlow

VOLUME = 4e-4  # m² a particle at dx = 0.02 m


def pump_cost(crossing, steps, every, dt):
    """µs a step of the pump, and the pipe as it ends."""
    pipe = ReturnFlow(VOLUME, 1.4, crossing)
    t0 = time.perf_counter()
    for n in range(steps):
        if n % every == 0:
            pipe.land([n])
        pipe.pump(dt, 0.28)
    return 1e6 * (time.perf_counter() - t0) / steps, pipe


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=20000)
    ap.add_argument("--every", type=int, default=1)
    ap.add_argument("--dt", type=float, default=0.0025)
    a = ap.parse_args()
    for _ in range(2):
        plain, _ = pump_cost(0.0, a.steps, a.every, a.dt)
        lead, pipe = pump_cost(3.02, a.steps, a.every, a.dt)
        print(f"the pump: {plain:.1f} µs a step without the lead, {lead:.1f} µs with it "
              f"({len(pipe.batch_t)} batches waiting, {len(pipe.lead.t)} entries of the "
              f"lead's history)")


if __name__ == "__main__":
    main()
