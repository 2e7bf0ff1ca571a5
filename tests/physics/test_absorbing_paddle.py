"""Active absorption: in a flume closed by a vertical wall, the absorbing paddle keeps the
wave envelope steady once the reflection has come back; the same flume with a plain
(reflecting) paddle does not: the waves re-reflected by the paddle pile up.

Flume 2.5 m long (two wavelengths, so that re-reflected waves add in phase), d = 0.2 m,
T = 1 s, H = 0.04 m, dx = 0.02 m, 20 s. The wave needs about 4 s for a round trip.

The envelope is the first-harmonic height 2|a(ω)| over each 4-s window
(`complex_amplitude`), not the crest-to-trough range: the range picks the extremes of the
gauge's particle noise, and across four solver settings whose pressures agree to 1e-6 of
their size (Jacobi or two-level preconditioner, tolerance 1e-6 or 1e-9) its max/min ratio
with absorption scattered over 1.08–1.29, the first harmonic's over 1.07–1.14. Without
absorption the first harmonic grows 1.6-fold over the same windows."""

import numpy as np
import pytest

from isph import scene as scene_mod
from isph.analysis.reflection import complex_amplitude
from isph.simulation import Simulation

from .recording import GaugeRecord

LENGTH, DX = 2.5, 0.02


def closed_flume(absorbing):
    t = 3 * DX
    return scene_mod.from_dict({
        "name": "closed_flume", "dx": DX, "duration": 20.0, "output_interval": 5.0,
        "gauge_interval": 0.02,
        "domain": {"xmin": -0.2, "xmax": LENGTH + t, "zmin": -t, "zmax": 0.5},
        "fluid_regions": [{"box": [0.0, 0.0, LENGTH, 0.2]}],
        "solids": [{"polygon": [[-0.2, -t], [LENGTH + t, -t], [LENGTH + t, 0.45],
                                [LENGTH, 0.45], [LENGTH, 0.0], [-0.2, 0.0]]}],
        "paddle": {"x": 0.0, "height": 0.04, "period": 1.0, "depth": 0.2,
                   "ramp_periods": 2, "absorbing": absorbing},
        "gauges": [{"name": "a", "x": 0.3 * LENGTH}],
    })


def envelopes(absorbing):
    """First-harmonic wave height (m) at the gauge in the 4-s windows from 8, 12, 16 s."""
    rec = GaugeRecord()
    Simulation(closed_flume(absorbing), progress=False).run(rec)
    t, eta = rec.t, rec.eta(0)
    out = []
    for start in (8.0, 12.0, 16.0):
        m = (t >= start) & (t < start + 4.0)
        out.append(2 * abs(complex_amplitude(t[m], eta[m], 1.0)))
    return np.array(out)


@pytest.mark.slow
def test_absorbing_paddle_keeps_the_envelope_steady():
    steady = envelopes(absorbing=True)
    piling = envelopes(absorbing=False)
    assert steady.max() / steady.min() < 1.25, steady
    assert piling[-1] / piling[0] > 1.3, piling
    assert piling[-1] > 1.5 * steady[-1]
