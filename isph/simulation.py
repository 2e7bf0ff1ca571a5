"""The time loop: adaptive Δt, schedules for snapshots, gauges and checkpoints, progress
and guards.

`Simulation(scene).run(writer)` advances the scene to its duration. Snapshots go to the
writer every ``output_interval`` and gauges, probes every ``gauge_interval``; the steps
up to each of these times are made equal so that the run lands on it exactly.
A run that produces NaN, whose pressure solve fails, that lets fluid through a wall or
whose time step collapses raises `InstabilityError` with a one-line cause.

Through a wall: a fluid particle found inside a solid body (a `solids` polygon, or the
paddle's column) more than one spacing dx from its boundary. The pressure keeps fluid a
spacing off the wall particles and the no-penetration guard puts back what comes within
half a spacing of the first layer (which sits dx/2 inside the body), so a healthy run
never has fluid more than about dx/2 inside a body; a particle deeper than dx has got
past both. Fluid that leaves the domain is removed (an open end, spray over the top),
unless its step ran that deep through a body on the way out. A body thinner than 2 dx
has no such depth, and there the check sees nothing.
"""

import logging
import math
import sys
import time

import numpy as np

from . import allocator, boundaries, diagnostics
from .integrator import ProjectionStep
from .overtopping import OvertoppingCounter
from .paddle import Paddle
from .particles import (ACTIVE, FLUID, LEFT_DOMAIN, OVERTOPPED, PADDLE, from_scene,
                        paddle_column)
from .recirculation import ReturnFlow
from .timestep import stable_dt

log = logging.getLogger("isph")


def _next_time(t, every):
    """The first multiple of ``every`` after t."""
    return (math.floor(t / every + 1e-6) + 1) * every


class InstabilityError(RuntimeError):
    """The run became unstable; the message says when, what and where."""


def resident_memory_mb():
    """The resident memory of this process now (MB), NaN where psutil is missing."""
    try:
        import psutil
    except ImportError:
        return math.nan
    return psutil.Process().memory_info().rss / 2**20


class Progress:
    """A bar on a terminal (tqdm), a log line every ``every_s`` seconds otherwise."""

    def __init__(self, duration, enabled=True, every_s=5.0):
        self.duration = duration
        self.every_s = every_s
        self.enabled = enabled
        self.bar = None
        self.t_wall0 = time.perf_counter()
        self.last = self.t_wall0
        if enabled and sys.stderr.isatty():
            from tqdm import tqdm

            self.bar = tqdm(total=duration, unit="s sim", bar_format=(
                "{l_bar}{bar}| {n:.3f}/{total:.3f} s [{elapsed}<{remaining}{postfix}]"))
        self._shown = 0.0

    def update(self, t, dt, iterations, n_particles):
        if not self.enabled:
            return
        now = time.perf_counter()
        if self.bar is not None:
            self.bar.update(t - self._shown)
            self._shown = t
            self.bar.set_postfix_str(f"dt={dt:.2e} ppe={iterations} n={n_particles}",
                                     refresh=False)
        elif now - self.last >= self.every_s:
            self.last = now
            elapsed = now - self.t_wall0
            eta = elapsed * (self.duration - t) / max(t, 1e-12)
            log.info("t=%.3f/%.3f s  dt=%.2e s  ppe_iterations=%d  particles=%d  eta=%.0f s  "
                     "memory=%.0f MB", t, self.duration, dt, iterations, n_particles, eta,
                     resident_memory_mb())

    def close(self):
        if self.bar is not None:
            self.bar.close()


class Simulation:
    """One scene's run. Holds the particles, the projection step and the clock."""

    def __init__(self, scene, progress=True):
        allocator.keep_freed_memory()  # the step's temporary arrays reuse freed memory
        self.scene = scene
        self.particles = from_scene(scene)
        self.stepper = ProjectionStep(scene, self.particles)
        self.t = 0.0
        self.n_steps = 0
        self.dt_sum = 0.0
        self.dt_min = math.inf
        self.wall_time_s = 0.0
        self.left_domain = []  # ids of particles removed because they left the domain
        self.landed = []       # ids of overtopped particles removed once landed behind
        self.progress = progress
        ts = scene.section("time_step")
        self.cfl = ts["cfl"]
        self.force_factor = ts["force_factor"]
        self.dt_max = ts["dt_max"]
        self.dt_floor = ts["dt_min"]
        self.gauges = scene.section("gauges")
        # schedules (part of the state a checkpoint keeps)
        self.next_out = 0.0
        self.next_gauge = 0.0
        self.last_out = -1.0
        self.next_checkpoint = float(scene.data.get("checkpoint_interval") or 0.0)
        self.stable_dt_now = self.dt_max
        self.paddle = None
        pad = scene.section("paddle")
        if pad:
            P = self.particles
            f = P.kind == FLUID
            _, _, _, _, self.paddle_bed, self.still_water_level = paddle_column(
                scene, P.x[f], P.z[f])
            self.paddle = Paddle(pad["x"], pad["height"], pad["period"], pad["depth"],
                                 stroke=pad.get("stroke"), ramp_periods=pad["ramp_periods"],
                                 absorbing=pad["absorbing"], g=scene.gravity,
                                 order=pad["order"])
        self.probes = scene.section("probes")
        self.overtopping = None
        ot = scene.section("overtopping")
        if ot:
            P = self.particles
            self.overtopping = OvertoppingCounter(ot["x"], ot["z_min"], P.mass / scene.rho0,
                                                  P.n_total, margin=0.5 * scene.dx)
        # the return of landed water through the paddle face (overtopping.return)
        self.returns = None
        if ot and ot["return"] == "recirculate":
            self.returns = ReturnFlow(self.particles.mass / scene.rho0, self.paddle.period)
        self.last_gauge_volume = 0.0  # overtopping volume at the previous gauge sample
        self.last_gauge_t = 0.0
        # the bodies fluid must not be found deep inside (guard): the solids, then the
        # paddle's column (its particles stay in place: walls and paddle are never removed)
        self.body_names = [f"solids[{i}]" for i in range(len(scene.solids))] + ["the paddle"]
        self._solid_vertices = boundaries.pack_polygons(scene.solids)
        pad_idx = np.flatnonzero(self.particles.kind == PADDLE)
        self._paddle = slice(pad_idx[0], pad_idx[-1] + 1) if pad_idx.size else None

    # --- measurements ---
    def gauge_values(self):
        P = self.particles
        f = P.kind == FLUID
        eta = diagnostics.surface_elevation(P.x[f], P.z[f], [g["x"] for g in self.gauges],
                                            self.scene.dx)
        pp = diagnostics.probe_pressure(P.x[f], P.z[f], P.p[f], [p["x"] for p in self.probes],
                                        [p["z"] for p in self.probes], self.scene.h)
        return eta, pp

    def next_dt(self):
        P = self.particles
        f = P.kind == FLUID
        u_max = float(np.sqrt((P.u[f] ** 2 + P.w[f] ** 2).max())) if np.any(f) else 0.0
        nu_max = self.scene.nu + (float(P.nu_t.max()) if P.n else 0.0)
        return stable_dt(self.scene.h, u_max, self.stepper.a_max, nu_max, self.cfl,
                         self.force_factor, self.dt_max)

    def paddle_face_eta(self):
        """η (m, from the still-water level) just in front of the paddle face."""
        P = self.particles
        f = P.kind == FLUID
        dx = self.scene.dx
        xg = self.paddle.x + 1.5 * dx
        z = diagnostics.surface_elevation(P.x[f], P.z[f], [xg], dx)[0]
        return z - self.still_water_level

    def overtopping_sample(self):
        """Cumulative overtopping volume (m²), the mean rate (m²/s) since the last gauge
        sample and the cumulative volume returned to the flume (m²); zeros for a scene
        without an overtopping line (or without a return)."""
        if self.overtopping is None:
            return 0.0, 0.0, 0.0
        v = self.overtopping.volume
        span = self.t - self.last_gauge_t
        rate = (v - self.last_gauge_volume) / span if span > 0 else 0.0
        self.last_gauge_volume, self.last_gauge_t = v, self.t
        returned = self.returns.returned_volume if self.returns is not None else 0.0
        return v, rate, returned

    def status_by_id(self):
        """Status flag per particle id (ACTIVE, OVERTOPPED, LEFT_DOMAIN) for the outputs:
        overtopped = counted by the overtopping line, whether still simulated or landed."""
        st = np.full(self.particles.n_total, ACTIVE, np.int8)
        st[np.asarray(self.left_domain, dtype=np.int64)] = LEFT_DOMAIN
        if self.overtopping is not None:
            st[self.overtopping.counted] = OVERTOPPED
        return st

    def _move_paddle(self, dt):
        """The paddle's motion over the step (its stage timer ``paddle``: the target
        motion, the absorption's face gauge and the return flow's inflow)."""
        if self.paddle is None:
            return None
        t0 = time.perf_counter()
        eta = None
        inflow = 0.0
        if self.paddle.absorbing or self.returns is not None:
            eta = self.paddle_face_eta()
        if self.returns is not None:
            depth = self.still_water_level - self.paddle_bed + (eta if np.isfinite(eta)
                                                                else 0.0)
            inflow = self.returns.pump(dt, depth)
        disp, u_new, a = self.paddle.advance(self.t, dt, eta if self.paddle.absorbing
                                             else None, inflow)
        # the mask is of the particles as they stand (fluid removal keeps paddle order)
        mask = self.particles.kind == PADDLE
        self.stepper.timers.add("paddle", time.perf_counter() - t0)
        return mask, disp, u_new, a

    def _count_overtopping(self, x_old, z_old):
        """Count the fluid that crossed the overtopping line during the step (the
        particles as they stood before it, in the same order: nothing was removed)."""
        P = self.particles
        f = P.kind == FLUID
        self.overtopping.update(P.ids[f], x_old[f], z_old[f], P.x[f], P.z[f])

    def _remove_escaped(self, x_old, z_old):
        """Fluid that left the domain, and overtopped water that has landed behind the
        structure, leave the computation. (x_old, z_old): the positions before the step,
        to tell fluid that left through an open end from fluid that jumped through a wall
        and out of the domain in one step (`_left_through_a_wall`)."""
        P = self.particles
        d = self.scene.domain
        fluid = P.kind == FLUID
        out = fluid & ~((P.x >= d["xmin"]) & (P.x <= d["xmax"])
                        & (P.z >= d["zmin"]) & (P.z <= d["zmax"]))
        # a non-finite position is not "outside": the guard reports it, nothing removes it
        out &= np.isfinite(P.x) & np.isfinite(P.z)
        if np.any(out):
            self._left_through_a_wall(np.flatnonzero(out), x_old, z_old)
        landed = np.zeros(P.n, bool)
        if self.overtopping is not None:
            landed = fluid & ~out & self.overtopping.landed(P.ids, P.x, P.z)
        if np.any(out) or np.any(landed):
            self.left_domain.extend(P.ids[out].tolist())
            self.landed.extend(P.ids[landed].tolist())
            if self.returns is not None:
                self.returns.land(P.ids[landed])
            keep = ~(out | landed)
            P.keep(keep)
            self.stepper.free = self.stepper.free[keep]

    def _return_water(self):
        """Once the return flow has moved the paddle a spacing forward, put a column of
        landed particles in the spacing in front of it, where its front layer stood, up
        to the level of the water beside it, and step the paddle back (`isph.recirculation`).
        Waits while fewer landed particles than the column needs are in the pipe."""
        dx = self.scene.dx
        if self.paddle.offset < dx:
            return
        t0 = time.perf_counter()
        P = self.particles
        fluid = P.kind == FLUID
        face = self.paddle.x
        beside = fluid & (P.x >= face) & (P.x < face + 1.5 * dx)
        if not np.any(beside):
            return
        top = P.z[beside].max()
        slots = np.flatnonzero((P.kind == PADDLE) & P.ppe_wall & (P.z <= top + 0.5 * dx))
        ids = self.returns.take_ids(slots.size)
        if ids is None:
            return
        self.overtopping.release(ids)
        P.add_fluid(ids, P.x[slots], P.z[slots], np.full(slots.size, self.paddle.u),
                    np.zeros(slots.size), P.p[slots], np.full(slots.size, self.scene.rho0))
        self.stepper.free = np.concatenate([self.stepper.free, np.zeros(slots.size, bool)])
        P.x[P.kind == PADDLE] -= dx
        self.paddle.step_back(dx)
        self.stepper.timers.add("paddle", time.perf_counter() - t0)

    def _bodies(self):
        """Vertices of the bodies for `boundaries.first_inside`: the solids' polygons, and
        the paddle's column as a rectangle around its particles where it stands now."""
        vx, vz, off = self._solid_vertices
        if self._paddle is None:
            return vx, vz, off
        P, h = self.particles, 0.5 * self.scene.dx
        px, pz = P.x[self._paddle], P.z[self._paddle]
        x0, x1, z0, z1 = px.min() - h, px.max() + h, pz.min() - h, pz.max() + h
        return (np.concatenate([vx, [x0, x1, x1, x0]]), np.concatenate([vz, [z0, z0, z1, z1]]),
                np.append(off, off[-1] + 4))

    def _escaped_through_a_wall(self):
        """(index, body name, depth in m) of the first fluid particle more than dx inside
        a body, or None."""
        t0 = time.perf_counter()
        P = self.particles
        a, k, depth = boundaries.first_inside(P.x, P.z, P.kind == FLUID, *self._bodies(),
                                              self.scene.dx)
        self.stepper.timers.add("wall_escape_guard", time.perf_counter() - t0)
        return None if a < 0 else (int(a), self.body_names[k], float(depth))

    def _left_through_a_wall(self, out, x_old, z_old):
        """Raise `InstabilityError` if the step of any particle of ``out`` (indices of
        fluid that has just left the domain) ran more than dx deep through a body: its
        straight path from (x_old, z_old) sampled every dx/4."""
        P, dx = self.particles, self.scene.dx
        x0, z0, x1, z1 = x_old[out], z_old[out], P.x[out], P.z[out]
        n = np.maximum(np.ceil(np.hypot(x1 - x0, z1 - z0) / (0.25 * dx)).astype(np.int64), 1)
        owner = np.repeat(np.arange(out.size), n + 1)
        s = np.arange(owner.size) - np.repeat(np.cumsum(n + 1) - (n + 1), n + 1)
        s = s / n[owner]
        sx, sz = x0[owner] + s * (x1 - x0)[owner], z0[owner] + s * (z1 - z0)[owner]
        k, b, _ = boundaries.first_inside(sx, sz, np.ones(sx.size, bool), *self._bodies(), dx)
        if k >= 0:
            i = out[owner[k]]
            raise InstabilityError(
                f"step {self.n_steps}, t={self.t:.4f} s: fluid particle id {int(P.ids[i])} "
                f"left the domain at (x={P.x[i]:.3f}, z={P.z[i]:.3f}) through "
                f"{self.body_names[b]}: its step from (x={x_old[i]:.3f}, z={z_old[i]:.3f}) "
                f"crossed the body")

    def _check_time_step(self, dt):
        """Before a step: stop if the step (and the stable one) fell below dt_min."""
        if dt < self.dt_floor and self.stable_dt_now < self.dt_floor:
            raise InstabilityError(
                f"step {self.n_steps}, t={self.t:.4f} s: time step {dt:.1e} s fell below "
                f"dt_min={self.dt_floor:.1e} s")

    def _check_state(self):
        """After a step: stop on a non-finite state, a failed pressure solve or fluid
        through a wall. (The state a step starts from is the one the last step checked,
        or a checkpoint of one, so it is not checked again.)"""
        P = self.particles
        bad = ~(np.isfinite(P.x) & np.isfinite(P.z) & np.isfinite(P.u) & np.isfinite(P.w)
                & np.isfinite(P.p))
        if np.any(bad):
            i = int(np.flatnonzero(bad)[0])
            raise InstabilityError(
                f"step {self.n_steps}, t={self.t:.4f} s: non-finite state at particle id "
                f"{int(P.ids[i])} (x={P.x[i]:.3f}, z={P.z[i]:.3f})")
        s = self.stepper.last_solve
        if not s.converged:
            raise InstabilityError(
                f"step {self.n_steps}, t={self.t:.4f} s: pressure solve did not converge "
                f"(relative residual {s.residual:.1e} after {s.iterations} iterations)")
        escaped = self._escaped_through_a_wall()
        if escaped is not None:
            i, body, depth = escaped
            raise InstabilityError(
                f"step {self.n_steps}, t={self.t:.4f} s: fluid particle id {int(P.ids[i])} "
                f"(x={P.x[i]:.3f}, z={P.z[i]:.3f}) is {depth:.3f} m inside {body}: it went "
                f"through the wall")

    # --- the loop ---
    def advance(self, dt, t_end=None):
        """One step of dt (s): guards, the paddle, the projection step, overtopping,
        removals and the clock (set to ``t_end`` when given, so a step lands exactly)."""
        self._check_time_step(dt)
        x_old, z_old = self.particles.x, self.particles.z  # the step makes new arrays
        self.stepper.step(dt, self._move_paddle(dt))
        if self.overtopping is not None:
            self._count_overtopping(x_old, z_old)
        self.t = t_end if t_end is not None else self.t + dt
        self.n_steps += 1
        self.dt_sum += dt
        self.dt_min = min(self.dt_min, self.stable_dt_now)
        self._remove_escaped(x_old, z_old)
        if self.returns is not None:
            self._return_water()
        self._check_state()

    def run(self, writer=None, checkpoint=None, checkpoint_wall_s=120.0):
        """Advance to the scene's duration, sending snapshots and gauges to ``writer``.

        ``checkpoint(sim)`` is called every ``checkpoint_interval`` of simulated time if
        the scene sets one, else every ``checkpoint_wall_s`` seconds of wall time.
        """
        sc = self.scene
        out_every = float(sc.data["output_interval"])
        gauge_every = float(sc.data["gauge_interval"])
        ckpt_every = sc.data.get("checkpoint_interval")
        bar = Progress(sc.duration, self.progress)
        t_wall0 = time.perf_counter()
        wall_before = self.wall_time_s
        last_ckpt_wall = t_wall0
        eps = 1e-9
        try:
            while True:
                if self.t >= self.next_gauge - eps:
                    if writer is not None:
                        writer.gauges(self.t, *self.gauge_values(),
                                      *self.overtopping_sample())
                    self.next_gauge = _next_time(self.t, gauge_every)
                at_end = self.t >= sc.duration - eps
                if self.t >= self.next_out - eps or (at_end and self.last_out < self.t):
                    if writer is not None:
                        writer.snapshot(self.t, self.particles, self.status_by_id())
                    self.last_out = self.t
                    self.next_out = _next_time(self.t, out_every)
                if at_end:
                    break
                if checkpoint is not None and self.n_steps > 0:
                    now = time.perf_counter()
                    due = (self.t >= self.next_checkpoint - eps if ckpt_every
                           else now - last_ckpt_wall >= checkpoint_wall_s)
                    if due:
                        self.wall_time_s = wall_before + now - t_wall0
                        checkpoint(self)
                        last_ckpt_wall = time.perf_counter()
                        if ckpt_every:
                            self.next_checkpoint = _next_time(self.t, float(ckpt_every))
                dt = self.stable_dt_now = self.next_dt()
                # land exactly on the next scheduled sample, so that records of different
                # runs share their time coordinate: the steps up to it are made equal
                # (never a sliver of a step: the density term of the PPE source scales as
                # 1/Δt², and a tiny step would turn a density error into a violent kick)
                target = min(self.next_gauge, self.next_out, sc.duration)
                remaining = target - self.t
                n_left = max(1, math.ceil(remaining / dt - 1e-9))
                dt = remaining / n_left
                landing = n_left == 1
                self.advance(dt, target if landing else None)
                bar.update(self.t, dt, self.stepper.last_solve.iterations, self.particles.n)
        finally:
            bar.close()
            self.wall_time_s = wall_before + time.perf_counter() - t_wall0
        return self

    # --- restart ---
    STATE_ARRAYS = ("x", "z", "u", "w", "p", "rho", "nu_t", "kind", "ids", "ppe_wall",
                    "backing", "nx", "nz")

    def state(self):
        """Everything needed to continue the run: a dict of numpy arrays and scalars."""
        P = self.particles
        st = {f"particles_{k}": getattr(P, k) for k in self.STATE_ARRAYS}
        st.update(
            mass=P.mass, n_total=P.n_total, t=self.t, n_steps=self.n_steps,
            dt_sum=self.dt_sum, dt_min=self.dt_min, wall_time_s=self.wall_time_s,
            left_domain=np.asarray(self.left_domain, dtype=np.int64),
            landed=np.asarray(self.landed, dtype=np.int64),
            last_gauge_volume=self.last_gauge_volume, last_gauge_t=self.last_gauge_t,
            next_out=self.next_out, next_gauge=self.next_gauge, last_out=self.last_out,
            next_checkpoint=self.next_checkpoint, a_max=self.stepper.a_max,
            free=self.stepper.free, wall_hits=self.stepper.wall_hits,
            timer_names=np.array(list(self.stepper.timers), dtype=str),
            timer_values=np.array(list(self.stepper.timers.values()), dtype=float),
        )
        if self.paddle is not None:
            st.update(paddle_x=self.paddle.x, paddle_u=self.paddle.u,
                      paddle_offset=self.paddle.offset)
        if self.overtopping is not None:
            st.update(self.overtopping.state())
        if self.returns is not None:
            st.update(self.returns.state())
        return st

    def restore(self, st):
        """Continue from a `state` dict (the scene must be the one the state came from)."""
        P = self.particles
        for k in self.STATE_ARRAYS:
            setattr(P, k, np.array(st[f"particles_{k}"]))
        P.mass = float(st["mass"])
        P.n_total = int(st["n_total"])
        self.t = float(st["t"])
        self.n_steps = int(st["n_steps"])
        self.dt_sum = float(st["dt_sum"])
        self.dt_min = float(st["dt_min"])
        self.wall_time_s = float(st["wall_time_s"])
        self.left_domain = [int(i) for i in st["left_domain"]]
        self.landed = [int(i) for i in st["landed"]]
        self.last_gauge_volume = float(st["last_gauge_volume"])
        self.last_gauge_t = float(st["last_gauge_t"])
        self.next_out = float(st["next_out"])
        self.next_gauge = float(st["next_gauge"])
        self.last_out = float(st["last_out"])
        self.next_checkpoint = float(st["next_checkpoint"])
        self.stepper.a_max = float(st["a_max"])
        self.stepper.free = np.array(st["free"], dtype=bool)
        self.stepper.wall_hits = int(st["wall_hits"])
        self.stepper.timers.clear()
        for name, value in zip(st["timer_names"], st["timer_values"]):
            self.stepper.timers[str(name)] = float(value)
        if self.paddle is not None:
            self.paddle.x = float(st["paddle_x"])
            self.paddle.u = float(st["paddle_u"])
            self.paddle.offset = float(st["paddle_offset"])
        if self.overtopping is not None:
            self.overtopping.restore(st)
        if self.returns is not None:
            self.returns.restore(st)

    def metadata(self):
        """What the run did, for the outputs' global attributes."""
        timers = dict(self.stepper.timers)
        total = sum(timers.values()) or 1.0
        return {
            "n_steps": self.n_steps,
            "wall_time_s": round(self.wall_time_s, 3),
            "dt_mean": self.dt_sum / max(self.n_steps, 1),
            "dt_min": self.dt_min if self.n_steps else 0.0,  # of the stable steps
            "physics_terms": " ".join(self.stepper.terms),
            "stage_time_share": " ".join(f"{k}={v / total:.3f}" for k, v in timers.items()),
            "particles_left_domain": len(self.left_domain),
            "particles_overtopped": self.overtopping.n_counted if self.overtopping else 0,
            "overtopping_volume_m2": self.overtopping.volume if self.overtopping else 0.0,
            "wall_guard_corrections": int(self.stepper.wall_hits),
            "overtopping_return": (self.scene.data["overtopping"]["return"]
                                   if self.overtopping else "none"),
            "particles_landed": len(self.landed),
            "particles_returned": self.returns.n_inserted if self.returns else 0,
            "returned_volume_m2": self.returns.returned_volume if self.returns else 0.0,
            "return_pipe_volume_m2": self.returns.pipe_volume if self.returns else 0.0,
        }
