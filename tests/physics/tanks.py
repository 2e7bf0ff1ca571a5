"""Closed tanks of still water drawn as a user would draw them: a bed and two side walls of
any thickness, faces anywhere relative to the particle lattice, the outer faces open to
the domain around the tank. Used by `test_still_water_walls.py` (the cheap corner of the
matrix) and by `tests/validation/still_water_matrix.py` (the whole matrix)."""

import math

import numpy as np

from isph import geometry, operators
from isph import scene as scene_mod
from isph.neighbours import kernel_pairs
from isph.particles import FLUID, from_scene
from isph.simulation import Simulation

WIDTH, WALL_HEIGHT, MARGIN = 0.8, 0.8, 0.1  # m


SLOPE_RISE = 0.4  # m: a beach in the tank rises this high, above the water


def still_tank(dx, thickness, depth, offset=0.0, duration=10.0, u_shape=False, slope=None,
               sloped_faces="lattice", free_surface=None):
    """The scene of a tank ``WIDTH`` wide filled to ``depth`` (m) with walls and bed
    ``thickness`` spacings thick, its inner faces ``offset`` spacings off the lattice's
    cell edges; ``u_shape``: one U polygon instead of three abutting rectangles;
    ``slope``: a beach of 1:``slope`` against the right-hand wall, from the bed to
    `SLOPE_RISE` above it, or lower where its toe would come closer than WIDTH/4 to the
    left wall (a solid triangle, its face off the lattice's axes), its walls built as
    ``sloped_faces`` says (the scene's ``walls.sloped_faces``); ``free_surface``: the
    scene's `free_surface` section (its defaults when None)."""
    t = thickness * dx
    x0 = z0 = offset * dx
    x1, top = x0 + WIDTH, z0 + WALL_HEIGHT
    if u_shape:
        solids = [{"polygon": [[x0 - t, z0 - t], [x1 + t, z0 - t], [x1 + t, top], [x1, top],
                               [x1, z0], [x0, z0], [x0, top], [x0 - t, top]]}]
    else:
        solids = [{"polygon": [[x0 - t, z0 - t], [x1 + t, z0 - t], [x1 + t, z0],
                               [x0 - t, z0]]},
                  {"polygon": [[x0 - t, z0], [x0, z0], [x0, top], [x0 - t, top]]},
                  {"polygon": [[x1, z0], [x1 + t, z0], [x1 + t, top], [x1, top]]}]
    if slope is not None:
        rise = min(SLOPE_RISE, 0.75 * WIDTH / slope)  # the toe at least WIDTH/4 from x0
        solids.append({"polygon": [[x1 - slope * rise, z0], [x1, z0], [x1, z0 + rise]]})
    return scene_mod.from_dict({
        "name": "still_tank", "dx": dx, "duration": duration,
        "output_interval": duration / 20,
        "domain": {"xmin": x0 - t - MARGIN, "xmax": x1 + t + MARGIN,
                   "zmin": z0 - t - MARGIN, "zmax": top + MARGIN},
        "fluid_regions": [{"box": [x0, z0, x1, z0 + depth]}],
        "solids": solids,
        "walls": {"sloped_faces": sloped_faces},
        "free_surface": free_surface or {},
    })


def density_beside_the_beach(scene, z_low, z_high):
    """The set-up particles of a tank with a beach (`still_tank(..., slope=...)`): the
    fluid within 3 dx in front of the beach's face with z_low < z < z_high (m), and its
    summation density over ρ0 less one. Returns (particles, selection, departure)."""
    P = from_scene(scene)
    rho = operators.density(kernel_pairs(P.x, P.z, np.ones(P.n, bool), 2 * scene.h,
                                         scene.h), P.mass, scene.h)
    x0, z0, _, _, n_x, n_z = geometry.sloped_faces(scene.solids, scene.domain)[0]
    s = (P.x - x0) * n_x + (P.z - z0) * n_z
    beside = (P.kind == FLUID) & (s < 3 * scene.dx) & (P.z < z_high) & (P.z > z_low)
    return P, beside, rho[beside] / scene.rho0 - 1.0


class Stillness:
    """A writer that keeps, per snapshot, the fastest fluid particle's speed (m/s)."""

    def __init__(self):
        self.speeds = []

    def snapshot(self, t, particles, status=None):
        f = particles.kind == FLUID
        self.speeds.append(float(np.hypot(particles.u[f], particles.w[f]).max()))

    def gauges(self, *args, **kwargs):
        pass


def run_still(scene, depth):
    """Run a still tank; returns a dict: the largest speed over the run as a fraction of
    √(g d) (``speed``), the largest relative departure of the pressure from hydrostatic at
    depths of 3 dx and more at the end (``pressure``), fluid particles lost and the wall
    guard's corrections."""
    sim = Simulation(scene, progress=False)
    n0 = sim.particles.n_fluid
    rec = Stillness()
    sim.run(rec)
    P = sim.particles
    fluid = P.kind == FLUID
    z_s = P.z[fluid & sim.stepper.free].mean()
    deep = fluid & (P.z < z_s - 3 * scene.dx)
    ref = scene.rho0 * abs(scene.gravity) * (z_s - P.z[deep])
    return {"speed": max(rec.speeds) / math.sqrt(abs(scene.gravity) * depth),
            "pressure": float(np.abs(P.p[deep] / ref - 1).max()),
            "lost": n0 - P.n_fluid, "guard": int(sim.stepper.wall_hits),
            "particles": P.n}
