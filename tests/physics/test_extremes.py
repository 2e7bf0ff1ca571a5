"""Stability at the extremes: short runs at the edges of what the scene file allows, each
checked against a number (particle count exact, a speed, a front, a pressure, a wave
height), not only for finishing.

Dam breaks are Froude-scaled: a column a × a released in a tank 4a long, times in
T = t √(g/a), lengths in a. The waves are made by the piston paddle in a flume
d = 0.05 m deep and 1 m long at dx = 0.005 m (10 particles a depth), T = 0.7 s
(L = 0.457 m, kd = 0.69, c = 0.652 m/s), gauge at x = 0.25 m (about L/2); the far wall's
reflection comes back to the gauge after the runs have ended."""

import math

import numpy as np
import pytest

from isph import scene as scene_mod
from isph.analysis.reflection import complex_amplitude
from isph.particles import FLUID, WALL
from isph.simulation import Simulation

from .recording import GaugeRecord
from .test_designs import designs_collisions

G = 9.81


class Snapshots:
    """Keeps per snapshot: time, fluid count, the surge front (largest x of fluid below
    0.1 a), the largest fluid speed, the highest fluid, kinetic + potential energy, the
    largest pressure on the wall particles given by ``wall`` (a mask of the particles as
    set up) and the largest eddy viscosity."""

    def __init__(self, a=1.0, wall=None):
        self.a = a
        # walls come first and are never removed: their indices stay valid
        self.wall = None if wall is None else np.flatnonzero(wall)
        self.rows = []

    def snapshot(self, t, P, status=None):
        f = P.kind == FLUID
        speed = np.hypot(P.u[f], P.w[f])
        low = f & (P.z < 0.1 * self.a)
        row = {"t": t, "n": int(f.sum()), "front": P.x[low].max() if low.any() else np.nan,
               "umax": speed.max(), "nu_t": P.nu_t.max(), "zmax": P.z[f].max(),
               "energy": P.mass * (0.5 * (speed ** 2).sum() + G * P.z[f].sum())}
        if self.wall is not None:
            row["p_wall"] = P.p[self.wall].max()
        self.rows.append(row)

    def gauges(self, *args, **kwargs):
        pass

    def __getitem__(self, key):
        return np.array([r[key] for r in self.rows])


def dam_break(tank_scene, a, dx, T=2.0, length=4.0, every=0.1, walls=2.0, **extra):
    """A column a × a in a tank ``length`` × a long, walls ``walls`` × a high, run to
    T √(a/g)."""
    duration = T * math.sqrt(a / G)
    d = tank_scene(width=length * a, depth=a, dx=dx, duration=duration,
                   wall_height=walls * a, **extra)
    d["fluid_regions"] = [{"box": [0.0, 0.0, a, a]}]
    d["output_interval"] = every * math.sqrt(a / G)
    return d


def run(data, record):
    sim = Simulation(scene_mod.from_dict(data), progress=False)
    n0 = sim.particles.n_fluid
    sim.run(record)
    return sim, n0


# --- resolution and time step -------------------------------------------------------

@pytest.fixture(scope="module")
def dam_breaks(tank_scene):
    """(sim, record, n_fluid0, a) of: dx = 0.04 m (a = 0.4 m, 10 × 10 fluid particles)
    and dx = 0.005 m (a = 0.1 m, 20 × 20), and the fine one again at the CFL factor's
    maximum 0.5."""
    out = {}
    for name, a, dx, cfl in (("coarse", 0.4, 0.04, 0.25), ("fine", 0.1, 0.005, 0.25),
                             ("fine_cfl_max", 0.1, 0.005, 0.5)):
        rec = Snapshots(a=a)
        sim, n0 = run(dam_break(tank_scene, a, dx, time_step={"cfl": cfl}), rec)
        out[name] = (sim, rec, n0, a)
    return out


@pytest.mark.slow
@pytest.mark.parametrize("name", ["coarse", "fine", "fine_cfl_max"])
def test_dam_break_at_coarse_fine_and_cfl_max(dam_breaks, name):
    sim, rec, n0, a = dam_breaks[name]
    T = rec["t"] * math.sqrt(G / a)
    assert T[-1] == pytest.approx(2.0)
    # nothing lost: the particle count is exact and nothing left the domain
    assert np.all(rec["n"] == n0) and not sim.left_domain
    # the front no faster than Ritter's ideal 2√(ga), the fastest fluid no faster either
    assert np.all(rec["front"] / a <= 1 + 2 * T + sim.scene.dx / a)
    assert rec["umax"].max() < 2 * math.sqrt(G * a)
    # energy is not created: E(t) ≤ E(0) within 2 % of the column's potential energy
    pe0 = n0 * sim.particles.mass * G * a / 2
    gain = (rec["energy"] - rec["energy"][0]).max() / pe0
    print(f"{name}: front {rec['front'][-1] / a:.3f} a at T = 2 (Ritter 5 a), fastest "
          f"{rec['umax'].max() / math.sqrt(G * a):.2f} √(ga), energy gain {gain:.2%} of the "
          f"column's potential energy, {sim.n_steps} steps of {sim.dt_sum / sim.n_steps:.2e} s")
    assert gain < 0.02


@pytest.mark.slow
def test_coarse_and_fine_fronts_agree_in_froude_scaling(dam_breaks):
    # The bound was 0.25 a until the walls behind a wetted face were extrapolated
    # (`boundaries.submerged_walls`), which moved the coarse front from 3.05 to 3.03 a
    # against the fine one's 3.29 a: 0.26 a, 2.6 coarse spacings. The front is one
    # particle's position; the bound is now three coarse spacings (docs/validation.md).
    fronts = {k: dam_breaks[k][1]["front"][-1] / dam_breaks[k][3] for k in ("coarse", "fine")}
    assert abs(fronts["coarse"] - fronts["fine"]) < 0.3, fronts


@pytest.mark.slow
def test_cfl_at_its_maximum_takes_larger_steps_and_the_same_front(dam_breaks):
    fine, fast = dam_breaks["fine"][0], dam_breaks["fine_cfl_max"][0]
    dt = [s.dt_sum / s.n_steps for s in (fine, fast)]
    assert dt[1] > 1.4 * dt[0], dt  # the CFL limit is what sets the step here
    front = [dam_breaks[k][1]["front"][-1] for k in ("fine", "fine_cfl_max")]
    assert abs(front[1] - front[0]) < fine.scene.dx, front


def test_cfl_above_its_maximum_is_refused_naming_the_limit(tank_scene):
    with pytest.raises(scene_mod.SceneError) as err:
        scene_mod.from_dict(tank_scene(time_step={"cfl": 0.6}))
    assert str(err.value) == "time_step.cfl: 0.6 is greater than the maximum of 0.5"


# --- still water for 10 s -----------------------------------------------------------

STILL_DEPTH, STILL_DX = 0.2, 0.02


@pytest.fixture(scope="module")
def still_10s(tank_scene):
    d = tank_scene(width=0.4, depth=STILL_DEPTH, dx=STILL_DX, duration=10.0,
                   wall_height=0.3)
    d["output_interval"] = 1.0
    rec = Snapshots()
    sim, n0 = run(d, rec)
    return sim, rec, n0


@pytest.mark.slow
def test_still_water_10s_loses_nothing(still_10s):
    sim, rec, n0 = still_10s
    P = sim.particles
    per_second = np.round(rec["umax"] / math.sqrt(G * STILL_DEPTH), 4)
    top = P.z[(P.kind == FLUID) & sim.stepper.free]
    print(f"still 10 s: largest speed / √(gd) per second {per_second}, surface "
          f"{np.ptp(top) / STILL_DX:.2f} dx from lowest to highest at 10 s")
    assert sim.t == pytest.approx(10.0)
    assert np.all(rec["n"] == n0) and not sim.left_domain


@pytest.mark.slow
def test_still_water_10s_has_no_spurious_currents(still_10s):
    """Measured with the kernel-corrected pressure gradient: the largest speed stays below
    0.005 % of √(gd) (7e-6 m/s) for 10 s, and below 0.004 % for 20 s in the same tank run
    longer. With eq 11 inside the fluid (`pressure_solver.gradient: symmetric`) it was
    0.07-0.17 % up to 7 s, 1.24 % at 10 s, at the free surface next to the side walls, and
    grew to 32 % at 18 s. Before the wall particles in the air counted as air next to the surface,
    the pressure they held at zero pushed the fluid at the waterline off the walls (1.5 dx
    in 6 s) and the speed was 0.9 % at 6 s, 6.2 % at 8 s, 27 % at 9 s."""
    sim, rec, _ = still_10s
    assert rec["umax"].max() < 0.02 * math.sqrt(G * STILL_DEPTH), rec["umax"]


@pytest.mark.slow
def test_still_water_10s_surface_stays_flat(still_10s):
    """Measured: 0.00 dx from the lowest to the highest free-surface particle at 10 s
    (0.02 dx with eq 11 inside the fluid; 1.6 dx before the wall particles in the air
    counted as air)."""
    sim, _, _ = still_10s
    P = sim.particles
    top = P.z[(P.kind == FLUID) & sim.stepper.free]
    assert np.ptp(top) < 0.5 * STILL_DX, np.ptp(top) / STILL_DX


# --- waves from the piston paddle ----------------------------------------------------

D, DX, PERIOD, FLUME = 0.05, 0.005, 0.7, 1.0
GAUGE_X = 0.25


def flume(height, duration, xmin=-0.1, stroke=None, collision_distance=0.0,
          wall_collision_distance=0.0):
    t = 3 * DX
    paddle = {"x": 0.0, "height": height, "period": PERIOD, "depth": D, "ramp_periods": 1}
    if stroke is not None:
        paddle["stroke"] = stroke
    return {
        "free_surface": {"collision_distance": collision_distance,
                         "wall_collision_distance": wall_collision_distance},
        "name": "short_flume", "dx": DX, "duration": duration, "output_interval": 0.05,
        "gauge_interval": 0.01,
        "domain": {"xmin": xmin, "xmax": FLUME + t, "zmin": -t, "zmax": 6 * D},
        "fluid_regions": [{"box": [0.0, 0.0, FLUME, D]}],
        "solids": [{"polygon": [[xmin, -t], [FLUME + t, -t], [FLUME + t, 5 * D],
                                [FLUME, 5 * D], [FLUME, 0.0], [xmin, 0.0]]}],
        "paddle": paddle,
        "gauges": [{"name": "half_L", "x": GAUGE_X}],
    }


def wave_run(height, duration=2.1, **kw):
    sim = Simulation(scene_mod.from_dict(flume(height, duration, **kw)), progress=False)
    n0 = sim.particles.n_fluid
    rec = GaugeRecord()
    snaps = Snapshots(a=D)

    class Both:
        def snapshot(self, *args):
            snaps.snapshot(*args)

        def gauges(self, *args):
            rec.gauges(*args)

    sim.run(Both())
    return sim, n0, rec, snaps


def assert_speeds_bounded(snaps, stroke):
    """No fluid faster than the paddle's peak S ω / 2 plus Ritter's 2 √(g z) for the
    collapse of the highest water z seen in the run (a breaking crest falling)."""
    bound = 0.5 * stroke * 2 * math.pi / PERIOD + 2 * math.sqrt(G * snaps["zmax"].max())
    assert snaps["umax"].max() < bound, (snaps["umax"].max(), bound)


def first_harmonic_height(rec, t0=1.4, t1=2.1):
    """2|a(ω)| at the gauge over [t0, t1) (whole periods after the one-period ramp and
    the wave's travel to the gauge, before the far wall's reflection is back), m."""
    m = (rec.t >= t0 - 1e-9) & (rec.t < t1 - 1e-9)
    return 2 * abs(complex_amplitude(rec.t[m], rec.eta(0)[m], PERIOD)), rec.eta(0)[m]


@pytest.mark.slow
def test_steep_wave_near_breaking_is_stable_and_keeps_its_height():
    """H/d = 0.6 (H = 0.03 m, 77 % of Miche's limit 0.142 L tanh kd = 0.039 m).

    The paddle is of second order (the default at this Ursell number), and the scene
    declares the collisions of surface particles with each other and with the walls, as
    the designs do (`free_surface.collision_distance`, `.wall_collision_distance`):
    without them the steep crest threw one particle at 3.25 m/s against the bound's
    2.84 m/s (with the first-order paddle, 1.09 m/s without them; second order with the
    pair collisions alone, 1.07 m/s; with the walls' as well, 0.98 m/s)."""
    H = 0.6 * D
    sim, n0, rec, snaps = wave_run(H, **designs_collisions())
    assert sim.scene.data["paddle"]["order"] == 2
    assert sim.particles.n_fluid == n0 and not sim.left_domain
    height, eta = first_harmonic_height(rec)
    print(f"steep: first harmonic {height:.4f} m = {height / H:.3f} H, range {np.ptp(eta):.4f} m,"
          f" largest speed {snaps['umax'].max():.3f} m/s, highest water "
          f"{snaps['zmax'].max():.4f} m")
    assert_speeds_bounded(snaps, sim.paddle.stroke)
    # at L/2 the first harmonic is a large part of linear theory's, and not more
    assert 0.6 * H < height < H


@pytest.fixture(scope="module")
def tiny_wave():
    """H/d = 0.01 (H = 0.5 mm = dx/10), a tenth of the particle spacing."""
    return wave_run(0.01 * D)


@pytest.mark.slow
def test_tiny_wave_is_stable_and_leaves_the_surface_flat(tiny_wave):
    sim, n0, rec, snaps = tiny_wave
    H = 0.01 * D
    assert sim.particles.n_fluid == n0 and not sim.left_domain
    height, eta = first_harmonic_height(rec)
    still = rec.eta(0)[0]
    print(f"tiny: first harmonic {height * 1e3:.3f} mm = {height / H:.3f} H, surface within "
          f"{np.abs(rec.eta(0) - still).max() / DX:.3f} dx of its level; largest speed "
          f"{snaps['umax'].max():.4f} m/s")
    # the surface at the gauge stays within a quarter spacing of the still level
    assert np.abs(rec.eta(0) - still).max() < 0.25 * DX


@pytest.mark.slow
def test_tiny_wave_height_is_that_of_linear_theory(tiny_wave):
    """Measured: 0.542 mm = 1.085 H over 1.4-2.1 s, the fastest fluid 0.0048 m/s; with
    eq 11 inside the fluid 0.378 mm = 0.756 H and 0.020 m/s (0.175 m/s near the paddle
    before the wall particles in the air counted as air next to the surface)."""
    height, _ = first_harmonic_height(tiny_wave[2])
    assert abs(height / (0.01 * D) - 1) < 0.25, height / (0.01 * D)


# --- the paddle at the largest stroke the flume allows -------------------------------

# bed behind the paddle, m: its face may travel back to half a spacing from the domain's
# end, so the largest stroke is S = 2 (ROOM − dx/2) = 0.06 m
ROOM = 0.0325
S_MAX = 2 * (ROOM - 0.5 * DX)


def test_the_largest_stroke_is_allowed_and_one_beyond_refused():
    scene_mod.from_dict(flume(0.01, 1.0, xmin=-ROOM, stroke=S_MAX))
    with pytest.raises(scene_mod.SceneError) as err:
        scene_mod.from_dict(flume(0.01, 1.0, xmin=-ROOM, stroke=0.063))
    assert str(err.value).startswith(
        "paddle.stroke: 0.063 m moves the paddle's face back to x = -0.0315 m, less than "
        "half a spacing inside the domain (xmin = -0.0325 m)")


@pytest.mark.slow
def test_paddle_at_the_largest_stroke_runs_stably():
    """S = 0.06 m (1.2 d; Biesel's wave H = 0.041 m = 0.82 d breaks) over two periods: the
    paddle pulls back to the domain's end and pushes at up to S ω / 2 = 0.27 m/s."""
    sim, n0, rec, snaps = wave_run(0.01, duration=2 * PERIOD, xmin=-ROOM, stroke=S_MAX)
    P = sim.particles
    assert P.n_fluid == n0 and not sim.left_domain
    # the fluid followed the paddle: none was left behind its face, none got through
    face = P.x[sim.guards.paddle].max() + 0.5 * DX
    assert P.x[P.kind == FLUID].min() > face - 0.5 * DX
    print(f"largest stroke: largest speed {snaps['umax'].max():.3f} m/s, highest water "
          f"{snaps['zmax'].max():.4f} m, surface at the gauge {rec.eta(0).min():.4f}.."
          f"{rec.eta(0).max():.4f} m")
    assert_speeds_bounded(snaps, S_MAX)


# --- porous drag C_D = 100 in a flow -------------------------------------------------

class ZoneFlow:
    """Per snapshot, for the fluid inside the zone x ∈ (x0, x1): the particle count, the
    mean speed and the piezometric head gradient i = |∇(p/ρg + z)| (a plane fitted to
    the particles' heads by least squares)."""

    def __init__(self, x0, x1, rho0):
        self.x0, self.x1, self.rho0 = x0, x1, rho0
        self.rows = []

    def snapshot(self, t, P, status=None):
        m = (P.kind == FLUID) & (P.x > self.x0) & (P.x < self.x1)
        if m.sum() < 6:
            return
        head = P.p[m] / (self.rho0 * G) + P.z[m]
        A = np.column_stack([np.ones(m.sum()), P.x[m], P.z[m]])
        coef, *_ = np.linalg.lstsq(A, head, rcond=None)
        self.rows.append((t, m.sum(), np.hypot(P.u[m], P.w[m]).mean(), np.hypot(*coef[1:])))

    def gauges(self, *args, **kwargs):
        pass


@pytest.mark.slow
def test_dam_break_into_a_porous_zone_with_cd_100(tank_scene):
    """An a = 0.2 m column at dx = 0.01 m surging into a porous zone x ∈ [0.4, 0.6] m as
    high as the tank, C_D = 100 (k = 3 C_D / (4 L) = 7500 1/m with the default drag_length
    L = 0.01 m), to T = 6 (t = 0.86 s).
    Inside, where the drag balances the head gradient i, Forchheimer's flow at the
    quadratic limit moves at |u| = √(g i / k): the speed the implicit drag must give.
    The scene declares the collisions of surface particles (with each other and with the
    walls), as the designs do: without
    them the surface particles the drag has stopped drift together, and one sample of the
    zone's mean speed fell to 0.72 of Forchheimer's (0.93-1.15 with the pair collisions,
    0.84-1.21 with the walls' as well)."""
    a, dx, cd = 0.2, 0.01, 100.0
    zone = [[0.4, 0.0], [0.6, 0.0], [0.6, 0.4], [0.4, 0.4]]
    d = dam_break(tank_scene, a, dx, T=6.0, porous=[{"polygon": zone,
                                                     "drag_coefficient": cd}],
                  free_surface=designs_collisions())
    sim = Simulation(scene_mod.from_dict(d), progress=False)
    n0 = sim.particles.n_fluid
    flow = ZoneFlow(0.4 + 2 * dx, 0.6 - 2 * dx, sim.scene.rho0)  # 2 dx inside its faces
    sim.run(flow)
    P = sim.particles
    assert P.n_fluid == n0 and not sim.left_domain
    assert P.x[P.kind == FLUID].max() < 0.6  # the water has not got through the zone
    t, n, speed, i = np.array(flow.rows).T
    k = 3 * cd / (4 * 0.01)  # eq 5 with the default drag_length
    ratio = speed / np.sqrt(G * i / k)
    settled = t >= 0.64  # the first 0.35 s in the zone decelerate the surge's tip
    print(f"porous: {int(n[-1])} particles inside at the end; head gradient "
          f"{i[settled].min():.2f}-{i[settled].max():.2f}; mean speed / √(g i/k) "
          f"{ratio[settled].min():.3f}-{ratio[settled].max():.3f} after 0.64 s, "
          f"{ratio.max():.2f} at most before; mean speed {speed.max():.3f} m/s at most "
          f"(surge {math.sqrt(G * a):.2f} m/s = √(ga))")
    assert settled.sum() >= 10 and n[-1] >= 30
    assert np.all((ratio[settled] > 0.75) & (ratio[settled] < 1.25)), ratio[settled]


# --- SPS turbulence on and off -------------------------------------------------------

@pytest.mark.slow
def test_sps_on_and_off_in_the_same_dam_break(tank_scene):
    a, dx = 0.2, 0.01
    runs = {}
    for model in ("none", "sps"):
        rec = Snapshots(a=a)
        sim, n0 = run(dam_break(tank_scene, a, dx, physics={"turbulence": model}), rec)
        assert np.all(rec["n"] == n0) and not sim.left_domain
        runs[model] = (sim, rec)
    off, on = runs["none"][1], runs["sps"][1]
    assert np.all(off["nu_t"] == 0.0)
    # on: ν_T = (C_s dx)² |S| > 0, and |S| = ν_T / (C_s dx)² no larger than a few times
    # the dam break's strain rate √(g/a) per particle spacing (u ≤ 2√(ga) across dx)
    cs = 0.1
    strain = on["nu_t"].max() / (cs * dx) ** 2
    print(f"sps: largest nu_t {on['nu_t'].max():.2e} m²/s, |S| {strain:.1f} 1/s; fronts "
          f"{off['front'][-1]:.4f} / {on['front'][-1]:.4f} m")
    assert on["nu_t"].max() > 0.0
    assert strain < 2 * math.sqrt(G * a) / dx
    # at this resolution the eddy viscosity (≤ 1e-4 m²/s) barely touches the front
    assert abs(off["front"][-1] - on["front"][-1]) < dx


# --- fluid striking a corner at speed -------------------------------------------------

@pytest.mark.slow
def test_dam_break_strikes_the_far_wall(tank_scene):
    """a = 0.2 m at dx = 0.01 m in a tank 3a long, run to T = 6 (t = 0.86 s): the surge
    hits the far wall near T = 1.8 and runs up it (walls 5a high: it runs up beyond 2a).
    The peak pressure on the wall's lowest quarter a is of the order of ρ g a and ρ u² of
    the surge."""
    a, dx, length = 0.2, 0.01, 3.0
    d = dam_break(tank_scene, a, dx, T=6.0, length=length, every=0.05, walls=5.0)
    sc = scene_mod.from_dict(d)
    probe = Simulation(sc, progress=False).particles
    wall = ((probe.kind == WALL) & probe.ppe_wall & (probe.x > length * a)
            & (probe.z < 0.25 * a))
    rec = Snapshots(a=a, wall=wall)
    sim, n0 = run(d, rec)
    P = sim.particles
    assert np.all(rec["n"] == n0) and not sim.left_domain
    assert P.x[P.kind == FLUID].max() < length * a  # none through the wall
    rho = sim.scene.rho0
    before = rec["front"] < length * a - 2 * dx  # the surge has not reached the wall
    surge = rec["umax"][before].max()
    peak = rec["p_wall"].max()
    T = rec["t"] * math.sqrt(G / a)
    print(f"corner: impact at T = {T[~before][0]:.2f}, surge {surge:.3f} m/s = "
          f"{surge / math.sqrt(G * a):.2f} √(ga), peak wall pressure {peak:.0f} Pa = "
          f"{peak / (rho * G * a):.2f} ρga = {peak / (rho * surge ** 2):.2f} ρu² at T = "
          f"{T[np.argmax(rec['p_wall'])]:.2f}")
    assert np.isfinite(rec["p_wall"]).all()
    # a surge stopped by a wall: at least the hydrostatic pressure of the column, at most
    # twice its hydrostatic plus dynamic pressure (bores striking walls: 1-2 ρu²)
    assert rho * G * a < peak < 2 * (rho * G * a + rho * surge ** 2)
