"""The parts of a run that act around the projection step, each called by `Simulation`
at defined points of every step (as PySPH's pre- and post-step callbacks):

1. ``before_step(sim, dt)``: before the projection step; may return the motion of the
   paddle's particles over the step (mask, displacement m, velocity m/s, acceleration
   m/s²), which the projection step applies;
2. ``after_step(sim, x_old, z_old, remove)``: after it, on the particles as they stood
   (nothing removed yet; ``x_old``, ``z_old``: the positions before the step, m); a part
   marks in the boolean array ``remove`` the fluid that leaves the computation, and the
   simulation removes all of it at once;
3. ``after_removal(sim)``: after the removal (particles may be added here).

Each part keeps its own books and gives them to the checkpoint (``state``/``restore``)
and to the outputs' attributes (``metadata``). A scene that has no paddle, no overtopping
line or no return has no such part, and it costs nothing.

- `Outflow`: fluid that left the domain (an open end, spray over the top).
- `Wavemaker`: the piston paddle (`isph.paddle`), with its absorption's face gauge.
- `OvertoppingLine`: the overtopping count (`isph.overtopping`) and the removal of
  overtopped water that has landed behind the structure.
- `WaterReturn`: the return of landed water through the paddle face
  (`isph.recirculation`, ``overtopping.return: recirculate``).
"""

import math
import time

import numpy as np

from . import diagnostics
from .overtopping import OvertoppingCounter
from .paddle import Paddle
from .particles import FLUID, PADDLE, paddle_column
from .recirculation import ReturnFlow


class StepPart:
    """A part of the step that does nothing at any point (the base of the others)."""

    def before_step(self, sim, dt):
        return None

    def after_step(self, sim, x_old, z_old, remove):
        pass

    def after_removal(self, sim):
        pass

    def state(self):
        return {}

    def restore(self, st):
        pass

    def metadata(self):
        return {}


class Outflow(StepPart):
    """Fluid outside the scene's domain leaves the computation (its ids in
    ``left_domain``), unless its step ran through a body on the way out
    (`isph.guards.Guards.left_through_a_wall` stops the run then)."""

    def __init__(self, domain):
        self.domain = domain
        self.left_domain = []

    def after_step(self, sim, x_old, z_old, remove):
        P, d = sim.particles, self.domain
        out = (P.kind == FLUID) & ~((P.x >= d["xmin"]) & (P.x <= d["xmax"])
                                    & (P.z >= d["zmin"]) & (P.z <= d["zmax"]))
        # a non-finite position is not "outside": the guard reports it, nothing removes it
        out &= np.isfinite(P.x) & np.isfinite(P.z)
        if np.any(out):
            sim.guards.left_through_a_wall(sim, np.flatnonzero(out), x_old, z_old)
            self.left_domain.extend(P.ids[out].tolist())
            remove |= out

    def state(self):
        return {"left_domain": np.asarray(self.left_domain, dtype=np.int64)}

    def restore(self, st):
        self.left_domain = [int(i) for i in st["left_domain"]]

    def metadata(self):
        return {"particles_left_domain": len(self.left_domain)}


class Wavemaker(StepPart):
    """The piston paddle of the scene's ``paddle`` section: its target motion, the
    absorption's gauge just in front of the face and, where water is returned, the
    return's inflow on top (stage timer ``paddle``). ``paddle_bed``,
    ``still_water_level``: z (m) of the bed and of the water at the paddle at set-up."""

    def __init__(self, scene, particles):
        pad = scene.paddle
        f = particles.kind == FLUID
        _, _, _, _, self.paddle_bed, self.still_water_level = paddle_column(
            scene, particles.x[f], particles.z[f])
        self.dx = scene.dx
        self.paddle = Paddle(pad.x, pad.height, pad.period, pad.depth, stroke=pad.stroke,
                             ramp_periods=pad.ramp_periods, absorbing=pad.absorbing,
                             g=scene.gravity, order=pad.order,
                             second_order_gain=pad.second_order_gain or 1.0,
                             mass_transport_gain=pad.mass_transport_gain or 0.0)
        self.inflow = None  # a `WaterReturn`, when the scene returns landed water

    def face_eta(self, particles):
        """η (m, from the still-water level) just in front of the paddle face."""
        f = particles.kind == FLUID
        z = diagnostics.surface_elevation(particles.x[f], particles.z[f],
                                          [self.paddle.x + 1.5 * self.dx], self.dx)[0]
        return z - self.still_water_level

    def before_step(self, sim, dt):
        t0 = time.perf_counter()
        P = sim.particles
        eta = None
        inflow = 0.0
        if self.paddle.absorbing or self.inflow is not None:
            eta = self.face_eta(P)
        if self.inflow is not None:
            depth = self.still_water_level - self.paddle_bed + (eta if np.isfinite(eta)
                                                                else 0.0)
            inflow = self.inflow.pump(dt, depth)
        disp, u_new, a = self.paddle.advance(sim.clock.t, dt, eta if self.paddle.absorbing
                                             else None, inflow)
        # the mask is of the particles as they stand (fluid removal keeps paddle order)
        mask = P.kind == PADDLE
        sim.stepper.timers.add("paddle", time.perf_counter() - t0)
        return mask, disp, u_new, a

    def state(self):
        return {"paddle_x": self.paddle.x, "paddle_u": self.paddle.u,
                "paddle_offset": self.paddle.offset}

    def restore(self, st):
        self.paddle.x = float(st["paddle_x"])
        self.paddle.u = float(st["paddle_u"])
        self.paddle.offset = float(st["paddle_offset"])


class OvertoppingLine(StepPart):
    """The overtopping count across the scene's ``overtopping`` line (a margin of half a
    spacing, `isph.overtopping`), the mean rate between gauge samples, and the removal of
    counted water that has landed behind the structure (its ids in ``landed``; handed to
    the return, where there is one)."""

    def __init__(self, scene, particles):
        ot = scene.overtopping
        self.counter = OvertoppingCounter(ot.x, ot.z_min, particles.mass / scene.rho0,
                                          particles.n_total, margin=0.5 * scene.dx)
        self.return_mode = ot.return_mode
        self.landed = []
        self.returns = None  # a `WaterReturn`, when the scene returns landed water
        self.last_sample_volume = 0.0  # m², at the previous gauge sample
        self.last_sample_t = 0.0       # s

    def after_step(self, sim, x_old, z_old, remove):
        P = sim.particles
        fluid = P.kind == FLUID
        self.counter.update(P.ids[fluid], x_old[fluid], z_old[fluid], P.x[fluid], P.z[fluid])
        landed = fluid & ~remove & self.counter.landed(P.ids, P.x, P.z)
        if np.any(landed):
            self.landed.extend(P.ids[landed].tolist())
            if self.returns is not None:
                self.returns.flow.land(P.ids[landed])
            remove |= landed

    def sample(self, t):
        """The cumulative volume (m²) and the mean rate (m²/s) since the previous sample."""
        v = self.counter.volume
        span = t - self.last_sample_t
        rate = (v - self.last_sample_volume) / span if span > 0 else 0.0
        self.last_sample_volume, self.last_sample_t = v, t
        return v, rate

    def state(self):
        return {"landed": np.asarray(self.landed, dtype=np.int64),
                "last_gauge_volume": self.last_sample_volume,
                "last_gauge_t": self.last_sample_t, **self.counter.state()}

    def restore(self, st):
        self.landed = [int(i) for i in st["landed"]]
        self.last_sample_volume = float(st["last_gauge_volume"])
        self.last_sample_t = float(st["last_gauge_t"])
        self.counter.restore(st)

    def metadata(self):
        return {"particles_overtopped": self.counter.n_counted,
                "overtopping_volume_m2": self.counter.volume,
                "overtopping_return": self.return_mode,
                "particles_landed": len(self.landed)}


class WaterReturn(StepPart):
    """The return pipe (`isph.recirculation.ReturnFlow`): the landed water is pumped back
    as an inflow through the paddle face, and once the paddle has moved a spacing forward
    a column of landed particles takes the spacing in front of it."""

    def __init__(self, scene, particles, wavemaker, line, still_water_length):
        paddle = wavemaker.paddle
        # the flume's long-wave crossing, L/√(g d) (s), L the still-water surface's length
        crossing = still_water_length / math.sqrt(paddle.g * paddle.depth)
        self.flow = ReturnFlow(particles.mass / scene.rho0, paddle.period, crossing)
        self.dx = scene.dx
        self.rho0 = scene.rho0
        self.wavemaker = wavemaker
        self.line = line
        wavemaker.inflow = self
        line.returns = self

    def pump(self, dt, depth):
        """The inflow velocity (m/s) over a step dt (s) with ``depth`` (m) at the face."""
        return self.flow.pump(dt, depth)

    def after_removal(self, sim):
        """Once the return flow has moved the paddle a spacing forward, put a column of
        landed particles in the spacing in front of it, where its front layer stood, up
        to the level of the water beside it, and step the paddle back. Waits while fewer
        landed particles than the column needs are in the pipe."""
        paddle, dx = self.wavemaker.paddle, self.dx
        if paddle.offset < dx:
            return
        t0 = time.perf_counter()
        P = sim.particles
        fluid = P.kind == FLUID
        face = paddle.x
        beside = fluid & (P.x >= face) & (P.x < face + 1.5 * dx)
        if not np.any(beside):
            return
        top = P.z[beside].max()
        slots = np.flatnonzero((P.kind == PADDLE) & P.ppe_wall & (P.z <= top + 0.5 * dx))
        ids = self.flow.take_ids(slots.size)
        if ids is None:
            return
        self.line.counter.release(ids)
        P.add_fluid(ids, P.x[slots], P.z[slots], np.full(slots.size, paddle.u),
                    np.zeros(slots.size), P.p[slots], np.full(slots.size, self.rho0))
        sim.stepper.particles_added(slots.size)
        P.x[P.kind == PADDLE] -= dx
        paddle.step_back(dx)
        sim.stepper.timers.add("paddle", time.perf_counter() - t0)

    def state(self):
        return self.flow.state()

    def restore(self, st):
        self.flow.restore(st)

    def metadata(self):
        return {"particles_returned": self.flow.n_inserted,
                "returned_volume_m2": self.flow.returned_volume,
                "return_pipe_volume_m2": self.flow.pipe_volume}


def from_scene(scene, particles, still_water_length):
    """The parts the scene declares, in the order they act: the outflow, then the paddle,
    the overtopping line and the return where the scene has them (the return's lead
    takes the flume's crossing from the still-water surface's ``still_water_length``,
    m, `diagnostics.still_water_length`)."""
    parts = [Outflow(scene.domain)]
    wavemaker = line = None
    if scene.paddle is not None:
        wavemaker = Wavemaker(scene, particles)
        parts.append(wavemaker)
    if scene.overtopping is not None:
        line = OvertoppingLine(scene, particles)
        parts.append(line)
        if scene.overtopping.return_mode == "recirculate":
            parts.append(WaterReturn(scene, particles, wavemaker, line,
                                     still_water_length))
    return parts
