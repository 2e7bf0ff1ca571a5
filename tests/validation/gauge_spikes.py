"""One-sample spikes in the gauge records of a workflow run.

A sample of a gauge's surface elevation is a spike of size s when it stands out from both
its neighbours in time on the same side by s: s = min(|η_i − η_(i−1)|, |η_i − η_(i+1)|)
where the two differences have the same sign. A detached particle that a gauge took for
the surface shows as such a spike; the continuous surface of a wave sampled every 10 ms
moves by at most a few millimetres between samples. Prints, for every design and repeat
under the preset's results, the number of samples of all gauges that are spikes larger
than 20 mm and 5 mm, and the largest s.

    python -m tests.validation.gauge_spikes [results/paper]
"""

import sys
from pathlib import Path

import numpy as np
import xarray as xr

THRESHOLDS_M = (0.020, 0.005)


def spike_sizes(eta):
    """s per interior sample (m) of ``eta`` (time along axis 0, gauges along axis 1)."""
    mid = eta[1:-1]
    before, after = mid - eta[:-2], mid - eta[2:]
    same_side = np.sign(before) == np.sign(after)
    return np.where(same_side, np.minimum(np.abs(before), np.abs(after)), 0.0)


def main(root="results/paper"):
    runs = sorted(Path(root).glob("*/r*/gauges.nc"))
    if not runs:
        sys.exit(f"no gauges.nc under {root}/*/r*/")
    for path in runs:
        with xr.open_dataset(path) as ds:
            eta = ds["eta"].transpose("time", "gauge").values
        s = np.nan_to_num(spike_sizes(eta))
        counts = ", ".join(f"> {1000 * t:g} mm: {int(np.count_nonzero(s > t))}"
                           for t in THRESHOLDS_M)
        print(f"{path.parent.parent.name} {path.parent.name}: {counts}; "
              f"largest {1000 * s.max():.1f} mm over {eta.shape[1]} gauges")


if __name__ == "__main__":
    main(*sys.argv[1:2])
