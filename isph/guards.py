"""The run's guards: checks before and after each step that stop a run gone wrong with
`InstabilityError` and a one-line cause (when, what, where).

- Before a step: the time step (and the stable one) fell below ``time_step.dt_min``.
- After a step: a non-finite position, velocity or pressure; a pressure solve that did not
  converge; fluid through a wall.
- For fluid that has just left the domain: whether its step ran through a body on the way.

Through a wall: a fluid particle found inside a solid body (a `solids` polygon, or the
paddle's column) more than one spacing dx from its boundary. The pressure keeps fluid a
spacing off the wall particles and the no-penetration guard of the step
(`isph.boundaries`) puts back what comes within half a spacing of the first layer (which
sits dx/2 inside the body), so a healthy run never has fluid more than about dx/2 inside a
body; a particle deeper than dx has got past both. Fluid that leaves the domain is removed
(an open end, spray over the top), unless its step ran that deep through a body on the way
out. A body thinner than 2 dx has no such depth, and there the check sees nothing.

The guards never change the particles; they only read them (and time themselves).
"""

import time

import numpy as np

from . import boundaries
from .particles import FLUID, PADDLE


class InstabilityError(RuntimeError):
    """The run became unstable; the message says when, what and where."""


class Guards:
    """The checks of one run: the bodies fluid must not be found deep inside (the solids,
    then the paddle's column; walls and paddle particles are never removed, so the
    paddle's particles keep their slice) and the time-step floor ``dt_min`` (s)."""

    def __init__(self, scene, particles, dt_min):
        self.dx = scene.dx
        self.dt_min = float(dt_min)
        self.body_names = [f"solids[{i}]" for i in range(len(scene.solids))] + ["the paddle"]
        self._solid_vertices = boundaries.pack_polygons(scene.solids)
        pad = np.flatnonzero(particles.kind == PADDLE)
        self.paddle = slice(pad[0], pad[-1] + 1) if pad.size else None

    @staticmethod
    def _where(sim):
        return f"step {sim.clock.n_steps}, t={sim.clock.t:.4f} s"

    def bodies(self, particles):
        """Vertices of the bodies for `boundaries.first_inside`: the solids' polygons, and
        the paddle's column as a rectangle around its particles where it stands now."""
        vx, vz, off = self._solid_vertices
        if self.paddle is None:
            return vx, vz, off
        h = 0.5 * self.dx
        px, pz = particles.x[self.paddle], particles.z[self.paddle]
        x0, x1, z0, z1 = px.min() - h, px.max() + h, pz.min() - h, pz.max() + h
        return (np.concatenate([vx, [x0, x1, x1, x0]]), np.concatenate([vz, [z0, z0, z1, z1]]),
                np.append(off, off[-1] + 4))

    def before_step(self, sim, dt):
        """Stop if the step dt (s) and the stable one both fell below dt_min."""
        if dt < self.dt_min and sim.stable_dt_now < self.dt_min:
            raise InstabilityError(
                f"{self._where(sim)}: time step {dt:.1e} s fell below "
                f"dt_min={self.dt_min:.1e} s")

    def after_step(self, sim):
        """Stop on a non-finite state, a failed pressure solve or fluid through a wall.
        (The state a step starts from is the one the last step checked, or a checkpoint of
        one, so it is not checked again.)"""
        P = sim.particles
        bad = ~(np.isfinite(P.x) & np.isfinite(P.z) & np.isfinite(P.u) & np.isfinite(P.w)
                & np.isfinite(P.p))
        if np.any(bad):
            i = int(np.flatnonzero(bad)[0])
            raise InstabilityError(
                f"{self._where(sim)}: non-finite state at particle id "
                f"{int(P.ids[i])} (x={P.x[i]:.3f}, z={P.z[i]:.3f})")
        s = sim.stepper.last_solve
        if not s.converged:
            raise InstabilityError(
                f"{self._where(sim)}: pressure solve did not converge "
                f"(relative residual {s.residual:.1e} after {s.iterations} iterations)")
        escaped = self.escaped_through_a_wall(sim)
        if escaped is not None:
            i, body, depth = escaped
            raise InstabilityError(
                f"{self._where(sim)}: fluid particle id {int(P.ids[i])} "
                f"(x={P.x[i]:.3f}, z={P.z[i]:.3f}) is {depth:.3f} m inside {body}: it went "
                f"through the wall")

    def escaped_through_a_wall(self, sim):
        """(index, body name, depth in m) of the first fluid particle more than dx inside
        a body, or None (stage timer ``wall_escape_guard``)."""
        t0 = time.perf_counter()
        P = sim.particles
        a, k, depth = boundaries.first_inside(P.x, P.z, P.kind == FLUID, *self.bodies(P),
                                              self.dx)
        sim.stepper.timers.add("wall_escape_guard", time.perf_counter() - t0)
        return None if a < 0 else (int(a), self.body_names[k], float(depth))

    def left_through_a_wall(self, sim, out, x_old, z_old):
        """Stop if the step of any particle of ``out`` (indices of fluid that has just
        left the domain) ran more than dx deep through a body: its straight path from
        (x_old, z_old) sampled every dx/4."""
        P, dx = sim.particles, self.dx
        x0, z0, x1, z1 = x_old[out], z_old[out], P.x[out], P.z[out]
        n = np.maximum(np.ceil(np.hypot(x1 - x0, z1 - z0) / (0.25 * dx)).astype(np.int64), 1)
        owner = np.repeat(np.arange(out.size), n + 1)
        s = np.arange(owner.size) - np.repeat(np.cumsum(n + 1) - (n + 1), n + 1)
        s = s / n[owner]
        sx, sz = x0[owner] + s * (x1 - x0)[owner], z0[owner] + s * (z1 - z0)[owner]
        k, b, _ = boundaries.first_inside(sx, sz, np.ones(sx.size, bool), *self.bodies(P), dx)
        if k >= 0:
            i = out[owner[k]]
            raise InstabilityError(
                f"{self._where(sim)}: fluid particle id {int(P.ids[i])} "
                f"left the domain at (x={P.x[i]:.3f}, z={P.z[i]:.3f}) through "
                f"{self.body_names[b]}: its step from (x={x_old[i]:.3f}, z={z_old[i]:.3f}) "
                f"crossed the body")
