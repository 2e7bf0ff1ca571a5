"""The generated wave: in an empty flume, a wavelength from the paddle, the height of a
small wave (H/d = 0.14) agrees with Fenton's wave of the target's H, T and d within 10 %.

T = 1 s in d = 0.28 m (L = 1.35 m, kd = 1.31), H = 0.04 m, dx = 0.01 m (28 particles over
the depth, 4 over the height). The flume is long enough (6 m) that nothing reflected by
its far wall reaches the gauges before the measurement ends; the measurement is over the
three periods after the ramp's waves have arrived. The height is that of the first
harmonic, 2|a(ω)| over the three periods (`isph.analysis.reflection.complex_amplitude`),
averaged over five gauges at 0.8, 0.9, 1.0, 1.1 and 1.2 L, and compared with the first
harmonic of Fenton's stream-function wave (`isph.analysis.waves.fenton`): this wave is
only mildly nonlinear (Ursell number 3.3; Fenton's first harmonic is 0.992 H, its crest
+0.0217 m and its trough −0.0183 m), so the paddle is first-order (the default below
Ursell 5), and its mean crest-to-trough height over those periods is compared with H.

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
from isph.analysis import waves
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


def measured_wave(dx):
    """The statistics (`waves.record_statistics`) of the gauges at 0.8–1.2 L over the
    three periods from t = 3.5 s, averaged over the gauges."""
    scene, wavelength = flume_scene(dx)
    assert scene.data["paddle"]["order"] == 1
    rec = GaugeRecord()
    Simulation(scene, progress=False).run(rec)
    t = rec.t
    m = (t >= 3.5 - 1e-9) & (t < 3.5 + 3 * PERIOD - 1e-9)
    stats = [waves.record_statistics(t[m], rec.eta(i)[m], PERIOD, still_water_level=DEPTH)
             for i in range(len(GAUGES_L))]
    return {key: np.mean([s[key] for s in stats])
            for key in ("first_harmonic", "height", "crest", "trough")}


@pytest.mark.slow
def test_small_wave_height_matches_the_target_a_wavelength_from_the_paddle():
    wave = measured_wave(0.01)
    ref = waves.fenton(HEIGHT, PERIOD, DEPTH)
    print(f"first harmonic {wave['first_harmonic']:.4f} m (Fenton {ref.first_harmonic:.4f}),"
          f" crest-to-trough {wave['height']:.4f} m (H {HEIGHT}), crest {wave['crest']:+.4f}"
          f" ({ref.crest:+.4f}), trough {wave['trough']:+.4f} ({ref.trough:+.4f}) m")
    assert wave["first_harmonic"] == pytest.approx(ref.first_harmonic, rel=0.10)
    assert wave["height"] == pytest.approx(HEIGHT, rel=0.10)
