"""Active absorption: in a flume closed by a vertical wall, the absorbing paddle keeps the
wave envelope steady once the reflection has come back; the same flume with a plain
(reflecting) paddle does not: the waves re-reflected by the paddle pile up.

Flume 2.5 m long (two wavelengths, so that re-reflected waves add in phase), d = 0.2 m,
T = 1 s, H = 0.04 m, dx = 0.02 m, 20 s. The wave needs about 4 s for a round trip.

The envelope is the first-harmonic height 2|a(ω)| over each 4-s window
(`complex_amplitude`) at a gauge 0.75 m from the paddle, not the crest-to-trough range,
which picks the extremes of the gauge's particle noise.

What tells the two paddles apart is the wave leaving the paddle once the wall's
reflection has come back: the incident wave, separated from the reflected one by least
squares over nine gauges at 0.5–1.8 m (`separate`). A plain paddle re-reflects what comes
back, so in linear theory the incident wave becomes the generated one over
|1 − e^{2ikℓ}| = 2|sin kℓ| = 0.76 (ℓ = 2.5 m, k = 5.18 1/m): 1.32 times the generated
wave; the absorbing paddle sends out the generated wave only. Measured (amplitude over
H/2 in the windows from 8, 12, 16 s): plain 1.36, 1.20, 1.21; absorbing 0.71, 0.84, 0.86.
The absorbing paddle takes out some of its own wave as well: in the empty 6-m flume of
the wave-height test it generates 7 % less than the plain paddle at dx = 0.02 m.

With the pressure gradient of eq 11 inside the fluid (before the kernel-corrected one
was the default) the plain paddle's envelope at the gauge grew 1.6-fold over the windows;
with the corrected gradient it beats instead (0.066, 0.063, 0.077 m), as a wave between
two reflectors without damping should, so growth is no longer what is asserted."""

import numpy as np
import pytest

from isph import scene as scene_mod
from isph.analysis.reflection import complex_amplitude, separate
from isph.simulation import Simulation

from .recording import GaugeRecord

LENGTH, DX, HEIGHT, PERIOD, DEPTH = 2.5, 0.02, 0.04, 1.0, 0.2
ENVELOPE_GAUGE = 0.3 * LENGTH
SEPARATION_GAUGES = (0.5, 0.65, 0.8, 0.95, 1.1, 1.25, 1.4, 1.6, 1.8)
WINDOWS = (8.0, 12.0, 16.0)  # starts of the 4-s windows, after the reflection is back


def closed_flume(absorbing):
    t = 3 * DX
    return scene_mod.from_dict({
        "name": "closed_flume", "dx": DX, "duration": 20.0, "output_interval": 5.0,
        "gauge_interval": 0.02,
        "domain": {"xmin": -0.2, "xmax": LENGTH + t, "zmin": -t, "zmax": 0.5},
        "fluid_regions": [{"box": [0.0, 0.0, LENGTH, 0.2]}],
        "solids": [{"polygon": [[-0.2, -t], [LENGTH + t, -t], [LENGTH + t, 0.45],
                                [LENGTH, 0.45], [LENGTH, 0.0], [-0.2, 0.0]]}],
        "paddle": {"x": 0.0, "height": HEIGHT, "period": PERIOD, "depth": DEPTH,
                   "ramp_periods": 2, "absorbing": absorbing},
        "gauges": [{"name": f"x{x:.2f}", "x": x}
                   for x in (ENVELOPE_GAUGE,) + SEPARATION_GAUGES],
    })


def measure(absorbing):
    """Per 4-s window from 8, 12, 16 s: the first-harmonic wave height (m) at the
    envelope gauge, and the incident wave's amplitude (m) from the separation gauges."""
    rec = GaugeRecord()
    Simulation(closed_flume(absorbing), progress=False).run(rec)
    t = rec.t
    eta = np.array([rec.eta(i) for i in range(1 + len(SEPARATION_GAUGES))])
    envelope, incident = [], []
    for start in WINDOWS:
        m = (t >= start) & (t < start + 4.0)
        envelope.append(2 * abs(complex_amplitude(t[m], eta[0, m], PERIOD)))
        a_i, _, _ = separate(t[m], eta[1:, m], np.array(SEPARATION_GAUGES), PERIOD, DEPTH)
        incident.append(a_i)
    return np.array(envelope), np.array(incident)


@pytest.mark.slow
def test_absorbing_paddle_keeps_the_envelope_steady():
    steady, incident_absorbed = measure(absorbing=True)
    _, incident_plain = measure(absorbing=False)
    assert steady.max() / steady.min() < 1.25, steady
    # the plain paddle re-reflects the wall's wave (1.32 x the generated one in linear
    # theory); the absorbing one sends out no more than it generates
    assert np.all(incident_plain > 1.3 * incident_absorbed), (incident_plain,
                                                               incident_absorbed)
    assert np.all(incident_absorbed < 1.05 * HEIGHT / 2), incident_absorbed
