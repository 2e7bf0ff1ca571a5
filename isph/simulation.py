"""The time loop: adaptive Δt, the schedules of snapshots, gauges and checkpoints, and the
parts and guards called at defined points of each step.

`Simulation(scene).run(writer)` advances the scene to its duration. Snapshots go to the
writer every ``output_interval`` and gauges, probes every ``gauge_interval``; the steps
up to each of these times are made equal so that the run lands on it exactly.

One step (`Simulation.advance`):

1. the guards' check of the time step (`isph.guards`);
2. each part's ``before_step`` (`isph.step_parts`: the paddle's motion);
3. the projection step (`isph.integrator.ProjectionStep`);
4. the clock (`isph.clock.Clock`);
5. each part's ``after_step`` (the outflow, the overtopping count and the landed water),
   then the removal of the fluid they marked, at once;
6. each part's ``after_removal`` (the return of landed water at the paddle);
7. the guards' check of the new state: a run that produces NaN, whose pressure solve
   fails or that lets fluid through a wall raises `InstabilityError` with a one-line cause.
"""

import math
import time

import numpy as np

from . import allocator, diagnostics, step_parts
from .clock import Clock, next_multiple
from .guards import Guards, InstabilityError
from .integrator import ProjectionStep
from .particles import ACTIVE, FLUID, LEFT_DOMAIN, OVERTOPPED, from_scene
from .progress import Progress
from .timestep import stable_dt

__all__ = ["Simulation", "InstabilityError"]


class Simulation:
    """One scene's run: the particles, the projection step, the clock, the parts of the
    step the scene declares and the guards."""

    def __init__(self, scene, progress=True):
        allocator.keep_freed_memory()  # the step's temporary arrays reuse freed memory
        self.scene = scene
        self.particles = from_scene(scene)
        self.stepper = ProjectionStep(scene, self.particles)
        self.progress = progress
        ts = scene.time_step
        self.cfl = ts.cfl
        self.force_factor = ts.force_factor
        self.dt_max = ts.dt_max
        self.clock = Clock(next_checkpoint=scene.checkpoint_interval or 0.0)
        self.stable_dt_now = self.dt_max  # s, the stable step the current step was cut from
        self.guards = Guards(scene, self.particles, ts.dt_min)
        f = self.particles.kind == FLUID
        self.still_water_length = diagnostics.still_water_length(
            self.particles.z[f], scene.still_water_level, scene.dx)  # m
        self.parts = step_parts.from_scene(scene, self.particles, self.still_water_length)
        self.outflow = self._part(step_parts.Outflow)
        self.wavemaker = self._part(step_parts.Wavemaker)
        self.overtopping_line = self._part(step_parts.OvertoppingLine)
        self.water_return = self._part(step_parts.WaterReturn)

    def _part(self, kind):
        return next((p for p in self.parts if isinstance(p, kind)), None)

    # --- what the parts hold, by their models ---
    @property
    def t(self):
        """Simulated time, s."""
        return self.clock.t

    @property
    def n_steps(self):
        return self.clock.n_steps

    @property
    def dt_sum(self):
        """Sum of the steps taken, s."""
        return self.clock.dt_sum

    @property
    def paddle(self):
        """The `isph.paddle.Paddle`, or None."""
        return self.wavemaker.paddle if self.wavemaker else None

    @property
    def overtopping(self):
        """The `isph.overtopping.OvertoppingCounter`, or None."""
        return self.overtopping_line.counter if self.overtopping_line else None

    @property
    def returns(self):
        """The `isph.recirculation.ReturnFlow`, or None."""
        return self.water_return.flow if self.water_return else None

    @property
    def left_domain(self):
        """Ids of the particles removed because they left the domain."""
        return self.outflow.left_domain

    @property
    def landed(self):
        """Ids of the overtopped particles removed once landed behind the structure."""
        return self.overtopping_line.landed if self.overtopping_line else []

    # --- measurements ---
    def gauge_values(self):
        """Surface elevation z (m) at each gauge and pressure (Pa) at each probe."""
        P = self.particles
        f = P.kind == FLUID
        sc = self.scene
        eta = diagnostics.surface_elevation(P.x[f], P.z[f], [g.x for g in sc.gauges], sc.dx)
        pp = diagnostics.probe_pressure(P.x[f], P.z[f], P.p[f], [p.x for p in sc.probes],
                                        [p.z for p in sc.probes], sc.h)
        return eta, pp

    def next_dt(self):
        """The stable step (s) of the current state (`isph.timestep.stable_dt`)."""
        P = self.particles
        f = P.kind == FLUID
        u_max = float(np.sqrt((P.u[f] ** 2 + P.w[f] ** 2).max())) if np.any(f) else 0.0
        nu_max = self.scene.nu + (float(P.nu_t.max()) if P.n else 0.0)
        return stable_dt(self.scene.h, u_max, self.stepper.a_max, nu_max, self.cfl,
                         self.force_factor, self.dt_max)

    def overtopping_sample(self):
        """Cumulative overtopping volume (m²), the mean rate (m²/s) since the last gauge
        sample and the cumulative volume returned to the flume (m²); zeros for a scene
        without an overtopping line (or without a return)."""
        if self.overtopping_line is None:
            return 0.0, 0.0, 0.0
        v, rate = self.overtopping_line.sample(self.t)
        returned = self.returns.returned_volume if self.returns is not None else 0.0
        return v, rate, returned

    @property
    def paddle_drift(self):
        """The absorbing paddle's drift (m): its face's position less its target motion
        and the return's offset (0 for a paddle that moves as prescribed, and without
        one)."""
        p = self.paddle
        if p is None:
            return 0.0
        return p.x - p.target_position(self.t) - p.offset

    @property
    def flume_level(self):
        """The flume's mean water level from its water (m, about the still-water level;
        `diagnostics.flume_level`): the paddle's drift times the depth at its face, less
        the water overtopped and not yet pumped back, over the still-water surface's
        length."""
        overtopped = self.overtopping.volume if self.overtopping is not None else 0.0
        returned = self.returns.returned_volume if self.returns is not None else 0.0
        depth = self.scene.paddle.depth if self.scene.paddle is not None else 0.0
        return diagnostics.flume_level(self.paddle_drift, depth, overtopped, returned,
                                       self.still_water_length)

    def status_by_id(self):
        """Status flag per particle id (ACTIVE, OVERTOPPED, LEFT_DOMAIN) for the outputs:
        overtopped = counted by the overtopping line, whether still simulated or landed."""
        st = np.full(self.particles.n_total, ACTIVE, np.int8)
        st[np.asarray(self.left_domain, dtype=np.int64)] = LEFT_DOMAIN
        if self.overtopping is not None:
            st[self.overtopping.counted] = OVERTOPPED
        return st

    # --- the loop ---
    def advance(self, dt, t_end=None):
        """One step of dt (s), in the order of the module docstring; the clock is set to
        ``t_end`` when given, so that a step lands exactly on a schedule."""
        self.guards.before_step(self, dt)
        P = self.particles
        x_old, z_old = P.x, P.z  # the step makes new arrays
        motion = None
        for part in self.parts:
            motion = part.before_step(self, dt) or motion
        self.stepper.step(dt, motion)
        self.clock.tick(dt, self.stable_dt_now, t_end)
        remove = np.zeros(P.n, bool)
        for part in self.parts:
            part.after_step(self, x_old, z_old, remove)
        if np.any(remove):
            keep = ~remove
            P.keep(keep)
            self.stepper.particles_removed(keep)
        for part in self.parts:
            part.after_removal(self)
        self.guards.after_step(self)

    def run(self, writer=None, checkpoint=None, checkpoint_wall_s=120.0, every=()):
        """Advance to the scene's duration, sending snapshots and gauges to ``writer``.

        ``checkpoint(sim)`` is called every ``checkpoint_interval`` of simulated time if
        the scene sets one, else every ``checkpoint_wall_s`` seconds of wall time.
        ``every``: pairs (seconds, callback): each ``callback(sim)`` is called between
        steps once that much wall time has passed since its last call (for what concerns
        the machine, not the physics: `isph.core_share`).
        """
        sc, c = self.scene, self.clock
        out_every, gauge_every = sc.output_interval, sc.gauge_interval
        ckpt_every = sc.checkpoint_interval
        bar = Progress(sc.duration, self.progress)
        t_wall0 = time.perf_counter()
        wall_before = c.wall_time_s
        last_ckpt_wall = t_wall0
        last_call = [t_wall0] * len(every)
        eps = 1e-9
        try:
            while True:
                if c.t >= c.next_gauge - eps:
                    if writer is not None:
                        writer.gauges(c.t, *self.gauge_values(), *self.overtopping_sample(),
                                      self.flume_level)
                    c.next_gauge = next_multiple(c.t, gauge_every)
                at_end = c.t >= sc.duration - eps
                if c.t >= c.next_out - eps or (at_end and c.last_out < c.t):
                    if writer is not None:
                        writer.snapshot(c.t, self.particles, self.status_by_id())
                    c.last_out = c.t
                    c.next_out = next_multiple(c.t, out_every)
                if at_end:
                    break
                if checkpoint is not None and c.n_steps > 0:
                    now = time.perf_counter()
                    due = (c.t >= c.next_checkpoint - eps if ckpt_every
                           else now - last_ckpt_wall >= checkpoint_wall_s)
                    if due:
                        c.wall_time_s = wall_before + now - t_wall0
                        checkpoint(self)
                        last_ckpt_wall = time.perf_counter()
                        if ckpt_every:
                            c.next_checkpoint = next_multiple(c.t, ckpt_every)
                dt = self.stable_dt_now = self.next_dt()
                # land exactly on the next scheduled sample, so that records of different
                # runs share their time coordinate: the steps up to it are made equal
                # (never a sliver of a step: the density term of the PPE source scales as
                # 1/Δt², and a tiny step would turn a density error into a violent kick)
                target = min(c.next_gauge, c.next_out, sc.duration)
                remaining = target - c.t
                n_left = max(1, math.ceil(remaining / dt - 1e-9))
                dt = remaining / n_left
                landing = n_left == 1
                self.advance(dt, target if landing else None)
                bar.update(c.t, dt, self.stepper.last_solve.iterations, self.particles.n)
                if every:
                    now = time.perf_counter()
                    for i, (seconds, callback) in enumerate(every):
                        if now - last_call[i] >= seconds:
                            callback(self)
                            last_call[i] = now
        finally:
            bar.close()
            c.wall_time_s = wall_before + time.perf_counter() - t_wall0
        return self

    # --- restart ---
    STATE_ARRAYS = ("x", "z", "u", "w", "p", "rho", "nu_t", "kind", "ids", "ppe_wall",
                    "backing", "nx", "nz")

    def state(self):
        """Everything needed to continue the run: a dict of numpy arrays and scalars (the
        particles', the clock's, the projection step's and each part's)."""
        P = self.particles
        st = {f"particles_{k}": getattr(P, k) for k in self.STATE_ARRAYS}
        st.update(mass=P.mass, n_total=P.n_total, **self.clock.state(),
                  **self.stepper.state())
        # what a scene without an overtopping line keeps all the same (one set of keys)
        st.update(landed=np.empty(0, np.int64), last_gauge_volume=0.0, last_gauge_t=0.0)
        for part in self.parts:
            st.update(part.state())
        return st

    def restore(self, st):
        """Continue from a `state` dict (the scene must be the one the state came from)."""
        P = self.particles
        for k in self.STATE_ARRAYS:
            setattr(P, k, np.array(st[f"particles_{k}"]))
        P.mass = float(st["mass"])
        P.n_total = int(st["n_total"])
        self.clock.restore(st)
        self.stepper.restore(st)
        for part in self.parts:
            part.restore(st)

    def metadata(self):
        """What the run did, for the outputs' global attributes."""
        c = self.clock
        timers = dict(self.stepper.timers)
        total = sum(timers.values()) or 1.0
        meta = {
            "n_steps": c.n_steps,
            "wall_time_s": round(c.wall_time_s, 3),
            "dt_mean": c.dt_mean,
            "dt_min": c.dt_min if c.n_steps else 0.0,  # of the stable steps
            "physics_terms": " ".join(self.stepper.terms),
            "stage_time_share": " ".join(f"{k}={v / total:.3f}" for k, v in timers.items()),
            "particles_left_domain": 0,
            "particles_overtopped": 0,
            "overtopping_volume_m2": 0.0,
            "wall_guard_corrections": int(self.stepper.wall_hits),
            "wall_guard_particles": int(np.count_nonzero(self.stepper.wall_guarded)),
            "overtopping_return": "none",
            "particles_landed": 0,
            "particles_returned": 0,
            "returned_volume_m2": 0.0,
            "return_pipe_volume_m2": 0.0,
        }
        for part in self.parts:
            meta.update(part.metadata())
        return meta
