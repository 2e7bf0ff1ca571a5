"""One projection step of ISPH (eqs 6–9), calling only the terms the scene declared.

    prediction   u* = u_t + Δt (g + ν0∇²u + (1/ρ)∇·τ), then porous drag F implicitly,
                 r* = r_t + Δt u*                                              (eq 6)
    pressure     ∇·(∇P/ρ*) = S at r*, P = 0 on the free surface               (eq 9, 14)
    correction   u_{t+1} = u* − Δt ∇P/ρ*                                       (eq 7, 11)
    position     r_{t+1} = r_t + ½ Δt (u_t + u_{t+1})                         (eq 8)
    shifting     r_{t+1} += δr (optional), then the no-penetration guard

Wall particles are fixed (the paddle's move rigidly, `step(moving=…)`). The wall layer
that faces the fluid is in the pressure solve wherever it touches fluid; the layers
behind it extrapolate hydrostatically from each particle that sums over them
(`pressure_poisson.assemble`). In every sum a wall particle counts with the reference
density ρ0. The pressure gradient of eq 7 is the kernel-corrected (renormalised) one on
every fluid particle, eq 11 only where a particle has too few neighbours for it (spray);
`pressure_solver.gradient: symmetric` keeps eq 11 inside the fluid and the corrected one
on the free surface only. Eq 11 is not zero for a uniform pressure where the surface cuts
the kernel support: in the rows below the surface it adds a force of order g that does not
shrink with dx, and it damped a standing wave by 15 % a period at every spacing from 0.02
to 0.005 m (`tests/physics/test_standing_wave.py`).
Wall particles whose pressure is zero because they stand in the air ("dry": flagged
free, or backing one that is) count as air, not as wall, in the rows next to the surface
and in the renormalised gradient: at P = 0 they sit above the hydrostatic line that the
air extrapolation continues, and that excess pushed the fluid at a wall's waterline off
the wall (1.5 dx in 6 s of still water, which then went unstable).
The README's "The method" lists these choices and why.
"""

import math
import time

import numpy as np
from numba import njit, prange

from . import boundaries, free_surface, operators, pressure_poisson
from .kernels import SUPPORT
from .neighbours import kernel_pairs
from .particles import FLUID, WALL
from .physics import collision, porous, shifting, turbulence, viscosity

# side of the two-level PPE preconditioner's coarse cells, in particle spacings: on the
# paper case's system at t = 6.7 s it took 16 / 21 / 24 / 32 iterations at 2 / 3 / 4 / 6 dx
# (Jacobi alone 162); at 2 dx its factor cost more than the iterations saved
COARSE_CELL = 3.0


@njit(cache=True, parallel=True)
def has_neighbour(flag, start, index):
    """True for particles with at least one neighbour whose ``flag`` is set."""
    n = flag.shape[0]
    out = np.zeros(n, np.bool_)
    for a in prange(n):
        for k in range(start[a], start[a + 1]):
            if flag[index[k]]:
                out[a] = True
                break
    return out


@njit(cache=True)
def largest_acceleration(u_new, w_new, u, w, fluid, dt):
    """max |u_new − u| / Δt over the fluid particles (m/s², 0 without fluid): the
    projection's acceleration, for the force criterion of the next step, in one pass
    instead of four temporary arrays."""
    a_max = 0.0
    for i in range(fluid.shape[0]):
        if fluid[i]:
            a_max = max(a_max, math.hypot(u_new[i] - u[i], w_new[i] - w[i]) / dt)
    return a_max


class Timers(dict):
    """Wall-clock seconds per stage of the step."""

    def add(self, name, seconds):
        self[name] = self.get(name, 0.0) + seconds


class ProjectionStep:
    """Advances a `Particles` state by one time step; keeps per-stage timings.

    The terms that run are decided once from the scene (``terms``): gravity, the
    pressure projection and the centred position update always; laminar viscosity when
    ν > 0; SPS turbulence when `physics.turbulence` is `sps`; porous drag when the scene
    has `porous` zones; shifting when enabled; the collisions of surface particles with
    each other and with walls when `free_surface` gives their distances. A term that is
    off costs nothing: its kernels are never called. Each optional term has its own timer.
    """

    def __init__(self, scene, particles):
        self.scene = scene
        self.particles = particles
        self.h = scene.h
        self.dx = scene.dx
        self.rho0 = scene.rho0
        self.g = scene.gravity
        self.mass = particles.mass
        self.volume = self.mass / self.rho0
        self.radius = SUPPORT * self.h
        self.skin = 0.05 * self.dx
        ppe = scene.pressure_solver
        self.alpha = ppe.density_weight
        self.tolerance = ppe.tolerance
        self.max_iterations = ppe.max_iterations
        self.method = ppe.method
        self.renormalised = ppe.gradient == "renormalised"
        fs = scene.free_surface
        self.div_threshold = fs.divergence_threshold
        self.rho_threshold = fs.density_threshold
        self.collision_distance = fs.collision_distance * self.dx
        self.wall_collision_distance = fs.wall_collision_distance * self.dx
        self.clip_negative_pressure = fs.clip_negative_pressure
        sh = scene.shifting
        self.shifting = sh.enabled
        self.shift_coefficient = sh.coefficient
        self.shift_max = sh.max_fraction * self.dx
        self.shift_tangential = sh.surface == "tangential"
        self.viscous = scene.nu > 0.0
        self.sps = scene.physics.turbulence == "sps"
        self.smagorinsky = scene.physics.smagorinsky
        self.porous_zones = porous.zone_rates(scene.section("porous") or [], scene.nu)
        self.terms = ["pressure_projection"]
        if self.g != 0.0:
            self.terms.insert(0, "gravity")
        if self.viscous:
            self.terms.append("laminar_viscosity")
        if self.sps:
            self.terms.append("sps_turbulence")
        if self.porous_zones:
            self.terms.append("porous_drag")
        if self.shifting:
            self.terms.append("shifting")
        if self.collision_distance > 0.0:
            self.terms.append("surface_collisions")
        if self.wall_collision_distance > 0.0:
            self.terms.append("wall_collisions")
        self.timers = Timers()
        self.last_solve = pressure_poisson.SolveStats()
        self.free = np.zeros(particles.n, bool)
        self.a_max = 0.0
        self.wall_hits = 0  # corrections made by the no-penetration guard (particle-steps)
        # by particle id: corrected at least once (how many particles the guard concerns)
        self.wall_guarded = np.zeros(particles.n_total, bool)
        # the guard's faces per fixed wall particle (walls come first and never move, so
        # their indices hold while fluid is added and removed); the paddle keeps its normal
        self.guard_faces = boundaries.guard_faces(
            particles.x, particles.z, particles.kind == WALL, particles.ppe_wall,
            particles.nx, particles.nz, self.dx)
        self.refresh_density()

    def particles_removed(self, keep):
        """The particles were filtered by the mask ``keep`` (`Particles.keep`): the
        free-surface flags follow."""
        self.free = self.free[keep]

    def particles_added(self, n):
        """``n`` fluid particles were appended (`Particles.add_fluid`): not free surface
        until the next step's detection."""
        self.free = np.concatenate([self.free, np.zeros(n, bool)])

    def state(self):
        """What the step carries from one step to the next, for a checkpoint: the largest
        acceleration (m/s², for the next Δt), the free-surface flags, the guard's count
        and the stage timers."""
        return {"a_max": self.a_max, "free": self.free, "wall_hits": self.wall_hits,
                "wall_guarded": self.wall_guarded,
                "timer_names": np.array(list(self.timers), dtype=str),
                "timer_values": np.array(list(self.timers.values()), dtype=float)}

    def restore(self, st):
        """Continue from a `state` dict."""
        self.a_max = float(st["a_max"])
        self.free = np.array(st["free"], dtype=bool)
        self.wall_hits = int(st["wall_hits"])
        guarded = st.get("wall_guarded")  # absent from checkpoints of earlier versions
        self.wall_guarded = (np.array(guarded, dtype=bool) if guarded is not None
                             else np.zeros_like(self.wall_guarded))
        self.timers.clear()
        for name, value in zip(st["timer_names"], st["timer_values"]):
            self.timers[str(name)] = float(value)

    def refresh_density(self):
        """Summation density and the free-surface flags at the current positions."""
        P = self.particles
        pairs = kernel_pairs(P.x, P.z, np.ones(P.n, bool), self.radius, self.h)
        P.rho[:] = operators.density(pairs, self.mass, self.h)
        div_r = self._position_divergence(P.x, P.z, P.kind == FLUID, pairs)
        self.free = free_surface.detect(div_r, P.rho, self.rho0, self.div_threshold,
                                        self.rho_threshold)

    def _position_divergence(self, x, z, fluid, pairs):
        """∇·r of every particle, the wall particles in the air left out of the fluid's
        sums (`free_surface.dry_walls`)."""
        dry = free_surface.dry_walls(~fluid, fluid, z, self.particles.nz, pairs.start,
                                     pairs.index, 0.5 * self.dx)
        return operators.position_divergence(x, z, pairs, self.volume, fluid, dry)

    def _effective_density(self, rho, fluid):
        rho_eff = rho.copy()
        rho_eff[~fluid] = self.rho0
        return rho_eff

    def step(self, dt, moving=None):
        """Advance by dt (s). ``moving`` = (mask, displacement, velocity, acceleration)
        moves the flagged wall particles (the paddle) rigidly in x over the step (m, m/s,
        m/s² at the end of the step)."""
        P = self.particles
        T = self.timers
        fluid = P.kind == FLUID
        everyone = np.ones(P.n, bool)

        # --- neighbours and density at r_t, prediction (eq 6) ---
        t0 = time.perf_counter()
        pairs = kernel_pairs(P.x, P.z, everyone, self.radius, self.h)
        T.add("neighbours", time.perf_counter() - t0)
        t0 = time.perf_counter()
        rho_t = operators.density(pairs, self.mass, self.h)
        us = P.u.copy()
        ws = P.w.copy()
        ws[fluid] += dt * self.g
        T.add("prediction", time.perf_counter() - t0)
        if self.viscous or self.sps:
            rho_eff_t = self._effective_density(rho_t, fluid)
        if self.viscous and not self.sps:
            t0 = time.perf_counter()
            nu = np.full(P.n, self.scene.nu)
            ax, az = viscosity.viscous_acceleration(P.x, P.z, P.u, P.w, rho_eff_t, nu, pairs,
                                                    self.mass, self.h, fluid)
            us += dt * ax
            ws += dt * az
            T.add("laminar_viscosity", time.perf_counter() - t0)
        if self.sps:
            # with SPS on, the laminar term is summed in the strain rate's pass over the
            # pairs (the same bits as `viscosity.viscous_acceleration`), timed with SPS
            t0 = time.perf_counter()
            out = turbulence.sps_acceleration(P.x, P.z, P.u, P.w, rho_eff_t, pairs,
                                              self.mass, self.dx, self.smagorinsky, fluid,
                                              self.scene.nu, self.h)
            nu_t, ax, az = out[:3]
            if self.viscous:
                us += dt * out[3]
                ws += dt * out[4]
            P.nu_t[:] = nu_t
            us += dt * ax
            ws += dt * az
            T.add("sps_turbulence", time.perf_counter() - t0)
        if self.porous_zones:
            t0 = time.perf_counter()
            lin = np.zeros(P.n)
            quad = np.zeros(P.n)
            lin[fluid], quad[fluid] = porous.drag_rates(P.x[fluid], P.z[fluid],
                                                        self.porous_zones)
            porous.apply_drag(us, ws, lin, quad, dt)
            T.add("porous_drag", time.perf_counter() - t0)
        t0 = time.perf_counter()
        xs = P.x + dt * np.where(fluid, us, 0.0)
        zs = P.z + dt * np.where(fluid, ws, 0.0)
        gax = np.zeros(P.n)
        gaz = np.full(P.n, self.g)
        if moving is not None:
            mover, disp, u_mover, a_mover = moving
            xs[mover] += disp
            gax[mover] = -a_mover
        T.add("prediction", time.perf_counter() - t0)

        # --- neighbours and density at r* ---
        t0 = time.perf_counter()
        pairs = kernel_pairs(xs, zs, everyone, self.radius + self.skin, self.h)
        start, index = pairs.start, pairs.index
        T.add("neighbours", time.perf_counter() - t0)

        # --- pressure Poisson equation (eq 9) ---
        t0 = time.perf_counter()
        rho_star = operators.density(pairs, self.mass, self.h)
        rho_eff = self._effective_density(rho_star, fluid)
        div_r = self._position_divergence(xs, zs, fluid, pairs)
        free = free_surface.detect(div_r, rho_star, self.rho0, self.div_threshold,
                                   self.rho_threshold)
        at_surface = free_surface.walls_at_surface_level(
            ~fluid, free & fluid, zs, P.nz, start, index,
            free_surface.WATERLINE_TOLERANCE * self.dx)
        free |= at_surface
        wall_front = P.ppe_wall & has_neighbour(fluid, start, index)
        unknown = ~free & (fluid | wall_front)
        # walls enter the source with the velocity they would have if gravity acted on
        # them too (u_wall + Δt g): the hydrostatic part of the wall condition
        # (∂P/∂n = ρ g·n) is carried by the wall pressures, not by a spurious source.
        ws_src = np.where(fluid, ws, ws + dt * self.g)
        div_u = operators.divergence_difference(xs, zs, us, ws_src, rho_eff, pairs, self.mass)
        density_term = (self.rho0 - rho_t) / (self.rho0 * dt * dt)
        # the density error is the fluid's; where the free surface cuts the kernel
        # support the summation density is low without any expansion: no correction there
        near_surface = has_neighbour(free, start, index)
        density_term[~fluid | near_surface] = 0.0
        source = div_u / dt + self.alpha * density_term
        # wall particles outside the solve are extrapolated behind a wetted face: back
        # layers whose front particle is wet, and any other wall particle behind a wet
        # one and not above it (`boundaries.submerged_walls`)
        back = P.backing >= 0
        extrap = np.zeros(P.n, bool)
        extrap[back] = unknown[P.backing[back]]
        extrap |= boundaries.submerged_walls(~fluid & ~unknown & ~at_surface, unknown & ~fluid,
                                             xs, zs, P.nx, P.nz, start, index, 0.5 * self.dx)
        p_known = np.where(unknown, P.p, 0.0)
        # wall particles whose pressure is zero because they stand in the air (or back
        # one that does): next to the surface they are air, not wall
        dry = ~fluid & ~unknown & ~extrap
        A, b, row = pressure_poisson.assemble(xs, zs, rho_eff, p_known, source, unknown,
                                              pairs, self.mass, self.h, extrap,
                                              self.rho0, gax, gaz, near_surface,
                                              (0.0, self.g), dry, ~fluid)
        T.add("ppe_assembly", time.perf_counter() - t0)
        t0 = time.perf_counter()
        sol, stats = pressure_poisson.solve(A, b, P.p[unknown], self.tolerance,
                                            self.max_iterations, self.method,
                                            (xs[unknown], zs[unknown]),
                                            COARSE_CELL * self.dx, diagonal_first=True)
        T.add("ppe_solve", time.perf_counter() - t0)
        self.last_solve = stats

        # --- correction (eq 7) and centred position update (eq 8) ---
        t0 = time.perf_counter()
        p_new = np.zeros(P.n)
        p_new[unknown] = sol
        if self.clip_negative_pressure:
            # water next to a free surface holds no tension: the surface would give
            p_new[near_surface & (p_new < 0.0)] = 0.0
        # back layers: the pressure of their front particle plus the hydrostatic
        # difference (what the outputs show; the sums above extrapolate per pair)
        boundaries.back_layer_pressure(p_new, xs, zs, P.backing, self.rho0, gax, gaz)
        # the kernel-corrected gradient on all fluid (default), or eq 11 inside and the
        # corrected one on the free surface only (`pressure_solver.gradient: symmetric`)
        corrected = fluid if self.renormalised else fluid & free
        gx, gz = operators.pressure_gradient(xs, zs, p_new, rho_eff, pairs, self.mass,
                                             fluid & ~corrected, extrap, self.rho0, gax, gaz)
        operators.pressure_gradient_renormalised(xs, zs, p_new, rho_eff, pairs, self.mass,
                                                 self.volume, corrected, extrap, self.rho0,
                                                 gax, gaz, 0.1, dry, gx, gz)
        u_new = np.where(fluid, us - dt * gx, P.u)
        w_new = np.where(fluid, ws - dt * gz, P.w)
        if moving is not None:
            # the paddle ends the step at its new speed; for every wall particle (u_new,
            # w_new) is then the wall's velocity, which the wall collisions and the
            # guard read
            u_new[mover] = u_mover
        if self.collision_distance > 0.0:
            # surface particles that the zero pressure cannot keep apart
            du, dw = collision.collide(xs, zs, u_new, w_new, fluid, free, start, index,
                                       self.collision_distance)
            u_new += du
            w_new += dw
        if self.wall_collision_distance > 0.0:
            # surface particles landing on a solid face, which the wall's pressure stops
            # only after a few steps (timed as its own term)
            T.add("correction", time.perf_counter() - t0)
            t0 = time.perf_counter()
            du, dw = collision.collide_walls(xs, zs, u_new, w_new, fluid, free, P.ppe_wall,
                                             P.nx, P.nz, u_new, w_new, start, index,
                                             self.wall_collision_distance, self.dx)
            u_new += du
            w_new += dw
            T.add("wall_collisions", time.perf_counter() - t0)
            t0 = time.perf_counter()
        x_new = P.x + 0.5 * dt * (P.u + u_new)
        z_new = P.z + 0.5 * dt * (P.w + w_new)
        if moving is not None:
            x_new[mover] = xs[mover]
        self.a_max = largest_acceleration(u_new, w_new, P.u, P.w, fluid, dt)
        T.add("correction", time.perf_counter() - t0)

        if self.shifting:
            t0 = time.perf_counter()
            # the concentration gradient at r_{t+1}, over the lists found at r* (within
            # their skin: the two positions differ by ½ Δt² |a|)
            dxs, dzs = shifting.shift(x_new, z_new, u_new, w_new, start, index, self.volume,
                                      self.h, self.dx, dt, self.shift_coefficient,
                                      self.shift_max, fluid, free, self.shift_tangential)
            x_new += dxs
            z_new += dzs
            T.add("shifting", time.perf_counter() - t0)

        t0 = time.perf_counter()
        hit = boundaries.no_penetration(
            x_new, z_new, u_new, w_new, fluid, P.ppe_wall, *self.guard_faces, u_new, w_new,
            start, index, 0.5 * self.dx)
        guarded = hit > 0
        self.wall_hits += int(np.count_nonzero(guarded))
        self.wall_guarded[P.ids[guarded]] = True
        T.add("correction", time.perf_counter() - t0)

        P.x, P.z, P.u, P.w, P.p, P.rho = x_new, z_new, u_new, w_new, p_new, rho_star
        self.free = free
        return stats
