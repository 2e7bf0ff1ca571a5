"""The generated wave: in an empty flume, a wavelength from the paddle, the height of a
small wave (H/d = 0.14) agrees with the target within 10 %.

T = 1 s in d = 0.28 m (L = 1.35 m, kd = 1.31), H = 0.04 m, dx = 0.01 m (28 particles over
the depth, 4 over the height). The flume is long enough (6 m) that nothing reflected by
its far wall reaches the gauges before the measurement ends; the measurement is over the
three periods after the ramp's waves have arrived. The height is that of the first
harmonic, 2|a(ω)| over the three periods (`isph.analysis.reflection.complex_amplitude`),
the wave linear theory predicts, averaged over five gauges at 0.8, 0.9, 1.0, 1.1 and
1.2 L.

Measured, height over target − 1 at 0.5 / 0.8 … 1.2 (mean) / 1.5 L:
- dx = 0.01 m: −5.0 / −1.5 / −2.4 %; the five gauges −2.3 … −1.1 %.
- dx = 0.02 m: +1 / +8.0 / +6.5 %, and a five-gauge mean of +6.8 … +9.1 % over three
  solver settings (Jacobi or two-level preconditioner, tolerance 1e-6 or 1e-9): inside the
  10 %, but by little, so the test runs at 0.01 m.
With eq 11's pressure gradient inside the fluid (`pressure_solver.gradient: symmetric`,
the default before) the wave lost about 10 % a wavelength: −12 … −20 % at dx = 0.02 m and
−14 % at 0.01 m, the loss that `test_standing_wave.py` measures without a paddle.
"""

import numpy as np
import pytest

from isph import scene as scene_mod
from isph.analysis.reflection import complex_amplitude
from isph.paddle import wavenumber
from isph.simulation import Simulation

from .recording import GaugeRecord

DEPTH, PERIOD, HEIGHT, LENGTH = 0.28, 1.0, 0.04, 6.0
GAUGES_L = (0.8, 0.9, 1.0, 1.1, 1.2)  # gauge positions, in wavelengths from the paddle


def flume_scene(dx):
    t = 3 * dx
    wavelength = 2 * np.pi / wavenumber(PERIOD, DEPTH)
    return scene_mod.from_dict({
        "name": "wave_height", "dx": dx, "duration": 6.5, "output_interval": 6.5,
        "gauge_interval": 0.01,
        "domain": {"xmin": -0.2, "xmax": LENGTH + t, "zmin": -t, "zmax": 0.6},
        "fluid_regions": [{"box": [0.0, 0.0, LENGTH, DEPTH]}],
        "solids": [{"polygon": [[-0.2, -t], [LENGTH + t, -t], [LENGTH + t, 0.55],
                                [LENGTH, 0.55], [LENGTH, 0.0], [-0.2, 0.0]]}],
        "paddle": {"x": 0.0, "height": HEIGHT, "period": PERIOD, "depth": DEPTH,
                   "ramp_periods": 2},
        "gauges": [{"name": f"x{f:.1f}L", "x": f * wavelength} for f in GAUGES_L],
    }), wavelength


def measured_height(dx):
    """First-harmonic wave height (m) over the three periods from t = 3.5 s, the mean of
    the gauges at 0.8–1.2 L."""
    scene, wavelength = flume_scene(dx)
    rec = GaugeRecord()
    Simulation(scene, progress=False).run(rec)
    t = rec.t
    m = (t >= 3.5 - 1e-9) & (t < 3.5 + 3 * PERIOD - 1e-9)
    return np.mean([2 * abs(complex_amplitude(t[m], rec.eta(i)[m], PERIOD))
                    for i in range(len(GAUGES_L))])


@pytest.mark.slow
def test_small_wave_height_matches_the_target_a_wavelength_from_the_paddle():
    height = measured_height(0.01)
    assert height == pytest.approx(HEIGHT, rel=0.10)
